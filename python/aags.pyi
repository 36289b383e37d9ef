"""Type stub of the package aags: the extension aags._aags (python/src/*.cpp) and, in the last
block, the pure-Python parts (python/aags/*.py); docs/PYTHON.md.

The __init__ keywords of the planners and environments are generated from the parameter
tables (regenerate: build/aags params --update python/aags.pyi docs/PLANNERS.md
docs/ENVIRONMENTS.md docs/PYTHON.md; tests/params_test.cpp checks they are current and
that every key of every table is here).

Planner keyword arguments are the keys of the command line's JSON planner configs; a bad key
or value raises InvalidArgument (a ValueError) with the command line's message.
"""
from typing import Any, Hashable, Iterable, Literal, Optional, Protocol, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

class InvalidArgument(ValueError): ...
class IoError(OSError): ...
class ModelError(RuntimeError):
    """A user's model failed in a study: the trial, the entry and the model's traceback."""

class Rng:
    """Seeded xoshiro256** generator; the `rng` a simulator's step receives."""
    def __init__(self, seed: int = 0) -> None: ...
    def seed(self, seed: int) -> None: ...
    def random(self) -> float: ...
    def integers(self, low: int, high: Optional[int] = None) -> int: ...
    def uniform(self, low: float = 0.0, high: float = 1.0) -> float: ...
    def normal(self, loc: float = 0.0, scale: float = 1.0) -> float: ...
    def bernoulli(self, p: float) -> bool: ...
    def exponential(self) -> float: ...
    def bits(self) -> int: ...

def derive_seed(master: int, path: Sequence[int] = ...) -> int: ...

FocalSetSpec = Iterable[Union[int, Literal["L", "U"]]]
FocalSetTuple = Tuple[Union[int, str], ...]

class MassFunction:
    def __init__(self, num_outcomes: int, masses: dict = ...) -> None: ...
    num_outcomes: int
    frame: FocalSetTuple
    masses: npt.NDArray[np.float64]
    focal_sets: list[FocalSetTuple]
    def add(self, set: FocalSetSpec, mass: float) -> None: ...
    def mass_of(self, set: FocalSetSpec) -> float: ...
    def total_mass(self) -> float: ...
    def belief(self, set: FocalSetSpec) -> float: ...
    def plausibility(self, set: FocalSetSpec) -> float: ...
    def expectation(self, values: Sequence[float], v_min: Optional[float] = None,
                    v_max: Optional[float] = None) -> Tuple[float, float]: ...
    def discount(self, confidence: float) -> None: ...
    def __len__(self) -> int: ...

class BeliefFunction:
    confidence: float
    num_outcomes: int
    num_cells: int
    merged: bool
    mass: MassFunction
    masses: npt.NDArray[np.float64]
    focal_sets: list[FocalSetTuple]
    bel: npt.NDArray[np.float64]
    pl: npt.NDArray[np.float64]
    def belief(self, set: FocalSetSpec) -> float: ...
    def plausibility(self, set: FocalSetSpec) -> float: ...
    def expectation(self, values: Sequence[float], v_min: Optional[float] = None,
                    v_max: Optional[float] = None) -> Tuple[float, float]: ...
    def lower_expectation(self, values: Sequence[float], v_min: Optional[float] = None) -> float: ...
    def upper_expectation(self, values: Sequence[float], v_max: Optional[float] = None) -> float: ...

def dist2belief(counts: Sequence[int], epsilon: float = 0.2, confidence_model: str = "logistic",
                confidence: Optional[float] = None, k_max: int = 12,
                method: Literal["nonneg", "pinv"] = "nonneg") -> BeliefFunction: ...

class ConfidenceModel:
    def __init__(self, name: str = "logistic") -> None: ...
    name: str
    def confidence(self, epsilon: float, samples: float, outcomes: int = 2) -> float: ...
    def samples_for(self, epsilon: float, confidence: float, outcomes: int = 2) -> Optional[float]: ...
    def samples_needed(self, epsilon: float, confidence: float, outcomes: int = 2) -> Optional[int]: ...
    def epsilon_for(self, confidence: float, samples: float, outcomes: int = 2) -> Optional[float]: ...

def confidence_models() -> list[str]: ...
def confidence(model: str, epsilon: float, samples: float, outcomes: int = 2) -> float: ...
def samples_needed(model: str, epsilon: float, confidence: float, outcomes: int = 2) -> Optional[int]: ...
def samples_for(model: str, epsilon: float, confidence: float, outcomes: int = 2) -> Optional[float]: ...
def epsilon_for(model: str, confidence: float, samples: float, outcomes: int = 2) -> Optional[float]: ...
def hurwicz(lower: Any, upper: Any, alpha: float) -> Any: ...
def hurwicz_argmax(bounds: Sequence[Tuple[float, float]], alpha: float) -> int: ...

# ---- Environments ---------------------------------------------------------------------

class SailingState:
    def __init__(self, x: int, y: int, heading: int, wind: npt.ArrayLike) -> None: ...
    def to_dict(self, env: "Sailing") -> dict: ...
    x: int
    y: int
    heading: int
    pose: Tuple[int, int, int]
    def wind(self, cell: int) -> int: ...

class GridState:
    def __init__(self, x: int, y: int) -> None: ...
    x: int
    y: int

class _Environment:
    name: str
    reward_bounds: Tuple[float, float]
    time_limit: int
    goal: Tuple[int, int]
    config: dict
    initial_state: Any
    def reset(self) -> Any: ...
    def actions(self, state: Any) -> list[int]: ...
    def step(self, state: Any, action: int, rng: Rng) -> Tuple[Any, float, bool]: ...
    def position(self, state: Any) -> Tuple[int, int]: ...
    def on_reef(self, state: Any) -> bool: ...

class Sailing(_Environment):
    # BEGIN GENERATED aags params: pyi-init sailing (regenerate: build/aags params --update python/aags.pyi docs/PLANNERS.md docs/ENVIRONMENTS.md docs/PYTHON.md)
    def __init__(
        self,
        *,
        size: Union[int, Sequence[int]] = [40, 40],  # grid size: N (N × N) or [W, H]
        wind_change_prob: float = 0.1,  # probability p_wind that a cell's wind turns per step
        initial_wind: Union[str, int, Sequence[Sequence[int]]] = "random",  # the wind field at the start
        rudder: str = "broken",  # actions 0, 1, 2 (broken) or -1, 0, 1 (symmetric)
        heading_wrap: str = "mod8",  # new heading h + a: mod8 = (h + a) mod 8; released = 0 above 7, 7 below 0 (the released code's)
        goal_terminal: bool = False,  # [R] the goal ends the episode
        time_limit: int = 100,  # steps of an episode
        start: Optional[Sequence[int]] = None,  # start pose (null: drawn from the seed)
        goal: Optional[Sequence[int]] = None,  # goal cell (null: drawn from the seed)
        reef_reward: float = -400.0,  # reward on a reef cell (R_min)
        goal_reward: float = 1100.0,  # reward at the goal (R_max)
        step_cost: float = 0.01,  # cost of every other step
        wind_penalty: float = 1.0,  # weight of the wind term (0 = the released code as it runs, which skips it)
        shoal_penalty: float = 0.1,  # penalty within shoal_width of the edge
        shoal_width: int = 10,  # width of the shoals
        goal_radius: float = 5.0,  # radius of the near-goal bonus
        near_goal_bonus: float = 1000.0,  # bonus at the goal's edge (R_max - 100)
        seed: int = 0,  # draws an absent start (stream 1), goal (2) and wind field (3)
    ) -> None: ...
    # END GENERATED
    width: int
    height: int
    def reset(self) -> SailingState: ...
    def wind_field(self, state: SailingState) -> npt.NDArray[np.int32]: ...

class GridWorld(_Environment):
    # BEGIN GENERATED aags params: pyi-init grid_world (regenerate: build/aags params --update python/aags.pyi docs/PLANNERS.md docs/ENVIRONMENTS.md docs/PYTHON.md)
    def __init__(
        self,
        *,
        size: Union[int, Sequence[int]] = [50, 50],  # grid size: N (N × N) or [W, H]
        slip_prob: float = 0.1,  # probability of staying in place instead of moving
        start: Optional[Sequence[int]] = None,  # start cell (null: drawn from the seed)
        goal: Optional[Sequence[int]] = None,  # goal cell (null: drawn from the seed)
        trap: Optional[Sequence[int]] = None,  # centre of the trap's reward bump (null: no trap)
        trap_radius: float = 5.0,  # radius of the trap's bump
        goal_radius: float = 5.0,  # radius of the goal's reward bump
        step_cost: float = 0.01,  # cost of every step
        goal_terminal: bool = True,  # the goal ends the episode (false: it pays each step spent on it)
        time_limit: int = 100,  # steps of an episode
        seed: int = 0,  # draws an absent start (stream 1) and goal (stream 2)
    ) -> None: ...
    # END GENERATED
    trap: Optional[Tuple[int, int]]
    def reset(self) -> GridState: ...

class GridTunnel(GridWorld):
    # BEGIN GENERATED aags params: pyi-init grid_tunnel (regenerate: build/aags params --update python/aags.pyi docs/PLANNERS.md docs/ENVIRONMENTS.md docs/PYTHON.md)
    def __init__(
        self,
        *,
        size: Union[int, Sequence[int]] = [35, 11],  # grid size: N (N × N) or [W, H]
        slip_prob: float = 0.0,  # probability of staying in place instead of moving
        start: Optional[Sequence[int]] = [25, 5],  # start cell (null: drawn from the seed)
        goal: Optional[Sequence[int]] = [10, 5],  # goal cell (null: drawn from the seed)
        trap: Optional[Sequence[int]] = [27, 5],  # centre of the trap's reward bump (null: no trap)
        trap_radius: float = 5.0,  # radius of the trap's bump
        goal_radius: float = 5.0,  # radius of the goal's reward bump
        step_cost: float = 0.01,  # cost of every step
        goal_terminal: bool = True,  # the goal ends the episode (false: it pays each step spent on it)
        time_limit: int = 100,  # steps of an episode
        seed: int = 0,  # draws an absent start (stream 1) and goal (stream 2)
    ) -> None: ...
    # END GENERATED

class FiniteMdp(_Environment):
    """A textbook environment: an exact finite MDP; states are ints 0..num_states-1."""
    num_states: int
    state_count: int  # the states an episode can be in (AAGS's frame_value "states")
    action_names: list[str]
    initial_state: int
    def reset(self) -> int: ...
    def transitions(self, state: int, action: int) -> list[Tuple[float, int, float, bool]]: ...

class FrozenLake(FiniteMdp):
    # BEGIN GENERATED aags params: pyi-init frozenlake (regenerate: build/aags params --update python/aags.pyi docs/PLANNERS.md docs/ENVIRONMENTS.md docs/PYTHON.md)
    def __init__(
        self,
        *,
        map: Union[str, Sequence[str]] = "4x4",  # the lake, top row first: S start, F frozen, H hole, G goal (Gymnasium's MAPS by name)
        slippery: bool = True,  # the intended move or either perpendicular one, 1/3 each (false: the intended move)
        time_limit: Optional[int] = None,  # steps of an episode (null: Gymnasium's, 200 for "8x8", else 100)
        seed: int = 0,  # unused (the layout is fixed); accepted like every environment's seed
    ) -> None: ...
    # END GENERATED

class Gambler(FiniteMdp):
    # BEGIN GENERATED aags params: pyi-init gambler (regenerate: build/aags params --update python/aags.pyi docs/PLANNERS.md docs/ENVIRONMENTS.md docs/PYTHON.md)
    def __init__(
        self,
        *,
        goal: int = 100,  # capital that wins (reward 1, terminal)
        p_heads: float = 0.4,  # probability that a flip wins the stake
        start: Optional[int] = None,  # capital at the start (null: max(1, goal / 4))
        time_limit: int = 100,  # steps of an episode
        seed: int = 0,  # unused (the layout is fixed); accepted like every environment's seed
    ) -> None: ...
    # END GENERATED

class RiverSwim(FiniteMdp):
    # BEGIN GENERATED aags params: pyi-init riverswim (regenerate: build/aags params --update python/aags.pyi docs/PLANNERS.md docs/ENVIRONMENTS.md docs/PYTHON.md)
    def __init__(
        self,
        *,
        states: int = 6,  # cells of the river (the paper's: 6)
        time_limit: int = 100,  # steps of an episode
        seed: int = 0,  # unused (the layout is fixed); accepted like every environment's seed
    ) -> None: ...
    # END GENERATED

class SixArms(FiniteMdp):
    # BEGIN GENERATED aags params: pyi-init sixarms (regenerate: build/aags params --update python/aags.pyi docs/PLANNERS.md docs/ENVIRONMENTS.md docs/PYTHON.md)
    def __init__(
        self,
        *,
        time_limit: int = 100,  # steps of an episode
        seed: int = 0,  # unused (the layout is fixed); accepted like every environment's seed
    ) -> None: ...
    # END GENERATED

class CliffWalking(FiniteMdp):
    # BEGIN GENERATED aags params: pyi-init cliff (regenerate: build/aags params --update python/aags.pyi docs/PLANNERS.md docs/ENVIRONMENTS.md docs/PYTHON.md)
    def __init__(
        self,
        *,
        slip: float = 0.0,  # probability that the move is a uniformly random one of the four instead
        time_limit: int = 100,  # steps of an episode
        seed: int = 0,  # unused (the layout is fixed); accepted like every environment's seed
    ) -> None: ...
    # END GENERATED

class WindyCorridor(FiniteMdp):
    # BEGIN GENERATED aags params: pyi-init corridor (regenerate: build/aags params --update python/aags.pyi docs/PLANNERS.md docs/ENVIRONMENTS.md docs/PYTHON.md)
    def __init__(
        self,
        *,
        cells: int = 20,  # cells; the start is cell 0, the goal (terminal) the last
        push: float = 0.2,  # probability that the wind pushes a right move one cell back
        reward_min: float = -1.0,  # declared R_min (the rewards are −1 and +10; below −1 declares looser bounds than the rewards)
        time_limit: int = 150,  # steps of an episode
        seed: int = 0,  # unused (the layout is fixed); accepted like every environment's seed
    ) -> None: ...
    # END GENERATED

class EpisodeTracker:
    def __init__(self, env: _Environment, start: Any) -> None: ...
    def record(self, next_state: Any, reward: float, terminal: bool = False) -> None: ...
    metrics: dict

# ---- Exact solutions (docs/PYTHON.md, "Exact solutions") --------------------------------

class ExplicitModel(Protocol):
    """What aags.solve needs of a Python model (step() is not needed)."""
    reward_bounds: Tuple[float, float]
    def actions(self, state: Hashable) -> Sequence[int]: ...
    def transitions(self, state: Hashable, action: int) -> Sequence[Tuple[float, Hashable, float, bool]]: ...

class Solution:
    """V*, Q* and the uniform-random policy's value at the solved state."""
    value: float                 # V*(state)
    actions: list[int]           # the state's actions, in the model's order
    q: list[float]               # Q*(state, a), one per entry of actions
    optimal: list[int]           # every action within 1e-9·(1 + |V*|) of V*
    random_value: float          # the uniform-random policy's value at the state
    random_q: list[float]        # its Q, one per entry of actions
    states: int                  # states reachable from the state
    iterations: int              # sweeps of the optimal-value iteration
    residual: float              # its final Bellman residual
    gamma: float
    def to_dict(self) -> dict: ...

def solve(model: Union[str, ExplicitModel], state: Any = None, gamma: float = 0.95, max_states: int = 1000000,
          tolerance: float = 1e-10, max_iterations: int = 100000, env_config: Optional[dict] = None) -> Solution: ...

# ---- Planners -------------------------------------------------------------------------

class Simulator(Protocol):
    """What a Python model provides (states: hashable values). Optional members, attributes
    or methods: value_bounds = (V_min, V_max) bounding every return; state_count = how many
    states an episode can be in (AAGS's frame_value "states"); episode_metrics (studies)."""
    reward_bounds: Tuple[float, float]
    def actions(self, state: Hashable) -> Sequence[int]: ...
    def step(self, state: Hashable, action: int, rng: Rng) -> Tuple[Hashable, float, bool]: ...

Model = Union[Simulator, Sailing, GridWorld, FiniteMdp]

class ActionStatistics:
    action: int
    lower: float
    upper: float
    value: float
    count: int
    def to_dict(self) -> dict: ...

class DecisionDiagnostics:
    """How informed a decision was (docs/PLANNERS.md, "Decision diagnostics"); NaN or an
    empty list where the planner has no such quantity (to_dict: None)."""
    root_counts: list[int]
    max_depth: int
    vacuous_fraction: float
    interval_width: float
    known_edges: int
    h_margin: float
    frame_mass_root: list[float]
    def to_dict(self) -> dict: ...

class Decision:
    action: int
    samples: int
    nodes: int
    trajectories: int
    seconds: float
    node_limit_reached: bool
    stop_reason: str  # 'budget', 'max_seconds', 'idle', 'node_limit', 'interrupted', 'terminal_root'
    actions: list[ActionStatistics]
    diagnostics: DecisionDiagnostics
    def to_dict(self) -> dict: ...

class Planner:
    config: dict
    model: Model
    def plan(self, state: Any) -> Decision: ...
    def reset(self) -> None: ...
    def last_graph(self) -> dict: ...
    def run_episode(self, seed: int = 0, max_steps: Optional[int] = None) -> dict: ...

class AAGS(Planner):
    # BEGIN GENERATED aags params: pyi-init aags (regenerate: build/aags params --update python/aags.pyi docs/PLANNERS.md docs/ENVIRONMENTS.md docs/PYTHON.md)
    def __init__(
        self,
        model: Model,
        config: Optional[dict] = None,
        *,
        alpha: float = 0.5,  # ambiguity attitude α (Eq. 3): 0 robust, 1 optimistic
        gamma: float = 0.95,  # discount γ
        value_bounds: Optional[Tuple[float, float]] = None,  # range of the discounted values; null = R/(1-γ) from the model's reward bounds (or the model's own value_bounds); else overlapped with R/(1-γ)
        epsilon: float = 0.2,  # accuracy ε of dist2belief (released code: 0.2)
        confidence: float = 0.9,  # required confidence c_req of "known" (s, a)
        budget: int = 500,  # generative-model calls per decision (paper: 500)
        max_seconds: float = 0.0,  # time limit per decision in seconds, 0 = none: budget or time, whichever comes first, ends the search
        horizon: int = 50,  # trajectory depth D (paper: 50)
        confidence_model: str = "logistic",  # confidence model of dist2belief (docs/CONFIDENCE.md)
        k_max: int = 12,  # K_max: outcomes per (s, a) before merging ([R])
        dist2belief: str = "nonneg",  # [R] non-negative minimum-norm solve; pinv = the paper's literal pseudo-inverse
        confidence_outcomes: str = "two",  # k at which hoeffding/calibrated c(eps, N, k) is taken: two = 2 and k_max = K_max (both monotone: c never falls when an edge gets a sample), observed = the observed outcomes (not monotone)
        belief: str = "imprecise_dirichlet",  # fixed_epsilon = the paper (eps fixed, discount c(eps, N)); fixed_confidence = c_req fixed, eps(c_req, N) from the model's inverse, no discount (tends to the empirical distribution); imprecise_dirichlet = Walley's IDM, frame s/(N + s) (idm_strength), eps and the confidence model unused
        idm_strength: float = 2.0,  # s of belief = imprecise_dirichlet: singletons n_i/(N + s), frame s/(N + s) (Walley 1996)
        released_frame: bool = False,  # released code's frame: k = 1 frame 1 - c; k >= 2 frame c_req, sets times 1 - c_req, renormalised
        released_intervals: bool = False,  # released code's intervals p_i +- eps_r, eps_r its fixed-point fit (0 for confidence >= 0.75)
        released_merge: bool = False,  # released code's merging: from K_max - 1 outcomes on, K_max - 1 equal-width bins by value
        seed: int = 0,  # seed of every random choice (decision d uses derive_seed(seed, [d, ...]))
        max_nodes: int = 1000000,  # node cap of the graph
        reuse_graph: bool = False,  # keep the graph between decisions
        max_idle_trajectories: int = 50,  # [R] stop after this many trajectories without a model call (everything known)
        beta_scale: float = 1.0,  # multiplies the propagation threshold β; 0 = exact
        tolerance: float = 1e-09,  # absolute propagation tolerance
        node_bound: str = "hurwicz",  # node bounds: hurwicz = of a* = argmax H (paper); sampled = a* among the sampled actions when any is; max = L = max Q⁻, U = max Q⁺ (as GBOP)
        expand: str = "optimistic",  # trajectory action: optimistic = argmax Q⁺ (paper); all_first = an unsampled action first while the node has one; leader_challenger = at the root the wider interval of the leader (argmax H) and the challenger (argmax Q⁺ of the others), below it argmax Q⁺ (Kaufmann & Koolen 2017)
        recommend: str = "hurwicz",  # root choice: hurwicz = argmax H (paper); conditioned = argmax H of each belief function conditioned on its observed outcomes (frame mass removed; a sampled action first)
        frame_value: str = "states",  # what the frame's phantoms (an outcome not seen yet) are worth: range = V_min, V_max (paper); states = R_min + gamma min(0, L), R_max + gamma max(0, U) over the model's states once the search has met all of them (the model's state_count), else as range
        known: str = "never",  # when (s, a) stops calling the model: count = once N(s, a) >= N(eps, c_req, k), then free empirical steps (paper); never = every step calls the model (no belief is frozen while the budget lasts)
        tie_break: str = "dominance",  # actions within the tolerance of the best H (a*, the recommendation) or of the best Q+ (the trajectory): first = the first (a*) or seeded random (paper); dominance = the greatest Q- + Q+ first, so a weakly dominated action is never chosen at alpha = 0 or 1
        released_node_init: bool = False,  # [released] a new node starts at its parent edge's [Q⁻, Q⁺] and keeps them until an action of it is sampled
        released_horizon_leaf: bool = False,  # [released] a node created by a trajectory's last step (cut at the horizon) is worth L = U = r/(1-γ), r that step's reward, until an action of it is sampled
        released_delta: bool = False,  # [released] Δ(s) = 0.1 in τ(s) at every node
        released_propagation: bool = False,  # [released] backpropagation: the trajectory's nodes once each in a seeded random order; a node never queues the parent that created it
        released_known: bool = False,  # [released] (s, a) is known when N(s, a) > t(ε, 1 - confidence) = 17.64 at the defaults, whatever k
        profile: str = "consistent",  # a named set of keys (`paper`: belief = "fixed_epsilon", expand = "optimistic", frame_value = "range", known = "count", node_bound = "hurwicz", recommend = "hurwicz", released_delta = false, released_frame = false, released_horizon_leaf = false, released_intervals = false, released_known = false, released_merge = false, released_node_init = false, released_propagation = false, tie_break = "first"; `released`: belief = "fixed_epsilon", expand = "optimistic", frame_value = "range", known = "count", node_bound = "hurwicz", recommend = "hurwicz", released_delta = true, released_frame = true, released_horizon_leaf = true, released_intervals = true, released_known = true, released_merge = true, released_node_init = true, released_propagation = true, tie_break = "first"; `consistent`: belief = "imprecise_dirichlet", frame_value = "states", known = "never", tie_break = "dominance"; explicit keys override the profile)
    ) -> None: ...
    # END GENERATED

class UCT(Planner):
    # BEGIN GENERATED aags params: pyi-init uct (regenerate: build/aags params --update python/aags.pyi docs/PLANNERS.md docs/ENVIRONMENTS.md docs/PYTHON.md)
    def __init__(
        self,
        model: Model,
        config: Optional[dict] = None,
        *,
        c: float = 8.0,  # exploration constant of UCB1 (paper: 8)
        gamma: float = 0.95,  # discount γ (paper: 0.95)
        value_bounds: Optional[Tuple[float, float]] = None,  # range of the discounted values; null = R/(1-γ) from the model's reward bounds (or the model's own value_bounds); else overlapped with R/(1-γ)
        budget: int = 500,  # generative-model calls per decision, tree and rollouts (paper: 500)
        max_seconds: float = 0.0,  # time limit per decision in seconds, 0 = none: budget or time, whichever comes first, ends the search
        rollout: int = 25,  # random rollout length (paper: 25)
        horizon: int = 50,  # tree depth limit
        seed: int = 0,  # seed of the planner's generator
        max_nodes: int = 1000000,  # node cap of the tree
    ) -> None: ...
    # END GENERATED

class GBOP(Planner):
    # BEGIN GENERATED aags params: pyi-init gbop (regenerate: build/aags params --update python/aags.pyi docs/PLANNERS.md docs/ENVIRONMENTS.md docs/PYTHON.md)
    def __init__(
        self,
        model: Model,
        config: Optional[dict] = None,
        *,
        gamma: float = 0.95,  # discount γ
        value_bounds: Optional[Tuple[float, float]] = None,  # range of the discounted values; null = R/(1-γ) from the model's reward bounds (or the model's own value_bounds); else overlapped with R/(1-γ)
        budget: int = 500,  # generative-model calls per decision
        max_seconds: float = 0.0,  # time limit per decision in seconds, 0 = none: budget or time, whichever comes first, ends the search
        horizon: int = 50,  # trajectory depth D
        seed: int = 0,  # seed of the planner's random choices
        max_nodes: int = 1000000,  # node cap of the graph
        reuse_graph: bool = False,  # keep the graph between decisions
        tolerance: float = 1e-09,  # value-iteration tolerance
    ) -> None: ...
    # END GENERATED


# ---- Pure Python (python/aags/gym.py, python/aags/episodes.py); not generated --------------

class _GymSnapshot:  # aags.gym.Snapshot
    key: Hashable
    observation: Any
    data: Any

class GymModel:
    env: Any
    reward_bounds: Tuple[float, float]
    value_bounds: Optional[Tuple[float, float]]
    state_count: Optional[int]
    def __init__(self, env: Any, reward_bounds: Tuple[float, float] = ..., key: Optional[Any] = None,
                 get_state: Optional[Any] = None, set_state: Optional[Any] = None,
                 actions: Optional[Sequence[int]] = None, value_bounds: Optional[Tuple[float, float]] = None,
                 state_count: Optional[int] = None) -> None: ...
    def reset(self, seed: Optional[int] = None, options: Optional[dict] = None) -> Tuple[Any, dict]: ...
    def act(self, action: int) -> Tuple[Any, float, bool, bool, dict]: ...
    def snapshot(self, observation: Any = None) -> _GymSnapshot: ...
    def actions(self, state: _GymSnapshot) -> list[int]: ...
    def step(self, state: _GymSnapshot, action: int, rng: Rng) -> Tuple[_GymSnapshot, float, bool]: ...

def run_episode(planner: Planner, model: Optional[Model] = None, state: Any = None, steps: Optional[int] = None,
                seed: int = 0) -> dict: ...

def run_experiment(config: Union[dict, str], out_dir: str, threads: int = 0, resume: bool = False,
                   shard: Optional[str] = None, record_episodes: bool = False,
                   progress: bool = False) -> dict:
    """A study, as `aags experiment` runs it; config["env"] may be a Python model's factory
    (recorded as "python:MODULE:NAME"); with a Python model, threads=N worker processes."""
