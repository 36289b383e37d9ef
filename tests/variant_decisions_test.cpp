// A measurement, not a check (disabled; run with --gtest_also_run_disabled_tests): on 60
// seeded sailing start states (the paper's 40x40 setting) away from the goal, how often the
// first decision of AAGS takes the root action with the best immediate reward, per α and
// variant (docs/BENCHMARKS.md, "AAGS search variants on sailing"). Sailing's reward is a function of the state
// and the action (the departure cell's wind before it changes), so each action's immediate
// reward is one step of the model.
#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <vector>

#include "aags/env/sailing.hpp"
#include "aags/planners/aags.hpp"
#include "aags/rng.hpp"

namespace aags {
namespace {

TEST(VariantDecisions, DISABLED_BestImmediateRewardShare) {
  std::vector<SailingConfig> starts;
  for (std::uint64_t seed = 0; starts.size() < 60; ++seed) {
    SailingConfig c;
    c.seed = seed;
    const Sailing env(c);
    if (euclidean_distance(env.position(env.initial_state()), env.goal()) > c.rewards.goal_radius) starts.push_back(c);
  }
  const std::vector<const char*> variants = {
      "{}", R"({"node_bound": "sampled"})", R"({"node_bound": "max"})", R"({"recommend": "conditioned"})",
      R"({"node_bound": "sampled", "recommend": "conditioned"})", R"({"node_bound": "max", "recommend": "conditioned"})",
      R"({"profile": "released"})", R"({"profile": "released", "recommend": "conditioned"})"};
  for (const char* variant : variants) {
    for (double alpha : {0.0, 0.5}) {
      int best = 0;
      for (std::size_t i = 0; i < starts.size(); ++i) {
        const Sailing env(starts[i]);
        const auto& s0 = env.initial_state();
        std::vector<double> reward;
        for (Action a : env.actions(s0)) {
          Rng rng(i);
          reward.push_back(env.step(s0, a, rng).reward);
        }
        AagsConfig base;
        base.alpha = alpha;
        base.seed = i;
        AagsPlanner planner(env, AagsConfig::parameters().from_json(nlohmann::json::parse(variant), base));
        const Decision d = planner.plan(s0);
        const auto actions = env.actions(s0);
        double chosen = 0.0, top = -INFINITY;
        for (std::size_t a = 0; a < actions.size(); ++a) {
          top = std::max(top, reward[a]);
          if (actions[a] == d.action) chosen = reward[a];
        }
        best += chosen == top ? 1 : 0;
      }
      std::printf("%-60s alpha %.1f  best immediate reward %2d / %zu\n", variant, alpha, best, starts.size());
      std::fflush(stdout);
    }
  }
}

}  // namespace
}  // namespace aags
