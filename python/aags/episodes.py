"""Episodes of any model with their per-step trace (docs/PYTHON.md, "Episodes").

run_episode plays one episode: at every step the planner decides from the current state
and the model's step(state, action, rng) draws the transition from aags.Rng(seed). The
model is a built-in environment, a Python simulator or a GymModel (whose step moves a copy
of the environment, never the real one).
"""
import numbers

from . import _aags

__all__ = ["run_episode"]


def _invalid(field, value, allowed):
    # The library's message format (aags/error.hpp): "<field> = <value> is invalid: <allowed>".
    return _aags.InvalidArgument(f"{field} = {value!r} is invalid: {allowed}")


def _start_state(model, state):
    if state is not None:
        return state
    if hasattr(model, "snapshot"):  # a GymModel: where the real environment is now
        return model.snapshot()
    if hasattr(model, "initial_state"):  # a built-in environment
        return model.initial_state
    raise _invalid("state", None, "required for a model without initial_state or snapshot(): the state to start from")


def _step_count(model, steps):
    if steps is None:
        steps = getattr(model, "time_limit", None)
        if steps is None:
            raise _invalid("steps", None, "required for a model without time_limit: the number of steps, >= 0")
    if not isinstance(steps, numbers.Integral) or isinstance(steps, bool) or steps < 0:
        raise _invalid("steps", steps, "must be an int >= 0")
    return int(steps)


def run_episode(planner, model=None, state=None, steps=None, seed=0):
    """One episode, one planner.plan() per step, with its per-step trace.

    planner: aags.AAGS, aags.GBOP or aags.UCT. model: what the transitions are drawn from
    (default planner.model). state: the start (default: a built-in environment's
    initial_state, a GymModel's snapshot(); required for other simulators). steps: at most
    this many steps (default the environment's time_limit), fewer when a state is terminal.
    seed: the transitions are drawn from aags.Rng(seed).

    Returns a dict: seed, steps, total_reward (undiscounted), terminal, final_state, trace
    (one dict per step: t, state, action, reward, terminal, next_state and decision, the
    Decision's to_dict()) and, on a built-in environment, metrics (the episode metrics of
    aags.EpisodeTracker; planner.run_episode plays the same episode in C++).
    """
    if model is None:
        model = planner.model
    state = _start_state(model, state)
    steps = _step_count(model, steps)
    rng = _aags.Rng(seed)
    tracker = _aags.EpisodeTracker(model, state) if isinstance(model, (_aags.Sailing, _aags.GridWorld, _aags.FiniteMdp)) else None
    trace = []
    total_reward = 0.0
    terminal = False
    for t in range(steps):
        decision = planner.plan(state)
        next_state, reward, terminal = model.step(state, decision.action, rng)
        terminal = bool(terminal)
        trace.append({"t": t, "state": state, "action": decision.action, "reward": reward, "terminal": terminal,
                      "next_state": next_state, "decision": decision.to_dict()})
        if tracker is not None:
            tracker.record(next_state, reward, terminal)
        total_reward += reward
        state = next_state
        if terminal:
            break
    result = {"seed": seed, "steps": len(trace), "total_reward": total_reward, "terminal": terminal,
              "final_state": state, "trace": trace}
    if tracker is not None:
        result["metrics"] = tracker.metrics
    return result
