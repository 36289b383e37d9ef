#!/usr/bin/python3
"""A small stochastic MDP written in pure Python, planned on by AAGS (several ambiguity
attitudes α), GBOP and UCT through the aags module (docs/PYTHON.md).

    PYTHONPATH=build/python /usr/bin/python3 examples/python_mdp.py [--episodes 10] [--budget 500]

The river path: positions 0..8, the goal at 8 (reward 1, terminal), -0.02 per other step.
  walk (0): one step forward, surely.
  jump (1): three steps forward with probability 0.75; otherwise the walker falls in the
            river and is washed back to position 0.
Jumping is optimal where the expected gain beats the risk (value iteration below prints
the optimal policy, close to a tie at position 0); whether a planner jumps depends on how it
treats the ambiguity of what it has only sampled a few times: here robust AAGS (α = 0) jumps
more often than optimistic AAGS (α = 1). The command above, with its defaults (budget 500,
10 episodes), prints exactly this (tests/python/test_examples.py checks it):

    optimal policy by position 0..7 (w walk, J jump): JJJJJJww
    Q*(0, walk) = 0.715, Q*(0, jump) = 0.738

    planner        first action  mean return  mean steps  jump share
    AAGS α=0.0             jump        0.900         6.0        0.77
    AAGS α=0.25            walk        0.890         6.5        0.62
    AAGS α=0.5             jump        0.900         6.0        0.50
    AAGS α=0.75            walk        0.844         8.8        0.44
    AAGS α=1.0             walk        0.804        10.8        0.32
    GBOP                   jump        0.906         5.7        0.65
    UCT                    jump        0.904         5.8        0.64

    Per-action statistics of one AAGS α=0.5 decision at position 0:
      walk: Q- =    0.297  Q+ =    6.554  H =    3.425  samples = 82
      jump: Q- =    0.333  Q+ =    6.589  H =    3.461  samples = 32
"""
import argparse
import statistics

import aags

GOAL = 8
STEP_COST = 0.02
P_JUMP = 0.75


class RiverPath:
    reward_bounds = (-STEP_COST, 1.0)

    def actions(self, state):
        return [0, 1]

    def step(self, state, action, rng):
        if action == 0:
            nxt = state + 1
        else:
            nxt = min(state + 3, GOAL) if rng.random() < P_JUMP else 0
        if nxt == GOAL:
            return nxt, 1.0, True
        return nxt, -STEP_COST, False


def value_iteration(gamma, sweeps=2000):
    """Exact Q(s, a) of the river path (the model is known here; the planners only sample)."""
    v = [0.0] * (GOAL + 1)

    def q(s, a):
        def value(n):
            return 1.0 if n == GOAL else -STEP_COST + gamma * v[n]
        if a == 0:
            return value(s + 1)
        return P_JUMP * value(min(s + 3, GOAL)) + (1 - P_JUMP) * value(0)

    for _ in range(sweeps):
        v = [max(q(s, 0), q(s, 1)) for s in range(GOAL)] + [0.0]
    return {s: (q(s, 0), q(s, 1)) for s in range(GOAL)}


def run_episodes(make_planner, episodes, max_steps=40):
    """Undiscounted return and steps to the goal of `episodes` episodes from position 0."""
    model = RiverPath()
    returns, steps, jumps = [], [], 0
    for episode in range(episodes):
        planner = make_planner(model, seed=episode)
        rng = aags.Rng(1000 + episode)  # the environment's own draws
        state, total = 0, 0.0
        for t in range(max_steps):
            action = planner.plan(state).action
            jumps += action == 1
            state, reward, terminal = model.step(state, action, rng)
            total += reward
            if terminal:
                break
        returns.append(total)
        steps.append(t + 1)
    return statistics.mean(returns), statistics.mean(steps), jumps / sum(steps)


def main():
    parser = argparse.ArgumentParser(description="AAGS, GBOP and UCT on a Python MDP")
    parser.add_argument("--episodes", type=int, default=10)
    parser.add_argument("--budget", type=int, default=500)
    parser.add_argument("--gamma", type=float, default=0.95)
    args = parser.parse_args()

    q = value_iteration(args.gamma)
    policy = "".join("J" if q[s][1] > q[s][0] else "w" for s in range(GOAL))
    print(f"optimal policy by position 0..{GOAL - 1} (w walk, J jump): {policy}")
    print(f"Q*(0, walk) = {q[0][0]:.3f}, Q*(0, jump) = {q[0][1]:.3f}\n")

    common = dict(budget=args.budget, gamma=args.gamma)
    planners = {f"AAGS α={alpha}": (lambda alpha: lambda m, seed: aags.AAGS(m, alpha=alpha, seed=seed, **common))(alpha)
                for alpha in [0.0, 0.25, 0.5, 0.75, 1.0]}
    planners["GBOP"] = lambda m, seed: aags.GBOP(m, seed=seed, **common)
    planners["UCT"] = lambda m, seed: aags.UCT(m, c=8.0, rollout=25, seed=seed, **common)

    print(f"{'planner':14} {'first action':>12} {'mean return':>12} {'mean steps':>11} {'jump share':>11}")
    for name, make in planners.items():
        decision = make(RiverPath(), 0).plan(0)
        first = "jump" if decision.action == 1 else "walk"
        mean_return, mean_steps, jump_share = run_episodes(make, args.episodes)
        print(f"{name:14} {first:>12} {mean_return:12.3f} {mean_steps:11.1f} {jump_share:11.2f}")
    print("\nPer-action statistics of one AAGS α=0.5 decision at position 0:")
    for a in aags.AAGS(RiverPath(), alpha=0.5, **common).plan(0).actions:
        print(f"  {'walk' if a.action == 0 else 'jump'}: Q- = {a.lower:8.3f}  Q+ = {a.upper:8.3f}  "
              f"H = {a.value:8.3f}  samples = {a.count}")


if __name__ == "__main__":
    main()
