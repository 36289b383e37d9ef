// Planners on the built-in environments (aags.Sailing, aags.GridWorld, aags.GridTunnel, the
// textbook environments of aags.FiniteMdp):
// the planner template is instantiated with the concrete C++ environment, so nothing of
// Python is on the hot path, and the GIL is released while planning. Ctrl-C raises
// KeyboardInterrupt in the caller after the current trajectory (interrupt.hpp).
#include <atomic>
#include <optional>
#include <vector>

#include <pybind11/stl.h>

#include "aags/env/episode.hpp"
#include "aags/env/finite_mdp.hpp"
#include "aags/env/grid_world.hpp"
#include "aags/env/sailing.hpp"
#include "aags/error.hpp"
#include "aags/experiment/episode_runner.hpp"
#include "aags/inspect.hpp"
#include "graph.hpp"
#include "interrupt.hpp"
#include "aags/experiment/runner.hpp"
#include "aags/experiment/study.hpp"
#include "planners.hpp"

namespace aags::python {
namespace {

template <class State>
State state_from(py::handle state) {
  if constexpr (std::is_same_v<State, FiniteState>) {  // an int (bindings.hpp)
    if (!py::isinstance<py::int_>(state) || py::isinstance<py::bool_>(state)) {
      throw py::type_error("plan(state): expected a state of the planner's environment (an int), got " +
                           py::repr(state).cast<std::string>());
    }
    return state.cast<FiniteState>();
  } else {
  if constexpr (std::is_same_v<State, GridState>) {
    if (!py::isinstance<GridState>(state) && py::isinstance<py::tuple>(state) && py::len(state) == 2) {
      return GridState{py::cast<int>(state[py::int_(0)]), py::cast<int>(state[py::int_(1)])};
    }
  }
  if (!py::isinstance<State>(state)) {
    throw py::type_error("plan(state): expected a state of the planner's environment (" +
                         py::str(py::type::of<State>().attr("__name__")).cast<std::string>() + "), got " +
                         py::repr(state).cast<std::string>());
  }
  return state.cast<const State&>();
  }
}

template <class Config, class Env>
class EnvironmentPlanner final : public AnyPlanner {
 public:
  using Planner = typename PlannerOf<Config, Env>::type;
  using State = typename Env::State;

  // The environment is owned by its Python object, which the Python planner keeps alive.
  EnvironmentPlanner(const Env& env, Config config) : env_(env), config_(std::move(config)) {
    planner_.emplace(env_, config_);
  }

  Decision plan(py::handle state) override {
    const State s = state_from<State>(state);
    if constexpr (std::is_same_v<Env, Sailing> || std::is_same_v<Env, FiniteMdp>) check_state(env_, s);
    InterruptibleCall interruptible;
    {
      py::gil_scoped_release release;
      last_ = planner_->plan(s);
    }
    interruptible.finish();  // raises KeyboardInterrupt after Ctrl-C
    return *last_;
  }

  void reset() override {
    last_.reset();
    planner_.emplace(env_, config_);
  }

  nlohmann::ordered_json last_graph() const override {
    return last_graph_json(env_, *planner_, last_, position_summary(env_), environment_view());
  }

  nlohmann::json config() const override { return config_.to_json(); }

  // The library's episode loop (aags/experiment/episode_runner.hpp) with this planner
  // object, dynamics from Rng(seed); the observer collects what the dict returns.
  py::dict run_episode(std::uint64_t seed, std::optional<int> max_steps) override {
    if (max_steps && *max_steps < 0) throw_invalid("max_steps", *max_steps, "expected a whole number >= 0 (or None)");
    std::vector<Action> actions;
    std::vector<double> rewards;
    std::vector<Cell> positions{env_.position(env_.initial_state())};
    experiment::EpisodeResult episode;
    last_.reset();  // the episode's decisions are not kept
    InterruptibleCall interruptible;
    {
      py::gil_scoped_release release;
      Rng rng(seed);
      episode = experiment::run_episode(
          env_, *planner_, rng, {.steps = max_steps.value_or(-1)},
          [&](const Decision& decision, const Transition<State>& transition) {
            actions.push_back(decision.action);
            rewards.push_back(transition.reward);
            positions.push_back(env_.position(transition.next));
          });
    }
    interruptible.finish();  // raises KeyboardInterrupt after Ctrl-C (the episode was broken off)
    py::dict result = from_json(to_json(episode.metrics)).cast<py::dict>();
    result["seed"] = seed;
    result["actions"] = actions;
    result["rewards"] = rewards;
    py::list cells;
    for (Cell c : positions) cells.append(py::make_tuple(c.x, c.y));
    result["positions"] = cells;
    return result;
  }

 private:
  nlohmann::ordered_json environment_view() const {
    if constexpr (std::is_same_v<Env, Sailing> || std::is_same_v<Env, FiniteMdp>) {
      return inspect::environment_view(env_);
    } else {
      return inspect::environment_view(env_, "grid_world");  // the tunnel is a grid world with a trap
    }
  }

  const Env& env_;
  Config config_;
  std::optional<Planner> planner_;
  std::optional<Decision> last_;  // of the last plan(), for last_graph()
};

}  // namespace

std::unique_ptr<AnyPlanner> make_environment_planner(PlannerKind kind, py::handle model, const nlohmann::json& json) {
  const bool is_sailing = py::isinstance<Sailing>(model);
  const bool is_grid = !is_sailing && py::isinstance<GridWorld>(model);
  const bool is_finite = !is_sailing && !is_grid && py::isinstance<FiniteMdp>(model);
  if (!is_sailing && !is_grid && !is_finite) return nullptr;
  return visit_config(kind, json, [&](auto config) -> std::unique_ptr<AnyPlanner> {
    using Config = decltype(config);
    if (is_sailing) return std::make_unique<EnvironmentPlanner<Config, Sailing>>(model.cast<const Sailing&>(), config);
    if (is_finite) return std::make_unique<EnvironmentPlanner<Config, FiniteMdp>>(model.cast<const FiniteMdp&>(), config);
    return std::make_unique<EnvironmentPlanner<Config, GridWorld>>(model.cast<const GridWorld&>(), config);
  });
}

void bind_experiment(py::module_& m) {
  m.def(
      "run_experiment",
      [](py::handle config, const std::string& out_dir, int threads, bool resume, std::optional<std::string> shard,
         bool record_episodes, bool progress) {
        const experiment::StudyConfig study = experiment::StudyConfig::from_json(to_json(config, "config"));
        experiment::RunOptions options;
        options.out_dir = out_dir;
        options.threads = threads;
        options.resume = resume;
        if (shard) std::tie(options.shard_index, options.shard_count) = experiment::parse_shard(*shard);
        options.record_episodes = record_episodes;
        options.progress = progress;
        experiment::RunSummary summary;
        std::atomic<bool> stop{false};
        options.stop = &stop;
        InterruptibleCall interruptible(&stop);  // Ctrl-C: the jobs in flight are written, then KeyboardInterrupt
        {
          py::gil_scoped_release release;
          summary = experiment::run_study(study, options);
        }
        interruptible.finish();
        py::list records;
        for (const nlohmann::json& record : experiment::read_trials(options.out_dir)) records.append(from_json(record));
        py::dict result;
        result["jobs_total"] = summary.jobs_total;
        result["jobs_skipped"] = summary.jobs_skipped;
        result["jobs_run"] = summary.jobs_run;
        result["seconds"] = summary.seconds;
        result["records"] = records;
        return result;
      },
      py::arg("config"), py::arg("out_dir"), py::arg("threads") = 0, py::arg("resume") = false,
      py::arg("shard") = py::none(), py::arg("record_episodes") = false, py::arg("progress") = false,
      R"doc(Runs a study, as `aags experiment CONFIG.json --out OUT_DIR` does (docs/EXPERIMENTS.md).

config: the study config as a dict (the JSON of configs/*.json); out_dir: where config.json
and trials.jsonl (one record per finished (trial, planner)) are written; threads (0: all
cores), resume, shard ("I/N"), record_episodes as on the command line. The GIL is released
while the study runs; Ctrl-C lets the jobs in flight finish and be written, then raises
KeyboardInterrupt (resume=True runs the rest). Returns {"jobs_total", "jobs_skipped", "jobs_run", "seconds",
"records"}, records being every line of trials.jsonl as a dict. A bad config or option
raises ValueError (aags.InvalidArgument) naming the keyword; an output that cannot be
written (a full disk, a file size limit, permissions) raises OSError (aags.IoError).)doc");
}

}  // namespace aags::python
