"""Planners on simulators written in Python: a known optimal action, reproducibility with
seeds, equality with the C++ environment path, exceptions raised by the simulator, and bad
parameters (ValueError with the command line's messages)."""
import math
import subprocess
import traceback

import pytest

import aags

PLANNERS = {
    "aags-robust": lambda model, **kw: aags.AAGS(model, alpha=0.0, **kw),
    "aags": lambda model, **kw: aags.AAGS(model, alpha=0.5, **kw),
    "aags-optimistic": lambda model, **kw: aags.AAGS(model, alpha=1.0, **kw),
    "uct": lambda model, **kw: aags.UCT(model, **kw),
    "gbop": lambda model, **kw: aags.GBOP(model, **kw),
}


class TwoRooms:
    """From "start", action 0 leads to room "left" with probability 0.9 (else "right"),
    action 1 to "right" with probability 0.9. In a room, both actions end the episode with
    reward 1 with probability 0.9 (left) or 0.1 (right), else 0.

        start --0--> left (0.9) | right (0.1)        left  --*--> end, r ~ Bernoulli(0.9)
        start --1--> left (0.1) | right (0.9)        right --*--> end, r ~ Bernoulli(0.1)
    """

    reward_bounds = (0.0, 1.0)
    P_LEFT = {0: 0.9, 1: 0.1}
    P_WIN = {"left": 0.9, "right": 0.1}

    def actions(self, state):
        return [0, 1]

    def step(self, state, action, rng):
        if state == "start":
            return ("left" if rng.random() < self.P_LEFT[action] else "right"), 0.0, False
        return "end", float(rng.random() < self.P_WIN[state]), True


def two_rooms_q(gamma):
    """Exact Q(start, a) by backward induction (the rooms' value is their win probability)."""
    v = TwoRooms.P_WIN
    return {a: gamma * (p * v["left"] + (1 - p) * v["right"]) for a, p in TwoRooms.P_LEFT.items()}


def stats(decision):
    d = decision.to_dict()
    del d["seconds"]
    return d


@pytest.mark.parametrize("name", sorted(PLANNERS))
def test_known_optimal_action(name):
    q = two_rooms_q(0.95)
    assert q[0] > q[1]  # 0.779 vs 0.171
    for seed in range(5):
        decision = PLANNERS[name](TwoRooms(), budget=500, seed=seed).plan("start")
        assert decision.action == 0, (seed, decision)
        assert 0 < decision.samples <= 500
        assert [a.action for a in decision.actions] == [0, 1]
        assert sum(a.count for a in decision.actions) <= decision.samples
        assert decision.nodes >= 3  # start, left, right (and "end" for the trees)
        if name == "uct":
            # The mean estimate of the optimal action: about 250 samples of γ·Bernoulli, sd < 0.035.
            best = decision.actions[0]
            assert best.value == pytest.approx(q[0], abs=0.14)
        elif name.startswith("aags"):
            for a in decision.actions:
                assert a.lower <= a.upper
                assert a.value == pytest.approx(aags.hurwicz(a.lower, a.upper, decision_alpha(name)))


def decision_alpha(name):
    return {"aags-robust": 0.0, "aags": 0.5, "aags-optimistic": 1.0}[name]


class Recording(TwoRooms):
    """TwoRooms that records every draw it makes."""

    def __init__(self):
        self.draws = []

    def step(self, state, action, rng):
        u = rng.random()
        self.draws.append((state, action, u, rng.integers(1000)))
        if state == "start":
            return ("left" if u < self.P_LEFT[action] else "right"), 0.0, False
        return "end", float(u < self.P_WIN[state]), True


@pytest.mark.parametrize("name", sorted(PLANNERS))
def test_reproducible_with_seeds(name):
    def run(seed):
        model = Recording()
        planner = PLANNERS[name](model, budget=200, seed=seed)
        decisions = [stats(planner.plan("start")), stats(planner.plan("left"))]
        return decisions, model.draws

    first, draws = run(7)
    again, draws_again = run(7)
    assert first == again
    assert draws == draws_again and len(draws) > 0
    # Another seed draws other numbers.
    _, other_draws = run(8)
    assert other_draws != draws


def test_rng_outside_planning_is_its_own():
    rng = aags.Rng(5)
    a = [rng.random() for _ in range(3)] + [rng.integers(10), rng.integers(3, 7)]
    rng.seed(5)
    b = [rng.random() for _ in range(3)] + [rng.integers(10), rng.integers(3, 7)]
    assert a == b
    assert all(0.0 <= x < 1.0 for x in a[:3]) and 0 <= a[3] < 10 and 3 <= a[4] < 7
    with pytest.raises(ValueError):
        rng.integers(0)
    # A reference kept from inside step() stays usable (it falls back to its own generator).
    kept = []

    class Keeper(TwoRooms):
        def step(self, state, action, rng):
            kept.append(rng)
            return super().step(state, action, rng)

    aags.AAGS(Keeper(), budget=20).plan("start")
    assert 0.0 <= kept[0].random() < 1.0


class PyGrid:
    """aags.GridWorld re-implemented in Python (docs/ALGORITHMS.md §8; src/env/grid_world.cpp), states
    as (x, y) tuples, drawing the slip from the rng exactly as the C++ step does."""

    DX = [0, -1, 0, 1, 0]
    DY = [-1, 0, 1, 0, 0]

    def __init__(self, size, slip, goal, step_cost=0.01, radius=5.0):
        self.size, self.slip, self.goal, self.cost, self.radius = size, slip, goal, step_cost, radius
        self.reward_bounds = (-step_cost, 1.0)

    def actions(self, state):
        return [0, 1, 2, 3, 4]

    def step(self, state, action, rng):
        x, y = state
        if not (self.slip > 0 and rng.random() < self.slip):
            nx, ny = x + self.DX[action], y + self.DY[action]
            if 0 <= nx < self.size and 0 <= ny < self.size:
                x, y = nx, ny
        d = math.sqrt((self.goal[0] - x) ** 2 + (self.goal[1] - y) ** 2)
        reward = 1.0 - (d / self.radius) ** 2 if d < self.radius else -self.cost
        return (x, y), reward, (x, y) == self.goal


@pytest.mark.parametrize("planner", ["aags", "uct"])
def test_python_simulator_matches_the_cpp_environment(planner):
    """The same problem as a Python simulator and as the built-in environment: the adapter
    adds nothing of its own, so the searches are identical."""
    env = aags.GridWorld(size=9, slip_prob=0.2, start=[1, 1], goal=[6, 5])
    py_env = PyGrid(9, 0.2, (6, 5))
    make = aags.AAGS if planner == "aags" else aags.UCT
    for seed in range(3):
        cpp = make(env, budget=300, seed=seed, horizon=20).plan(env.reset())
        py = make(py_env, budget=300, seed=seed, horizon=20).plan((1, 1))
        assert (cpp.action, cpp.samples, cpp.nodes, cpp.trajectories) == (py.action, py.samples, py.nodes, py.trajectories)
        for a, b in zip(cpp.actions, py.actions):
            assert (a.action, a.count) == (b.action, b.count)
            assert a.lower == pytest.approx(b.lower, rel=1e-12, abs=1e-12)
            assert a.upper == pytest.approx(b.upper, rel=1e-12, abs=1e-12)


class Failing(TwoRooms):
    def __init__(self, fail_at):
        self.fail_at = fail_at
        self.calls = 0

    def step(self, state, action, rng):
        self.calls += 1
        if self.calls == self.fail_at:
            raise KeyError("simulator broke at call %d" % self.calls)
        return super().step(state, action, rng)


@pytest.mark.parametrize("name", sorted(PLANNERS))
def test_exception_in_step_reaches_the_caller(name):
    model = Failing(fail_at=37)
    planner = PLANNERS[name](model, budget=300, seed=3)
    with pytest.raises(KeyError, match="simulator broke at call 37") as info:
        planner.plan("start")
    # The traceback goes down into the simulator's step.
    frames = traceback.extract_tb(info.value.__traceback__)
    assert frames[-1].name == "step" and frames[-1].filename == __file__
    # The planner is usable afterwards: as newly constructed.
    model.fail_at = None
    after = stats(planner.plan("start"))
    fresh = stats(PLANNERS[name](TwoRooms(), budget=300, seed=3).plan("start"))
    assert after == fresh
    # α = 1 under the default profile recommends argmax Q⁺, the search's own index: at budget
    # 300 the less-sampled action (docs/PLANNERS.md, "Profiles").
    assert after["action"] == 0 or name == "aags-optimistic"


def test_errors_in_other_simulator_calls():
    class BadActions(TwoRooms):
        def actions(self, state):
            if state == "left":
                raise RuntimeError("no actions here")
            return [0, 1]

    with pytest.raises(RuntimeError, match="no actions here"):
        aags.AAGS(BadActions()).plan("start")

    class Unhashable(TwoRooms):
        def step(self, state, action, rng):
            return ["left"], 0.0, False

    with pytest.raises(TypeError, match="unhashable"):
        aags.UCT(Unhashable()).plan("start")

    class BadReturn(TwoRooms):
        def step(self, state, action, rng):
            return "left", 0.0

    with pytest.raises(TypeError, match=r"must return \(next_state, reward, terminal\)"):
        aags.AAGS(BadReturn()).plan("start")

    class OutOfBounds(TwoRooms):
        def step(self, state, action, rng):
            return "end", 2.5, True

    with pytest.raises(ValueError, match=r"reward returned by step\(\) = 2.5 is invalid: must be within reward_bounds"):
        aags.AAGS(OutOfBounds()).plan("start")

    class NoStep:
        reward_bounds = (0, 1)

        def actions(self, state):
            return [0]

    with pytest.raises(TypeError, match="missing: step"):
        aags.AAGS(NoStep())

    class BadBounds(TwoRooms):
        reward_bounds = (1.0, 0.0)

    with pytest.raises(ValueError, match="reward_bounds"):
        aags.UCT(BadBounds())

    # A simulator that plans with its own planner from inside step is refused.
    class Reentrant(TwoRooms):
        def step(self, state, action, rng):
            self.planner.plan(state)

    model = Reentrant()
    model.planner = aags.AAGS(model)
    with pytest.raises(RuntimeError, match="already planning"):
        model.planner.plan("start")


# The library's messages, which the command line prints after "aags: error: ".
BAD_PARAMETERS = [
    (aags.AAGS, {"alpha": 2}, "aags config: alpha = 2 is invalid: must be in [0, 1]"),
    (aags.AAGS, {"budget": 0}, "aags config: budget = 0 is invalid: must be >= 1"),
    (aags.AAGS, {"epsilon": 0.0}, "aags config: epsilon = 0 is invalid: must be in (0, 1]"),
    (aags.AAGS, {"alpha": "high"}, 'aags config: alpha = "high" is invalid: expected a number'),
    (aags.AAGS, {"horizon": 2.5}, "aags config: horizon = 2.5 is invalid: expected an integer"),
    (aags.AAGS, {"confidence_model": "bogus"}, "aags config: confidence_model = bogus is invalid: expected one of paper, logistic"),
    (aags.AAGS, {"alpah": 0.5}, "aags config: alpah = 0.5 is invalid: unknown key; allowed keys: alpha, gamma"),
    (aags.UCT, {"c": -1.0}, "uct config: c = -1 is invalid: must be finite and >= 0"),
    (aags.UCT, {"rollout": -2}, "uct config: rollout = -2 is invalid: must be >= 0"),
    (aags.UCT, {"alpha": 0.5}, "uct config: alpha = 0.5 is invalid: unknown key; allowed keys: c, gamma"),
]


@pytest.mark.parametrize("cls,kwargs,message", BAD_PARAMETERS, ids=lambda v: str(v)[:30])
def test_bad_parameters_raise_value_error(cls, kwargs, message):
    for model in [TwoRooms(), aags.GridWorld()]:
        with pytest.raises(ValueError) as info:
            cls(model, **kwargs)
        assert isinstance(info.value, aags.InvalidArgument)
        assert str(info.value).startswith(message)
        # A config dict is read the same way.
        with pytest.raises(ValueError, match="^" + message.replace("(", r"\(").replace(")", r"\)").replace("[", r"\[").replace("]", r"\]")):
            cls(model, config=kwargs)


def cli_has_plan(cli):
    return subprocess.run([cli, "plan", "--help"], capture_output=True).returncode == 0


@pytest.mark.parametrize("cls,kwargs,message", BAD_PARAMETERS, ids=lambda v: str(v)[:30])
def test_bad_parameters_same_message_as_the_cli(cli, cls, kwargs, message):
    if not cli_has_plan(cli):
        pytest.skip("this build's CLI has no `aags plan` subcommand yet")
    import json

    planner = "aags" if cls is aags.AAGS else "uct"
    run = subprocess.run([cli, "plan", "--env", "grid_world", "--planner", planner,
                          "--planner-config", json.dumps(kwargs)], capture_output=True, text=True, timeout=60)
    assert run.returncode == 2 and run.stdout == ""
    with pytest.raises(ValueError) as info:
        cls(TwoRooms(), **kwargs)
    assert run.stderr.strip() == "aags: error: " + str(info.value)


def test_config_is_the_json_config():
    planner = aags.AAGS(TwoRooms(), config={"alpha": 0.25, "budget": 100}, budget=50)
    assert planner.config["alpha"] == 0.25 and planner.config["budget"] == 50
    assert planner.config["gamma"] == 0.95  # the default
    assert aags.UCT(TwoRooms()).config["c"] == 8.0
    assert "alpha = 0.5" in aags.AAGS.__doc__ and "budget = 500" in aags.AAGS.__doc__


class CountingRing:
    """A 20-state ring whose actions() returns a new list and counts its calls: the planners
    must ask for a state's actions once, when its node is created, not once per sample."""

    reward_bounds = (0.0, 1.0)

    def __init__(self, n=20):
        self.n = n
        self.action_calls = 0
        self.step_calls = 0

    def actions(self, state):
        self.action_calls += 1
        return [0, 1]

    def step(self, state, action, rng):
        self.step_calls += 1
        return (state + 1 + action + (1 if rng.random() < 0.5 else 0)) % self.n, 0.5, False


@pytest.mark.parametrize("name", ["AAGS", "GBOP"])
def test_actions_asked_once_per_new_node(name):
    ring = CountingRing()
    planner = getattr(aags, name)(ring, budget=500, horizon=20, seed=5)
    for root in range(3):
        ring.action_calls = ring.step_calls = 0
        decision = planner.plan(root)
        assert ring.step_calls == decision.samples
        assert decision.nodes == 20  # the whole ring is reached
        assert ring.action_calls == decision.nodes  # the root included, once each


def test_uct_without_rollouts_asks_actions_per_new_tree_node_only():
    ring = CountingRing()
    planner = aags.UCT(ring, budget=500, horizon=20, seed=5, rollout=0)
    decision = planner.plan(0)
    assert ring.action_calls == decision.nodes


class TwoStep:
    """s0 --0 (r 0.3)--> s1 --either (r 0.8, terminal)--> end; s0 --1 (r 0.6)--> s2 --either
    (r 0.2, terminal)--> end. Deterministic, the actions of s1 (s2) identical: a search does
    not depend on how ties are broken."""

    reward_bounds = (0.0, 1.0)
    ROOT = {0: ("s1", 0.3), 1: ("s2", 0.6)}
    LAST = {"s1": 0.8, "s2": 0.2}

    def actions(self, state):
        return [] if state == "end" else [0, 1]

    def step(self, state, action, rng):
        if state == "s0":
            nxt, r = self.ROOT[action]
            return nxt, r, False
        return "end", self.LAST[state], True


def test_decision_diagnostics_by_hand():
    # Budget 4: two trajectories s0 -> s_a -> end, one per root action (after the first,
    # Q⁺ of the sampled root action is below V_max). Every sampled edge has N = 1, k = 1:
    # frame mass f = 1 - c(0.2, 1, 1)·0.9, g = 1 - f. At α = 1/2 the unsampled action of s1
    # (s2) has the greater H (q < V/2), so s1 and s2 stay [0, V]: 2 of the 3 expanded nodes
    # are vacuous; H(s0, 1) - H(s0, 0) = g·(0.6 - 0.3). V = 1/(1 - 0.95) = 20.
    v = 1.0 / (1.0 - 0.95)
    f = 1.0 - aags.confidence("logistic", 0.2, 1, 1) * 0.9
    d = aags.AAGS(TwoStep(), alpha=0.5, budget=4, horizon=5, seed=1, profile="paper").plan("s0")  # Alg. 1's belief
    diag = d.diagnostics
    assert diag.root_counts == [1, 1]
    assert diag.max_depth == 2
    assert diag.vacuous_fraction == pytest.approx(2.0 / 3.0, abs=1e-15)
    # Widths (U - L)/V: s1, s2 vacuous (1); the root's is a1's [g·0.6, g·(0.6 + γV) + f·V].
    assert diag.interval_width == pytest.approx((2.0 + (1.0 - f) * 0.95 + f) / 3.0, abs=1e-12)
    assert diag.known_edges == 0
    assert diag.h_margin == pytest.approx((1.0 - f) * 0.3 / v, abs=1e-12)
    assert diag.frame_mass_root == pytest.approx([f, f], abs=1e-12)
    assert d.to_dict()["diagnostics"] == diag.to_dict()
    assert diag.to_dict()["root_counts"] == [1, 1]
    # UCT: no bounds (NaN; None in the dict), no belief functions; Q(s0, a) = r_a + γ·q_a.
    u = aags.UCT(TwoStep(), budget=4, seed=1).plan("s0").diagnostics
    assert math.isnan(u.vacuous_fraction)
    assert u.to_dict()["vacuous_fraction"] is None
    assert math.isnan(u.interval_width) and u.to_dict()["interval_width"] is None
    assert u.frame_mass_root == []
    assert u.h_margin == pytest.approx(((0.3 + 0.95 * 0.8) - (0.6 + 0.95 * 0.2)) / v, abs=1e-12)
    g = aags.GBOP(TwoStep(), budget=4, horizon=5, seed=1).plan("s0").diagnostics
    assert g.root_counts == [1, 1] and g.known_edges == 0 and g.frame_mass_root == []


class DeclaredRange(TwoRooms):
    """TwoRooms declaring the range of its values: one reward in [0, 1], at the end, so every
    return lies in [0, 1] where R/(1 - gamma) says [0, 20]."""

    value_bounds = (0.0, 1.0)


def unsampled_bounds(planner):
    decision = planner.plan("start")
    unsampled = [a for a in decision.actions if a.count == 0]
    assert len(unsampled) == 1
    return unsampled[0].lower, unsampled[0].upper


@pytest.mark.parametrize("cls", [aags.AAGS, aags.GBOP])
def test_value_bounds_from_the_model_or_the_config(cls):
    # Budget 1: one root action is sampled, the other starts from the value range in use.
    assert unsampled_bounds(cls(TwoRooms(), budget=1)) == pytest.approx((0.0, 20.0))
    assert unsampled_bounds(cls(DeclaredRange(), budget=1)) == pytest.approx((0.0, 1.0))
    # The keyword overrides the model's declaration; both are overlapped with R/(1 - gamma).
    assert unsampled_bounds(cls(DeclaredRange(), budget=1, value_bounds=(-5.0, 2.0))) == pytest.approx((0.0, 2.0))
    assert cls(TwoRooms(), value_bounds=(0, 3)).config["value_bounds"] == [0.0, 3.0]


def test_value_bounds_errors_name_the_key():
    with pytest.raises(ValueError, match=r"value_bounds = \[1, 0\] is invalid: must be finite numbers"):
        aags.AAGS(TwoRooms(), value_bounds=(1, 0))
    with pytest.raises(ValueError, match=r"value_bounds = \[30, 40\] is invalid: must overlap R/\(1-gamma\) = \[0, 20\]"):
        aags.UCT(TwoRooms(), value_bounds=(30, 40))
    bad = DeclaredRange()
    bad.value_bounds = (2.0, 1.0)
    with pytest.raises(ValueError, match=r"value_bounds = \(2.0, 1.0\) is invalid: expected None or \(V_min, V_max\)"):
        aags.AAGS(bad)
    bad.value_bounds = None  # declared as none: R/(1 - gamma)
    assert unsampled_bounds(aags.AAGS(bad, budget=1)) == pytest.approx((0.0, 20.0))


class Cycle:
    """Three states, two actions, nothing terminal (tests/test_models.hpp, make_stochastic):
    every state is one an episode can be in."""

    reward_bounds = (0.0, 1.0)
    TABLE = {0: [[(0.5, 0, 0.2), (0.5, 1, 0.0)], [(0.8, 1, 0.1), (0.2, 2, 0.6)]],
             1: [[(0.3, 0, 0.5), (0.7, 2, 0.9)], [(1.0, 1, 0.3)]],
             2: [[(0.6, 0, 1.0), (0.4, 2, 0.0)], [(0.5, 1, 0.4), (0.5, 2, 0.7)]]}

    def actions(self, state):
        return [0, 1]

    def step(self, state, action, rng):
        u, total = rng.uniform(), 0.0
        for p, nxt, r in self.TABLE[state][action]:
            total += p
            if u < total:
                return nxt, r, False
        return nxt, r, False


class CountedCycle(Cycle):
    state_count = 3


def root_bounds(model):
    d = aags.AAGS(model, alpha=0.5, budget=2000, horizon=20, seed=3).plan(0)
    return [(a.lower, a.upper) for a in d.actions]


def test_state_count_lets_aags_value_unseen_outcomes_over_the_states():
    plain = root_bounds(Cycle())
    too_many = CountedCycle()
    too_many.state_count = 4  # never all met: the range rule exactly
    assert root_bounds(too_many) == plain
    counted = root_bounds(CountedCycle())
    # The phantoms below V_max = 20: every root upper bound falls.
    assert all(c[1] < p[1] - 0.1 for c, p in zip(counted, plain))
    assert root_bounds(CountedCycle()) == counted  # seeded
    assert aags.AAGS(CountedCycle(), frame_value="range", budget=2000, horizon=20, alpha=0.5, seed=3).plan(0) \
        .actions[0].upper == pytest.approx(plain[0][1], abs=0)
    assert aags.RiverSwim().state_count == 6 and aags.FrozenLake().state_count == 11


@pytest.mark.parametrize("bad", [0, -2, "3", 2.5, True])
def test_state_count_errors_name_the_key(bad):
    model = CountedCycle()
    model.state_count = bad
    with pytest.raises(ValueError, match=r"state_count = .* is invalid: expected None or an integer >= 1"):
        aags.AAGS(model)
    with pytest.raises(ValueError, match=r"GymModel: state_count = .* is invalid: must be None or an int >= 1"):
        aags.GymModel(object(), reward_bounds=(0, 1), actions=[0], state_count=bad)
