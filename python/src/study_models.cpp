// A user's Python model in a study: the provider of "env": "python:MODULE:FACTORY"
// (include/aags/experiment/external_model.hpp; docs/PYTHON.md, "Studies of your model").
//
// The factory is MODULE's attribute FACTORY (a dotted path allowed), called as
// FACTORY(**env_config); it returns a model of the protocol of py_model.hpp, or a Gymnasium
// environment with a finite reward_range, which is wrapped in aags.GymModel. Each job calls
// the factory anew, so a model that keeps state between episodes cannot make a record depend
// on the jobs a worker ran before it. The trial's start is the config's "start" (JSON arrays
// as tuples, to be hashable) or model.initial_state(rng) with rng = aags.Rng(trial seed); the
// transitions draw from aags.Rng(env step seed) (study.hpp's seeds); the episode lasts
// "steps" steps, default model.time_limit. The optional hook
//   model.episode_metrics(states, actions, rewards, terminal) -> {name: number, bool or None}
// (states s_0 .. s_T, actions and rewards of the T steps) adds the record's "model_metrics".
//
// The GIL: the study runs with it released; each call here takes it. The runner forks
// worker processes for --threads N > 1 (needs_processes), with Python's fork hooks.
#include <optional>
#include <string>
#include <vector>

#include "aags/error.hpp"
#include "aags/experiment/episode_runner.hpp"
#include "aags/experiment/external_model.hpp"
#include "aags/experiment/runner.hpp"
#include "aags/experiment/study.hpp"
#include "aags/planners/decision_json.hpp"
#include "aags/planners/planner_registry.hpp"
#include "bindings.hpp"
#include "py_model.hpp"
#include "py_state.hpp"

namespace aags::python {
namespace {

using nlohmann::json;

// "TypeError: message" of the exception being handled, on one line.
std::string one_line(const py::error_already_set& error) {
  std::string text = py::str(error.type().attr("__name__")).cast<std::string>();
  const std::string message = py::str(error.value()).cast<std::string>();
  if (!message.empty()) text += ": " + message;
  for (char& c : text) c = (c == '\n' || c == '\r') ? ' ' : c;
  return text;
}

std::string traceback_of(const py::error_already_set& error) {
  const py::object lines =
      py::module_::import("traceback").attr("format_exception")(error.type(), error.value(), error.trace());
  return py::str("").attr("join")(lines).cast<std::string>();
}

struct ModelName {
  std::string module;
  std::string factory;
};

ModelName parse_name(const std::string& env) {
  const std::size_t second = env.find(':', 7);  // after "python:"
  if (second == std::string::npos || second == 7 || second + 1 == env.size() || env.find(':', second + 1) != std::string::npos) {
    throw_invalid("env", env, "expected python:MODULE:FACTORY, e.g. python:my_simulator:make_model");
  }
  return {env.substr(7, second - 7), env.substr(second + 1)};
}

// MODULE.FACTORY, imported; InvalidArgument naming env otherwise.
py::object find_factory(const std::string& env) {
  const ModelName name = parse_name(env);
  py::object object;
  try {
    object = py::module_::import("importlib").attr("import_module")(name.module);
  } catch (const py::error_already_set& error) {
    throw_invalid("env", env, "module " + name.module + " does not import: " + one_line(error));
  }
  std::string path = name.module;
  std::size_t begin = 0;
  while (begin <= name.factory.size()) {
    const std::size_t dot = std::min(name.factory.find('.', begin), name.factory.size());
    const std::string part = name.factory.substr(begin, dot - begin);
    if (part.empty() || !py::hasattr(object, part.c_str())) {
      const std::string where = py::hasattr(object, "__file__") ? " (" + py::str(object.attr("__file__")).cast<std::string>() + ")" : "";
      throw_invalid("env", env, path + where + " has no attribute " + (part.empty() ? "''" : part));
    }
    object = object.attr(part.c_str());
    path += "." + part;
    begin = dot + 1;
  }
  if (!PyCallable_Check(object.ptr())) throw_invalid("env", env, path + " is not callable: " + repr_of(object));
  return object;
}

// Every key of env_config must be a keyword the factory takes (unless it takes **kwargs).
void check_keywords(const std::string& env, const py::object& factory, const json& env_config) {
  py::object signature;
  try {
    signature = py::module_::import("inspect").attr("signature")(factory);
  } catch (const py::error_already_set&) {
    return;  // no signature (a builtin): the call itself will tell
  }
  const py::object kinds = py::module_::import("inspect").attr("Parameter");
  std::vector<std::string> names;
  for (const auto& item : signature.attr("parameters").attr("values")()) {
    const py::object kind = item.attr("kind");
    if (kind.equal(kinds.attr("VAR_KEYWORD"))) return;
    if (kind.equal(kinds.attr("POSITIONAL_OR_KEYWORD")) || kind.equal(kinds.attr("KEYWORD_ONLY"))) {
      names.push_back(item.attr("name").cast<std::string>());
    }
  }
  for (const auto& [key, value] : env_config.items()) {
    if (std::find(names.begin(), names.end(), key) != names.end()) continue;
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
    const std::vector<std::string_view> views(names.begin(), names.end());
    throw_invalid("env_config." + key, value.dump(),
                  "the factory of " + env + " takes no such keyword; it takes: " + (list.empty() ? "(none)" : list) +
                      did_you_mean(key, views));
  }
}

// JSON -> a hashable Python value: arrays become tuples.
py::object hashable_from_json(const json& value) {
  if (value.is_array()) {
    py::tuple tuple(value.size());
    for (std::size_t i = 0; i < value.size(); ++i) tuple[i] = hashable_from_json(value[i]);
    return tuple;
  }
  return from_json(value);
}

// A state in records and traces: its JSON form when it has one, else {"repr": repr(state)}.
json state_json(py::handle state) {
  try {
    return to_json(state, "state");
  } catch (const py::builtin_exception&) {
  } catch (const py::error_already_set&) {
  } catch (const InvalidArgument&) {
  }
  return {{"repr", repr_of(state)}};
}

// The model the factory returns, as a simulator; a Gymnasium environment is wrapped.
py::object as_model(const std::string& env, py::object made) {
  const std::string missing = missing_members(made, {"actions", "step", "reward_bounds"});
  if (missing.empty()) return made;
  if (py::hasattr(made, "reset") && py::hasattr(made, "action_space") && py::hasattr(made, "step")) {
    py::object range = py::getattr(made, "reward_range", py::none());
    const py::object math = py::module_::import("math");
    const bool finite = !range.is_none() && py::len(range) == 2 && math.attr("isfinite")(range[py::int_(0)]).cast<bool>() &&
                        math.attr("isfinite")(range[py::int_(1)]).cast<bool>();
    if (!finite) {
      throw_invalid("env", env,
                    "the factory returned a Gymnasium environment without a finite reward_range " + repr_of(range) +
                        ": return aags.GymModel(env, reward_bounds=(R_min, R_max)) instead");
    }
    return py::module_::import("aags").attr("GymModel")(made, py::arg("reward_bounds") = range);
  }
  throw_invalid("env", env,
                "the factory returned " + repr_of(made).substr(0, 80) + ", not a model: it lacks " + missing +
                    " (docs/PYTHON.md: actions(state), step(state, action, rng), reward_bounds)");
}

// The episode of one job: the simulator with the trial's start and the study's steps.
class EpisodeModel {
 public:
  using State = PyState;
  EpisodeModel(const PyModel& model, PyState start, int steps) : model_(model), start_(std::move(start)), steps_(steps) {}
  PyActions actions(const State& state) const noexcept { return model_.actions(state); }
  Transition<State> step(const State& state, Action action, Rng& rng) const { return model_.step(state, action, rng); }
  RewardBounds reward_bounds() const noexcept { return model_.reward_bounds(); }
  std::optional<ValueBounds> value_bounds() const noexcept { return model_.value_bounds(); }
  std::optional<std::size_t> state_count() const noexcept { return model_.state_count(); }
  State initial_state() const { return start_; }
  int time_limit() const noexcept { return steps_; }
  json pose_json(const State& state) const { return python::state_json(state.value); }
  json state_json(const State& state) const { return python::state_json(state.value); }

 private:
  const PyModel& model_;
  PyState start_;
  int steps_;
};
static_assert(EpisodicModel<EpisodeModel>);

// model.episode_metrics(...) as the record's "model_metrics".
json model_metrics(const py::object& model, const py::list& states, const py::list& actions, const py::list& rewards,
                   bool terminal) {
  const py::object result = model.attr("episode_metrics")(states, actions, rewards, terminal);
  if (!py::isinstance<py::dict>(result)) {
    throw py::type_error("episode_metrics(states, actions, rewards, terminal) must return a dict {name: number}, got " +
                         repr_of(result).substr(0, 80));
  }
  json metrics = json::object();
  for (const auto& [key, value] : result.cast<py::dict>()) {
    const bool number = py::isinstance<py::int_>(value) || py::isinstance<py::float_>(value) || value.is_none();
    if (!py::isinstance<py::str>(key) || !number) {
      throw py::type_error("episode_metrics() must return {str: int, float, bool or None}, got the item " + repr_of(key) +
                           ": " + repr_of(value).substr(0, 60));
    }
    metrics[key.cast<std::string>()] = to_json(value, "episode_metrics");
  }
  return metrics;
}

class PythonModels final : public experiment::ExternalModels {
 public:
  std::optional<int> check(const experiment::StudyConfig& config) const override {
    const py::gil_scoped_acquire gil;
    const py::object factory = find_factory(config.env);
    check_keywords(config.env, factory, config.env_config);
    py::object model;
    try {
      model = as_model(config.env, call_factory(factory, config.env_config));
    } catch (const py::error_already_set& error) {
      throw_invalid("env", config.env, "its factory raised " + one_line(error));
    }
    try {
      PyModel checked(model);  // the members and reward_bounds
    } catch (const py::builtin_exception& error) {
      throw_invalid("env", config.env, error.what());
    } catch (const InvalidArgument& error) {
      throw_invalid("env", config.env, error.what());
    }
    if (config.start.is_null() && !PyCallable_Check(py::getattr(model, "initial_state", py::none()).ptr())) {
      throw_invalid("start", "(missing)", "required: the model of " + config.env + " has no initial_state(rng)");
    }
    if (!config.start.is_null()) {
      try {
        PyState::from(hashable_from_json(config.start));
      } catch (const py::error_already_set& error) {
        throw_invalid("start", config.start.dump(), "expected a hashable state: " + one_line(error));
      }
    }
    const py::object limit = py::getattr(model, "time_limit", py::none());
    if (limit.is_none()) return std::nullopt;
    const py::object value = PyCallable_Check(limit.ptr()) ? limit() : limit;
    if (!py::isinstance<py::int_>(value) || value.cast<long long>() < 1) {
      throw_invalid("env", config.env, "its model's time_limit must be an int >= 1, got " + repr_of(value));
    }
    return value.cast<int>();
  }

  json run_job(const experiment::StudyConfig& config, int trial, std::size_t entry_index, bool record_trace,
               json* trace_out, bool record_decisions) const override {
    const py::gil_scoped_acquire gil;
    const experiment::PlannerEntry& entry = config.entries.at(entry_index);
    const std::string where = "trial " + std::to_string(trial) + ", entry \"" + entry.label + "\"";
    try {
      return run_checked(config, trial, entry_index, record_trace, trace_out, record_decisions);
    } catch (py::error_already_set& error) {
      if (error.matches(PyExc_KeyboardInterrupt)) throw;
      throw ModelError(where + ": the model " + config.env + " raised " + one_line(error) + "\n" + traceback_of(error));
    } catch (const py::builtin_exception& error) {
      throw ModelError(where + ": the model " + config.env + ": " + error.what());
    } catch (const InvalidArgument& error) {
      throw ModelError(where + ": the model " + config.env + ": " + error.what());
    }
  }

  bool needs_processes() const override { return true; }

  void before_fork() const override {
    gil_ = PyGILState_Ensure();
    PyOS_BeforeFork();
  }
  void after_fork_in_parent() const override {
    PyOS_AfterFork_Parent();
    PyGILState_Release(gil_);
  }
  void after_fork_in_child() const override {
    PyOS_AfterFork_Child();
    PyGILState_Release(gil_);
  }
  void before_child_exit() const override {
    const py::gil_scoped_acquire gil;
    for (const char* stream : {"stdout", "stderr"}) {
      try {
        py::module_::import("sys").attr(stream).attr("flush")();
      } catch (const py::error_already_set&) {
      }
    }
  }

 private:
  static py::object call_factory(const py::object& factory, const json& env_config) {
    return factory(**from_json(env_config).cast<py::dict>());
  }

  json run_checked(const experiment::StudyConfig& config, int trial, std::size_t entry_index, bool record_trace,
                   json* trace_out, bool record_decisions) const {
    const experiment::PlannerEntry& entry = config.entries.at(entry_index);
    const experiment::TrialSeeds seeds = experiment::trial_seeds(config.master_seed, trial, entry.label);
    const json resolved = experiment::job_params(config, trial, entry_index);
    const py::object model = as_model(config.env, call_factory(find_factory(config.env), config.env_config));
    const PyModel simulator(model);
    const py::object start = config.start.is_null() ? model.attr("initial_state")(PyRng(seeds.trial))
                                                    : hashable_from_json(config.start);
    const EpisodeModel episodic(simulator, PyState::from(start), config.steps);
    const bool wants_metrics = py::hasattr(model, "episode_metrics");
    py::list states, actions, rewards;
    if (wants_metrics) states.append(start);
    bool terminal = false;
    json first_decision;
    const experiment::EpisodeOptions options{
        .steps = config.steps, .record_trace = record_trace, .record_decisions = record_decisions};
    experiment::EpisodeResult episode = with_named_planner(episodic, entry.planner, resolved, [&](auto& planner) {
      Rng env_rng(seeds.env_steps);
      return experiment::run_episode(episodic, planner, env_rng, options,
                                     [&](const Decision& decision, const Transition<PyState>& transition) {
                                       if (config.mode == experiment::StudyMode::decisions && first_decision.is_null()) {
                                         first_decision = json(to_json(decision));
                                       }
                                       terminal = transition.terminal;
                                       if (!wants_metrics) return;
                                       states.append(transition.next.value);
                                       actions.append(decision.action);
                                       rewards.append(transition.reward);
                                     });
    });
    json extra = json::object();
    if (wants_metrics) extra["model_metrics"] = model_metrics(model, states, actions, rewards, terminal);
    return experiment::job_record(config, trial, entry_index, resolved, config.env_config, episode, first_decision, extra,
                                  record_trace ? trace_out : nullptr);
  }

  mutable PyGILState_STATE gil_{};
};

}  // namespace

void register_study_models() {
  experiment::register_external_models("python", std::make_shared<PythonModels>());
}

}  // namespace aags::python
