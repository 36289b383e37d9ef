#!/usr/bin/env python3
"""The package as its users get it (ctest python.package; docs/PYTHON.md, "Installing").

Creates a virtual environment (python3 -m venv --system-site-packages: Debian's numpy and
pytest stay visible) in a temporary directory, pip-installs this repository into it offline
(--no-build-isolation --no-index) from a copy of the source tree, checks the installed
metadata (version = VERSION, licence MIT, LICENSE shipped), `aags.__version__` and
`aags --version`, and runs the pytest suite tests/python with that environment's Python and
no PYTHONPATH, from a directory outside the source tree; the suite checks that `aags` is
imported from the environment (AAGS_EXPECT_PACKAGE_UNDER). The extension is taken from the
build directory given (setup.py's AAGS_CMAKE_BUILD_DIR: brought up to date, not rebuilt).

    tests/python_package_test.py --source . --build build --cli build/aags
"""
import argparse
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import time


def run(command, **kwargs):
    print("+", " ".join(str(c) for c in command), flush=True)
    return subprocess.run([str(c) for c in command], check=True, **kwargs)


def copy_source(source, destination):
    # The source tree without build directories, VCS data or files of earlier installs.
    ignore_top = shutil.ignore_patterns("build*", ".git", "results", "out", "dist", "*.egg-info")
    ignore_all = shutil.ignore_patterns("__pycache__", "*.pyc", "_aags*.so", "*.egg-info")

    def ignore(directory, names):
        ignored = set(ignore_all(directory, names))
        if pathlib.Path(directory) == source:
            ignored |= set(ignore_top(directory, names))
        return ignored

    shutil.copytree(source, destination, ignore=ignore)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--source", type=pathlib.Path, required=True)
    parser.add_argument("--build", type=pathlib.Path, required=True)
    parser.add_argument("--cli", type=pathlib.Path, required=True)
    args = parser.parse_args()
    source, build = args.source.resolve(), args.build.resolve()
    start = time.monotonic()
    with tempfile.TemporaryDirectory(prefix="aags-venv-") as scratch:
        scratch = pathlib.Path(scratch)
        copy_source(source, scratch / "src")
        venv = scratch / "venv"
        run([sys.executable, "-m", "venv", "--system-site-packages", venv])
        python = venv / "bin" / "python"
        env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
        env["AAGS_CMAKE_BUILD_DIR"] = str(build)
        run([python, "-m", "pip", "install", "--no-build-isolation", "--no-index", "--no-cache-dir", "-q",
             scratch / "src"], env=env, cwd=scratch)

        version = (source / "VERSION").read_text().strip()
        check = ("import importlib.metadata as m, aags, sys; d = m.distribution('aags'); "
                 "print(aags.__version__, d.version, d.metadata['License'], aags.__file__, "
                 "any(str(f).endswith('LICENSE') for f in d.files))")
        out = run([python, "-c", check], env=env, cwd=scratch, capture_output=True, text=True).stdout.split()
        print("installed:", out)
        module_version, dist_version, licence, location, has_license = out
        assert module_version == dist_version == version, (module_version, dist_version, version)
        assert licence == "MIT" and has_license == "True", (licence, has_license)
        assert pathlib.Path(location).resolve().is_relative_to(venv.resolve()), location
        cli = run([args.cli, "--version"], capture_output=True, text=True).stdout.strip()
        assert cli == f"aags {version}", cli

        # The suite, against the installed package (test_package.py checks where aags comes
        # from: pytest puts tests/python itself on sys.path, not the source's python/).
        tests = source / "tests" / "python"
        env.update(AAGS_CLI=str(args.cli.resolve()), AAGS_SOURCE_DIR=str(source), AAGS_BUILD_DIR=str(build),
                   AAGS_EXPECT_PACKAGE_UNDER=str(venv))
        run([python, "-B", "-m", "pytest", "-q", "-p", "no:cacheprovider", tests], env=env, cwd=scratch)
    print(f"python.package: {time.monotonic() - start:.1f} s", flush=True)


if __name__ == "__main__":
    main()
