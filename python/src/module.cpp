// The compiled part of the Python package `aags` (docs/PYTHON.md): the extension module
// aags._aags, re-exported by python/aags/__init__.py beside the pure-Python parts.
#include "aags/error.hpp"
#include "aags/version.hpp"
#include "bindings.hpp"

PYBIND11_MODULE(_aags, m) {
  m.doc() = R"doc(aags: ambiguity-aware online planning (AAGS, GBOP, UCT) from Python.

Planners on built-in environments or on simulators written in Python:

    import aags
    class Coin:
        reward_bounds = (0.0, 1.0)
        def actions(self, state): return [0, 1]
        def step(self, state, action, rng):
            return state, float(rng.random() < (0.3 if action == 0 else 0.6)), True
    decision = aags.AAGS(Coin(), alpha=0.5, budget=200, seed=1).plan("start")
    decision.action, decision.samples, decision.actions

Belief functions: aags.dist2belief, aags.MassFunction; confidence models:
aags.confidence, aags.samples_needed, aags.ConfidenceModel; the criterion: aags.hurwicz.
Environments: aags.Sailing, aags.GridWorld, aags.GridTunnel; the textbook environments
(aags.FiniteMdp, exact tables): aags.FrozenLake, aags.Gambler, aags.RiverSwim, aags.SixArms,
aags.CliffWalking, aags.WindyCorridor. Parameter names are those of
the command line's JSON configs; a bad value raises aags.InvalidArgument (a ValueError)
with the command line's message, an output that cannot be written aags.IoError (an
OSError). See docs/PYTHON.md.)doc";

  // User errors of the library (aags::InvalidArgument) are ValueErrors in Python; outputs
  // that cannot be written (aags::IoError: a full disk, permissions) are OSErrors.
  py::register_exception<aags::InvalidArgument>(m, "InvalidArgument", PyExc_ValueError);
  py::register_exception<aags::IoError>(m, "IoError", PyExc_OSError);
  // A user's model failed in a study (its traceback in the message).
  py::register_exception<aags::ModelError>(m, "ModelError", PyExc_RuntimeError);

  aags::python::bind_core(m);
  aags::python::bind_environments(m);
  aags::python::bind_planners(m);
  aags::python::bind_experiment(m);
  aags::python::bind_solve(m);
  aags::python::bind_cli(m);
  aags::python::register_study_models();
  m.attr("__version__") = aags::kVersion;  // the VERSION file
}
