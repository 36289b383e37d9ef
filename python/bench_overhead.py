#!/usr/bin/python3
"""Overhead of planning on a Python simulator (docs/PYTHON.md, "Speed").

    PYTHONPATH=build/python /usr/bin/python3 python/bench_overhead.py [--budget 500] [--repeats 31] [--only 3]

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

A third measurement is that of aags.GymModel on a Gymnasium-style environment (GymGrid:
the same grid world with Gymnasium's step, a Dict observation of numpy arrays and
np_random): per sample, beyond what planning on a Gymnasium environment has to cost anyway,
the environment's own step and the snapshot copy (copy.deepcopy of the environment),

    GymModel overhead = plan(GymModel) / samples - (copy.deepcopy + env.step), replayed

and its parts: seeding the copy's np_random from the planner's rng, the default key of the
observation, and the rest (Snapshot objects, the binding and the search).

Times are CPU times of this process (time.process_time), not wall times, so that other
jobs on a shared machine do not inflate them; --wall uses wall time instead.
"""
import math
import argparse
import copy
import pathlib
import statistics
import sys
import time

import numpy as np

# This directory holds the package's sources (python/aags/) without its compiled part: import
# the built (PYTHONPATH=build/python) or installed package instead.
sys.path[:] = [p for p in sys.path if pathlib.Path(p or ".").resolve() != pathlib.Path(__file__).resolve().parent]
import aags  # noqa: E402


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


class GymGrid:
    """PyGrid as a Gymnasium-style environment (reset, step -> 5-tuple, Discrete, np_random)."""

    class Discrete:
        n, start = 5, 0

    action_space = Discrete()

    def __init__(self):
        self.x, self.y = 1, 1
        self.np_random = np.random.default_rng(0)

    @property
    def unwrapped(self):
        return self

    def _obs(self):
        return {"position": np.array([self.x, self.y], dtype=np.int64)}

    def reset(self, seed=None, options=None):
        if seed is not None:
            self.np_random = np.random.default_rng(seed)
        self.x, self.y = 1, 1
        return self._obs(), {}

    def step(self, action):
        if not self.np_random.random() < 0.2:
            nx, ny = self.x + PyGrid.DX[action], self.y + PyGrid.DY[action]
            if 0 <= nx < 9 and 0 <= ny < 9:
                self.x, self.y = nx, ny
        d = math.sqrt((6 - self.x) ** 2 + (5 - self.y) ** 2)
        at_goal = (self.x, self.y) == (6, 5)
        return self._obs(), (1.0 - (d / 5.0) ** 2 if d < 5.0 else -0.01), at_goal, False, {}


def per_call_seconds(function, calls, repeats):
    """Median cost of function(*call) over the recorded calls, minus the empty loop's."""
    per_call = []
    for _ in range(repeats):
        start = clock()
        for call in calls:
            function(*call)
        looped = clock() - start
        start = clock()
        for call in calls:
            pass
        empty = clock() - start
        per_call.append((looped - empty) / len(calls))
    return statistics.median(per_call)


def gym_model_overhead(planners, repeats):
    """Part 3: aags.GymModel beyond the environment's step and the snapshot copy."""
    print("\n3. aags.GymModel on a Gymnasium-style 9x9 grid world: beyond deepcopy + env.step")
    print(f"{'planner':8} {'plan µs/sample':>15} {'copy+step µs':>13} {'overhead µs':>12} "
          f"{'of which: seed µs':>18} {'key µs':>7}")
    for name, make in planners.items():
        model = aags.GymModel(GymGrid(), reward_bounds=(-0.01, 1.0))
        model.reset(seed=0)
        calls = []
        record = model.step
        model.step = lambda state, action, rng: (calls.append((state, action)), record(state, action, rng))[1]
        make(model).plan(model.snapshot())
        del model.step  # back to the class's step

        def copy_and_step(state, action):
            # The copy as GymModel makes it: its shared np_random is not copied.
            copy.deepcopy(state.data, {id(model._generator): model._generator}).step(action)

        env_cost = per_call_seconds(copy_and_step, calls, repeats)
        rng = aags.Rng(1)
        seed_cost = per_call_seconds(lambda s, a: model._seeded_generator(rng.bits()), calls, repeats)
        observations = [(s.observation,) for s, _ in calls]
        key_cost = per_call_seconds(aags.gym.hashable, observations, repeats)
        per_sample, _ = plan_seconds_per_sample(make(model), model.snapshot(), repeats)
        print(f"{name:8} {per_sample * 1e6:15.2f} {env_cost * 1e6:13.2f} {(per_sample - env_cost) * 1e6:12.2f} "
              f"{seed_cost * 1e6:18.2f} {key_cost * 1e6:7.2f}")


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
    parser.add_argument("--only", type=int, choices=(1, 2, 3), help="run this part only")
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
    if args.only in (None, 1):
        ring_overhead(planners, args.repeats)
    if args.only in (None, 2):
        binding_overhead(planners, args.repeats)
    if args.only in (None, 3):
        gym_model_overhead(planners, args.repeats)


def ring_overhead(planners, repeats):
    print("\n1. Trivial Python model (50-state ring): planner + binding beyond the step call")
    print(f"{'planner':8} {'samples':>8} {'plan µs/sample':>15} {'step call µs':>13} {'overhead µs/sample':>19}")
    for name, make in planners.items():
        recorder = recording(Trivial)
        make(recorder).plan(0)
        step_cost = step_call_seconds(Trivial(), recorder.calls, repeats)
        per_sample, samples = plan_seconds_per_sample(make(Trivial()), 0, repeats)
        print(f"{name:8} {samples:8d} {per_sample * 1e6:15.3f} {step_cost * 1e6:13.3f} "
              f"{(per_sample - step_cost) * 1e6:19.3f}")


def binding_overhead(planners, repeats):
    print("\n2. Grid world 9x9 as a Python simulator vs aags.GridWorld: the binding alone")
    print(f"{'planner':8} {'Python µs/sample':>17} {'C++ µs/sample':>14} {'step call µs':>13} {'binding µs/sample':>18}")
    env = aags.GridWorld(size=9, slip_prob=0.2, start=[1, 1], goal=[6, 5])
    for name, make in planners.items():
        recorder = recording(PyGrid)
        make(recorder).plan((1, 1))
        step_cost = step_call_seconds(PyGrid(), recorder.calls, repeats)
        python, _ = plan_seconds_per_sample(make(PyGrid()), (1, 1), repeats)
        cpp, _ = plan_seconds_per_sample(make(env), env.reset(), repeats)
        print(f"{name:8} {python * 1e6:17.3f} {cpp * 1e6:14.3f} {step_cost * 1e6:13.3f} "
              f"{(python - cpp - step_cost) * 1e6:18.3f}")


if __name__ == "__main__":
    main()
