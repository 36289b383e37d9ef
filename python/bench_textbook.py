#!/usr/bin/python3
"""Cost per sample of UCT, GBOP and AAGS on the textbook environments through Python
(docs/BENCHMARKS.md, "Cost per sample", "Small models").

    PYTHONPATH=build/python /usr/bin/python3 python/bench_textbook.py [--budgets 1000 10000] [--repeats 5]

One decision from the start of each environment per repetition (a fresh search each time:
reuse_graph off), the planners' defaults otherwise (γ = 0.95, horizon 50; UCT c = 8,
rollout 25; AAGS α = 0.5). Two models per environment:

* `built-in`: the aags environment object itself (aags.FrozenLake(), ...): the search runs
  entirely in C++, so this is bench/textbook_bench.cpp's figure plus the binding's call;
* `python`: the same table as a Python model (actions/step in Python, sampling
  env.transitions(state, action) by inversion with rng.random()), as a user's own model is
  planned: every generative call is a Python call.

Printed per model and budget: CPU µs per sample (time.process_time of plan() / samples;
medians over the repeats) of each planner, and GBOP / UCT, AAGS / UCT (ratios of the
medians of the same run).
"""
import argparse
import pathlib
import statistics
import sys
import time

# This directory holds the package's sources (python/aags/) without its compiled part: import
# the built (PYTHONPATH=build/python) or installed package instead.
sys.path[:] = [p for p in sys.path if pathlib.Path(p or ".").resolve() != pathlib.Path(__file__).resolve().parent]
import aags  # noqa: E402

ENVIRONMENTS = {
    "frozenlake": lambda: aags.FrozenLake(),
    "gambler": lambda: aags.Gambler(goal=16, start=5),
    "riverswim": lambda: aags.RiverSwim(),
    "sixarms": lambda: aags.SixArms(),
    "cliff": lambda: aags.CliffWalking(slip=0.1),
    "corridor": lambda: aags.WindyCorridor(),
}
PLANNERS = {"uct": aags.UCT, "gbop": aags.GBOP, "aags": aags.AAGS}


class TableModel:
    """An environment's exact table as a plain Python model."""

    def __init__(self, env):
        self.reward_bounds = env.reward_bounds
        n = env.num_states
        self._actions = [tuple(env.actions(s)) for s in range(n)]
        self._outcomes = {}
        for s in range(n):
            for a in self._actions[s]:
                cumulative, rows = 0.0, []
                for p, nxt, r, terminal in env.transitions(s, a):
                    cumulative += p
                    rows.append((cumulative, nxt, r, terminal))
                self._outcomes[(s, a)] = rows

    def actions(self, state):
        return self._actions[state]

    def step(self, state, action, rng):
        u = rng.random()
        rows = self._outcomes[(state, action)]
        for cumulative, nxt, r, terminal in rows:
            if u < cumulative:
                return nxt, r, terminal
        _, nxt, r, terminal = rows[-1]
        return nxt, r, terminal


def per_sample(planner_class, model, start, budget, repeats):
    planner = planner_class(model, budget=budget, seed=1)
    planner.plan(start)  # warm-up, untimed
    times, samples = [], 0
    for _ in range(repeats):
        t0 = time.process_time()
        decision = planner.plan(start)
        times.append((time.process_time() - t0) / decision.samples)
        samples = decision.samples
    return statistics.median(times) * 1e6, samples


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--budgets", type=int, nargs="+", default=[1000, 10000])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--models", nargs="+", default=["built-in", "python"], choices=["built-in", "python"])
    args = parser.parse_args()
    print(f"{'env':10} {'model':8} {'budget':>6} {'UCT µs':>8} {'GBOP µs':>8} {'AAGS µs':>8} "
          f"{'GBOP/UCT':>8} {'AAGS/UCT':>8} {'AAGS samples':>12}")
    for name, make in ENVIRONMENTS.items():
        env = make()
        for kind in args.models:
            model = env if kind == "built-in" else TableModel(env)
            for budget in args.budgets:
                cost = {p: per_sample(c, model, env.initial_state, budget, args.repeats) for p, c in PLANNERS.items()}
                uct, gbop, a = cost["uct"][0], cost["gbop"][0], cost["aags"][0]
                print(f"{name:10} {kind:8} {budget:>6} {uct:8.2f} {gbop:8.2f} {a:8.2f} {gbop / uct:8.1f} {a / uct:8.1f} "
                      f"{cost['aags'][1]:>12}", flush=True)


if __name__ == "__main__":
    main()
