// The windy corridor (tests/test_models.hpp, WindyCorridor; docs/PLANNERS.md, "When AAGS or
// GBOP misbehave on your model"): 20 cells, "right" pushed back 20% of the time, −1 per step,
// +10 on the terminal goal. Whole episodes from cell 0 with fixed seeds.
//
// CorridorReport (disabled; run with --gtest_also_run_disabled_tests) prints the table of
// docs/BENCHMARKS.md "The windy corridor": goal reached per planner setting over a few seeds.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <utility>
#include <variant>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "aags/env/factory.hpp"
#include "aags/env/finite_mdp.hpp"
#include "aags/planners/aags.hpp"
#include "aags/planners/gbop.hpp"
#include "aags/planners/uct.hpp"
#include "aags/rng.hpp"
#include "test_models.hpp"

namespace aags {
namespace {

using testing::WindyCorridor;

struct Episode {
  bool reached = false;
  int steps = 0;
  double reward = 0.0;
  std::uint64_t samples = 0;  // model calls of the planner, all decisions
};

// One episode from cell 0, at most `max_steps` steps; the wind draws from Rng(seed).
template <class Planner>
Episode run_episode(Planner& planner, const WindyCorridor& model, std::uint64_t seed, int max_steps = 150) {
  Rng wind(seed);
  Episode e;
  int s = 0;
  while (e.steps < max_steps) {
    const Decision d = planner.plan(s);
    e.samples += d.samples;
    const Transition<int> t = model.step(s, d.action, wind);
    ++e.steps;
    e.reward += t.reward;
    s = t.next;
    if (t.terminal) {
      e.reached = true;
      break;
    }
  }
  return e;
}

// The paper's rules unless the variant names a profile.
AagsConfig aags_config(const char* variant, double alpha, std::uint64_t seed) {
  AagsConfig base = AagsConfig::from_json(nlohmann::json{{"profile", "paper"}});
  base.alpha = alpha;
  base.seed = seed;
  return AagsConfig::parameters().from_json(nlohmann::json::parse(variant), base);
}

int goals(const char* variant, double alpha, int episodes, const WindyCorridor& model = WindyCorridor()) {
  int reached = 0;
  for (int i = 0; i < episodes; ++i) {
    AagsPlanner planner(model, aags_config(variant, alpha, 100 + static_cast<std::uint64_t>(i)));
    reached += run_episode(planner, model, 1000 + static_cast<std::uint64_t>(i)).reached ? 1 : 0;
  }
  return reached;
}

// The paper's rules never reach the goal: both actions' Q⁻ are exactly V_min at the start
// (every step pays R_min), and "left" (a sure self-loop at the wall, k = 1) wins on Q⁺
// through its frame mass.
TEST(Corridor, PaperRulesNeverReachTheGoal) {
  for (double alpha : {0.0, 0.5, 1.0}) EXPECT_EQ(goals("{}", alpha, 4), 0) << "alpha " << alpha;
}

// Declared reward bounds [−2, 10] (R_min below the step cost): Q⁻ is no longer pinned at
// V_min, and robust AAGS walks to the goal with the paper's rules and with either node-bound
// variant. (Measured: 5 of 5 episodes, 33-34 steps on average, the optimum's expectation
// being about 19/0.6 ≈ 32; the assertion leaves one episode of slack.)
TEST(Corridor, LooseRewardBoundsLetRobustAagsReachTheGoal) {
  const WindyCorridor loose(20, 0.2, -2.0);
  for (const char* variant : {"{}", R"({"node_bound": "sampled"})", R"({"node_bound": "max"})"}) {
    EXPECT_GE(goals(variant, 0.0, 5, loose), 4) << variant;
  }
}

TEST(Corridor, UctReachesTheGoal) {
  const WindyCorridor model;
  for (std::uint64_t i = 0; i < 4; ++i) {
    UctConfig c;
    c.seed = 100 + i;
    UctPlanner planner(model, c);
    EXPECT_TRUE(run_episode(planner, model, 1000 + i).reached) << "episode " << i;
  }
}

// Prints goals reached / episodes, mean steps of the successful ones, mean model calls per
// decision, per setting (AAGS_CORRIDOR_SKIP=n skips the first n AAGS rows).
TEST(Corridor, DISABLED_Report) {
  const WindyCorridor model;
  const int episodes = 5;
  const auto print = [](const std::string& label, const std::vector<Episode>& runs) {
    int reached = 0, steps = 0;
    std::uint64_t samples = 0, decisions = 0;
    for (const Episode& e : runs) {
      reached += e.reached ? 1 : 0;
      steps += e.reached ? e.steps : 0;
      samples += e.samples;
      decisions += static_cast<std::uint64_t>(e.steps);
    }
    std::printf("%-70s goal %d/%zu  steps %5.1f  samples/decision %5.1f\n", label.c_str(), reached, runs.size(),
                reached ? static_cast<double>(steps) / reached : 0.0,
                static_cast<double>(samples) / static_cast<double>(decisions));
    std::fflush(stdout);
  };
  const WindyCorridor loose(20, 0.2, -2.0);  // R_min declared below the step cost
  const std::vector<std::pair<const WindyCorridor*, const char*>> settings = {
      {&model, "{}"},
      {&model, R"({"node_bound": "sampled"})"},
      {&model, R"({"node_bound": "max"})"},
      {&model, R"({"expand": "all_first"})"},
      {&model, R"({"recommend": "conditioned"})"},
      {&model, R"({"node_bound": "max", "recommend": "conditioned"})"},
      {&model, R"({"node_bound": "sampled", "recommend": "conditioned"})"},
      {&model, R"({"profile": "released"})"},
      {&model, R"({"profile": "released", "recommend": "conditioned"})"},
      {&model, R"({"max_idle_trajectories": 1000})"},
      {&model, R"({"node_bound": "max", "max_idle_trajectories": 1000})"},
      {&model, R"({"gamma": 0.99, "epsilon": 0.05, "budget": 2000})"},
      {&loose, "{}"},
      {&loose, R"({"node_bound": "sampled"})"},
      {&loose, R"({"node_bound": "max"})"},
      {&loose, R"({"recommend": "conditioned"})"},
      {&loose, R"({"node_bound": "sampled", "recommend": "conditioned"})"},
      {&loose, R"({"node_bound": "max", "recommend": "conditioned"})"},
      {&model, R"({"belief": "fixed_confidence"})"},
      {&loose, R"({"belief": "fixed_confidence"})"},
      {&model, R"({"value_bounds": [-20, 10]})"},
      {&model, R"({"profile": "consistent"})"},
      {&model, R"({"profile": "consistent", "value_bounds": [-20, 10]})"},
  };
  const char* skip = std::getenv("AAGS_CORRIDOR_SKIP");  // rows to skip (already printed)
  int row = 0;
  for (const auto& [m, variant] : settings) {
    for (double alpha : {0.0, 0.5, 1.0}) {
      if (skip != nullptr && row++ < std::atoi(skip)) continue;
      std::vector<Episode> runs;
      for (int i = 0; i < episodes; ++i) {
        AagsPlanner planner(*m, aags_config(variant, alpha, 100 + static_cast<std::uint64_t>(i)));
        runs.push_back(run_episode(planner, *m, 1000 + static_cast<std::uint64_t>(i)));
      }
      print(std::string(m == &loose ? "[R_min -2] " : "") + "AAGS " + variant + " alpha " +
                std::to_string(alpha).substr(0, 3),
            runs);
    }
  }
  for (const bool declared : {false, true}) {
    for (std::uint64_t budget : {500u, 2000u}) {
      std::vector<Episode> runs;
      for (int i = 0; i < episodes; ++i) {
        GbopConfig c;
        c.budget = budget;
        c.seed = 100 + static_cast<std::uint64_t>(i);
        if (declared) c.value_bounds = ValueBounds{-20.0, 10.0};
        GbopPlanner planner(model, c);
        runs.push_back(run_episode(planner, model, 1000 + static_cast<std::uint64_t>(i)));
      }
      print("GBOP budget " + std::to_string(budget) + (declared ? " value_bounds [-20, 10]" : ""), runs);
    }
  }
  std::vector<Episode> runs;
  for (int i = 0; i < episodes; ++i) {
    UctConfig c;
    c.seed = 100 + static_cast<std::uint64_t>(i);
    UctPlanner planner(model, c);
    runs.push_back(run_episode(planner, model, 1000 + static_cast<std::uint64_t>(i)));
  }
  print("UCT (c 8, rollout 25)", runs);
}

// The consistent profile (docs/ALGORITHMS.md §10) with the tight bounds [−1, 10] that pin the
// paper's Q⁻ at V_min: every α reaches the goal once the budget lets the search see it.
TEST(Corridor, ConsistentProfileWithTightBoundsReachesTheGoalAtEveryAlpha) {
  const WindyCorridor model(20, 0.2, -1.0);
  const std::vector<std::pair<double, std::uint64_t>> settings = {{0.0, 2000}, {0.5, 2000}, {1.0, 10000}};
  for (const auto& [alpha, budget] : settings) {
    for (std::uint64_t episode = 0; episode < 2; ++episode) {
      AagsConfig c = aags_config(R"({"profile": "consistent"})", alpha, 100 + episode);
      c.budget = budget;
      AagsPlanner<WindyCorridor> planner(model, c);
      const Episode e = run_episode(planner, model, 1000 + episode);
      EXPECT_TRUE(e.reached) << "alpha " << alpha << " episode " << episode;
      EXPECT_LE(e.steps, 100) << "alpha " << alpha << " episode " << episode;  // optimal: 24 on average
    }
  }
}

// The corridor's values lie in [−20, 10]: −1 per step is at worst −1/(1 − γ) = −20, and the
// goal's +10 comes once, at the end, so no return exceeds 10; R/(1 − γ) says [−20, 200].
// Declared (value_bounds, docs/ALGORITHMS.md §2), the frame mass is no longer valued at an
// upper bound twenty times any real value, and every attitude reaches the goal at the
// budget where the undeclared range reaches it at α = 0 only. (Measured, 6 episodes per α
// at budget 500: 6 6 6 6 5 goals for α = 0, .25, .5, .75, 1; without the declaration
// 6 1 0 0 0.)
TEST(Corridor, DeclaredValueBoundsReachTheGoalAtEveryAlphaAtBudget500) {
  const WindyCorridor model(20, 0.2, -1.0);
  for (double alpha : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    int reached = 0, undeclared = 0;
    for (std::uint64_t episode = 0; episode < 6; ++episode) {
      AagsConfig c = aags_config(R"({"profile": "consistent", "value_bounds": [-20, 10]})", alpha, 100 + episode);
      AagsPlanner<WindyCorridor> planner(model, c);
      reached += run_episode(planner, model, 1000 + episode).reached ? 1 : 0;
      c.value_bounds.reset();
      AagsPlanner<WindyCorridor> wide(model, c);
      undeclared += run_episode(wide, model, 1000 + episode).reached ? 1 : 0;
    }
    EXPECT_GE(reached, 5) << "alpha " << alpha;
    if (alpha >= 0.5) {
      EXPECT_EQ(undeclared, 0) << "alpha " << alpha;  // what the declaration changes
    }
  }
}

// The textbook corridor (aags::make_env("corridor"): the same 20 cells, reward bounds
// [−1, 10]) declares the 19 states an episode can be in, so the default profile's
// frame_value = states values an unseen outcome over them once its search has met them
// all (docs/ALGORITHMS.md §10, rule 4), instead of at V_max = 200 at every step: with the
// declared reward bounds alone, and no value_bounds, every α reaches the goal at budget
// 1 000, where frame_value = range reaches it less often at α ≥ 0.5. (Measured on these
// seeds, 4 episodes per α: 4 of 4 at every α under states; 4, 4, 1, 0, 0 under range for
// α = 0, .25, .5, .75, 1; the test runs 3 and 2 of them.
// With `aags run --env corridor --budget 1000 --episodes 6`: 6 of 6 at every α under states;
// 6, 0, 0, 0 of 6 at α = 0, .5, .75, 1 under range.)
TEST(Corridor, StatesFrameReachesTheGoalAtEveryAlphaWithTheRewardBoundsAlone) {
  const FiniteMdp model = std::get<FiniteMdp>(make_env("corridor", nlohmann::json::object()));
  ASSERT_EQ(model.state_count(), 19U);
  ASSERT_EQ(model.reward_bounds().min, -1.0);
  auto reached = [&](const AagsConfig& c, std::uint64_t episode) {
    AagsPlanner<FiniteMdp> planner(model, c);
    Rng wind(1000 + episode);
    FiniteState s = model.initial_state();
    for (int step = 0; step < 150; ++step) {
      const Transition<FiniteState> t = model.step(s, planner.plan(s).action, wind);
      if (t.terminal) return true;
      s = t.next;
    }
    return false;
  };
  for (double alpha : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    for (std::uint64_t episode = 0; episode < 3; ++episode) {
      AagsConfig c;  // the default profile
      c.alpha = alpha;
      c.budget = 1000;
      c.seed = 100 + episode;
      EXPECT_TRUE(reached(c, episode)) << "alpha " << alpha << " episode " << episode;
      // What the rule changes (the range rule's failures run all 150 steps: two episodes,
      // at the attitudes where it never reaches the goal).
      c.frame_value = "range";
      if (alpha >= 0.75 && episode < 2) {
        EXPECT_FALSE(reached(c, episode)) << "alpha " << alpha << " episode " << episode;
      }
    }
  }
}

}  // namespace
}  // namespace aags
