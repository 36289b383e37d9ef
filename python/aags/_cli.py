"""The `aags` command of the package (pyproject.toml's console script; `python -m aags`).

It runs the command line compiled into the extension (aags._aags._cli_main), the same code
as the checkout's build/aags, so every subcommand, flag, message and exit code is the same;
here a study may also name a Python model ("env": "python:MODULE:FACTORY", docs/PYTHON.md).
As `python -m` does, the current directory comes first on sys.path, so a model module in
it is found; it is also put first on PYTHONPATH, so processes started from here find it too:
the job scripts of `aags submit` run in the study directory, with the environment sbatch
passes on from the submitter.
"""
import os
import sys

from . import _aags


def _self_program():
    # What aags submit's job scripts run: build/aags when it handed the command over
    # ($AAGS_SELF), else this console script, else nothing (the default, /proc/self/exe,
    # would be the bare interpreter).
    handed_over = os.environ.get("AAGS_SELF")
    if handed_over:
        return handed_over
    program = os.path.abspath(sys.argv[0]) if sys.argv and sys.argv[0] else ""
    if os.path.isfile(program) and os.access(program, os.X_OK) and not program.endswith(".py"):
        return program
    beside = os.path.join(os.path.dirname(sys.executable), "aags")
    return beside if os.access(beside, os.X_OK) else ""


def main(argv=None):
    argv = sys.argv[1:] if argv is None else list(argv)
    here = os.getcwd()
    if here not in sys.path:
        sys.path.insert(0, here)
    inherited = os.environ.get("PYTHONPATH", "")
    if here not in inherited.split(os.pathsep):
        os.environ["PYTHONPATH"] = here + (os.pathsep + inherited if inherited else "")
    sys.stdout.flush()
    return _aags._cli_main(["aags"] + argv, _self_program())


if __name__ == "__main__":
    sys.exit(main())
