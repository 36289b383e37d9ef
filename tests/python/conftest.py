"""Shared fixtures of the Python tests (run by ctest as python.pytest, with Debian's pytest).

ctest sets PYTHONPATH to the build's python/ directory (the module aags) and AAGS_CLI to the
command-line tool of the same build; run by hand:
    PYTHONPATH=build/python AAGS_CLI=build/aags /usr/bin/python3 -m pytest -q tests/python
"""
import os
import pathlib

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("AAGS_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))


@pytest.fixture(scope="session")
def cli():
    """Path of the `aags` command-line tool of this build."""
    path = pathlib.Path(os.environ.get("AAGS_CLI", SOURCE_DIR / "build" / "aags"))
    if not path.is_file():
        pytest.fail(f"the aags CLI is not at {path}: set AAGS_CLI (ctest does)")
    return str(path)
