"""The README's "Start here" and "Quick start" run as written.

Every command of the "try" column of "Start here" runs with this build's CLI and exits 0 (the
corridor line also shows what its row claims: every episode reaches the goal); the Python
and the C++ quick starts run (the C++ one compiled against this build's library) and print
what their "prints" comment says. The rows' measurements themselves are the benchmarks' and
tests' (docs/BENCHMARKS.md, tests/corridor_test.cpp); this keeps the guide runnable.
"""
import os
import re
import shlex
import subprocess
import sys

import pytest

from conftest import SOURCE_DIR


def section(title):
    """The README's text from '## title' to the next '## ' heading."""
    text = (SOURCE_DIR / "README.md").read_text()
    start = text.index(f"\n## {title}\n")
    end = text.find("\n## ", start + 1)
    return text[start:end if end != -1 else len(text)]


def fenced(text, language):
    blocks = re.findall(rf"```{language}\n(.*?)```", text, flags=re.S)
    assert len(blocks) == 1, f"expected one ```{language} block, found {len(blocks)}"
    return blocks[0]


def printed_claim(code, comment):
    """X of the code's `<comment> prints X`."""
    match = re.search(rf"{re.escape(comment)} prints (\S+)", code)
    assert match, f"the quick start no longer says what it prints ({comment} prints ...)"
    return match.group(1)


def start_here_commands():
    rows = [line for line in section("Start here").splitlines() if line.startswith("| ") and "build/aags" in line]
    commands = [cell for row in rows for cell in re.findall(r"`(build/aags [^`]+)`", row)]
    assert len(rows) >= 5 and len(commands) == len(rows), rows
    return sorted(set(commands))


def test_start_here_stays_short():
    lines = section("Start here").strip("\n").splitlines()
    assert len(lines) <= 20, f"'Start here' is {len(lines)} lines (at most 20)"
    assert len((SOURCE_DIR / "README.md").read_text().splitlines()) < 150


@pytest.mark.parametrize("command", start_here_commands())
def test_start_here_command_runs(command, cli, tmp_path):
    argv = shlex.split(command)
    argv[0] = cli
    run = subprocess.run(argv, cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip()
    if "corridor" in command and "value_bounds" in command:
        episodes = [line for line in run.stdout.splitlines() if line.startswith("episode ")]
        assert episodes and all("at goal from step" in line for line in episodes), run.stdout


def test_python_quick_start_prints_what_it_says(tmp_path):
    code = fenced(section("Quick start"), "python")
    assert len(code.strip("\n").splitlines()) <= 10
    script = tmp_path / "quick.py"
    script.write_text(code)
    run = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=300,
                         env=dict(os.environ))
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip() == printed_claim(code, "#")


def test_cpp_quick_start_prints_what_it_says(tmp_path):
    build = os.environ.get("AAGS_BUILD_DIR")
    if not build:
        pytest.skip("AAGS_BUILD_DIR not set (ctest sets it): no library to link the C++ quick start against")
    code = fenced(section("Quick start"), "cpp")
    assert len(code.strip("\n").splitlines()) <= 10
    source = tmp_path / "quick.cpp"
    source.write_text(code)
    binary = tmp_path / "quick"
    compile_run = subprocess.run(
        ["c++", "-std=c++20", "-O1", f"-I{SOURCE_DIR / 'include'}", str(source), str(static_library(build)),
         "-o", str(binary)], capture_output=True, text=True, timeout=600)
    assert compile_run.returncode == 0, compile_run.stderr
    run = subprocess.run([str(binary)], capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip() == printed_claim(code, "//")


def static_library(build):
    library = os.path.join(build, "libaags.a")
    assert os.path.isfile(library), f"{library} is missing: the build has no static library"
    return library
