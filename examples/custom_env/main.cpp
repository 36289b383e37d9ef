// Runs the user's CliffWalk (cliff_walk.hpp) twice: with uniformly random actions and with
// the AAGS planner, which needs nothing but the GenerativeModel interface. Prints the
// episode metrics of both as JSON lines.
#include <iostream>

#include <nlohmann/json.hpp>

#include "aags/env/episode.hpp"
#include "aags/planners/aags.hpp"
#include "cliff_walk.hpp"

template <class ChooseAction>
aags::EpisodeMetrics run_episode(const example::CliffWalk& env, aags::Rng& rng, ChooseAction choose) {
  auto state = env.initial_state();
  aags::EpisodeTracker<example::CliffWalk> tracker(env, state);
  for (int t = 0; t < env.time_limit(); ++t) {
    const auto transition = env.step(state, choose(state), rng);
    tracker.record(transition);
    state = transition.next;
    if (transition.terminal) break;
  }
  return tracker.metrics();
}

int main() {
  const example::CliffWalk env{.length = 12, .slip = 0.2};

  aags::Rng random_rng(aags::derive_seed(1, {0}));
  aags::Rng choice_rng(aags::derive_seed(1, {1}));
  const auto random_metrics = run_episode(env, random_rng, [&](const auto&) {
    return choice_rng.bernoulli(0.5) ? aags::Action{+1} : aags::Action{-1};
  });

  aags::AagsConfig config;  // paper defaults; a small budget suffices for a 12-cell corridor
  config.budget = 200;
  config.horizon = 20;
  config.seed = 7;
  aags::AagsPlanner<example::CliffWalk> planner(env, config);
  aags::Rng planned_rng(aags::derive_seed(1, {0}));  // same dynamics stream as the random run
  const auto planned_metrics = run_episode(env, planned_rng, [&](const auto& s) { return planner.plan(s).action; });

  std::cout << nlohmann::json{{"policy", "random"}, {"metrics", aags::to_json(random_metrics)}}.dump() << '\n';
  std::cout << nlohmann::json{{"policy", "aags"}, {"metrics", aags::to_json(planned_metrics)}}.dump() << '\n';
  return 0;
}
