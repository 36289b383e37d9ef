#pragma once
// Shared pieces of the Python module `aags` (docs/PYTHON.md): the conversions
// between Python values and JSON (planner and environment configs are built as JSON from
// keyword arguments and read by the library's own from_json, so validation and messages
// are the command line's), the RNG object handed to Python simulators, and the entry
// points of the translation units.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>
#include <pybind11/pybind11.h>

#include "aags/env/finite_mdp.hpp"
#include "aags/env/sailing.hpp"
#include "aags/planners/decision.hpp"
#include "aags/rng.hpp"

namespace py = pybind11;

// The states of the textbook environments (aags.FrozenLake, ...; aags::FiniteState) are
// plain Python ints, the state indices (Gymnasium's observations). Whether an int is a state
// of a given environment is checked where the environment is known (check_state below).
namespace pybind11::detail {
template <>
struct type_caster<aags::FiniteState> {
  PYBIND11_TYPE_CASTER(aags::FiniteState, const_name("int"));
  bool load(handle src, bool convert) {
    if (PyBool_Check(src.ptr())) return false;
    type_caster<int> index;
    if (!index.load(src, convert)) return false;
    value.index = static_cast<int>(index);
    return true;
  }
  static handle cast(const aags::FiniteState& state, return_value_policy, handle) {
    return PyLong_FromLong(state.index);
  }
};
}  // namespace pybind11::detail

namespace aags::python {

// Python value -> JSON: None, bool, int, float, str, list/tuple, dict with str keys
// (numpy scalars through __index__ / __float__, numpy arrays as their nested lists).
// Anything else: TypeError naming `what`.
nlohmann::json to_json(py::handle value, std::string_view what);
// JSON -> Python value (objects become dicts, arrays lists).
py::object from_json(const nlohmann::json& value);
// A config object from an optional dict (or None) overridden by keyword arguments.
nlohmann::json config_json(py::handle config, const py::kwargs& kwargs, std::string_view what);
// "Parameters (keyword = default: allowed; meaning):" and one line per key of the parameter
// table `table` ("aags", "sailing", ...; aags/parameter_catalogue.hpp): the docstrings'
// parameter lists, generated from the tables.
std::string parameter_doc(const std::string& table);

// The generator a Python simulator receives as `rng`. While the planner calls the
// simulator's step, the object draws from the planner's own aags::Rng (lent for the
// duration of the call, so a planner's seed fixes the simulator's draws too); at any other
// time, e.g. if the user keeps a reference to it, it draws from a generator of its own.
class PyRng {
 public:
  explicit PyRng(std::uint64_t seed = 0) : own_(seed) {}
  Rng& get() noexcept { return lent_ != nullptr ? *lent_ : own_; }
  void reseed(std::uint64_t seed) noexcept { own_.reseed(seed); }

  // Scope of one lending.
  class Loan {
   public:
    Loan(PyRng& target, Rng& rng) noexcept : target_(target), previous_(target.lent_) { target.lent_ = &rng; }
    ~Loan() { target_.lent_ = previous_; }
    Loan(const Loan&) = delete;
    Loan& operator=(const Loan&) = delete;

   private:
    PyRng& target_;
    Rng* previous_;
  };

 private:
  Rng own_;
  Rng* lent_ = nullptr;
};

// A planner over some model, type-erased for Python. Implementations: planners.cpp (Python
// simulators, GIL held) and planners_env.cpp (built-in environments, GIL released).
class AnyPlanner {
 public:
  virtual ~AnyPlanner() = default;
  virtual Decision plan(py::handle state) = 0;
  // Back to the freshly constructed planner (its seed's first decision next).
  virtual void reset() = 0;
  virtual nlohmann::json config() const = 0;
  // One whole episode on a built-in environment: metrics, actions, rewards, positions.
  virtual py::dict run_episode(std::uint64_t seed, std::optional<int> max_steps) = 0;
  // The decision graph of the last plan() (python/src/graph.hpp); ValueError if none.
  virtual nlohmann::ordered_json last_graph() const = 0;
};

enum class PlannerKind { kAags, kGbop, kUct };

// A planner on a built-in environment (aags.Sailing, aags.GridWorld, aags.GridTunnel, the
// textbook environments aags.FrozenLake, ... of aags.FiniteMdp), or
// nullptr when `model` is not one of them. Config errors: InvalidArgument.
std::unique_ptr<AnyPlanner> make_environment_planner(PlannerKind kind, py::handle model,
                                                     const nlohmann::json& config);

// A state built in Python (aags.SailingState(...)) must fit the environment it is used with:
// the position on its grid and its number of wind cells; InvalidArgument otherwise.
void check_state(const Sailing& env, const SailingState& state);
// A textbook environment's state must be one of its indices 0..S-1.
void check_state(const FiniteMdp& env, const FiniteState& state);

void bind_core(py::module_& m);          // core.cpp: Rng, belief functions, confidence, Hurwicz
void bind_environments(py::module_& m);  // environments.cpp
void bind_planners(py::module_& m);      // planners.cpp
void bind_experiment(py::module_& m);    // planners_env.cpp: run_experiment (if the runner is built)
void bind_solve(py::module_& m);         // solve.cpp: aags.solve, aags.Solution
void bind_cli(py::module_& m);           // cli.cpp: _cli_main, the command line
void register_study_models();            // study_models.cpp: "env": "python:MODULE:FACTORY"

}  // namespace aags::python
