#pragma once
// One episode of a planner on an environment (DESIGN §8 episode metrics; issue 5): the
// closed loop
//   s_0 = env.initial_state();  for t = 0 .. steps-1:
//     a_t = planner.plan(s_t).action;  (s_{t+1}, r_t, terminal) = env.step(s_t, a_t, env_rng)
//     stop after a terminal transition.
// The metrics come from EpisodeTracker (aags/env/episode.hpp), the one home of the
// study's metrics; this loop adds the decision statistics (wall time, samples) and, on
// request, a per-step trace for plots (the paper's Fig. 1 paths and Fig. 3 episode).
//
// run_planner_episode() is the by-name entry point (planner name + JSON params on an
// AnyEnvironment): the experiment runner uses it, and `aags run` can too.

#include <algorithm>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include <nlohmann/json.hpp>

#include "aags/env/episode.hpp"
#include "aags/env/factory.hpp"
#include "aags/env/sailing.hpp"
#include "aags/planners/decision.hpp"
#include "aags/planners/planner_factory.hpp"
#include "aags/rng.hpp"

namespace aags::experiment {

struct EpisodeOutcome {
  EpisodeMetrics metrics;
  nlohmann::json start;  // [x, y] or, for sailing, [x, y, heading]
  nlohmann::json goal;   // [x, y]
  std::vector<double> decision_seconds;  // one per decision
  std::vector<std::uint64_t> decision_samples;
  // With record_trace: {"env", "width", "height", "goal", "states": [{"x","y"[,"heading",
  // "wind"]}...] (s_0..s_T), "actions": [...], "rewards": [...][, "trap": [x, y]]}; wind is
  // W·H digits 0..7, cell index y·W + x. Otherwise null.
  nlohmann::json trace;
};

namespace detail {

template <class E>
nlohmann::json state_json(const E& env, const typename E::State& state) {
  const Cell p = env.position(state);
  nlohmann::json out = {{"x", p.x}, {"y", p.y}};
  if constexpr (std::is_same_v<E, Sailing>) {
    out["heading"] = state.heading();
    std::string wind(static_cast<std::size_t>(env.cells()), '0');
    for (int c = 0; c < env.cells(); ++c) wind[static_cast<std::size_t>(c)] = static_cast<char>('0' + state.wind(c));
    out["wind"] = std::move(wind);
  }
  return out;
}

}  // namespace detail

// The episode loop is the planner factory's run_planned_episode (the one loop of the
// project); this adds the start, the goal and, on request, the per-step trace.
template <Environment E, class Planner>
EpisodeOutcome run_episode(const E& env, Planner& planner, int steps, Rng& env_rng, bool record_trace) {
  using State = typename E::State;
  EpisodeOutcome outcome;
  const State& initial = env.initial_state();
  const Cell start = env.position(initial);
  outcome.start = {start.x, start.y};
  if constexpr (std::is_same_v<E, Sailing>) outcome.start.push_back(initial.heading());
  outcome.goal = {env.goal().x, env.goal().y};
  nlohmann::json states = nlohmann::json::array(), actions = nlohmann::json::array(), rewards = nlohmann::json::array();
  if (record_trace) states.push_back(detail::state_json(env, initial));
  PlannedEpisode episode = run_planned_episode(
      env, planner, env_rng, steps, [&](const Decision& decision, const Transition<State>& transition) {
        if (!record_trace) return;
        actions.push_back(decision.action);
        rewards.push_back(transition.reward);
        states.push_back(detail::state_json(env, transition.next));
      });
  outcome.metrics = episode.metrics;
  outcome.decision_seconds = std::move(episode.decision_seconds);
  outcome.decision_samples = std::move(episode.decision_samples);
  if (record_trace) {
    outcome.trace = {{"width", env.config().width}, {"height", env.config().height}, {"goal", outcome.goal},
                     {"states", std::move(states)}, {"actions", std::move(actions)}, {"rewards", std::move(rewards)}};
    if constexpr (requires { env.trap(); }) {
      if (const auto trap = env.trap()) outcome.trace["trap"] = {trap->x, trap->y};
    }
  }
  return outcome;
}

// Builds the planner `planner` ("uct", "gbop", "aags") from its JSON config `params`
// (checked by the planner's from_json; "seed" included) for the concrete environment held
// by `env`, and runs one episode of `steps` steps whose environment randomness comes from
// Rng(env_seed).
EpisodeOutcome run_planner_episode(const AnyEnvironment& env, const std::string& planner, const nlohmann::json& params,
                                   int steps, std::uint64_t env_seed, bool record_trace);

}  // namespace aags::experiment
