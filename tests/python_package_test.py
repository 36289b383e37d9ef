#!/usr/bin/env python3
"""The package as its users get it (ctest python.package; docs/PYTHON.md, "Installing").

Creates a virtual environment (python3 -m venv --system-site-packages: Debian's numpy and
pytest stay visible) in a temporary directory, pip-installs this repository into it offline
(--no-build-isolation --no-index) from a copy of the source tree, checks the installed
metadata (version = VERSION, licence MIT, LICENSE shipped), `aags.__version__` and
`aags --version`, the environment's own `aags` command (on its PATH, the same version as
build/aags, running and reporting a study of a Python model with 2 workers), and runs the pytest suite tests/python with that environment's Python and
no PYTHONPATH, from a directory outside the source tree; the suite checks that `aags` is
imported from the environment (AAGS_EXPECT_PACKAGE_UNDER). The extension is taken from the
build directory given (setup.py's AAGS_CMAKE_BUILD_DIR: brought up to date, not rebuilt).

    tests/python_package_test.py --source . --build build --cli build/aags
"""
import argparse
import json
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


# A user's model beside the study config, outside the source tree: the `aags` command puts
# the current directory on sys.path, as `python -m` does.
USER_MODEL = '''
class Coin:
    reward_bounds = (0.0, 1.0)
    time_limit = 3
    def initial_state(self, rng):
        return 0
    def actions(self, state):
        return [0, 1]
    def step(self, state, action, rng):
        win = rng.random() < (0.3 if action == 0 else 0.6)
        return state + 1, float(win), False
    def episode_metrics(self, states, actions, rewards, terminal):
        return {"wins": sum(rewards)}
def make():
    return Coin()
'''


def check_console_script(venv, env, scratch, cli_version):
    # pip's `aags` is on the environment's PATH, is the same program as build/aags (version,
    # help) and runs a study of a Python model with 2 workers, then reports it.
    bin_dir = venv / "bin"
    script = shutil.which("aags", path=str(bin_dir))
    assert script and pathlib.Path(script).parent == bin_dir, script
    path_env = dict(env, PATH=f"{bin_dir}{os.pathsep}{env.get('PATH', '')}")
    version = run(["aags", "--version"], env=path_env, capture_output=True, text=True).stdout.strip()
    assert version == cli_version, (version, cli_version)
    help_text = run(["aags", "--help"], env=path_env, capture_output=True, text=True).stdout
    for subcommand in ("experiment", "report", "merge", "submit", "inspect", "run", "plan", "solve"):
        assert subcommand in help_text, subcommand
    user = scratch / "user"
    user.mkdir()
    (user / "coin_model.py").write_text(USER_MODEL)
    (user / "study.json").write_text(json.dumps({
        "env": "python:coin_model:make", "trials": 4, "master_seed": 5,
        "planners": [{"label": "UCT", "planner": "uct", "params": {"budget": 30}},
                     {"label": "AAGS", "planner": "aags", "params": {"budget": 30}}]}))
    summary = json.loads(run(["aags", "experiment", "study.json", "--out", "out", "--threads", "2", "--quiet"],
                             env=path_env, cwd=user, capture_output=True, text=True).stdout)
    assert summary["run"] == 8, summary
    table = run(["aags", "report", "out"], env=path_env, cwd=user, capture_output=True, text=True).stdout
    assert "wins [95% CI]" in table.splitlines()[0], table
    print("the environment's aags:", version, "ran and reported a Python-model study", flush=True)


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
        check_console_script(venv, env, scratch, cli)

        # The suite, against the installed package (test_package.py checks where aags comes
        # from: pytest puts tests/python itself on sys.path, not the source's python/).
        tests = source / "tests" / "python"
        env.update(AAGS_CLI=str(args.cli.resolve()), AAGS_SOURCE_DIR=str(source), AAGS_BUILD_DIR=str(build),
                   AAGS_EXPECT_PACKAGE_UNDER=str(venv))
        run([python, "-B", "-m", "pytest", "-q", "-p", "no:cacheprovider", tests], env=env, cwd=scratch)
    print(f"python.package: {time.monotonic() - start:.1f} s", flush=True)


if __name__ == "__main__":
    main()
