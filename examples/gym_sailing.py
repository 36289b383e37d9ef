#!/usr/bin/env python3
"""Planning with AAGS on a Gymnasium-style environment (docs/PYTHON.md, "Gymnasium environments").

GymSailing below follows the Gymnasium API (reset/step, a Discrete action space, a Dict
observation of numpy arrays, np_random) without importing Gymnasium: a boat with a broken
rudder (turn 0, 45 or 90 degrees, as in the paper's sailing study) crosses a small sea to a
goal; one wind blows everywhere and turns by 45 degrees with probability wind_change each
step; sailing straight into the wind does not move the boat; the edge of the sea is a reef.
aags.GymModel plans on copies of it; the real environment is only stepped by the episode.

    PYTHONPATH=build/python /usr/bin/python3 examples/gym_sailing.py [--episodes 5] [--budget 300]
(or with the package pip-installed: python3 examples/gym_sailing.py)
"""
import argparse

import numpy as np

import aags

DX = (0, 1, 1, 1, 0, -1, -1, -1)  # heading 0 = north, clockwise in 45-degree steps
DY = (1, 1, 0, -1, -1, -1, 0, 1)


class Discrete:
    def __init__(self, n):
        self.n, self.start = n, 0


class GymSailing:
    """A Gymnasium-API sailing task. Rewards: 1 at the goal, -1 on the reef (both end the
    episode), -0.01 per step otherwise; so reward_bounds = (-1, 1)."""

    def __init__(self, size=10, goal=(7, 7), wind_change=0.2):
        self.size, self.goal, self.wind_change = size, goal, wind_change
        self.action_space = Discrete(3)
        self._np_random = None
        self.pose = np.array([2, 2, 0])
        self.wind = 0

    @property
    def unwrapped(self):
        return self

    @property
    def np_random(self):
        if self._np_random is None:
            self._np_random = np.random.default_rng()
        return self._np_random

    @np_random.setter
    def np_random(self, value):
        self._np_random = value

    def _obs(self):
        return {"pose": self.pose.copy(), "wind": np.array([self.wind])}

    def reset(self, seed=None, options=None):
        if seed is not None:
            self._np_random = np.random.default_rng(seed)
        self.pose = np.array([2, 2, 0])
        self.wind = int(self.np_random.integers(8))  # the direction the wind comes from
        return self._obs(), {}

    def step(self, action):
        x, y, heading = (int(v) for v in self.pose)
        heading = (heading + int(action)) % 8
        if heading != self.wind:  # no way straight into the wind
            x, y = x + DX[heading], y + DY[heading]
        if self.np_random.random() < self.wind_change:
            self.wind = (self.wind + (1 if self.np_random.random() < 0.5 else -1)) % 8
        self.pose = np.array([x, y, heading])
        if (x, y) == self.goal:
            return self._obs(), 1.0, True, False, {}
        if not (0 < x < self.size - 1 and 0 < y < self.size - 1):
            return self._obs(), -1.0, True, False, {}
        return self._obs(), -0.01, False, False, {}


def play(alpha, seed, budget, max_steps=40):
    model = aags.GymModel(GymSailing(), reward_bounds=(-1.0, 1.0))
    planner = aags.AAGS(model, alpha=alpha, budget=budget, horizon=20, gamma=0.95, seed=seed)
    model.reset(seed=seed)
    total = 0.0
    for step in range(1, max_steps + 1):
        decision = planner.plan(model.snapshot())  # plans on copies of the environment
        _, reward, terminated, truncated, _ = model.act(decision.action)  # the real environment moves
        total += reward
        if terminated or truncated:
            break
    return total, step, reward == 1.0


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=5)
    parser.add_argument("--budget", type=int, default=300)
    args = parser.parse_args()
    print("alpha  mean return  goals  mean steps")
    for alpha in (0.0, 0.5, 1.0):
        results = [play(alpha, seed, args.budget) for seed in range(args.episodes)]
        returns, steps, goals = zip(*results)
        print(f"{alpha:5.1f}  {np.mean(returns):11.3f}  {sum(goals):2d}/{len(goals)}  {np.mean(steps):10.1f}")


if __name__ == "__main__":
    main()
