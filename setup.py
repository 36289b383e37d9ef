"""The compiled part of the Python package: setuptools builds the extension aags._aags with
this repository's CMake build (python/CMakeLists.txt), so there is one build description.

The rest is declared in pyproject.toml. Environment variables:
  AAGS_CMAKE_BUILD_DIR  an already configured build directory to reuse (e.g. build/): only
                        its target aags_python is brought up to date and copied, nothing is
                        recompiled that the directory already holds.
  CMAKE_ARGS            extra arguments of the configure step of a fresh build.
  CMAKE_CXX_COMPILER_LAUNCHER  (read by CMake) the compiler launcher; ccache when it is
                        installed and this is unset.
Without AAGS_CMAKE_BUILD_DIR, setuptools' temporary directory holds a fresh build of the
library and the extension only (no tests, benchmarks or command-line tool are compiled).
"""
import os
import pathlib
import shlex
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).resolve().parent


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build_dir = os.environ.get("AAGS_CMAKE_BUILD_DIR")
        if build_dir:
            build_dir = pathlib.Path(build_dir).resolve()
        else:
            build_dir = pathlib.Path(self.build_temp).resolve() / "cmake"
            configure = ["cmake", "-S", str(ROOT), "-B", str(build_dir), "-DCMAKE_BUILD_TYPE=Release",
                         f"-DPYTHON_EXECUTABLE={sys.executable}", "-DAAGS_BUILD_TESTS=OFF",
                         "-DAAGS_BUILD_BENCHMARKS=OFF", "-DAAGS_BUILD_PYTHON=ON"]
            if shutil.which("ninja"):
                configure += ["-G", "Ninja"]
            if shutil.which("ccache") and "CMAKE_CXX_COMPILER_LAUNCHER" not in os.environ:
                configure += ["-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"]
            configure += shlex.split(os.environ.get("CMAKE_ARGS", ""))
            subprocess.run(configure, check=True)
        subprocess.run(["cmake", "--build", str(build_dir), "--target", "aags_python"], check=True)

        package = build_dir / "python" / "aags"
        built = sorted(package.glob("_aags*.so"))
        if not built:
            raise RuntimeError(f"the CMake build in {build_dir} made no python/aags/_aags*.so "
                               "(is pybind11-dev installed? CMake says so when it is missing)")
        target = pathlib.Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(built[0], target)
        # The type stub CMake puts beside the extension (python/aags.pyi).
        shutil.copyfile(package / "__init__.pyi", target.parent / "__init__.pyi")


# setuptools' own build directory is not the CMake build's build/.
setup(ext_modules=[Extension("aags._aags", sources=[])], cmdclass={"build_ext": CMakeBuild},
      options={"build": {"build_base": "build-python"}})
