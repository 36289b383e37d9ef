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


# ---- The textbook environments (docs/ENVIRONMENTS.md, "Textbook environments") -------------

TEXTBOOK = [
    (aags.FrozenLake, "frozenlake"),
    (aags.Gambler, "gambler"),
    (aags.RiverSwim, "riverswim"),
    (aags.SixArms, "sixarms"),
    (aags.CliffWalking, "cliff"),
    (aags.WindyCorridor, "corridor"),
]


def outcome_set(outcomes):
    """transitions() as a set, probabilities rounded to 1e-12."""
    return {(round(p, 12), nxt, r, t) for p, nxt, r, t in outcomes}


def test_frozenlake_transitions_by_hand():
    # Gymnasium's FrozenLake-v1 4x4 slippery: from (3, 2) = 14, right is down (stays at the
    # bottom edge), right (onto G = 15, reward 1, terminal) or up (to 10), 1/3 each.
    env = aags.FrozenLake()
    assert isinstance(env, aags.FiniteMdp) and env.name == "frozenlake"
    assert env.num_states == 16 and env.initial_state == 0 and env.reset() == 0
    assert env.goal == (3, 3) and env.time_limit == 100 and env.reward_bounds == (0.0, 1.0)
    assert env.action_names == ["left", "down", "right", "up"]
    third = round(1 / 3, 12)
    assert outcome_set(env.transitions(14, 2)) == {(third, 14, 0.0, False), (third, 15, 1.0, True), (third, 10, 0.0, False)}
    # The corner, left: up and left both stay (one outcome, 2/3), down to 4.
    assert outcome_set(env.transitions(0, 0)) == {(round(2 / 3, 12), 0, 0.0, False), (third, 4, 0.0, False)}
    assert env.transitions(5, 3) == [(1.0, 5, 0.0, True)]  # a hole
    assert aags.FrozenLake(map="8x8").time_limit == 200
    lake = aags.FrozenLake(map=["SH", "FG"], slippery=False)
    assert lake.transitions(0, 1) == [(1.0, 2, 0.0, False)] and lake.transitions(2, 2) == [(1.0, 3, 1.0, True)]
    assert lake.config["map"] == ["SH", "FG"]


def test_gambler_transitions_by_hand():
    env = aags.Gambler(goal=16, p_heads=0.4, start=5)
    assert env.initial_state == 5 and env.actions(5) == [0, 1, 2, 3, 4] and env.actions(12) == [0, 1, 2, 3]
    assert outcome_set(env.transitions(12, 3)) == {(0.4, 16, 1.0, True), (0.6, 8, 0.0, False)}
    assert outcome_set(env.transitions(5, 4)) == {(0.4, 10, 0.0, False), (0.6, 0, 0.0, True)}
    assert aags.Gambler().initial_state == 25 and aags.Gambler(goal=16).initial_state == 4


@pytest.mark.parametrize("cls,name", TEXTBOOK)
def test_textbook_tables_sum_to_one_within_bounds(cls, name):
    env = cls()
    assert env.name == name
    low, high = env.reward_bounds
    for s in range(env.num_states):
        for a in env.actions(s):
            outcomes = env.transitions(s, a)
            assert sum(p for p, _, _, _ in outcomes) == pytest.approx(1.0, abs=1e-12)
            for p, nxt, r, _ in outcomes:
                assert 0 < p <= 1 and 0 <= nxt < env.num_states and low <= r <= high


# Upper 1e-4 quantiles of chi-square with 1..3 degrees of freedom.
CHI2_CRITICAL = {1: 15.137, 2: 18.421, 3: 21.108}


@pytest.mark.parametrize("env,state,action", [
    (aags.FrozenLake(), 1, 1),
    (aags.Gambler(), 25, 3),
    (aags.RiverSwim(), 3, 1),
    (aags.SixArms(), 0, 1),
    (aags.CliffWalking(slip=0.2), 36, 1),
    (aags.WindyCorridor(), 18, 1),
])
def test_textbook_steps_follow_transitions(env, state, action):
    # Pearson's chi-square of 20000 steps at a fixed seed against transitions().
    outcomes = env.transitions(state, action)
    counts = {(nxt, r, t): 0 for _, nxt, r, t in outcomes}
    rng = aags.Rng(7)
    n = 20000
    for _ in range(n):
        key = env.step(state, action, rng)
        assert key in counts, f"{env.name}: step drew {key}, not listed by transitions()"
        counts[key] += 1
    chi2 = sum((counts[(nxt, r, t)] - n * p) ** 2 / (n * p) for p, nxt, r, t in outcomes)
    assert chi2 < CHI2_CRITICAL[len(outcomes) - 1]


def test_textbook_planners_episodes_and_errors():
    env = aags.Gambler(goal=16, start=5)
    for planner in (aags.AAGS, aags.GBOP, aags.UCT):
        decision = planner(env, budget=300, seed=1).plan(env.initial_state)
        assert decision.action in env.actions(5) and decision.samples <= 300
    lake = aags.FrozenLake()
    uct = aags.UCT(lake, budget=100, seed=2)
    episode = uct.run_episode(seed=3, max_steps=5)
    assert 1 <= len(episode["actions"]) <= 5 and len(episode["positions"]) == len(episode["actions"]) + 1
    uct.plan(lake.initial_state)
    graph = uct.last_graph()
    assert graph["environment"]["name"] == "frozenlake" and graph["environment"]["width"] == 4
    tracker = aags.EpisodeTracker(lake, 0)
    tracker.record(1, 0.0)
    assert tracker.metrics["steps"] == 1
    with pytest.raises(ValueError, match="state = 16 is invalid: expected a state of frozenlake in 0..15"):
        lake.transitions(16, 0)
    with pytest.raises(ValueError, match="state = -1 is invalid"):
        uct.plan(-1)
    with pytest.raises(TypeError, match="expected a state of the planner's environment"):
        uct.plan("start")
    with pytest.raises(ValueError, match="action = 5 is invalid"):
        env.transitions(5, 5)
    with pytest.raises(ValueError, match=r"gambler env-config: p_heads = 1 is invalid: must be in \(0, 1\)"):
        aags.Gambler(p_heads=1)
    with pytest.raises(ValueError, match="frozenlake env-config: map = "):
        aags.FrozenLake(map=["SF", "FF"])
