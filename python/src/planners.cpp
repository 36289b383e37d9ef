// The planners in Python: aags.AAGS, aags.GBOP, aags.UCT on built-in environments
// (planners_env.cpp) or on simulators written in Python (here).
//
// A Python simulator is any object with
//   actions(state) -> sequence of ints
//   step(state, action, rng) -> (next_state, reward, terminal)
//   reward_bounds = (R_min, R_max)          (an attribute, or a method returning the pair)
//   value_bounds = (V_min, V_max) or None   (optional: the range of the discounted values)
// where states are hashable Python values. PyModel (py_model.hpp) adapts it to
// aags::GenerativeModel (aags/model.hpp): PyState holds the Python object and its hash (computed once), equality
// is Python's ==; step() lends the planner's aags::Rng to the aags.Rng object passed to
// Python. The planner runs with the GIL held (the simulator is Python). An exception raised
// by the simulator propagates through the planner to the caller unchanged (type, message,
// traceback), and the planner is rebuilt, so it is as newly constructed afterwards.
#include <array>
#include <atomic>
#include <climits>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "aags/error.hpp"
#include "aags/planners/decision_json.hpp"
#include "aags/parameter_catalogue.hpp"
#include "graph.hpp"
#include "planners.hpp"
#include "py_model.hpp"
#include "py_state.hpp"

namespace aags::python {
namespace {


template <class Config>
class PythonPlanner final : public AnyPlanner {
 public:
  using Planner = typename PlannerOf<Config, PyModel>::type;

  PythonPlanner(py::object model, Config config) : model_(std::move(model)), config_(std::move(config)) { reset(); }

  Decision plan(py::handle state) override {
    const PyState s = PyState::from(state);
    try {
      last_ = planner_->plan(s);
      return *last_;
    } catch (...) {
      // The search stopped half-way (e.g. the simulator raised): start afresh next time.
      reset();
      throw;
    }
  }

  void reset() override {
    last_.reset();
    planner_.reset();
    planner_.emplace(model_, config_);
  }

  nlohmann::ordered_json last_graph() const override {
    return last_graph_json(model_, *planner_, last_,
                           [](const PyState& s) { return nlohmann::ordered_json{{"text", state_repr(s.value)}}; });
  }

  nlohmann::json config() const override { return config_.to_json(); }

  py::dict run_episode(std::uint64_t, std::optional<int>) override {
    throw py::type_error(
        "planner.run_episode needs a built-in environment (aags.Sailing, aags.GridWorld, aags.GridTunnel, a textbook "
        "environment of aags.FiniteMdp); for a "
        "Python simulator or a GymModel use aags.run_episode(planner, state=..., steps=...)");
  }

 private:
  PyModel model_;
  Config config_;
  std::optional<Planner> planner_;
  std::optional<Decision> last_;  // of the last plan(), for last_graph()
};

std::unique_ptr<AnyPlanner> make_python_planner(PlannerKind kind, py::object model, const nlohmann::json& json) {
  return visit_config(kind, json, [&](auto config) -> std::unique_ptr<AnyPlanner> {
    return std::make_unique<PythonPlanner<decltype(config)>>(model, std::move(config));
  });
}

// ---- The Python classes ----------------------------------------------------------------

class PlannerHandle {
 public:
  PlannerHandle(PlannerKind kind, py::object model, const nlohmann::json& config) : model_(std::move(model)) {
    impl_ = make_environment_planner(kind, model_, config);
    if (!impl_) impl_ = make_python_planner(kind, model_, config);
  }
  virtual ~PlannerHandle() = default;

  Decision plan(py::handle state) {
    const Busy busy(*this);
    return impl_->plan(state);
  }
  py::dict run_episode(std::uint64_t seed, std::optional<int> max_steps) {
    if (max_steps && *max_steps < 0) throw_invalid("max_steps", *max_steps, "must be >= 0");
    const Busy busy(*this);
    return impl_->run_episode(seed, max_steps);
  }
  void reset() {
    const Busy busy(*this);
    impl_->reset();
  }
  py::object config() const { return from_json(impl_->config()); }
  py::object last_graph() {
    const Busy busy(*this);
    return from_json(impl_->last_graph());
  }
  const py::object& model() const noexcept { return model_; }

 private:
  // A planner serves one plan() at a time (a simulator calling its own planner, or two
  // threads while the GIL is released, would corrupt the search).
  class Busy {
   public:
    explicit Busy(PlannerHandle& handle) : handle_(handle) {
      if (handle.busy_.exchange(true)) {
        throw std::runtime_error("this planner is already planning (re-entrant or concurrent call)");
      }
    }
    ~Busy() { handle_.busy_ = false; }
    Busy(const Busy&) = delete;
    Busy& operator=(const Busy&) = delete;

   private:
    PlannerHandle& handle_;
  };

  py::object model_;
  std::unique_ptr<AnyPlanner> impl_;
  std::atomic<bool> busy_{false};
};

// One Python type per planner.
class AagsHandle : public PlannerHandle {
 public:
  using PlannerHandle::PlannerHandle;
};
class UctHandle : public PlannerHandle {
 public:
  using PlannerHandle::PlannerHandle;
};
class GbopHandle : public PlannerHandle {
 public:
  using PlannerHandle::PlannerHandle;
};

// "<header>\n\nParameters (keyword = default: allowed; meaning):\n  key = value: ...\n...", from
// the planner's parameter table (aags/parameter_catalogue.hpp): the text cannot drift from
// the code.
std::string planner_doc(const char* header, const char* table) {
  std::string text = std::string(header) + "\n\n" + parameter_doc(table);
  text += R"doc(
model: a built-in environment (aags.Sailing, aags.GridWorld, aags.GridTunnel, aags.FrozenLake,
aags.Gambler, aags.RiverSwim, aags.SixArms, aags.CliffWalking, aags.WindyCorridor) or a Python
simulator with actions(state), step(state, action, rng) -> (next_state, reward, terminal)
and reward_bounds = (R_min, R_max); states are hashable values. config: an optional dict of
the same keys (e.g. loaded from a JSON file), overridden by the keyword arguments. A bad key
or value raises aags.InvalidArgument (a ValueError) with the command line's message.

plan(state) -> Decision (.action, .samples, .nodes, .trajectories, .seconds, .actions, .diagnostics).)doc";
  return text;
}

template <class Handle>
void bind_planner(py::module_& m, const char* name, PlannerKind kind, const std::string& doc) {
  // pybind11 keeps the pointer: the text must outlive the module.
  const char* stored = (new std::string(doc))->c_str();
  py::class_<Handle, PlannerHandle>(m, name, stored)
      .def(py::init([kind](py::object model, py::object config, const py::kwargs& kwargs) {
             const char* what = kind == PlannerKind::kAags ? "aags config" : kind == PlannerKind::kUct ? "uct config" : "gbop config";
             return std::make_unique<Handle>(kind, std::move(model), config_json(config, kwargs, what));
           }),
           py::arg("model"), py::arg("config") = py::none());
}

std::string decision_repr(const Decision& d) {
  std::ostringstream out;
  out.precision(6);
  out << "Decision(action=" << d.action << ", samples=" << d.samples << ", nodes=" << d.nodes
      << ", trajectories=" << d.trajectories << ", seconds=" << d.seconds << ", actions=[";
  for (std::size_t i = 0; i < d.actions.size(); ++i) {
    const ActionStatistics& a = d.actions[i];
    out << (i ? ", " : "") << "(action=" << a.action << ", lower=" << a.lower << ", upper=" << a.upper
        << ", value=" << a.value << ", count=" << a.count << ")";
  }
  out << "])";
  return out.str();
}

py::dict action_dict(const ActionStatistics& a) {
  py::dict d;
  d["action"] = a.action;
  d["lower"] = a.lower;
  d["upper"] = a.upper;
  d["value"] = a.value;
  d["count"] = a.count;
  return d;
}

}  // namespace

// Decision and ActionStatistics, the result of plan().
void bind_decision(py::module_& m) {
  py::class_<ActionStatistics>(m, "ActionStatistics", "Search statistics of one root action.")
      .def_readonly("action", &ActionStatistics::action)
      .def_readonly("lower", &ActionStatistics::lower, "Q⁻(s0, a) (UCT: its mean estimate).")
      .def_readonly("upper", &ActionStatistics::upper, "Q⁺(s0, a) (UCT: its mean estimate).")
      .def_readonly("value", &ActionStatistics::value,
                    "What the recommendation maximises: H for AAGS, Q⁻ for GBOP, the mean for UCT.")
      .def_readonly("count", &ActionStatistics::count, "Samples of (s0, a).")
      .def("to_dict", &action_dict)
      .def("__repr__", [](const ActionStatistics& a) {
        std::ostringstream out;
        out.precision(6);
        out << "ActionStatistics(action=" << a.action << ", lower=" << a.lower << ", upper=" << a.upper
            << ", value=" << a.value << ", count=" << a.count << ")";
        return out.str();
      });

  py::class_<DecisionDiagnostics>(m, "DecisionDiagnostics",
                                  "How informed a decision was (docs/PLANNERS.md, \"Decision diagnostics\"); "
                                  "NaN or an empty list where the planner has no such quantity.")
      .def_readonly("root_counts", &DecisionDiagnostics::root_counts, "Samples per root action, in the model's order.")
      .def_readonly("max_depth", &DecisionDiagnostics::max_depth,
                    "Steps of the deepest trajectory (UCT: tree steps, rollouts not counted).")
      .def_readonly("vacuous_fraction", &DecisionDiagnostics::vacuous_fraction,
                    "Share of expanded nodes whose bounds are still [V_min, V_max] (AAGS, GBOP; UCT: NaN).")
      .def_readonly("interval_width", &DecisionDiagnostics::interval_width,
                    "Mean (U - L) / (V_max - V_min) of the expanded nodes (AAGS, GBOP; UCT: NaN).")
      .def_readonly("known_edges", &DecisionDiagnostics::known_edges, "Edges that count as known (AAGS; else 0).")
      .def_readonly("h_margin", &DecisionDiagnostics::h_margin,
                    "(best - second-best root value) / (V_max - V_min); 1 with one root action.")
      .def_readonly("frame_mass_root", &DecisionDiagnostics::frame_mass_root,
                    "Per root action, the frame mass of its belief function (AAGS; 1 if unsampled; else empty).")
      .def("to_dict", [](const DecisionDiagnostics& d) { return from_json(to_json(d)); },
           "The diagnostics as a dict, NaN as None: Decision.to_dict()[\"diagnostics\"].")
      .def("__repr__", [](const DecisionDiagnostics& d) {
        std::ostringstream out;
        out << "DecisionDiagnostics(" << to_json(d).dump() << ")";
        return out.str();
      });

  py::class_<Decision>(m, "Decision", "One decision and the statistics of the search that produced it.")
      .def_readonly("action", &Decision::action, "The recommended action.")
      .def_readonly("samples", &Decision::samples, "Generative-model calls spent (never above the budget).")
      .def_readonly("nodes", &Decision::nodes, "Nodes of the graph / tree at the end of the search.")
      .def_readonly("trajectories", &Decision::trajectories, "Trajectories sampled from the root.")
      .def_readonly("seconds", &Decision::seconds, "Wall time of the decision.")
      .def_readonly("node_limit_reached", &Decision::node_limit_reached, "The search stopped at max_nodes.")
      .def_property_readonly(
          "stop_reason", [](const Decision& d) { return std::string(to_string(d.stop_reason)); },
          "What ended the search: 'budget', 'max_seconds', 'idle', 'node_limit', 'interrupted' or 'terminal_root'.")
      .def_readonly("actions", &Decision::actions, "ActionStatistics of every root action, in the model's order.")
      .def_readonly("diagnostics", &Decision::diagnostics, "DecisionDiagnostics of the search.")
      .def("to_dict", [](const Decision& d) { return from_json(to_json(d)); },
           "The decision as a dict: the object `aags plan --json` prints (decision_json.hpp).")
      .def("__repr__", &decision_repr);
}

void bind_planners(py::module_& m) {
  bind_decision(m);

  py::class_<PlannerHandle>(m, "Planner", "Base class of aags.AAGS, aags.GBOP and aags.UCT.")
      .def("plan", &PlannerHandle::plan, py::arg("state"),
           "One decision from `state`: a Decision (.action, .samples, .nodes, .trajectories, .seconds, .actions, "
           ".diagnostics).")
      .def("run_episode", &PlannerHandle::run_episode, py::arg("seed") = 0, py::arg("max_steps") = py::none(),
           R"doc(A whole episode on the planner's built-in environment, one plan() per step.

The environment's transitions are drawn from aags.Rng(seed); the episode lasts the
environment's time_limit (or max_steps) steps or until a terminal state. Returns a dict: the
episode metrics (total_reward, steps, reef_steps, initial_distance, final_distance,
min_distance, first_step_at_goal, terminal) plus seed, actions, rewards and positions.)doc")
      .def("reset", &PlannerHandle::reset, "Back to the freshly constructed planner.")
      .def("last_graph", &PlannerHandle::last_graph,
           R"doc(The decision graph of the last plan(state) as a dict (schema_version 1, docs/INSPECT.md).

Every node (id, depth, state summary, L, U, visits, terminal) and edge (action, count N,
known, Q-, Q+, value, successors with counts and mean rewards, and for AAGS the focal sets
and masses of its belief function with the frame mass). States of a Python simulator are
summarised by repr() (at most 500 bytes), those of the built-in environments by their pose.
json.dump it to a file and run `aags inspect FILE.json --html OUT.html` to browse it.
Raises ValueError before the first plan() and after reset() or run_episode().)doc")
      .def_property_readonly("config", &PlannerHandle::config, "The full configuration, as a dict of JSON keys.")
      .def_property_readonly("model", &PlannerHandle::model);

  bind_planner<AagsHandle>(
      m, "AAGS", PlannerKind::kAags,
      planner_doc("AAGS(model, config=None, **parameters): the Ambiguity Attitude Graph Search (paper Alg. 2; "
                  "docs/ALGORITHMS.md §6).\n\nA graph search whose bounds come from Dempster-Shafer belief functions of the "
                  "sampled outcome counts; actions are ranked by the α-Hurwicz criterion H = (1-α)Q⁻ + αQ⁺.", "aags"));
  bind_planner<UctHandle>(
      m, "UCT", PlannerKind::kUct,
      planner_doc("UCT(model, config=None, **parameters): Upper Confidence bounds applied to Trees (Kocsis & "
                  "Szepesvári 2006; docs/ALGORITHMS.md §7), the ambiguity-neutral baseline.", "uct"));
  bind_planner<GbopHandle>(
      m, "GBOP", PlannerKind::kGbop,
      planner_doc("GBOP(model, config=None, **parameters): Monte-Carlo Graph Search, stochastic GBOP (Leurent & "
                  "Maillard 2020; docs/ALGORITHMS.md §7): KL-ball confidence regions on the search graph, recommendation "
                  "argmax Q⁻.", "gbop"));
}

}  // namespace aags::python
