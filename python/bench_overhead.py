#!/usr/bin/python3
"""Overhead of planning on a Python simulator (issue 6, "Speed"; docs/PYTHON.md).

    PYTHONPATH=build/python /usr/bin/python3 python/bench_overhead.py [--budget 500] [--repeats 31]

Per generative sample, AAGS (and UCT) at the given budget on a trivial Python model:

    overhead = (wall time of plan()) / samples  -  (cost of one Python step call)

The cost of one step call is measured by calling the same step(state, action, rng), with
the same arguments the planner used (recorded), from a Python loop, minus the cost of the
empty loop; so the overhead is everything the planner and the binding add: the call from
C++, argument and result conversion, hashing and comparing the Python states, actions()
calls for new states, and the search itself. Medians over the repeats. Target: <= 2 µs.

A second measurement isolates the binding alone: the grid world as a Python simulator
(PyGrid, the same one tests/python/test_planners.py checks to give searches identical to the
built-in environment's) against aags.GridWorld itself:

    binding overhead = plan(Python simulator) / samples - plan(C++ environment) / samples
                       - (cost of one Python step call)

Times are CPU times of this process (time.process_time), not wall times, so that other
jobs on a shared machine do not inflate them; --wall uses wall time instead.
"""
import math
import argparse
import statistics
import time

import aags


class Trivial:
    """A 50-state ring: each action moves 1 or 2 cells on (a coin flip), reward 0.5."""

    reward_bounds = (0.0, 1.0)
    ACTIONS = (0, 1)

    def actions(self, state):
        return self.ACTIONS

    def step(self, state, action, rng):
        return (state + 1 + action + (rng.random() < 0.5)) % 50, 0.5, False


class PyGrid:
    """aags.GridWorld(size=9, slip_prob=0.2, goal=[6, 5]) as a Python simulator."""

    DX = (0, -1, 0, 1, 0)
    DY = (-1, 0, 1, 0, 0)
    ACTIONS = (0, 1, 2, 3, 4)
    reward_bounds = (-0.01, 1.0)

    def actions(self, state):
        return self.ACTIONS

    def step(self, state, action, rng):
        x, y = state
        if not rng.random() < 0.2:
            nx, ny = x + self.DX[action], y + self.DY[action]
            if 0 <= nx < 9 and 0 <= ny < 9:
                x, y = nx, ny
        d = math.sqrt((6 - x) ** 2 + (5 - y) ** 2)
        return (x, y), (1.0 - (d / 5.0) ** 2 if d < 5.0 else -0.01), (x, y) == (6, 5)


def recording(model_class):
    class Recording(model_class):
        def __init__(self):
            self.calls = []

        def step(self, state, action, rng):
            self.calls.append((state, action))
            return model_class.step(self, state, action, rng)

    return Recording()


clock = time.process_time


def step_call_seconds(model, calls, repeats):
    """Median cost of one model.step call with the recorded arguments, from Python."""
    step = model.step
    rng = aags.Rng(1)
    per_call = []
    for _ in range(repeats):
        start = clock()
        for state, action in calls:
            step(state, action, rng)
        looped = clock() - start
        start = clock()
        for state, action in calls:
            pass
        empty = clock() - start
        per_call.append((looped - empty) / len(calls))
    return statistics.median(per_call)


def plan_seconds_per_sample(planner, state, repeats, plans_per_repeat=5):
    per_sample = []
    samples = 0
    for _ in range(repeats):
        start = clock()
        samples = 0
        for _ in range(plans_per_repeat):
            samples += planner.plan(state).samples
        per_sample.append((clock() - start) / samples)
    return statistics.median(per_sample), samples // plans_per_repeat


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--budget", type=int, default=500)
    parser.add_argument("--repeats", type=int, default=31)
    parser.add_argument("--wall", action="store_true", help="wall time instead of CPU time")
    args = parser.parse_args()
    global clock
    if args.wall:
        clock = time.perf_counter

    planners = {
        "AAGS": lambda model: aags.AAGS(model, budget=args.budget, seed=1),
        "UCT": lambda model: aags.UCT(model, budget=args.budget, seed=1),
    }
    if hasattr(aags, "GBOP"):
        planners["GBOP"] = lambda model: aags.GBOP(model, budget=args.budget, seed=1)

    print(f"budget {args.budget}, {args.repeats} repeats, medians, {'wall' if args.wall else 'CPU'} time")
    print("\n1. Trivial Python model (50-state ring): planner + binding beyond the step call")
    print(f"{'planner':8} {'samples':>8} {'plan µs/sample':>15} {'step call µs':>13} {'overhead µs/sample':>19}")
    for name, make in planners.items():
        recorder = recording(Trivial)
        make(recorder).plan(0)
        step_cost = step_call_seconds(Trivial(), recorder.calls, args.repeats)
        per_sample, samples = plan_seconds_per_sample(make(Trivial()), 0, args.repeats)
        print(f"{name:8} {samples:8d} {per_sample * 1e6:15.3f} {step_cost * 1e6:13.3f} "
              f"{(per_sample - step_cost) * 1e6:19.3f}")

    print("\n2. Grid world 9x9 as a Python simulator vs aags.GridWorld: the binding alone")
    print(f"{'planner':8} {'Python µs/sample':>17} {'C++ µs/sample':>14} {'step call µs':>13} {'binding µs/sample':>18}")
    env = aags.GridWorld(size=9, slip_prob=0.2, start=[1, 1], goal=[6, 5])
    for name, make in planners.items():
        recorder = recording(PyGrid)
        make(recorder).plan((1, 1))
        step_cost = step_call_seconds(PyGrid(), recorder.calls, args.repeats)
        python, _ = plan_seconds_per_sample(make(PyGrid()), (1, 1), args.repeats)
        cpp, _ = plan_seconds_per_sample(make(env), env.reset(), args.repeats)
        print(f"{name:8} {python * 1e6:17.3f} {cpp * 1e6:14.3f} {step_cost * 1e6:13.3f} "
              f"{(python - cpp - step_cost) * 1e6:18.3f}")


if __name__ == "__main__":
    main()
