"""The package's identity: its version (the VERSION file, also `aags --version`) and where it
is imported from (python.package runs this suite against a pip-installed copy)."""
import os
import pathlib
import subprocess

import aags
from conftest import SOURCE_DIR


def test_version_is_the_version_file_and_the_cli_s(cli):
    version = (SOURCE_DIR / "VERSION").read_text().strip()
    assert aags.__version__ == version
    run = subprocess.run([cli, "--version"], capture_output=True, text=True, timeout=30)
    assert run.returncode == 0 and run.stdout.strip() == f"aags {version}"


def test_package_is_imported_from_where_the_run_expects():
    # ctest's python.package sets AAGS_EXPECT_PACKAGE_UNDER to its virtual environment;
    # python.pytest runs the build tree's package (build/python/aags).
    expected = os.environ.get("AAGS_EXPECT_PACKAGE_UNDER") or os.environ.get("AAGS_BUILD_DIR")
    location = pathlib.Path(aags.__file__).resolve()
    assert location.name == "__init__.py" and location.parent.name == "aags"
    assert pathlib.Path(aags._aags.__file__).resolve().parent == location.parent
    if expected:
        assert location.is_relative_to(pathlib.Path(expected).resolve()), (location, expected)


def test_extension_names_present_themselves_as_aags():
    assert aags.AAGS.__module__ == "aags" and aags.SailingState.__module__ == "aags"
    assert aags.GymModel.__module__ == "aags.gym" and callable(aags.run_episode)
