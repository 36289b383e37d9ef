"""The numbers the examples' docstrings quote are what the examples print.

examples/python_mdp.py quotes its whole output for its default arguments; this runs it and
compares line by line, so a change of the planners that moves a number fails here until the
docstring is updated. (It keeps the documentation current; the planners' correctness is
tested against exact solutions elsewhere.) examples/gym_sailing.py quotes no measured
numbers; test_gym.py runs it.
"""
import ast
import os
import subprocess
import sys

from conftest import SOURCE_DIR

MARKER = "prints exactly this (tests/python/test_examples.py checks it):"


def quoted_output(path):
    """The indented block after MARKER in the module docstring, without its indentation."""
    doc = ast.get_docstring(ast.parse(path.read_text()), clean=False)
    assert MARKER in doc, f"{path.name}: its docstring no longer says which output it quotes"
    lines = doc.split(MARKER, 1)[1].strip("\n").split("\n")
    assert all(line == "" or line.startswith("    ") for line in lines), lines
    return [line[4:] for line in lines]


def test_python_mdp_docstring_quotes_what_it_prints():
    path = SOURCE_DIR / "examples" / "python_mdp.py"
    run = subprocess.run([sys.executable, str(path)], capture_output=True, text=True, timeout=600,
                         env=dict(os.environ))
    assert run.returncode == 0, run.stderr
    assert run.stdout.rstrip("\n").split("\n") == quoted_output(path)


def test_a_changed_number_is_caught(tmp_path):
    path = SOURCE_DIR / "examples" / "python_mdp.py"
    quoted = quoted_output(path)
    changed = tmp_path / "python_mdp.py"
    changed.write_text(path.read_text().replace("0.904         5.8", "0.896         6.2"))
    assert quoted_output(changed) != quoted
