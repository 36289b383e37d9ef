"""aags.run_experiment: a study from Python (docs/EXPERIMENTS.md, docs/PYTHON.md).

The study itself is the C++ runner's (aags._aags.run_experiment, the code of `aags
experiment`); this adds one convenience: the config's "env" may be the factory of a Python
model itself instead of its name "python:MODULE:FACTORY", which is what config.json records
(so `aags experiment --resume`, `aags merge` and `aags report` read the study as any other).
"""
import importlib

from . import _aags

__all__ = ["run_experiment"]


def _model_name(factory):
    module, qualname = getattr(factory, "__module__", None), getattr(factory, "__qualname__", "")
    found = None
    if module and "<" not in qualname:
        try:
            found = importlib.import_module(module)
            for part in qualname.split("."):
                found = getattr(found, part)
        except (ImportError, AttributeError):
            found = None
    if found is not factory:
        raise _aags.InvalidArgument(
            f"env = {factory!r} is invalid: a model factory given as an object must be found again by its module and "
            "name (a module-level function or class, not a lambda or a local function), because config.json "
            "records it as \"python:MODULE:FACTORY\"")
    return f"python:{module}:{qualname}"


def run_experiment(config, out_dir, threads=0, resume=False, shard=None, record_episodes=False, progress=False):
    if isinstance(config, dict) and callable(config.get("env")):
        config = dict(config, env=_model_name(config["env"]))
    return _aags.run_experiment(config, out_dir, threads=threads, resume=resume, shard=shard,
                                record_episodes=record_episodes, progress=progress)


run_experiment.__doc__ = _aags.run_experiment.__doc__ + """

config["env"] may also be a Python model's factory (a module-level function or class): it is
recorded as "python:MODULE:FACTORY". With a Python model, threads=N runs N worker processes."""
