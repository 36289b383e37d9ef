"""Planning on Gymnasium-style environments (docs/PYTHON.md, "Gymnasium environments").

GymModel turns an environment that follows the Gymnasium API -- reset(seed=None,
options=None) -> (obs, info), step(action) -> (obs, reward, terminated, truncated, info),
a Discrete action space (n, start) and np_random, a numpy Generator -- into a simulator of
the protocol aags.AAGS, aags.GBOP and aags.UCT accept: actions(state), step(state, action,
rng) -> (next_state, reward, terminal) and reward_bounds. Only that API is used: Gymnasium
itself is not imported.

A planner state is a Snapshot: a copy of the environment (copy.deepcopy of env.unwrapped,
or what a user-given get_state returns) with the observation it produced and that
observation's key. The search graph identifies two snapshots when their keys are equal, so
the key decides which states the graph merges.
"""
import copy
import math
import numbers

import numpy as np

__all__ = ["GymModel", "Snapshot", "hashable"]

# The copy's np_random before a step: PCG64 at a state made of one 64-bit word of the
# planner's rng. Setting the state of one generator costs a few µs; a new
# Generator(PCG64(seed)) would cost some 50-100 µs (its SeedSequence), more than most steps.
_PCG64_INCREMENT = 0xDA3E39CB94B95BDB  # PCG64's increment must be odd
_HIGH_MIX = 0x9E3779B97F4A7C15


def hashable(value):
    """The default key: an observation made hashable.

    numpy arrays become (bytes, shape, dtype), dicts sorted (key, value) tuples, lists and
    tuples tuples, numpy scalars Python numbers, recursively; anything else must be hashable
    already (TypeError otherwise).
    """
    if isinstance(value, np.ndarray):
        return (value.tobytes(), value.shape, value.dtype.str)
    if isinstance(value, dict):
        return tuple((k, hashable(value[k])) for k in sorted(value))
    if isinstance(value, (list, tuple)):
        return tuple(hashable(v) for v in value)
    if isinstance(value, np.generic):
        return value.item()
    hash(value)  # raises TypeError for an unhashable observation part
    return value


class Snapshot:
    """A planner state of a GymModel: the environment's state, its observation and its key.

    Equality and hash are the key's: the search graph merges snapshots of equal keys.
    """

    __slots__ = ("key", "observation", "data", "_hash")

    def __init__(self, key, observation, data):
        self.key = key
        self.observation = observation
        self.data = data  # the unwrapped env copy, or what get_state returned
        self._hash = hash(key)

    def __hash__(self):
        return self._hash

    def __eq__(self, other):
        return isinstance(other, Snapshot) and self.key == other.key

    def __repr__(self):
        return f"Snapshot(observation={self.observation!r})"


def _bounds_pair(name, value, strict, what):
    """(low, high) from a pair of finite numbers with low <= high (low < high if strict)."""
    message = f"GymModel: {name} = {{!r}} is invalid: {what}"
    try:
        low, high = (float(x) for x in value)
    except (TypeError, ValueError):
        raise ValueError(message.format(value)) from None
    if not (math.isfinite(low) and math.isfinite(high) and (low < high if strict else low <= high)):
        raise ValueError(message.format(value))
    return (low, high)


def _reward_bounds(value):
    return _bounds_pair("reward_bounds", value, False,
                        "required, a pair (R_min, R_max) of finite numbers with R_min <= R_max bounding every "
                        "reward of the environment (the planners' value bounds R/(1-gamma) rely on it)")


def _value_bounds(value):
    return _bounds_pair("value_bounds", value, True,
                        "None or a pair (V_min, V_max) of finite numbers with V_min < V_max")


def _action_list(env, actions):
    if actions is None:
        space = getattr(env, "action_space", None)
        n = getattr(space, "n", None)
        if n is None:
            raise TypeError(f"GymModel: the action space {space!r} is not Discrete (no n): pass actions=[...], "
                            "the list of int actions to plan over")
        start = int(getattr(space, "start", 0))
        return list(range(start, start + int(n)))
    result = []
    for a in actions:
        if not isinstance(a, numbers.Integral) or isinstance(a, bool):
            raise ValueError(f"GymModel: actions = {actions!r} is invalid: must be a non-empty list of distinct ints")
        result.append(int(a))
    if not result or len(set(result)) != len(result):
        raise ValueError(f"GymModel: actions = {actions!r} is invalid: must be a non-empty list of distinct ints")
    return result


class GymModel:
    """A Gymnasium-style environment as a model of aags.AAGS, aags.GBOP and aags.UCT.

    GymModel(env, reward_bounds=(lo, hi), key=None, get_state=None, set_state=None,
    actions=None, value_bounds=None, state_count=None)

    reward_bounds: (R_min, R_max) bounding every reward (required). value_bounds: optional
    (V_min, V_max) bounding every discounted return, when tighter than R/(1-gamma) (a
    one-off terminal reward or penalty; docs/PLANNERS.md "value_bounds"). state_count:
    optional, how many states (keys) an episode can be in, for AAGS's frame_value "states"
    (docs/PLANNERS.md "frame_value"; an upper bound is safe). key(observation): the
    search graph's identity of a state (default: hashable(observation)). get_state(env) ->
    data and set_state(env, data): a cheaper snapshot than copy.deepcopy(env.unwrapped)
    (both or neither; get_state must return an independent copy). actions: the int actions
    to plan over (default: those of the Discrete action space, start .. start + n - 1).

    model.snapshot(observation=None) is the real environment's current state as a planner
    state; planning steps copies only, never the real environment. Every step draws one
    64-bit word from the planner's rng and sets the copy's np_random (a numpy Generator over
    PCG64, shared by the copies) to a state made of it, so the planner's seed fixes the
    search. A step returns terminal when the environment says
    terminated or truncated.
    """

    def __init__(self, env, reward_bounds=None, key=None, get_state=None, set_state=None, actions=None,
                 value_bounds=None, state_count=None):
        if reward_bounds is None:
            raise ValueError("GymModel: reward_bounds is required: pass reward_bounds=(R_min, R_max) bounding every "
                             "reward of the environment (the planners' value bounds R/(1-gamma) rely on it)")
        if (get_state is None) != (set_state is None):
            raise ValueError("GymModel: get_state and set_state go together: give both or neither")
        self.env = env
        self.reward_bounds = _reward_bounds(reward_bounds)
        self.value_bounds = None if value_bounds is None else _value_bounds(value_bounds)
        if state_count is not None and (not isinstance(state_count, numbers.Integral) or isinstance(state_count, bool)
                                        or state_count < 1):
            raise ValueError(f"GymModel: state_count = {state_count!r} is invalid: must be None or an int >= 1, "
                             "the number of states an episode can be in")
        self.state_count = None if state_count is None else int(state_count)
        self.key = hashable if key is None else key
        self._get_state = get_state
        self._set_state = set_state
        self._actions = _action_list(env, actions)
        self._scratch = None  # the env get_state/set_state work on (a copy of the real one)
        # The one np_random of every copy being stepped: re-seeded before each step and never
        # deep-copied (it is in the memo of copy.deepcopy).
        self._bit_generator = np.random.PCG64(0)
        self._generator = np.random.Generator(self._bit_generator)
        self._observation = None
        self._has_observation = False

    # -- the real environment --------------------------------------------------------------
    def reset(self, seed=None, options=None):
        """env.reset(seed=seed, options=options), remembering the observation for snapshot()."""
        observation, info = self.env.reset(seed=seed, options=options)
        self._observation, self._has_observation = observation, True
        return observation, info

    def act(self, action):
        """env.step(action) on the real environment, remembering the observation for snapshot()."""
        observation, reward, terminated, truncated, info = self.env.step(action)
        self._observation, self._has_observation = observation, True
        return observation, reward, terminated, truncated, info

    def snapshot(self, observation=None):
        """The real environment's current state as a planner state.

        observation: the environment's latest observation; by default the one seen by the
        last model.reset() or model.act().
        """
        if observation is None:
            if not self._has_observation:
                raise ValueError("GymModel.snapshot: observation is unknown: pass the environment's latest "
                                 "observation (snapshot(obs)), or reset and step it through model.reset() and "
                                 "model.act()")
            observation = self._observation
        unwrapped = getattr(self.env, "unwrapped", self.env)
        if self._get_state is not None:
            data = self._get_state(unwrapped)
        else:
            data = copy.deepcopy(unwrapped)
            data.np_random = self._generator  # re-seeded before every step; never copied
        return Snapshot(self.key(observation), observation, data)

    # -- the simulator protocol of the planners --------------------------------------------
    def actions(self, state):
        return self._actions

    def step(self, state, action, rng):
        if self._get_state is None:
            sim = copy.deepcopy(state.data, {id(self._generator): self._generator})
        else:
            if self._scratch is None:
                self._scratch = copy.deepcopy(getattr(self.env, "unwrapped", self.env))
            sim = self._scratch
            self._set_state(sim, state.data)
        sim.np_random = self._seeded_generator(rng.bits())
        observation, reward, terminated, truncated, _ = sim.step(action)
        data = sim if self._get_state is None else self._get_state(sim)
        return Snapshot(self.key(observation), observation, data), float(reward), bool(terminated or truncated)

    def _seeded_generator(self, word):
        self._bit_generator.state = {
            "bit_generator": "PCG64", "has_uint32": 0, "uinteger": 0,
            "state": {"state": (word << 64) | (word ^ _HIGH_MIX), "inc": _PCG64_INCREMENT}}
        return self._generator

    def __repr__(self):
        return f"GymModel({self.env!r}, reward_bounds={self.reward_bounds!r}, actions={self._actions!r})"
