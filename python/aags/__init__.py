"""aags: ambiguity-aware online planning (AAGS, GBOP, UCT) from Python (docs/PYTHON.md).

The compiled extension aags._aags holds the planners, the built-in environments and the
belief-function tools; this package re-exports all of it and adds, in pure Python,
GymModel (planning on Gymnasium-style environments, aags/gym.py), run_episode (an
episode of any model with its per-step trace, aags/episodes.py), run_experiment's
acceptance of a model factory (aags/experiments.py) and the `aags` command (aags/_cli.py).
"""
from . import _aags
from ._aags import *  # noqa: F401,F403  (the extension's public names)
from ._aags import __version__  # noqa: F401  (the repository's VERSION file)

# The extension's classes and functions present themselves as aags.X (repr, help, pickle).
for _name in dir(_aags):
    _value = getattr(_aags, _name)
    if not _name.startswith("_") and getattr(_value, "__module__", None) == "aags._aags":
        try:
            _value.__module__ = "aags"
        except (AttributeError, TypeError):
            pass
del _name, _value

from .episodes import run_episode  # noqa: E402,F401  (replaces the extension's built-in-only one)
from .gym import GymModel  # noqa: E402,F401
from .experiments import run_experiment  # noqa: E402,F401  (takes a model factory too)

__doc__ = _aags.__doc__
