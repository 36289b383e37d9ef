#pragma once
// Choosing a planner by name at run time (the CLI's `aags plan` / `aags run`) without making
// the planners virtual. A planner is named "aags" | "gbop" | "uct" and configured by a JSON
// object whose keys are its config's (AagsConfig, GbopConfig, UctConfig ::from_json: unknown
// keys, wrong types and out-of-range values throw InvalidArgument naming the key). The
// caller's function is instantiated once per (environment, planner) pair with the concrete
// types, so the planner's hot loop calls the environment's step() directly:
//
//   aags::visit_planner(env, "uct", {{"budget", 100}}, [&](const auto& e, auto& planner) {
//     aags::Decision d = planner.plan(e.initial_state());
//   });
//
// Episodes: run_planned_episode() runs the closed loop
//   s_0 = env.initial_state();  for t < steps (default env.time_limit()):  a_t = plan(s_t).action;
//   (s_{t+1}, r_t, terminal) = env.step(s_t, a_t, env_rng);  stop after a terminal transition
// with one planner object for the whole episode, and returns the environment's episode
// metrics (EpisodeTracker, aags/env/episode.hpp) with the per-decision planning statistics.

#include <cstdint>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "aags/env/episode.hpp"
#include "aags/env/factory.hpp"
#include "aags/error.hpp"
#include "aags/model.hpp"
#include "aags/planners/aags.hpp"
#include "aags/planners/decision.hpp"
#include "aags/planners/gbop.hpp"
#include "aags/planners/uct.hpp"
#include "aags/rng.hpp"

namespace aags {

// The names visit_planner accepts, in the order of the paper's comparison: "aags", "gbop", "uct".
std::vector<std::string_view> planner_names();

// Throws InvalidArgument("<field> = \"name\" is invalid: expected one of aags, gbop, uct
// (did you mean \"uct\"?)") unless `name` is one of planner_names(); `field` names the
// input it came from (a CLI flag, a config key).
void check_planner_name(std::string_view name, std::string_view field = "planner");

// The planner's config parsed and validated, back as JSON with every key (defaults filled in).
nlohmann::json resolved_planner_config(std::string_view name, const nlohmann::json& config);

// Calls fn(planner) with a concrete planner for `model`, built from the JSON config. The
// model must outlive the call. Throws InvalidArgument for an unknown name or a bad config.
template <GenerativeModel M, class Fn>
decltype(auto) with_planner(const M& model, std::string_view name, const nlohmann::json& config, Fn&& fn) {
  check_planner_name(name);
  if (name == "aags") {
    AagsPlanner<M> planner(model, AagsConfig::from_json(config));
    return std::forward<Fn>(fn)(planner);
  }
  if (name == "gbop") {
    GbopPlanner<M> planner(model, GbopConfig::from_json(config));
    return std::forward<Fn>(fn)(planner);
  }
  UctPlanner<M> planner(model, UctConfig::from_json(config));
  return std::forward<Fn>(fn)(planner);
}

// Calls fn(environment, planner) with the concrete environment held by `env` and a
// concrete planner for it.
template <class Fn>
decltype(auto) visit_planner(const AnyEnvironment& env, std::string_view name, const nlohmann::json& config,
                             Fn&& fn) {
  return std::visit(
      [&](const auto& concrete) -> decltype(auto) {
        return with_planner(concrete, name, config, [&](auto& planner) -> decltype(auto) { return fn(concrete, planner); });
      },
      env);
}

// {"action", "samples", "nodes", "trajectories", "seconds", "node_limit_reached",
//  "actions": [{"action", "lower", "upper", "value", "count"}, ...]} (issue 4), keys in
// that order.
nlohmann::ordered_json to_json(const Decision& decision);

// One decision of the named planner from the environment's start state.
Decision plan_from_start(const AnyEnvironment& env, std::string_view planner, const nlohmann::json& config);

struct PlannedEpisode {
  EpisodeMetrics metrics;
  std::vector<double> decision_seconds;         // wall time of each decision, in order
  std::vector<std::uint64_t> decision_samples;  // generative-model calls of each decision
};

// Summary of the planning statistics of an episode: {"decisions", "seconds_per_decision":
// {"mean", "median", "max"}, "samples_per_decision": {"mean", "max"}} (zeros when no decision).
nlohmann::ordered_json planning_summary(const PlannedEpisode& episode);

// Does nothing with a step: the default observer of run_planned_episode.
struct IgnoreSteps {
  template <class State>
  void operator()(const Decision&, const Transition<State>&) const noexcept {}
};

// One episode (closed loop of the header comment) with `planner`, already built for `env`;
// the environment's randomness comes from `env_rng`. It lasts `steps` steps (negative: the
// environment's time_limit()) or until a terminal transition. `on_step(decision,
// transition)` sees every step in order (the experiment runner records its traces so).
// This is the one episode loop of the project: `aags run` and `aags experiment` both use it.
template <Environment E, class Planner, class OnStep = IgnoreSteps>
PlannedEpisode run_planned_episode(const E& env, Planner& planner, Rng& env_rng, int steps = -1,
                                   OnStep&& on_step = {}) {
  using State = typename E::State;
  if (steps < 0) steps = env.time_limit();
  State state = env.initial_state();
  EpisodeTracker<E> tracker(env, state);
  PlannedEpisode episode;
  episode.decision_seconds.reserve(static_cast<std::size_t>(steps));
  episode.decision_samples.reserve(static_cast<std::size_t>(steps));
  for (int t = 0; t < steps; ++t) {
    const Decision decision = planner.plan(state);
    episode.decision_seconds.push_back(decision.seconds);
    episode.decision_samples.push_back(decision.samples);
    Transition<State> transition = env.step(state, decision.action, env_rng);
    tracker.record(transition);
    on_step(decision, transition);
    if (transition.terminal) break;
    state = std::move(transition.next);
  }
  episode.metrics = tracker.metrics();
  return episode;
}

// One episode of the named planner on `env`, dynamics drawn from Rng(env_step_seed).
PlannedEpisode run_planned_episode(const AnyEnvironment& env, std::string_view planner, const nlohmann::json& config,
                                   std::uint64_t env_step_seed);

}  // namespace aags
