// Runs the user's CliffWalk (cliff_walk.hpp) with each of the three planners, AAGS, GBOP
// and UCT, which need nothing but the GenerativeModel interface, and with uniformly random
// actions for comparison. Every episode is the library's episode loop
// (aags::experiment::run_episode, aags/experiment/episode_runner.hpp) on the same dynamics
// stream; it takes any object with plan(state) -> aags::Decision, the random policy too.
// Prints one JSON line per policy: its name and the episode metrics.
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

#include "aags/experiment/episode_runner.hpp"
#include "aags/planners/aags.hpp"
#include "aags/planners/gbop.hpp"
#include "aags/planners/uct.hpp"
#include "cliff_walk.hpp"

namespace {

// Left or right with equal odds, from its own generator.
struct RandomPolicy {
  aags::Rng rng;
  aags::Decision plan(const example::CliffWalk::State&) {
    aags::Decision decision;
    decision.action = rng.bernoulli(0.5) ? +1 : -1;
    return decision;
  }
};

// One episode of `policy`; the walker's slips are drawn from the same stream for every policy.
template <class Policy>
void print_episode(const std::string& name, const example::CliffWalk& env, Policy& policy) {
  aags::Rng dynamics(aags::derive_seed(1, {0}));
  const aags::experiment::EpisodeResult episode = aags::experiment::run_episode(env, policy, dynamics);
  std::cout << nlohmann::json{{"policy", name}, {"metrics", aags::to_json(episode.metrics)}}.dump() << '\n';
}

}  // namespace

int main() {
  const example::CliffWalk env{.length = 12, .slip = 0.2};

  RandomPolicy random{aags::Rng(aags::derive_seed(1, {1}))};
  print_episode("random", env, random);

  // The paper's defaults, with a budget and depth that suit a 12-cell corridor.
  aags::AagsConfig aags_config;
  aags_config.budget = 200;
  aags_config.horizon = 20;
  aags_config.seed = 7;
  aags::AagsPlanner<example::CliffWalk> aags_planner(env, aags_config);
  print_episode("aags", env, aags_planner);

  aags::GbopConfig gbop_config;
  gbop_config.budget = 200;
  gbop_config.horizon = 20;
  gbop_config.seed = 7;
  aags::GbopPlanner<example::CliffWalk> gbop_planner(env, gbop_config);
  print_episode("gbop", env, gbop_planner);

  aags::UctConfig uct_config;
  uct_config.budget = 200;
  uct_config.horizon = 20;
  uct_config.rollout = 10;
  uct_config.seed = 7;
  aags::UctPlanner<example::CliffWalk> uct_planner(env, uct_config);
  print_episode("uct", env, uct_planner);
  return 0;
}
