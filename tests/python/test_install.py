"""`cmake --install` puts the package where the documented PYTHONPATH finds it (docs/PYTHON.md)."""
import os
import pathlib
import subprocess
import sys

import pytest


def test_installed_module_imports(tmp_path):
    build = os.environ.get("AAGS_BUILD_DIR")
    if not build:
        pytest.skip("AAGS_BUILD_DIR not set (ctest sets it)")
    prefix = tmp_path / "prefix"
    run = subprocess.run(["cmake", "--install", build, "--prefix", str(prefix)], capture_output=True, text=True,
                         timeout=300)
    assert run.returncode == 0, run.stderr
    site = prefix / os.environ.get("AAGS_PYTHON_INSTALL_DIR",
                                   f"lib/python{sys.version_info[0]}.{sys.version_info[1]}/site-packages")
    package = site / "aags"
    assert any(package.glob("_aags*.so")) and (package / "__init__.pyi").is_file()
    assert (package / "gym.py").is_file() and (package / "episodes.py").is_file()
    code = "import aags; print(aags.__file__); print(aags.UCT(aags.GridTunnel(), budget=50).plan((25, 5)).samples)"
    env = dict(os.environ, PYTHONPATH=str(site))
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, cwd=tmp_path,
                         timeout=60)
    assert run.returncode == 0, run.stderr
    location, samples = run.stdout.split()
    assert pathlib.Path(location).parent == package and samples == "50"
