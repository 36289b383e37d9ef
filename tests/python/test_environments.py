"""The built-in environments from Python: transitions and rewards by hand (docs/ALGORITHMS.md §8),
config errors, episode metrics, and whole episodes planned in C++."""
import math

import numpy as np
import pytest

import aags


def test_grid_tunnel_step_by_hand():
    env = aags.GridTunnel()
    assert isinstance(env, aags.GridWorld) and env.name == "grid_tunnel"
    assert env.goal == (10, 5) and env.trap == (27, 5) and env.reward_bounds == (-0.01, 1.0)
    start = env.reset()
    assert (start.x, start.y) == (25, 5) and tuple(start) == (25, 5)
    assert env.actions(start) == [0, 1, 2, 3, 4]
    rng = aags.Rng(0)
    # N from (25, 5): (25, 6); d_trap = √5 < 5, so -0.01 + (1 - 5/25)/2.
    nxt, reward, terminal = env.step(start, 2, rng)
    assert (nxt.x, nxt.y) == (25, 6) and not terminal
    assert reward == pytest.approx(-0.01 + (1 - 5 / 25) / 2)
    # Far from trap and goal: -step_cost; leaving the grid: stay.
    corner = aags.GridState(0, 0)
    nxt, reward, _ = env.step(corner, 0, rng)
    assert nxt == corner and reward == pytest.approx(-0.01)
    # Reaching the goal: reward 1 and terminal.
    nxt, reward, terminal = env.step(aags.GridState(11, 5), 1, rng)
    assert nxt == aags.GridState(10, 5) and reward == 1.0 and terminal
    assert hash(aags.GridState(3, 4)) == hash(aags.GridState(3, 4))
    with pytest.raises(ValueError, match="action = 7 is invalid"):
        env.step(start, 7, rng)


def test_grid_world_slip_frequency():
    # With slip_prob = 0.3 the agent stays in place 30% of the time: 4000 draws, sd 0.0072.
    env = aags.GridWorld(size=5, slip_prob=0.3, start=[2, 2], goal=[4, 4])
    rng = aags.Rng(11)
    stays = sum(env.step(aags.GridState(2, 2), 3, rng)[0] == aags.GridState(2, 2) for _ in range(4000))
    assert stays / 4000 == pytest.approx(0.3, abs=0.03)


def test_sailing_step_by_hand():
    env = aags.Sailing(initial_wind=0, start=[20, 20, 0], goal=[30, 30], wind_change_prob=0.0)
    assert env.name == "sailing" and env.reward_bounds == (-400.0, 1100.0)
    s = env.reset()
    assert s.pose == (20, 20, 0) and env.actions(s) == [0, 1, 2]
    field = env.wind_field(s)
    assert field.shape == (40, 40) and np.all(field == 0)
    # Action 2: h' = 2, vec(2) = (-1, 0), so p' = (19, 20); wind 0 = (0, -1) at the departure cell.
    nxt, reward, terminal = env.step(s, 2, aags.Rng(0))
    assert nxt.pose == (19, 20, 2) and not terminal
    gx, gy = 30 - 19, 30 - 20
    d = math.hypot(gx, gy)
    heading = (-1, 0)
    expected = (-0.01 - math.hypot(0 - heading[0], -1 - heading[1])
                - math.hypot(gx * math.sqrt(2) / d - heading[0], gy * math.sqrt(2) / d - heading[1]))
    assert reward == pytest.approx(expected, rel=1e-12)
    # Heading wraps mod 8 (docs/ALGORITHMS.md R8).
    s7 = aags.Sailing(initial_wind=0, start=[20, 20, 7], goal=[30, 30]).reset()
    assert env.step(s7, 2, aags.Rng(0))[0].heading == 1
    # A reef cell: x' = 0.
    reef = aags.Sailing(initial_wind=0, start=[1, 20, 2], goal=[30, 30]).reset()
    nxt, reward, _ = env.step(reef, 0, aags.Rng(0))
    assert nxt.pose[:2] == (0, 20) and reward == -400.0 and env.on_reef(nxt)


def test_environment_config_errors():
    with pytest.raises(ValueError, match="slip_prob"):
        aags.GridWorld(slip_prob=2.0)
    with pytest.raises(ValueError, match='did you mean "size"'):
        aags.GridWorld(sise=5)
    with pytest.raises(ValueError, match="rudder"):
        aags.Sailing(rudder="left")
    assert aags.Sailing(seed=4).config == aags.Sailing(seed=4).config
    assert aags.Sailing(seed=4).config["start"] != aags.Sailing(seed=5).config["start"] or \
        aags.Sailing(seed=4).config["goal"] != aags.Sailing(seed=5).config["goal"]


def test_episode_tracker_by_hand():
    env = aags.GridWorld(size=10, slip_prob=0.0, start=[0, 0], goal=[3, 0])
    start = env.reset()
    tracker = aags.EpisodeTracker(env, start)
    rng = aags.Rng(0)
    state = start
    total = 0.0
    for action in [3, 2, 0, 3, 3]:  # E to (1,0), N to (1,1), S to (1,0), E, E to the goal (3,0)
        state, reward, terminal = env.step(state, action, rng)
        tracker.record(state, reward, terminal)
        total += reward
    m = tracker.metrics
    assert m["steps"] == 5 and m["total_reward"] == pytest.approx(total)
    assert m["initial_distance"] == 3.0 and m["final_distance"] == 0.0 and m["min_distance"] == 0.0
    assert m["first_step_at_goal"] == 5 and m["terminal"] and m["reef_steps"] == 0


@pytest.mark.parametrize("make", [aags.AAGS, aags.UCT, aags.GBOP])
def test_run_episode_replays_and_reproduces(make):
    env = aags.GridWorld(size=12, slip_prob=0.1, start=[2, 2], goal=[8, 7], time_limit=30)
    result = make(env, budget=200, seed=5).run_episode(seed=9)
    again = make(env, budget=200, seed=5).run_episode(seed=9)
    assert result == again
    assert result["steps"] == len(result["actions"]) == len(result["rewards"]) <= 30
    assert result["total_reward"] == pytest.approx(sum(result["rewards"]))
    # Replaying the actions with the same environment seed gives the same trajectory.
    rng = aags.Rng(9)
    state = env.reset()
    for action, reward, position in zip(result["actions"], result["rewards"], result["positions"][1:]):
        state, r, terminal = env.step(state, action, rng)
        assert r == reward and env.position(state) == tuple(position)
    assert result["terminal"] == (result["first_step_at_goal"] is not None)


def test_planning_on_sailing():
    env = aags.Sailing(seed=2)
    for make in [aags.AAGS, aags.UCT]:
        decision = make(env, budget=300, seed=1).plan(env.reset())
        assert decision.action in (0, 1, 2) and 0 < decision.samples <= 300
        assert len(decision.actions) == 3
    with pytest.raises(TypeError):
        aags.AAGS(env).plan(aags.GridState(1, 1))  # a state of another environment
    with pytest.raises(TypeError, match="built-in environment"):
        aags.AAGS(type("M", (), {"reward_bounds": (0, 1), "actions": lambda s, x: [0],
                                 "step": lambda s, x, a, r: (x, 0.0, True)})()).run_episode()


def test_sailing_initial_wind_field_rows_are_y_then_x():
    # H = 2 rows of W = 3 directions: the wind of cell (x, y) is rows[y][x], as wind_field gives it.
    rows = [[0, 1, 2], [3, 4, 5]]
    env = aags.Sailing(size=[3, 2], initial_wind=rows)
    s = env.reset()
    assert env.wind_field(s).tolist() == rows
    assert [s.wind(y * 3 + x) for y in range(2) for x in range(3)] == [0, 1, 2, 3, 4, 5]
    assert env.config["initial_wind"] == rows
    # The string of W·H digits (a trace's "wind") and a numpy array are the same field.
    assert aags.Sailing(size=[3, 2], initial_wind="012345").reset() == s
    assert aags.Sailing(size=[3, 2], initial_wind=np.array(rows)).reset() == s


def test_sailing_state_fed_back_through_initial_wind():
    env = aags.Sailing(size=12, seed=4, wind_change_prob=0.3)
    s, rng = env.reset(), aags.Rng(11)
    for t in range(5):
        s = env.step(s, t % 3, rng)[0]
    record = s.to_dict(env)
    replay = aags.Sailing(size=12, seed=4, wind_change_prob=0.3,
                          start=[record["x"], record["y"], record["heading"]], initial_wind=record["wind"])
    assert replay.reset() == s and env.reset() != s
    assert aags.Sailing(size=12, seed=4, start=list(s.pose), initial_wind=env.wind_field(s)).reset() == s


def test_sailing_initial_wind_field_errors():
    with pytest.raises(ValueError, match=r"initial_wind = 3 rows of 3 directions is invalid: expected 2 rows"):
        aags.Sailing(size=[3, 2], initial_wind=[[0, 1, 2]] * 3)
    with pytest.raises(ValueError, match=r"initial_wind\[1\]\[2\] = 8 is invalid: expected an integer in \[0, 7\]"):
        aags.Sailing(size=[3, 2], initial_wind=[[0, 1, 2], [3, 4, 8]])
    with pytest.raises(ValueError, match=r"initial_wind\[0\]\[0\] = 0.5 is invalid: expected an integer direction"):
        aags.Sailing(size=[3, 2], initial_wind=[[0.5, 1, 2], [3, 4, 5]])
    with pytest.raises(ValueError, match=r"initial_wind = a string of 5 digits is invalid: expected W·H = 6 digits"):
        aags.Sailing(size=[3, 2], initial_wind="01234")
