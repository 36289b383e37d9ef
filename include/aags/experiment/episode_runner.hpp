#pragma once
// The episode runner: the one episode loop of the project (`aags run`, `aags experiment`,
// Python's Planner.run_episode and run_experiment all use it; docs/ALGORITHMS.md §8 for the
// episode metrics):
//
//   s_0 = env.initial_state();  for t = 0 .. steps-1 (default env.time_limit()):
//     d_t = planner.plan(s_t);  (s_{t+1}, r_t, terminal) = env.step(s_t, d_t.action, env_rng);
//     stop after a terminal transition.
//
// One planner object serves the whole episode (its own seeding contract decides what a
// decision draws). The metrics come from EpisodeTracker (aags/env/episode.hpp), the one home
// of the study's metrics; the loop adds the per-decision statistics (wall time, samples),
// the start pose and goal, and on request a per-step trace for plots (the paper's Fig. 1
// paths and Fig. 3 episode), described by the environment's optional members of
// aags/env/describe.hpp.

#include <cstdint>
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "aags/env/describe.hpp"
#include "aags/env/episode.hpp"
#include "aags/env/factory.hpp"
#include "aags/planners/decision.hpp"
#include "aags/planners/decision_json.hpp"
#include "aags/rng.hpp"

namespace aags::experiment {

struct EpisodeOptions {
  int steps = -1;             // negative: the environment's time_limit()
  bool record_trace = false;  // fill EpisodeResult::trace
  // With record_trace: also every step's decision, to_json(Decision)
  // (aags/planners/decision_json.hpp), in the trace's "decisions".
  bool record_decisions = false;
};

// The per-decision numbers of DecisionDiagnostics (decision.hpp) that an episode averages,
// and two about the chosen action: its root count N(s_0, a_chosen) and (AAGS) its frame
// mass. NaN where the planner has no such quantity.
struct DiagnosticsRow {
  double max_depth = 0.0;
  double vacuous_fraction = DecisionDiagnostics::kAbsent;
  double known_edges = 0.0;
  double h_margin = DecisionDiagnostics::kAbsent;
  double chosen_root_count = DecisionDiagnostics::kAbsent;
  double chosen_frame_mass = DecisionDiagnostics::kAbsent;
  double interval_width = DecisionDiagnostics::kAbsent;
};
DiagnosticsRow diagnostics_row(const Decision& decision);

struct EpisodeResult {
  EpisodeMetrics metrics;
  std::vector<double> decision_seconds;         // wall time of each decision, in order
  std::vector<std::uint64_t> decision_samples;  // generative-model calls of each decision
  std::vector<DiagnosticsRow> decision_diagnostics;  // of each decision
  nlohmann::json start;  // describe_pose(s_0): [x, y], for sailing [x, y, heading]
  nlohmann::json goal;   // [x, y]; null for a model without positions
  // With record_trace: describe_world(env) plus {"goal", "states": [describe_state(s_0), ...,
  // describe_state(s_T)], "actions": [a_0, ...], "rewards": [r_0, ...]} and, with
  // record_decisions, "decisions": [to_json(d_0), ...] (d_t made in states[t]). Otherwise null.
  nlohmann::json trace;
};

// The per-decision statistics of an episode, the one schema of study records and of
// `aags run --json`: {"decisions": n, "decision_seconds": {"median", "mean", "max"},
// "samples": {"total", "per_decision_mean", "per_decision_max"}} (zeros when n = 0),
// "diagnostics": {"max_depth", "vacuous_fraction", "interval_width", "known_edges", "h_margin",
// "chosen_root_count", "chosen_frame_mass"}: each the mean over the decisions that have it
// (DiagnosticsRow not NaN), null when none has.
nlohmann::json decision_statistics_json(const EpisodeResult& result);

// Does nothing with a step: the default observer of run_episode.
struct IgnoreSteps {
  template <class State>
  void operator()(const Decision&, const Transition<State>&) const noexcept {}
};

namespace detail {

// The trace of EpisodeResult::trace, one step at a time.
template <EpisodicModel E>
class TraceRecorder {
 public:
  TraceRecorder(const E& env, const typename E::State& start, bool record_decisions)
      : env_(env), record_decisions_(record_decisions) {
    states_.push_back(describe_state(env, start));
  }
  void record(const Decision& decision, const Transition<typename E::State>& transition) {
    if (record_decisions_) decisions_.push_back(nlohmann::json(to_json(decision)));
    actions_.push_back(decision.action);
    rewards_.push_back(transition.reward);
    states_.push_back(describe_state(env_, transition.next));
  }
  nlohmann::json finish(const nlohmann::json& goal) && {
    nlohmann::json trace = describe_world(env_);
    trace["goal"] = goal;
    trace["states"] = std::move(states_);
    trace["actions"] = std::move(actions_);
    trace["rewards"] = std::move(rewards_);
    if (record_decisions_) trace["decisions"] = std::move(decisions_);
    return trace;
  }

 private:
  const E& env_;
  bool record_decisions_;
  nlohmann::json decisions_ = nlohmann::json::array();
  nlohmann::json states_ = nlohmann::json::array();
  nlohmann::json actions_ = nlohmann::json::array();
  nlohmann::json rewards_ = nlohmann::json::array();
};

}  // namespace detail

// One episode (the loop of the header comment) with `planner`, already built for `env`; the
// environment's randomness comes from `env_rng`. `on_step(decision, transition)` sees every
// step in order (Python collects its actions and positions so).
template <EpisodicModel E, class Planner, class OnStep = IgnoreSteps>
EpisodeResult run_episode(const E& env, Planner& planner, Rng& env_rng, const EpisodeOptions& options = {},
                          OnStep&& on_step = {}) {
  using State = typename E::State;
  const int steps = options.steps < 0 ? env.time_limit() : options.steps;
  State state = env.initial_state();
  EpisodeTracker<E> tracker(env, state);
  EpisodeResult result;
  result.start = describe_pose(env, state);
  if constexpr (Environment<E>) result.goal = {env.goal().x, env.goal().y};
  std::optional<detail::TraceRecorder<E>> trace;
  if (options.record_trace) trace.emplace(env, state, options.record_decisions);
  result.decision_seconds.reserve(static_cast<std::size_t>(steps));
  result.decision_samples.reserve(static_cast<std::size_t>(steps));
  result.decision_diagnostics.reserve(static_cast<std::size_t>(steps));
  for (int t = 0; t < steps; ++t) {
    const Decision decision = planner.plan(state);
    result.decision_seconds.push_back(decision.seconds);
    result.decision_samples.push_back(decision.samples);
    result.decision_diagnostics.push_back(diagnostics_row(decision));
    Transition<State> transition = env.step(state, decision.action, env_rng);
    tracker.record(transition);
    if (trace) trace->record(decision, transition);
    on_step(decision, transition);
    if (transition.terminal) break;
    // Ctrl-C (aags/interrupt.hpp): the episode is broken off here; the caller, who asked
    // for interrupts, knows by interrupt_requested() that it is incomplete.
    if (decision.stop_reason == StopReason::interrupted) break;
    state = std::move(transition.next);
  }
  result.metrics = tracker.metrics();
  if (trace) result.trace = std::move(*trace).finish(result.goal);
  return result;
}

// One episode of the planner `planner` ("aags", "gbop", "uct"; aags/planners/
// planner_registry.hpp) built from its JSON config (checked by its from_json; "seed"
// included) for the concrete environment held by `env`; the environment's randomness
// comes from Rng(env_step_seed).
EpisodeResult run_episode_by_name(const AnyEnvironment& env, std::string_view planner, const nlohmann::json& config,
                                  std::uint64_t env_step_seed, const EpisodeOptions& options = {});

}  // namespace aags::experiment
