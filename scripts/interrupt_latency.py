#!/usr/bin/python3
"""Ctrl-C latency: the time from SIGINT to the end of an `aags plan` of a budget of 10^9 on
sailing 40x40 (exit 130), and to KeyboardInterrupt in a Python process planning on
aags.Sailing with the GIL released, per planner (docs/PLANNERS.md "Anytime planning").

    PYTHONPATH=build/python /usr/bin/python3 scripts/interrupt_latency.py build/aags [--repeat 5]

The signal is sent 0.5 s into the search (after the handler is installed: SigCgt in
/proc/PID/status). CLI latency is measured to the process's exit (printing the decision and
the process teardown included, freeing a graph of up to ~10^5 nodes); Python latency to the
moment the except clause runs (time.monotonic is CLOCK_MONOTONIC, shared by the processes).
"""
import argparse
import json
import signal
import statistics
import subprocess
import sys
import time

PYTHON_CHILD = r"""
import time, aags
env = aags.Sailing(seed=2023)
planner = aags.{planner}(env, budget=10**9, seed=1)
print("planning", flush=True)
try:
    planner.plan(env.initial_state)
except KeyboardInterrupt:
    print(time.monotonic(), flush=True)
"""


def catches_sigint(pid):
    try:
        with open(f"/proc/{pid}/status") as status:
            for line in status:
                if line.startswith("SigCgt:"):
                    return (int(line.split()[1], 16) >> (signal.SIGINT - 1)) & 1
    except OSError:
        pass
    return False


def cli_latency(cli, planner):
    args = [cli, "plan", "--env", "sailing", "--env-config", '{"size": 40}', "--planner", planner,
            "--budget", "1000000000", "--json"]
    child = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    while not catches_sigint(child.pid):
        time.sleep(0.005)
    time.sleep(0.5)
    sent = time.monotonic()
    child.send_signal(signal.SIGINT)
    out, err = child.communicate(timeout=120)
    ended = time.monotonic()
    assert child.returncode == 130, (child.returncode, err)
    decision = json.loads(out)
    assert decision["stop_reason"] == "interrupted"
    return ended - sent, decision["samples"]


def python_latency(planner):
    child = subprocess.Popen([sys.executable, "-c", PYTHON_CHILD.format(planner=planner)], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True)
    assert child.stdout.readline().strip() == "planning"
    time.sleep(0.5)
    sent = time.monotonic()
    child.send_signal(signal.SIGINT)
    out, err = child.communicate(timeout=120)
    assert child.returncode == 0, err
    return float(out.strip()) - sent


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("cli")
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--cli-only", action="store_true", help="skip the Python measurements")
    args = parser.parse_args()
    for planner in ["aags", "gbop", "uct"]:
        cli = [cli_latency(args.cli, planner) for _ in range(args.repeat)]
        py = [] if args.cli_only else [python_latency(planner.upper()) for _ in range(args.repeat)]
        print(json.dumps({
            "planner": planner,
            "cli_seconds_median": statistics.median(c[0] for c in cli), "cli_seconds_max": max(c[0] for c in cli),
            "python_seconds_median": statistics.median(py) if py else None, "python_seconds_max": max(py, default=None),
            "samples_at_interrupt_median": statistics.median(c[1] for c in cli)}), flush=True)


if __name__ == "__main__":
    main()
