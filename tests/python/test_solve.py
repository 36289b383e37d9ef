"""aags.solve and `aags solve` against an independent value iteration written here in numpy.

FrozenLake 4x4 slippery is written from Gymnasium's published definition
(gymnasium/envs/toy_text/frozen_lake.py, FrozenLake-v1): map SFFF/FHFH/FFFH/HFFG, actions 0 left,
1 down, 2 right, 3 up; slippery: the intended direction or either perpendicular one
((a - 1) mod 4, (a + 1) mod 4), 1/3 each; a move off the map stays; reward 1 on entering G;
entering H or G ends the episode. The gambler is Sutton & Barto's Example 4.3.
"""
import json
import subprocess

import numpy as np
import pytest

import aags

GAMMA = 0.95
MAP = ["SFFF", "FHFH", "FFFH", "HFFG"]
MOVES = {0: (0, -1), 1: (1, 0), 2: (0, 1), 3: (-1, 0)}  # left, down, right, up as (drow, dcol)


def frozen_lake_outcomes(row, col, action):
    """[(probability, (row', col'), reward, terminal)] of one step from a non-terminal cell."""
    n = len(MAP)
    outcomes = []
    for direction in ((action - 1) % 4, action, (action + 1) % 4):
        dr, dc = MOVES[direction]
        r, c = min(max(row + dr, 0), n - 1), min(max(col + dc, 0), n - 1)
        letter = MAP[r][c]
        outcomes.append((1.0 / 3.0, (r, c), 1.0 if letter == "G" else 0.0, letter in "GH"))
    return outcomes


class FrozenLake:
    """The Python model aags.solve sees: states are (row, col) tuples."""

    reward_bounds = (0.0, 1.0)

    def actions(self, state):
        return [0, 1, 2, 3]

    def transitions(self, state, action):
        return frozen_lake_outcomes(*state, action)


def value_iteration(P, R, D, gamma, sweeps=100_000):
    """Jacobi value iteration on arrays P[s, a, s'], R[s, a] (expected reward), D[s, a, s']
    (probability mass that ends the episode in s'); returns V*, Q*."""
    S = P.shape[0]
    v = np.zeros(S)
    for _ in range(sweeps):
        q = R + gamma * np.einsum("ijk,k->ij", P - D, v)
        new = q.max(axis=1)
        if np.max(np.abs(new - v)) < 1e-14:
            v = new
            break
        v = new
    return v, R + gamma * np.einsum("ijk,k->ij", P - D, v)


def random_policy_value(P, R, D, gamma):
    """The uniform-random policy's value by a linear solve: (I - γ P_π) V = R_π."""
    S = P.shape[0]
    P_pi = (P - D).mean(axis=1)
    R_pi = R.mean(axis=1)
    v = np.linalg.solve(np.eye(S) - gamma * P_pi, R_pi)
    return v, R + gamma * np.einsum("ijk,k->ij", P - D, v)


def frozen_lake_arrays():
    n = len(MAP)
    S, A = n * n, 4
    P, R, D = np.zeros((S, A, S)), np.zeros((S, A)), np.zeros((S, A, S))
    for row in range(n):
        for col in range(n):
            s = row * n + col
            for a in range(A):
                if MAP[row][col] in "GH":  # Gymnasium: (1.0, s, 0, True), never entered as a start
                    P[s, a, s] = D[s, a, s] = 1.0
                    continue
                for p, (r, c), reward, terminal in frozen_lake_outcomes(row, col, a):
                    P[s, a, r * n + c] += p
                    R[s, a] += p * reward
                    if terminal:
                        D[s, a, r * n + c] += p
    return P, R, D


def gambler_arrays(goal, p):
    """Capital 0..goal; stake k = a + 1 for action a in 0..min(s, goal - s) - 1 (padded with
    a copy of the last stake so that every state has goal/2 actions; only the first
    min(s, goal - s) are compared)."""
    S, A = goal + 1, goal // 2
    P, R, D = np.zeros((S, A, S)), np.zeros((S, A)), np.zeros((S, A, S))
    for s in range(S):
        for a in range(A):
            if s in (0, goal):
                P[s, a, s] = D[s, a, s] = 1.0
                continue
            stake = min(a + 1, s, goal - s)
            up, down = s + stake, s - stake
            P[s, a, up] += p
            P[s, a, down] += 1 - p
            R[s, a] = p * (up == goal)
            if up == goal:
                D[s, a, up] += p
            if down == 0:
                D[s, a, down] += 1 - p
    return P, R, D


# ---- FrozenLake written in Python -------------------------------------------------------


def test_python_frozen_lake_matches_numpy_value_iteration():
    P, R, D = frozen_lake_arrays()
    v, q = value_iteration(P, R, D, GAMMA)
    rv, rq = random_policy_value(P, R, D, GAMMA)
    s = aags.solve(FrozenLake(), (0, 0), gamma=GAMMA)
    assert s.value == pytest.approx(v[0], abs=1e-8)
    assert s.q == pytest.approx(list(q[0]), abs=1e-8)
    assert s.actions == [0, 1, 2, 3]
    assert s.optimal == [int(a) for a in np.flatnonzero(q[0] >= q[0].max() - 1e-9)]
    assert s.random_value == pytest.approx(rv[0], abs=1e-8)
    assert s.random_q == pytest.approx(list(rq[0]), abs=1e-8)
    assert s.states == 11  # 16 cells less 4 holes and the goal (entered only terminally)
    assert s.residual < 1e-10 and s.iterations > 1
    # Another start state, and the value is the published shape: left (0) is optimal at S.
    assert s.optimal == [0]
    s6 = aags.solve(FrozenLake(), (1, 2), gamma=GAMMA)
    assert s6.value == pytest.approx(v[6], abs=1e-8)
    assert s6.q == pytest.approx(list(q[6]), abs=1e-8)


def test_solution_fields_and_repr():
    s = aags.solve(FrozenLake(), (0, 0), gamma=0.9, tolerance=1e-12, max_states=100)
    assert s.gamma == 0.9
    assert "Solution(value=" in repr(s) and "optimal=[0]" in repr(s) and "states=11" in repr(s)
    d = s.to_dict()
    assert d["value"] == s.value and d["q"] == s.q and d["states"] == 11
    assert set(d) == {"value", "actions", "q", "optimal", "random_value", "random_q", "states", "iterations",
                      "residual", "gamma"}


# ---- The built-in environments, through the CLI and the bindings ------------------------


def solve_cli(cli, env, config=None, gamma=GAMMA):
    argv = [cli, "solve", "--env", env, "--gamma", repr(gamma), "--json"]
    if config is not None:
        argv += ["--env-config", json.dumps(config)]
    run = subprocess.run(argv, capture_output=True, text=True, check=True)
    return json.loads(run.stdout)


def test_builtin_frozenlake_matches_numpy_value_iteration(cli):
    P, R, D = frozen_lake_arrays()
    v, q = value_iteration(P, R, D, GAMMA)
    rv, _ = random_policy_value(P, R, D, GAMMA)
    out = solve_cli(cli, "frozenlake")
    py = aags.solve("frozenlake", gamma=GAMMA)
    for value, qs, random_value, states in ((out["value"], out["q"], out["random_value"], out["states"]),
                                            (py.value, py.q, py.random_value, py.states)):
        assert value == pytest.approx(v[0], abs=1e-8)
        assert qs == pytest.approx(list(q[0]), abs=1e-8)
        assert random_value == pytest.approx(rv[0], abs=1e-8)
        assert states == 11
    assert out["optimal"] == py.optimal == [0]
    # and from another state, by index (row 1, col 2 = 6); the environment object solves the same
    assert aags.solve("frozenlake", 6, gamma=GAMMA).value == pytest.approx(v[6], abs=1e-8)
    lake = aags.FrozenLake()
    assert aags.solve(lake, gamma=GAMMA).q == pytest.approx(list(q[0]), abs=1e-8)
    assert aags.solve(lake, 6, gamma=GAMMA).q == pytest.approx(list(q[6]), abs=1e-8)


def test_cli_readable_output(cli):
    run = subprocess.run([cli, "solve", "--env", "frozenlake"], capture_output=True, text=True, check=True)
    P, R, D = frozen_lake_arrays()
    v, q = value_iteration(P, R, D, GAMMA)
    lines = run.stdout.splitlines()
    assert lines[0].startswith("frozenlake (gamma 0.95): V*(start) = ")
    assert float(lines[0].split("= ")[1].split(",")[0]) == pytest.approx(v[0], abs=1e-9)
    assert lines[1].startswith("states 11, ")
    rows = [line.split() for line in lines[3:]]
    assert [int(r[0]) for r in rows] == [0, 1, 2, 3]
    assert [float(r[1]) for r in rows] == pytest.approx(list(q[0]), abs=1e-9)
    assert [r[0] for r in rows if "optimal" in r] == ["0"]


def test_builtin_gambler_matches_numpy_value_iteration(cli):
    goal, p, start = 16, 0.4, 5
    P, R, D = gambler_arrays(goal, p)
    v, q = value_iteration(P, R, D, GAMMA)
    stakes = min(start, goal - start)
    config = {"goal": goal, "p_heads": p, "start": start}
    out = solve_cli(cli, "gambler", config)
    py = aags.solve("gambler", env_config=config, gamma=GAMMA)
    for value, qs in ((out["value"], out["q"]), (py.value, py.q)):
        assert value == pytest.approx(v[start], abs=1e-8)
        assert qs == pytest.approx(list(q[start, :stakes]), abs=1e-8)
    assert out["actions"] == py.actions == list(range(stakes))
    obj = aags.solve(aags.Gambler(**config), gamma=GAMMA)
    assert obj.value == pytest.approx(v[start], abs=1e-8) and obj.optimal == [2, 4]
    for s in range(1, goal):  # every start, as a state of the same object
        solved = aags.solve(aags.Gambler(**config), s, gamma=GAMMA)
        assert solved.q == pytest.approx(list(q[s, :min(s, goal - s)]), abs=1e-8)
    # Stakes 3 and 5 (actions 2 and 4) tie exactly (tests/solve_test.cpp derives it by hand).
    assert out["optimal"] == py.optimal == [2, 4]
    assert out["states"] == py.states == 15
    # The random policy: uniform over the state's own stakes, by a linear solve over them.
    S = goal + 1
    P_pi, R_pi = np.zeros((S, S)), np.zeros(S)
    for s in range(1, goal):
        k = min(s, goal - s)
        P_pi[s] = (P[s, :k] - D[s, :k]).mean(axis=0)
        R_pi[s] = R[s, :k].mean()
    rv = np.linalg.solve(np.eye(S) - GAMMA * P_pi, R_pi)
    assert out["random_value"] == pytest.approx(rv[start], abs=1e-8)
    assert py.random_value == pytest.approx(rv[start], abs=1e-8)


# ---- Errors ------------------------------------------------------------------------------


class Broken(FrozenLake):
    def __init__(self, outcomes):
        self.outcomes = outcomes

    def transitions(self, state, action):
        return self.outcomes if state == "bad" and action == 2 else [(1.0, "bad", 0.0, False)]


def test_model_without_transitions_is_a_type_error():
    class Simulator:
        reward_bounds = (0.0, 1.0)

        def actions(self, state):
            return [0]

        def step(self, state, action, rng):
            return state, 0.0, True

    with pytest.raises(TypeError, match="missing: transitions"):
        aags.solve(Simulator(), 0)
    with pytest.raises(TypeError, match="missing: transitions.*aags.FrozenLake"):
        aags.solve(aags.Sailing())
    with pytest.raises(TypeError, match="env_config is only for an environment given by name"):
        aags.solve(aags.FrozenLake(), env_config={"slippery": False})
    with pytest.raises(TypeError, match="state is required"):
        aags.solve(FrozenLake())
    with pytest.raises(ValueError, match='model = "sailing" is invalid: has no exact transitions.*frozenlake'):
        aags.solve("sailing")


@pytest.mark.parametrize(
    "outcomes, message",
    [
        ([(0.5, 1, 0.0, True)], r"sum of the probabilities of transitions\(state 'bad', action 2\) = 0\.5"),
        ([(1.5, 1, 0.0, True), (-0.5, 2, 0.0, True)], r"probability of outcome 0 of transitions\(state 'bad', action 2\)"),
        ([(1.0, 1, 2.0, True)], r"reward of outcome 0 of transitions\(state 'bad', action 2\) = 2 .*reward_bounds"),
        ([(1.0, 1, 0.0)], r"transitions\(state 'bad', action 2\)\[0\] = \(1\.0, 1, 0\.0\) is invalid"),
        ([("x", 1, 0.0, True)], r"transitions\(state 'bad', action 2\)\[0\].*probability 'x' is not a number"),
        (None, r"transitions\(state 'bad', action 2\) = None is invalid"),
    ],
)
def test_bad_transitions_name_the_state_and_action(outcomes, message):
    with pytest.raises(ValueError, match=message):
        aags.solve(Broken(outcomes), "start")


def test_generators_and_unhashable_states():
    class Generating(FrozenLake):
        def transitions(self, state, action):
            yield from frozen_lake_outcomes(*state, action)

    assert aags.solve(Generating(), (0, 0)).value == pytest.approx(aags.solve(FrozenLake(), (0, 0)).value, abs=1e-15)
    with pytest.raises(TypeError, match=r"transitions\(state 'bad', action 2\)\[0\].*next_state \[1\] is not hashable"):
        aags.solve(Broken([(1.0, [1], 0.0, True)]), "start")


def test_option_errors():
    with pytest.raises(ValueError, match="gamma = 0 is invalid"):
        aags.solve(FrozenLake(), (0, 0), gamma=0.0)
    with pytest.raises(ValueError, match="max_states = 5 is invalid.*6 found"):
        aags.solve(FrozenLake(), (0, 0), max_states=5)
    with pytest.raises(ValueError, match="max_states = 0"):
        aags.solve(FrozenLake(), (0, 0), max_states=0)
    with pytest.raises(ValueError, match="state = 16 is invalid"):
        aags.solve("frozenlake", 16)
    with pytest.raises(TypeError, match="state index"):
        aags.solve(aags.FrozenLake(), (0, 0))
    with pytest.raises(ValueError, match="frozenlake env-config"):
        aags.solve("frozenlake", env_config={"slipery": True})
    with pytest.raises(ValueError, match="max_iterations = 1000 is invalid.*use gamma < 1"):
        aags.solve("riverswim", gamma=1.0, max_iterations=1000)


def test_model_exception_propagates():
    class Raising(FrozenLake):
        def transitions(self, state, action):
            raise KeyError("from the model")

    with pytest.raises(KeyError, match="from the model"):
        aags.solve(Raising(), (0, 0))
