"""aags.GymModel: planning on environments that follow the Gymnasium API (docs/PYTHON.md).

Gymnasium is not a dependency: Corridor below is written against that API exactly
(reset(seed=None, options=None) -> (obs, info); step(a) -> (obs, reward, terminated,
truncated, info); a Discrete action space; a Dict observation of numpy arrays; np_random a
numpy Generator with Gymnasium's lazy property), and TimeLimit is a wrapper as Gymnasium's.
"""
import copy

import numpy as np
import pytest

import aags


class Discrete:
    def __init__(self, n, start=0):
        self.n, self.start = n, start


class Corridor:
    """Cells 0..length-1; actions 0 left, 1 right, 2 stay. A move goes the other way with
    probability slip. Reaching the last cell ends the episode (terminated) with reward 1."""

    metadata = {"render_modes": []}

    def __init__(self, length=6, slip=0.2, start=1):
        self.length, self.slip, self.start = length, slip, start
        self.action_space = Discrete(3)
        self.position = start
        self.steps_taken = 0
        self._np_random = None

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
        return {"position": np.array([self.position], dtype=np.int64),
                "goal": np.array([self.length - 1], dtype=np.int64)}

    def reset(self, seed=None, options=None):
        if seed is not None:
            self._np_random = np.random.default_rng(seed)
        self.position = self.start if not options else options.get("start", self.start)
        return self._obs(), {}

    def step(self, action):
        self.steps_taken += 1
        move = {0: -1, 1: 1, 2: 0}[int(action)]
        if move and self.np_random.random() < self.slip:
            move = -move
        self.position = min(max(self.position + move, 0), self.length - 1)
        terminated = self.position == self.length - 1
        return self._obs(), 1.0 if terminated else 0.0, terminated, False, {}


class TimeLimit:
    """A wrapper as Gymnasium's: steps the inner env and truncates after max_steps."""

    def __init__(self, env, max_steps):
        self.env, self.max_steps, self.elapsed = env, max_steps, 0
        self.action_space = env.action_space

    @property
    def unwrapped(self):
        return self.env.unwrapped

    def reset(self, seed=None, options=None):
        self.elapsed = 0
        return self.env.reset(seed=seed, options=options)

    def step(self, action):
        self.elapsed += 1
        obs, reward, terminated, truncated, info = self.env.step(action)
        return obs, reward, terminated, truncated or self.elapsed >= self.max_steps, info


def q_values(env, gamma):
    """Q*(s, a) of Corridor by value iteration (the goal is absorbing with value 0)."""
    v = np.zeros(env.length)
    for _ in range(2000):
        q = np.zeros((env.length, 3))
        for x in range(env.length - 1):
            for a, move in enumerate((-1, 1, 0)):
                outcomes = [(move, 1.0)] if move == 0 else [(move, 1 - env.slip), (-move, env.slip)]
                for m, p in outcomes:
                    y = min(max(x + m, 0), env.length - 1)
                    q[x, a] += p * ((1.0 if y == env.length - 1 else 0.0) + gamma * v[y])
        v = q.max(axis=1)
        v[env.length - 1] = 0.0
    return q


def stats(decision):
    d = decision.to_dict()
    d.pop("seconds")
    return d


def test_reward_bounds_are_required_and_checked():
    with pytest.raises(ValueError, match="reward_bounds is required"):
        aags.GymModel(Corridor())
    with pytest.raises(ValueError, match=r"reward_bounds = \(1, 0\) is invalid"):
        aags.GymModel(Corridor(), reward_bounds=(1, 0))
    with pytest.raises(ValueError, match=r"value_bounds = \(1, 0\) is invalid: None or a pair"):
        aags.GymModel(Corridor(), reward_bounds=(0, 1), value_bounds=(1, 0))
    assert aags.GymModel(Corridor(), reward_bounds=(0, 1)).value_bounds is None
    assert aags.GymModel(Corridor(), reward_bounds=(0, 1), value_bounds=(0, 2)).value_bounds == (0.0, 2.0)
    with pytest.raises(ValueError, match="get_state and set_state go together"):
        aags.GymModel(Corridor(), reward_bounds=(0, 1), get_state=lambda env: env.position)


def test_actions_from_the_discrete_space_or_a_list():
    assert aags.GymModel(Corridor(), reward_bounds=(0, 1)).actions(None) == [0, 1, 2]
    env = Corridor()
    env.action_space = Discrete(2, start=1)
    assert aags.GymModel(env, reward_bounds=(0, 1)).actions(None) == [1, 2]
    assert aags.GymModel(Corridor(), reward_bounds=(0, 1), actions=[1, 2]).actions(None) == [1, 2]
    with pytest.raises(ValueError, match="actions = .* is invalid: must be a non-empty list of distinct ints"):
        aags.GymModel(Corridor(), reward_bounds=(0, 1), actions=[1, 1])
    env.action_space = object()
    with pytest.raises(TypeError, match="not Discrete"):
        aags.GymModel(env, reward_bounds=(0, 1))


def test_default_key_makes_dict_observations_hashable():
    a = {"position": np.array([3]), "goal": np.array([[5, 6]], dtype=np.int8)}
    b = {"goal": np.array([[5, 6]], dtype=np.int8), "position": np.array([3])}
    assert aags.gym.hashable(a) == aags.gym.hashable(b)
    assert hash(aags.gym.hashable(a)) == hash(aags.gym.hashable(b))
    # Same bytes, other dtype or shape: other keys.
    assert aags.gym.hashable(np.array([1, 0], dtype=np.int8)) != aags.gym.hashable(np.array([1], dtype=np.int16))
    assert aags.gym.hashable(np.zeros(4)) != aags.gym.hashable(np.zeros((2, 2)))
    assert aags.gym.hashable([np.float32(1.5), (2, "x")]) == (1.5, (2, "x"))


def test_snapshot_needs_an_observation():
    model = aags.GymModel(Corridor(), reward_bounds=(0, 1))
    with pytest.raises(ValueError, match="observation is unknown"):
        model.snapshot()
    obs, _ = model.env.reset(seed=1)
    assert model.snapshot(obs).key == aags.gym.hashable(obs)


def test_planning_never_steps_the_real_environment():
    env = TimeLimit(Corridor(slip=0.3), max_steps=50)
    model = aags.GymModel(env, reward_bounds=(0, 1))
    model.reset(seed=4)
    model.act(1)
    before = (env.unwrapped.position, env.unwrapped.steps_taken, env.elapsed,
              copy.deepcopy(env.unwrapped.np_random.bit_generator.state))
    for planner in (aags.AAGS(model, budget=300, seed=1), aags.GBOP(model, budget=300, seed=1),
                    aags.UCT(model, budget=300, seed=1)):
        assert 0 < planner.plan(model.snapshot()).samples <= 300
    after = (env.unwrapped.position, env.unwrapped.steps_taken, env.elapsed,
             env.unwrapped.np_random.bit_generator.state)
    assert before == after


@pytest.mark.parametrize("make", [aags.AAGS, aags.GBOP, aags.UCT])
def test_a_seed_fixes_the_search(make):
    model = aags.GymModel(Corridor(slip=0.3), reward_bounds=(0, 1))
    model.reset(seed=0)
    first = stats(make(model, budget=400, seed=7).plan(model.snapshot()))
    again = stats(make(model, budget=400, seed=7).plan(model.snapshot()))
    other = stats(make(model, budget=400, seed=8).plan(model.snapshot()))
    assert first == again
    assert first != other


class CorridorSimulator:
    """The deterministic Corridor as an aags simulator; like GymModel it draws one 64-bit
    word per step (GymModel seeds the copy's np_random with it), so the planner's own
    random choices see the same stream."""

    reward_bounds = (0.0, 1.0)

    def __init__(self, length):
        self.length = length

    def actions(self, state):
        return [0, 1, 2]

    def step(self, x, action, rng):
        rng.bits()
        y = min(max(x + {0: -1, 1: 1, 2: 0}[action], 0), self.length - 1)
        return y, 1.0 if y == self.length - 1 else 0.0, y == self.length - 1


@pytest.mark.parametrize("make", [aags.AAGS, aags.GBOP, aags.UCT])
def test_deterministic_env_plans_as_the_same_mdp_written_as_a_simulator(make):
    model = aags.GymModel(Corridor(length=7, slip=0.0), reward_bounds=(0, 1))
    model.reset()
    gym = stats(make(model, budget=300, seed=2, gamma=0.9).plan(model.snapshot()))
    sim = stats(make(CorridorSimulator(7), budget=300, seed=2, gamma=0.9).plan(1))
    assert gym == sim


def test_transitions_follow_the_environment_s_own_randomness():
    # 4000 steps "right" from cell 1 of a corridor with slip 0.2: the copies' np_random,
    # seeded from the rng, slips at rate 0.2 (binomial sd 0.0063; 5 sd allowed).
    model = aags.GymModel(Corridor(slip=0.2), reward_bounds=(0, 1))
    model.reset(seed=0)
    start, rng = model.snapshot(), aags.Rng(11)
    moves = [model.step(start, 1, rng)[0].observation["position"][0] for _ in range(4000)]
    assert set(moves) == {0, 2}
    assert abs(moves.count(0) / 4000 - 0.2) < 5 * 0.0063


# The risk-neutral baselines find the optimal action of value iteration (AAGS ranks by its
# α-Hurwicz bounds, which need not agree with Q* at this budget).
@pytest.mark.parametrize("make", [aags.GBOP, aags.UCT])
def test_stochastic_env_decision_is_the_optimal_action(make):
    env = Corridor(length=4, slip=0.2, start=1)
    q = q_values(env, gamma=0.9)
    assert q[1].argmax() == 1 and q[1, 1] - max(q[1, 0], q[1, 2]) > 0.05  # the truth: go right
    model = aags.GymModel(env, reward_bounds=(0, 1))
    model.reset(seed=3)
    decisions = [make(model, budget=1000, seed=s, gamma=0.9).plan(model.snapshot()).action for s in range(5)]
    assert decisions.count(1) >= 4, decisions


def test_get_state_set_state_pair_searches_as_deepcopy_does():
    def get_state(env):
        return (env.position, env.steps_taken)

    def set_state(env, data):
        env.position, env.steps_taken = data

    calls = {"set": 0}

    def counting_set_state(env, data):
        calls["set"] += 1
        set_state(env, data)

    env = Corridor(slip=0.3)
    deep = aags.GymModel(env, reward_bounds=(0, 1))
    pair = aags.GymModel(env, reward_bounds=(0, 1), get_state=get_state, set_state=counting_set_state)
    deep.reset(seed=5)
    pair.snapshot(env._obs())
    assert pair.snapshot(env._obs()).data == (1, 0)
    a = stats(aags.AAGS(deep, budget=300, seed=4).plan(deep.snapshot()))
    b = stats(aags.AAGS(pair, budget=300, seed=4).plan(pair.snapshot(env._obs())))
    assert a == b and calls["set"] == b["samples"] > 0
    assert (env.position, env.steps_taken) == (1, 0)


def test_truncation_is_terminal_and_rewards_are_checked():
    class Truncating(Corridor):
        def step(self, action):
            obs, reward, terminated, _, info = super().step(action)
            return obs, reward, terminated, True, info

    model = aags.GymModel(Truncating(slip=0.0), reward_bounds=(0, 1))
    model.reset()
    _, reward, terminal = model.step(model.snapshot(), 2, aags.Rng(0))
    assert (reward, terminal) == (0.0, True)
    narrow = aags.GymModel(Corridor(length=3, slip=0.0), reward_bounds=(0, 0.5))
    narrow.reset()
    with pytest.raises(ValueError, match="reward returned by step"):
        aags.UCT(narrow, budget=50, seed=0).plan(narrow.snapshot())


def test_run_episode_on_a_gym_model_plays_copies():
    env = Corridor(length=5, slip=0.2)
    model = aags.GymModel(env, reward_bounds=(0, 1))
    model.reset(seed=0)
    episode = aags.run_episode(aags.AAGS(model, budget=200, seed=1, gamma=0.9), steps=30, seed=3)
    again = aags.run_episode(aags.AAGS(model, budget=200, seed=1, gamma=0.9), steps=30, seed=3)
    assert [r["action"] for r in episode["trace"]] == [r["action"] for r in again["trace"]]
    assert episode["terminal"] and episode["total_reward"] == 1.0
    assert episode["final_state"].observation["position"][0] == 4
    assert env.position == 1 and env.steps_taken == 0  # the real env never moved


def test_gym_sailing_example_runs():
    import os
    import subprocess
    import sys

    from conftest import SOURCE_DIR

    run = subprocess.run([sys.executable, str(SOURCE_DIR / "examples" / "gym_sailing.py"), "--episodes", "1",
                          "--budget", "60"], capture_output=True, text=True, timeout=300, env=dict(os.environ))
    assert run.returncode == 0, run.stderr
    rows = run.stdout.strip().splitlines()
    assert rows[0].startswith("alpha") and [r.split()[0] for r in rows[1:]] == ["0.0", "0.5", "1.0"]
