"""Ctrl-C and time limits: a real SIGINT sent to a Python process planning on a built-in
environment with the GIL released raises KeyboardInterrupt there (not after the budget is
spent); max_seconds ends a search and says so. The time limits are generous (a budget of
10^9 would take hours; the test allows 60 s): pass/fail never rests on the 0.2 s target,
whose measured latency scripts/interrupt_latency.py reports."""
import os
import signal
import subprocess
import sys
import time

import pytest

import aags

CHILD = r"""
import sys, time
import aags
env = aags.Sailing(seed=2023)
planner = aags.{planner}(env, budget=10**9, horizon=50, seed=1)
print("planning", flush=True)
try:
    planner.plan(env.initial_state)
except KeyboardInterrupt:
    print("KeyboardInterrupt", time.monotonic(), flush=True)
    raise
print("returned", flush=True)
"""


def interrupt_child(code):
    """Starts `code` in a Python subprocess, sends SIGINT once it prints its first line, and
    returns (exit code, stdout lines, stderr, seconds from the signal to the exit)."""
    env = dict(os.environ)
    child = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             text=True, env=env)
    first = child.stdout.readline()
    assert first.strip() == "planning", first + child.stderr.read()
    time.sleep(0.3)  # well into the search
    sent = time.monotonic()
    child.send_signal(signal.SIGINT)
    try:
        out, err = child.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        child.kill()
        out, err = child.communicate()
        pytest.fail(f"the process ignored SIGINT for 60 s: {out} {err}")
    return child.returncode, [first.strip()] + out.splitlines(), err, time.monotonic() - sent


@pytest.mark.parametrize("planner", ["AAGS", "GBOP", "UCT"])
def test_sigint_raises_keyboard_interrupt_while_planning_without_the_gil(planner):
    code, lines, err, _ = interrupt_child(CHILD.format(planner=planner))
    assert any(line.startswith("KeyboardInterrupt") for line in lines), (lines, err)
    assert "returned" not in lines
    assert "KeyboardInterrupt" in err  # the traceback of the uncaught exception
    # An uncaught KeyboardInterrupt ends Python by SIGINT itself (as the shell expects).
    assert code == -signal.SIGINT


def test_sigint_during_run_episode_raises_keyboard_interrupt():
    code = r"""
import aags
env = aags.Sailing(seed=2023)
planner = aags.UCT(env, budget=10**9, seed=1)
print("planning", flush=True)
planner.run_episode(seed=3)
print("returned", flush=True)
"""
    exit_code, lines, err, _ = interrupt_child(code)
    assert "returned" not in lines
    assert "KeyboardInterrupt" in err
    assert exit_code == -signal.SIGINT


def test_a_user_handler_that_does_not_raise_gets_the_interrupted_decision():
    # The chained handler calls Python's; when the user's handler only records the signal,
    # plan() returns the decision of the interrupted search.
    code = r"""
import signal
import aags
seen = []
signal.signal(signal.SIGINT, lambda signum, frame: seen.append(signum))
env = aags.Sailing(seed=2023)
planner = aags.AAGS(env, budget=10**9, seed=1)
print("planning", flush=True)
d = planner.plan(env.initial_state)
print(d.stop_reason, d.samples < 10**9, seen == [signal.SIGINT], flush=True)
"""
    exit_code, lines, err, _ = interrupt_child(code)
    assert exit_code == 0, err
    assert lines[-1] == "interrupted True True", (lines, err)


def test_planning_after_an_interrupt_is_not_interrupted():
    # The interrupt request is cleared once raised: the next plan() searches to its budget.
    code = r"""
import aags
env = aags.Sailing(seed=2023)
planner = aags.GBOP(env, budget=10**9, seed=1)
print("planning", flush=True)
try:
    planner.plan(env.initial_state)
except KeyboardInterrupt:
    pass
d = aags.GBOP(env, budget=300, seed=1).plan(env.initial_state)
print(d.stop_reason, d.samples, flush=True)
"""
    exit_code, lines, err, _ = interrupt_child(code)
    assert exit_code == 0, err
    assert lines[-1] == "budget 300", (lines, err)


@pytest.mark.parametrize("planner", [aags.AAGS, aags.GBOP, aags.UCT])
def test_stop_reason_and_max_seconds(planner):
    env = aags.Sailing(seed=2023)
    d = planner(env, budget=400, seed=1).plan(env.initial_state)
    assert d.stop_reason == "budget"
    assert d.to_dict()["stop_reason"] == "budget"
    # A budget of 10^9 samples takes hours; 0.05 s ends the search long before.
    d = planner(env, budget=10**9, max_seconds=0.05, max_nodes=200000, seed=1).plan(env.initial_state)
    assert d.stop_reason == "max_seconds"
    assert 0 < d.samples < 10**9
    with pytest.raises(ValueError, match="max_seconds = -1"):
        planner(env, max_seconds=-1)
