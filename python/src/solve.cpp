// aags.solve (docs/PYTHON.md, "Exact solutions"): aags::solve (aags/solve.hpp) on a model
// written in Python that lists its transitions,
//   actions(state) -> sequence of ints
//   transitions(state, action) -> list of (probability, next_state, reward, terminal)
//   reward_bounds = (R_min, R_max)       (an attribute, or a method returning the pair)
// (step() is not needed), or on a built-in environment with exact transitions (C++ path,
// GIL released; bind_solve_builtin). States are hashable Python values, named in messages by
// their repr. The GIL is held while a Python model is solved (every transitions() call is
// Python); an exception raised by the model propagates unchanged.
#include <cmath>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <pybind11/stl.h>

#include "aags/env/factory.hpp"
#include "aags/env/textbook.hpp"
#include "aags/error.hpp"
#include "aags/solve.hpp"
#include "bindings.hpp"
#include "py_state.hpp"

namespace aags::python {
namespace {

class PyExplicitModel {
 public:
  using State = PyState;

  explicit PyExplicitModel(py::object model) : model_(std::move(model)) {
    const std::string missing = missing_members(model_, {"actions", "transitions", "reward_bounds"});
    if (!missing.empty()) {
      throw py::type_error("aags.solve: model " + repr_of(model_) +
                           " has no exact transitions: it needs actions(state), transitions(state, action) -> "
                           "[(probability, next_state, reward, terminal), ...] and reward_bounds = (R_min, R_max); "
                           "missing: " + missing +
                           " (the built-in environments that have them: aags.FiniteMdp's subclasses such as "
                           "aags.FrozenLake(), or a name such as \"frozenlake\")");
    }
    actions_ = model_.attr("actions");
    transitions_ = model_.attr("transitions");
    bounds_ = reward_bounds_of(model_);
  }

  std::vector<Action> actions(const State& state) const {
    const py::object result = actions_(state.value);
    std::vector<Action> out;
    try {
      for (const py::handle a : py::iter(result)) out.push_back(py::cast<Action>(a));
    } catch (const py::error_already_set&) {
      throw py::type_error("actions(" + repr_of(state.value) + ") must return a sequence of ints, got " + repr_of(result));
    } catch (const py::cast_error&) {
      throw py::type_error("actions(" + repr_of(state.value) + ") must return a sequence of ints, got " + repr_of(result));
    }
    return out;
  }

  std::vector<Outcome<State>> transitions(const State& state, Action action) const {
    const py::object result = transitions_(state.value, action);
    const std::string where = "transitions(state " + repr_of(state.value) + ", action " + std::to_string(action) + ")";
    const std::string form = "expected a list of (probability, next_state, reward, terminal) tuples";
    if (py::isinstance<py::str>(result) || !(py::isinstance<py::sequence>(result) || py::isinstance<py::iterator>(result) ||
                                              py::hasattr(result, "__iter__"))) {
      throw_invalid(where, repr_of(result), form);
    }
    std::vector<Outcome<State>> out;
    // Any iterable (a generator too) is read once into a list.
    const py::sequence items =
        py::isinstance<py::sequence>(result) ? result.cast<py::sequence>() : py::sequence(py::list(result));
    for (std::size_t i = 0; i < items.size(); ++i) {
      const py::object item = items[i];
      const std::string field = where + "[" + std::to_string(i) + "]";
      if (!py::isinstance<py::sequence>(item) || py::isinstance<py::str>(item) || py::len(item) != 4) {
        throw_invalid(field, repr_of(item), "expected a (probability, next_state, reward, terminal) tuple");
      }
      const py::sequence tuple = item.cast<py::sequence>();
      const auto number = [&](std::size_t k, const char* what) {
        const double x = PyFloat_AsDouble(tuple[k].ptr());
        if (x == -1.0 && PyErr_Occurred()) {
          PyErr_Clear();
          throw_invalid(field, repr_of(item), std::string("its ") + what + " " + repr_of(tuple[k]) + " is not a number");
        }
        return x;
      };
      Outcome<State> o;
      o.probability = number(0, "probability");
      o.reward = number(2, "reward");
      const py::object next = tuple[1];
      if (PyObject_Hash(next.ptr()) == -1 && PyErr_Occurred()) {
        PyErr_Clear();
        throw py::type_error(field + " = " + repr_of(item) + ": its next_state " + repr_of(next) +
                             " is not hashable (states must be hashable values)");
      }
      o.next = PyState::from(next);
      const int terminal = PyObject_IsTrue(tuple[3].ptr());
      if (terminal < 0) throw py::error_already_set();
      o.terminal = terminal == 1;
      out.push_back(std::move(o));
    }
    return out;
  }

  // Never called by aags::solve; present because an ExplicitModel is a GenerativeModel.
  Transition<State> step(const State&, Action, Rng&) const {
    throw std::logic_error("aags.solve does not sample its model");
  }
  RewardBounds reward_bounds() const noexcept { return bounds_; }

 private:
  py::object model_;
  py::object actions_;
  py::object transitions_;
  RewardBounds bounds_;
};
static_assert(ExplicitModel<PyExplicitModel>);

// What aags.solve returns (Python's aags.Solution): aags::Solution with the start's actions
// as Python ints, and the options it was solved with.
struct PySolution {
  Solution solution;
  SolveOptions options;
};

std::string list_text(const std::vector<double>& values) {
  std::ostringstream out;
  out.precision(10);
  out << '[';
  for (std::size_t i = 0; i < values.size(); ++i) out << (i ? ", " : "") << values[i];
  out << ']';
  return out.str();
}

std::string solution_repr(const PySolution& p) {
  const Solution& s = p.solution;
  std::ostringstream out;
  out.precision(10);
  out << "Solution(value=" << s.value << ", optimal=[";
  for (std::size_t i = 0; i < s.optimal.size(); ++i) out << (i ? ", " : "") << s.optimal[i];
  out << "], q=" << list_text(s.q) << ", random_value=" << s.random_value << ", states=" << s.states
      << ", gamma=" << p.options.gamma << ")";
  return out.str();
}

}  // namespace

// The start (None) or a state index of a FiniteMdp.
FiniteState finite_state(const FiniteMdp& env, py::handle state) {
  if (state.is_none()) return env.initial_state();
  if (!PyLong_Check(state.ptr())) {
    throw py::type_error("aags.solve: the state of " + env.name() + " is a state index (an int) or None (its start), got " +
                         repr_of(state));
  }
  const long long index = state.cast<long long>();
  if (index < 0 || index >= env.num_states()) {
    throw_invalid("state", index, env.name() + " has states 0.." + std::to_string(env.num_states() - 1));
  }
  return {static_cast<int>(index)};
}

Solution solve_finite(const FiniteMdp& env, py::handle state, const SolveOptions& options) {
  const FiniteState start = finite_state(env, state);
  py::gil_scoped_release release;  // pure C++ from here
  return solve(env, start, options);
}

// The built-in environments with exact transitions, solved in C++ with the GIL released:
// a FiniteMdp object (if the module binds one), or an environment's name with `env_config`
// (make_env's keys). nullopt when `model` is neither.
std::optional<Solution> solve_builtin(py::handle model, py::handle state, py::handle env_config,
                                      const SolveOptions& options) {
  if (py::isinstance<FiniteMdp>(model)) {
    if (!env_config.is_none()) throw py::type_error("aags.solve: env_config is only for an environment given by name");
    return solve_finite(model.cast<const FiniteMdp&>(), state, options);
  }
  if (!py::isinstance<py::str>(model)) {
    if (!env_config.is_none()) throw py::type_error("aags.solve: env_config is only for an environment given by name");
    return std::nullopt;
  }
  const std::string name = model.cast<std::string>();
  const nlohmann::json config = env_config.is_none() ? nlohmann::json::object() : to_json(env_config, "env_config");
  if (!config.is_object()) throw_invalid("env_config", config.dump(), "expected a dict");
  const AnyEnvironment env = make_env(name, config);
  if (!std::holds_alternative<FiniteMdp>(env)) {
    std::string list;
    for (const std::string_view n : textbook_names()) list += (list.empty() ? "" : ", ") + std::string(n);
    throw_invalid("model", "\"" + name + "\"", "has no exact transitions (a simulator only); aags.solve needs one of: " + list +
                                                  ", or a Python model with transitions(state, action)");
  }
  return solve_finite(std::get<FiniteMdp>(env), state, options);
}

void bind_solve(py::module_& m) {
  py::class_<PySolution>(m, "Solution",
                         "The exact solution of a model from one state (aags.solve): V*, Q*, the optimal actions and "
                         "the uniform-random policy's value.")
      .def_property_readonly("value", [](const PySolution& p) { return p.solution.value; }, "V*(state)")
      .def_property_readonly("actions", [](const PySolution& p) { return p.solution.actions; },
                             "the state's actions, in the model's order")
      .def_property_readonly("q", [](const PySolution& p) { return p.solution.q; },
                             "Q*(state, a), one per entry of actions")
      .def_property_readonly("optimal", [](const PySolution& p) { return p.solution.optimal; },
                             "every action whose Q* is within 1e-9·(1 + |V*|) of V*")
      .def_property_readonly("random_value", [](const PySolution& p) { return p.solution.random_value; },
                             "value of the uniform-random policy at the state")
      .def_property_readonly("random_q", [](const PySolution& p) { return p.solution.random_q; },
                             "Q of the uniform-random policy, one per entry of actions")
      .def_property_readonly("states", [](const PySolution& p) { return p.solution.states; },
                             "states reachable from the state (a terminal transition's successor is not counted)")
      .def_property_readonly("iterations", [](const PySolution& p) { return p.solution.iterations; },
                             "Gauss-Seidel sweeps of the optimal-value iteration")
      .def_property_readonly("residual", [](const PySolution& p) { return p.solution.residual; },
                             "its final Bellman residual (below tolerance)")
      .def_property_readonly("gamma", [](const PySolution& p) { return p.options.gamma; })
      .def("to_dict",
           [](const PySolution& p) {
             const Solution& s = p.solution;
             py::dict d;
             d["value"] = s.value;
             d["actions"] = s.actions;
             d["q"] = s.q;
             d["optimal"] = s.optimal;
             d["random_value"] = s.random_value;
             d["random_q"] = s.random_q;
             d["states"] = s.states;
             d["iterations"] = s.iterations;
             d["residual"] = s.residual;
             d["gamma"] = p.options.gamma;
             return d;
           },
           "The fields as a dict (the keys of `aags solve --json`).")
      .def("__repr__", &solution_repr);

  m.def(
      "solve",
      [](py::object model, py::object state, double gamma, long long max_states, double tolerance,
         int max_iterations, py::object env_config) {
        SolveOptions options;
        options.gamma = gamma;
        options.tolerance = tolerance;
        if (max_states < 1) throw_invalid("max_states", max_states, "expected >= 1");
        options.max_states = static_cast<std::size_t>(max_states);
        options.max_iterations = max_iterations;
        check_solve_options(options);
        if (std::optional<Solution> builtin = solve_builtin(model, state, env_config, options)) {
          return PySolution{std::move(*builtin), options};
        }
        const PyExplicitModel explicit_model(model);
        if (state.is_none()) {
          throw py::type_error("aags.solve: state is required for a Python model (the state to solve from)");
        }
        return PySolution{solve(explicit_model, PyState::from(state), options), options};
      },
      py::arg("model"), py::arg("state") = py::none(), py::arg("gamma") = 0.95,
      py::arg("max_states") = 1'000'000, py::arg("tolerance") = 1e-10, py::arg("max_iterations") = 100'000, py::arg("env_config") = py::none(),
      R"doc(The exact solution of `model` from `state` by value iteration (docs/PYTHON.md, "Exact solutions").

model: the name of a built-in environment with exact transitions ("frozenlake", "gambler",
  "riverswim", "sixarms", "cliff", "corridor"; its keys in env_config, a dict; state None = its
  start, else a state index), or any object with actions(state),
  transitions(state, action) -> [(probability, next_state, reward, terminal), ...] and
  reward_bounds = (R_min, R_max); states are hashable values.
gamma: discount in (0, 1]; 1 only where every policy's episodes end.
max_states: most states enumerated from `state` (more: ValueError naming max_states).
tolerance: the Bellman residual at which the iteration stops.
max_iterations: sweeps before the iteration is declared not to converge (ValueError).

Returns an aags.Solution: value, actions, q, optimal, random_value, random_q, states,
iterations, residual. Probabilities that do not sum to 1 (within 1e-9), negative ones, rewards
outside reward_bounds and malformed tuples raise aags.InvalidArgument (a ValueError) naming the
state and the action; a model without transitions raises TypeError.)doc");
}

}  // namespace aags::python
