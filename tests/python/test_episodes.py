"""aags.run_episode for any model, and built-in states rebuilt from trace records
(docs/PYTHON.md, "Episodes")."""
import json

import numpy as np
import pytest

import aags

PLANNERS = [aags.AAGS, aags.GBOP, aags.UCT]


def stats(decision):
    d = decision.to_dict()
    d.pop("seconds")
    return d


@pytest.mark.parametrize("make", PLANNERS)
def test_built_in_episode_is_the_c_plus_plus_episode(make):
    # Two implementations of one episode: the C++ loop of planner.run_episode and the
    # Python loop of aags.run_episode draw the transitions from the same aags.Rng(seed).
    env = aags.GridWorld(size=12, slip_prob=0.2, start=[2, 2], goal=[8, 7], time_limit=25)
    native = make(env, budget=150, seed=5).run_episode(seed=9)
    episode = aags.run_episode(make(env, budget=150, seed=5), seed=9)
    assert [r["action"] for r in episode["trace"]] == native["actions"]
    assert [r["reward"] for r in episode["trace"]] == native["rewards"]
    assert [env.position(r["next_state"]) for r in episode["trace"]] == [tuple(p) for p in native["positions"][1:]]
    assert episode["metrics"] == {k: native[k] for k in episode["metrics"]}
    assert episode["steps"] == native["steps"] and episode["terminal"] == native["terminal"]


class Chain:
    """0 -> 1 -> ... -> 4 (terminal): action 1 moves on with probability 0.7, action 0 with
    0.4; reward 1 on arrival at 4."""

    reward_bounds = (0.0, 1.0)

    def actions(self, state):
        return [0, 1]

    def step(self, state, action, rng):
        nxt = state + 1 if rng.random() < (0.7 if action == 1 else 0.4) else state
        return nxt, float(nxt == 4), nxt == 4


def test_python_simulator_episode_trace():
    planner = aags.AAGS(Chain(), budget=200, seed=1, gamma=0.9)
    episode = aags.run_episode(planner, state=0, steps=40, seed=2)
    again = aags.run_episode(aags.AAGS(Chain(), budget=200, seed=1, gamma=0.9), Chain(), 0, 40, 2)
    assert [r["action"] for r in episode["trace"]] == [r["action"] for r in again["trace"]]
    trace = episode["trace"]
    assert episode["terminal"] and episode["final_state"] == 4 and episode["total_reward"] == 1.0
    assert [r["t"] for r in trace] == list(range(len(trace))) and episode["steps"] == len(trace)
    for record, following in zip(trace, trace[1:]):
        assert record["next_state"] == following["state"] and not record["terminal"]
    assert trace[0]["state"] == 0 and trace[-1]["terminal"]
    assert all(r["decision"]["action"] == r["action"] and r["decision"]["samples"] <= 200 for r in trace)
    assert "metrics" not in episode
    # Replaying the actions with aags.Rng(seed) reproduces the transitions.
    rng, state = aags.Rng(2), 0
    for record in trace:
        state, reward, _ = Chain().step(state, record["action"], rng)
        assert (state, reward) == (record["next_state"], record["reward"])


def test_run_episode_argument_errors():
    planner = aags.UCT(Chain(), budget=20)
    with pytest.raises(aags.InvalidArgument, match="state = None is invalid: required"):
        aags.run_episode(planner, steps=3)
    with pytest.raises(aags.InvalidArgument, match="steps = None is invalid: required"):
        aags.run_episode(planner, state=0)
    with pytest.raises(aags.InvalidArgument, match="steps = -1 is invalid"):
        aags.run_episode(planner, state=0, steps=-1)
    assert aags.run_episode(planner, state=0, steps=0)["trace"] == []


def test_sailing_state_rebuilt_from_a_trace_record_plans_alike():
    env = aags.Sailing(size=12, seed=4, shoal_width=3, goal_radius=2.0)
    episode = aags.run_episode(aags.AAGS(env, budget=100, seed=3), steps=3, seed=1)
    original = episode["trace"][-1]["state"]
    record = json.loads(json.dumps(original.to_dict(env)))  # through JSON: plain values only
    assert set(record) == {"x", "y", "heading", "wind"} and np.array(record["wind"]).shape == (12, 12)
    rebuilt = aags.SailingState(**record)
    assert rebuilt == original and hash(rebuilt) == hash(original) and rebuilt.pose == original.pose
    assert (env.wind_field(rebuilt) == env.wind_field(original)).all()
    from_env_field = aags.SailingState(original.x, original.y, original.heading, env.wind_field(original))
    assert from_env_field == original
    for make in PLANNERS:
        assert stats(make(env, budget=300, seed=6).plan(rebuilt)) == stats(make(env, budget=300, seed=6).plan(original))


def test_sailing_state_arguments_are_checked():
    wind = np.zeros((4, 5), dtype=int)
    with pytest.raises(aags.InvalidArgument, match=r"SailingState x = 5 is invalid: must be in \[0, 4\]"):
        aags.SailingState(5, 0, 0, wind)
    with pytest.raises(aags.InvalidArgument, match="SailingState heading = 8 is invalid"):
        aags.SailingState(0, 0, 8, wind)
    bad = wind.copy()
    bad[2, 3] = 9
    with pytest.raises(aags.InvalidArgument, match=r"SailingState wind\[2\]\[3\] = 9 is invalid: must be in \[0, 7\]"):
        aags.SailingState(0, 0, 0, bad)
    with pytest.raises(aags.InvalidArgument, match="SailingState wind = .* is invalid: expected an \\(H, W\\) array"):
        aags.SailingState(0, 0, 0, [1, 2, 3])
    # A state of another grid is refused by the environment, not read out of bounds.
    env = aags.Sailing(size=6, seed=0)
    small = aags.SailingState(1, 1, 0, wind)
    with pytest.raises(aags.InvalidArgument, match="wind field is invalid: must have the environment's 6x6 cells"):
        aags.AAGS(env, budget=10).plan(small)
    with pytest.raises(aags.InvalidArgument, match="state = .* is invalid: the position must lie"):
        env.step(aags.SailingState(40, 1, 0, np.zeros((2, 64), dtype=int)), 0, aags.Rng(0))
