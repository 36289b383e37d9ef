// The textbook environments (aags/env/textbook.hpp) and their table (aags/env/finite_mdp.hpp):
// hand-computed table entries from the published definitions (Gymnasium's frozen_lake.py and
// cliffwalking.py, Sutton & Barto Example 4.3, Strehl & Littman 2008 Fig. 1, the windy
// corridor of docs/PLANNERS.md), invariants of every table, a χ² goodness-of-fit test that
// step() samples what transitions() lists, and the config errors.
#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <tuple>
#include <variant>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "aags/env/factory.hpp"
#include "aags/env/textbook.hpp"
#include "aags/error.hpp"
#include "aags/solve.hpp"

namespace aags {
namespace {

using ::testing::HasSubstr;
using nlohmann::json;

FiniteMdp env_of(const std::string& name, const json& config = json::object()) {
  return std::get<FiniteMdp>(make_env(name, config));
}

// One expected outcome of a hand-computed table entry.
struct Expected {
  double probability;
  int next;
  double reward;
  bool terminal;
};

// transitions(s, a) equals `expected` as a set (order free), probabilities to 1e-12.
void expect_entry(const FiniteMdp& env, int s, Action a, std::vector<Expected> expected) {
  const auto listed = env.transitions(FiniteState{s}, a);
  ASSERT_EQ(listed.size(), expected.size()) << env.name() << " (" << s << ", " << a << ")";
  for (const Expected& e : expected) {
    bool found = false;
    for (const auto& o : listed) {
      if (o.next.index == e.next && o.reward == e.reward && o.terminal == e.terminal) {
        EXPECT_NEAR(o.probability, e.probability, 1e-12) << env.name() << " (" << s << ", " << a << ") -> " << e.next;
        found = true;
      }
    }
    EXPECT_TRUE(found) << env.name() << " (" << s << ", " << a << ") lacks the outcome -> " << e.next << " reward "
                       << e.reward << " terminal " << e.terminal;
  }
}

// Every (s, a): probabilities in (0, 1] summing to 1, successors in range, rewards inside the
// declared bounds, outcomes distinct (merged), the Environment members consistent.
void expect_invariants(const FiniteMdp& env) {
  const RewardBounds bounds = env.reward_bounds();
  ASSERT_LE(bounds.min, bounds.max);
  ASSERT_GE(env.initial_state().index, 0);
  ASSERT_LT(env.initial_state().index, env.num_states());
  for (int s = 0; s < env.num_states(); ++s) {
    const auto actions = env.actions(FiniteState{s});
    ASSERT_FALSE(actions.empty()) << env.name() << " state " << s;
    for (std::size_t i = 0; i < actions.size(); ++i) {
      ASSERT_EQ(actions[i], static_cast<Action>(i));
      const auto listed = env.transitions(FiniteState{s}, actions[i]);
      double total = 0.0;
      for (std::size_t j = 0; j < listed.size(); ++j) {
        const auto& o = listed[j];
        EXPECT_GT(o.probability, 0.0);
        EXPECT_LE(o.probability, 1.0);
        EXPECT_GE(o.next.index, 0);
        EXPECT_LT(o.next.index, env.num_states());
        EXPECT_GE(o.reward, bounds.min);
        EXPECT_LE(o.reward, bounds.max);
        total += o.probability;
        for (std::size_t k = 0; k < j; ++k) {
          EXPECT_FALSE(listed[k].next == o.next && listed[k].reward == o.reward && listed[k].terminal == o.terminal)
              << env.name() << " (" << s << ", " << i << ") lists an outcome twice";
        }
      }
      EXPECT_NEAR(total, 1.0, 1e-12) << env.name() << " (" << s << ", " << i << ")";
    }
  }
}

// Upper 1e-4 quantiles of χ² with df = 1..6 degrees of freedom.
double chi2_critical(std::size_t df) {
  static const double kCritical[] = {15.137, 18.421, 21.108, 23.513, 25.745, 27.856};
  return kCritical[std::min<std::size_t>(df, 6) - 1];
}

// Pearson's χ² of `draws` sampled steps of (s, a) against `probabilities` (one per listed
// outcome of transitions(s, a), in its order); a sample that is none of the listed outcomes
// fails the test. Returns the statistic.
double chi2_of_steps(const FiniteMdp& env, int s, Action a, const std::vector<double>& probabilities, int draws,
                     std::uint64_t seed) {
  const auto listed = env.transitions(FiniteState{s}, a);
  std::vector<int> counts(listed.size(), 0);
  Rng rng(seed);
  for (int i = 0; i < draws; ++i) {
    const Transition<FiniteState> t = env.step(FiniteState{s}, a, rng);
    bool matched = false;
    for (std::size_t j = 0; j < listed.size(); ++j) {
      if (listed[j].next == t.next && listed[j].reward == t.reward && listed[j].terminal == t.terminal) {
        ++counts[j];
        matched = true;
        break;
      }
    }
    EXPECT_TRUE(matched) << env.name() << " (" << s << ", " << a << ") sampled an unlisted outcome -> " << t.next.index;
  }
  double chi2 = 0.0;
  for (std::size_t j = 0; j < listed.size(); ++j) {
    const double expected = draws * probabilities[j];
    chi2 += (counts[j] - expected) * (counts[j] - expected) / expected;
  }
  return chi2;
}

// step() follows transitions() for (s, a): χ² below the 1e-4 quantile at a fixed seed.
void expect_steps_follow_table(const FiniteMdp& env, int s, Action a, std::uint64_t seed) {
  const auto listed = env.transitions(FiniteState{s}, a);
  std::vector<double> p;
  for (const auto& o : listed) p.push_back(o.probability);
  if (listed.size() == 1) {  // a sure outcome: every sample is it
    chi2_of_steps(env, s, a, p, 1000, seed);
    return;
  }
  const double chi2 = chi2_of_steps(env, s, a, p, 40000, seed);
  EXPECT_LT(chi2, chi2_critical(listed.size() - 1)) << env.name() << " (" << s << ", " << a << ")";
}

// ---- The registry -----------------------------------------------------------------------

TEST(Textbook, RegisteredInMakeEnv) {
  const auto names = environment_names();
  for (std::string_view name : textbook_names()) {
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
    const AnyEnvironment env = make_env(name);
    ASSERT_TRUE(std::holds_alternative<FiniteMdp>(env)) << name;
    EXPECT_EQ(std::get<FiniteMdp>(env).name(), name);
    // The resolved config is the table's, every key, and builds the same environment.
    const FiniteMdp again = env_of(std::string(name), std::get<FiniteMdp>(env).to_json());
    EXPECT_EQ(again.num_states(), std::get<FiniteMdp>(env).num_states());
    EXPECT_EQ(again.to_json(), std::get<FiniteMdp>(env).to_json());
    // The CLI and the study pass a seed to every environment.
    EXPECT_NO_THROW(make_env(name, {{"seed", 7}})) << name;
  }
}

// ---- frozenlake: Gymnasium's FrozenLake-v1 ----------------------------------------------

TEST(FrozenLake, FourByFourSlipperyTable) {
  const FiniteMdp env = env_of("frozenlake");
  EXPECT_EQ(env.num_states(), 16);
  EXPECT_EQ(env.initial_state().index, 0);
  EXPECT_EQ(env.time_limit(), 100);  // Gymnasium's registration of FrozenLake-v1
  EXPECT_EQ(env.goal(), (Cell{3, 3}));
  EXPECT_EQ(env.position(FiniteState{6}), (Cell{2, 1}));  // state = row·4 + col, x = col, y = row
  EXPECT_EQ(env.reward_bounds().min, 0.0);
  EXPECT_EQ(env.reward_bounds().max, 1.0);
  // Corner (0, 0), left: up and left stay (merged, 2/3), down reaches (1, 0) = 4.
  expect_entry(env, 0, 0, {{2.0 / 3.0, 0, 0.0, false}, {1.0 / 3.0, 4, 0.0, false}});
  // Next to the hole (1, 1) = 5, from (0, 1), down: left to 0, down into the hole, right to 2.
  expect_entry(env, 1, 1, {{1.0 / 3.0, 0, 0.0, false}, {1.0 / 3.0, 5, 0.0, true}, {1.0 / 3.0, 2, 0.0, false}});
  // Beside the goal, (3, 2) = 14, right: down stays (bottom edge), right enters G (reward 1), up to 10.
  expect_entry(env, 14, 2, {{1.0 / 3.0, 14, 0.0, false}, {1.0 / 3.0, 15, 1.0, true}, {1.0 / 3.0, 10, 0.0, false}});
  // Above the goal, (2, 3) = 11 is a hole; from (2, 2) = 10, right: down to 14, right into the hole 11, up to 6.
  expect_entry(env, 10, 2, {{1.0 / 3.0, 14, 0.0, false}, {1.0 / 3.0, 11, 0.0, true}, {1.0 / 3.0, 6, 0.0, false}});
  // Holes and the goal: a terminal self-loop worth 0 (Gymnasium's P for G and H).
  for (int s : {5, 7, 11, 12, 15}) {
    for (Action a = 0; a < 4; ++a) expect_entry(env, s, a, {{1.0, s, 0.0, true}});
  }
  expect_invariants(env);
}

TEST(FrozenLake, NotSlipperyAndEightByEight) {
  const FiniteMdp still = env_of("frozenlake", {{"slippery", false}});
  expect_entry(still, 14, 2, {{1.0, 15, 1.0, true}});
  expect_entry(still, 0, 3, {{1.0, 0, 0.0, false}});  // up at the top edge stays
  expect_entry(still, 4, 1, {{1.0, 8, 0.0, false}});
  expect_invariants(still);

  const FiniteMdp big = env_of("frozenlake", {{"map", "8x8"}});
  EXPECT_EQ(big.num_states(), 64);
  EXPECT_EQ(big.time_limit(), 200);  // FrozenLake8x8-v1
  EXPECT_EQ(big.goal(), (Cell{7, 7}));
  // (2, 2) = 18, right: down to 26, right into the hole (2, 3) = 19, up to 10.
  expect_entry(big, 18, 2, {{1.0 / 3.0, 26, 0.0, false}, {1.0 / 3.0, 19, 0.0, true}, {1.0 / 3.0, 10, 0.0, false}});
  expect_invariants(big);
  EXPECT_EQ(env_of("frozenlake", {{"map", "8x8"}, {"time_limit", 50}}).time_limit(), 50);
}

TEST(FrozenLake, CustomMap) {
  const FiniteMdp env = env_of("frozenlake", {{"map", {"HSF", "FHG"}}, {"slippery", false}});
  EXPECT_EQ(env.num_states(), 6);
  EXPECT_EQ(env.initial_state().index, 1);
  EXPECT_EQ(env.goal(), (Cell{2, 1}));
  EXPECT_EQ(env.time_limit(), 100);
  expect_entry(env, 1, 0, {{1.0, 0, 0.0, true}});   // left into the hole
  expect_entry(env, 2, 1, {{1.0, 5, 1.0, true}});   // down onto the goal
  EXPECT_EQ(env.to_json().at("map"), json({"HSF", "FHG"}));
  expect_invariants(env);
}

TEST(FrozenLake, StepsFollowTheTable) {
  const FiniteMdp env = env_of("frozenlake");
  expect_steps_follow_table(env, 0, 0, 11);
  expect_steps_follow_table(env, 1, 1, 12);
  expect_steps_follow_table(env, 14, 2, 13);
  expect_steps_follow_table(env, 15, 3, 14);
}

// The χ² check has power: slippery steps are rejected against the intended move's
// probabilities shifted by 0.05.
TEST(FrozenLake, ChiSquareRejectsAWrongDistribution) {
  const FiniteMdp env = env_of("frozenlake");
  const auto listed = env.transitions(FiniteState{1}, 1);
  ASSERT_EQ(listed.size(), 3U);
  std::vector<double> wrong;
  for (std::size_t j = 0; j < 3; ++j) wrong.push_back(listed[j].next.index == 5 ? 1.0 / 3.0 + 0.05 : 1.0 / 3.0 - 0.025);
  EXPECT_GT(chi2_of_steps(env, 1, 1, wrong, 40000, 12), chi2_critical(2));
}

// Undiscounted optimal values over `steps` steps (finite-horizon value iteration over
// transitions(); a terminal successor is worth 0): the probability of reaching the goal in
// time for the 0/1-reward environments.
std::vector<double> optimal_values(const FiniteMdp& env, int steps) {
  std::vector<double> v(static_cast<std::size_t>(env.num_states()), 0.0);
  for (int t = 0; t < steps; ++t) {
    std::vector<double> next(v.size(), 0.0);
    for (int s = 0; s < env.num_states(); ++s) {
      double best = -INFINITY;
      for (const Action a : env.actions(FiniteState{s})) {
        double q = 0.0;
        for (const auto& o : env.transitions(FiniteState{s}, a)) {
          q += o.probability * (o.reward + (o.terminal ? 0.0 : v[static_cast<std::size_t>(o.next.index)]));
        }
        best = std::max(best, q);
      }
      next[static_cast<std::size_t>(s)] = best;
    }
    v = std::move(next);
  }
  return v;
}

// Gymnasium's registrations state the optimal success rate within the time limit:
// FrozenLake-v1 "optimum = 0.74" (100 steps), FrozenLake8x8-v1 "optimum = 0.91" (200 steps).
TEST(FrozenLake, OptimalSuccessWithinTheTimeLimitIsGymnasiums) {
  const FiniteMdp small = env_of("frozenlake");
  EXPECT_NEAR(optimal_values(small, small.time_limit())[0], 0.74, 0.005);
  const FiniteMdp big = env_of("frozenlake", {{"map", "8x8"}});
  EXPECT_NEAR(optimal_values(big, big.time_limit())[0], 0.91, 0.005);
}

// ---- gambler: Sutton & Barto Example 4.3 ------------------------------------------------

TEST(Gambler, Table) {
  const FiniteMdp env = env_of("gambler");
  EXPECT_EQ(env.num_states(), 101);
  EXPECT_EQ(env.initial_state().index, 25);  // max(1, goal / 4)
  EXPECT_EQ(env.goal(), (Cell{100, 0}));
  // Stakes 1..min(s, 100 - s): action a stakes a + 1.
  EXPECT_EQ(env.actions(FiniteState{30}).size(), 30U);
  EXPECT_EQ(env.actions(FiniteState{70}).size(), 30U);
  EXPECT_EQ(env.actions(FiniteState{50}).size(), 50U);
  EXPECT_EQ(env.actions(FiniteState{1}).size(), 1U);
  expect_entry(env, 50, 49, {{0.4, 100, 1.0, true}, {0.6, 0, 0.0, true}});  // bold play
  expect_entry(env, 1, 0, {{0.4, 2, 0.0, false}, {0.6, 0, 0.0, true}});
  expect_entry(env, 99, 0, {{0.4, 100, 1.0, true}, {0.6, 98, 0.0, false}});
  expect_entry(env, 30, 9, {{0.4, 40, 0.0, false}, {0.6, 20, 0.0, false}});
  expect_entry(env, 0, 0, {{1.0, 0, 0.0, true}});
  expect_entry(env, 100, 0, {{1.0, 100, 0.0, true}});
  expect_invariants(env);

  const FiniteMdp small = env_of("gambler", {{"goal", 16}, {"p_heads", 0.25}, {"start", 5}});
  EXPECT_EQ(small.initial_state().index, 5);
  EXPECT_EQ(small.actions(FiniteState{5}).size(), 5U);
  expect_entry(small, 5, 4, {{0.25, 10, 0.0, false}, {0.75, 0, 0.0, true}});
  expect_entry(small, 12, 3, {{0.25, 16, 1.0, true}, {0.75, 8, 0.0, false}});
  EXPECT_EQ(env_of("gambler", {{"goal", 16}}).initial_state().index, 4);
  EXPECT_EQ(env_of("gambler", {{"goal", 3}}).initial_state().index, 1);
}

// For p_heads < 1/2 bold play is optimal (Dubins & Savage; the policy of S&B Fig. 4.3), so
// V*(s) is its success probability: V*(50) = 0.4, V*(25) = 0.4² = 0.16, V*(75) = 0.4 + 0.6·0.4
// = 0.64 (undiscounted; 1000 sweeps of finite-horizon value iteration).
TEST(Gambler, OptimalValuesAreBoldPlays) {
  const std::vector<double> v = optimal_values(env_of("gambler"), 1000);
  EXPECT_NEAR(v[50], 0.4, 1e-9);
  EXPECT_NEAR(v[25], 0.16, 1e-9);
  EXPECT_NEAR(v[75], 0.64, 1e-9);
  EXPECT_NEAR(v[0], 0.0, 1e-12);
}

TEST(Gambler, StepsFollowTheTable) {
  const FiniteMdp env = env_of("gambler", {{"p_heads", 0.4}});
  expect_steps_follow_table(env, 50, 49, 21);
  expect_steps_follow_table(env, 25, 3, 22);
  expect_steps_follow_table(env, 99, 0, 23);
}

// ---- riverswim and sixarms: Strehl & Littman (2008) ----------------------------------

TEST(RiverSwim, Table) {
  const FiniteMdp env = env_of("riverswim");
  EXPECT_EQ(env.num_states(), 6);
  EXPECT_EQ(env.initial_state().index, 1);
  EXPECT_EQ(env.time_limit(), 100);
  EXPECT_EQ(env.reward_bounds().max, 1.0);
  expect_entry(env, 0, 0, {{1.0, 0, 5.0 / 10000.0, false}});  // 5, scaled by 1/10 000
  expect_entry(env, 0, 1, {{0.7, 0, 0.0, false}, {0.3, 1, 0.0, false}});
  expect_entry(env, 3, 0, {{1.0, 2, 0.0, false}});
  expect_entry(env, 3, 1, {{0.1, 2, 0.0, false}, {0.6, 3, 0.0, false}, {0.3, 4, 0.0, false}});
  expect_entry(env, 5, 1, {{0.7, 4, 0.0, false}, {0.3, 5, 1.0, false}});  // 10 000, scaled
  expect_entry(env, 5, 0, {{1.0, 4, 0.0, false}});
  expect_invariants(env);
  const FiniteMdp longer = env_of("riverswim", {{"states", 12}});
  EXPECT_EQ(longer.num_states(), 12);
  expect_entry(longer, 11, 1, {{0.7, 10, 0.0, false}, {0.3, 11, 1.0, false}});
  expect_entry(longer, 6, 1, {{0.1, 5, 0.0, false}, {0.6, 6, 0.0, false}, {0.3, 7, 0.0, false}});
  expect_invariants(longer);
}

TEST(RiverSwim, StepsFollowTheTable) {
  const FiniteMdp env = env_of("riverswim");
  expect_steps_follow_table(env, 0, 1, 31);
  expect_steps_follow_table(env, 3, 1, 32);
  expect_steps_follow_table(env, 5, 1, 33);
}

TEST(SixArms, Table) {
  const FiniteMdp env = env_of("sixarms");
  EXPECT_EQ(env.num_states(), 7);
  EXPECT_EQ(env.initial_state().index, 0);
  expect_entry(env, 0, 0, {{1.0, 1, 0.0, false}});
  expect_entry(env, 0, 1, {{0.15, 2, 0.0, false}, {0.85, 0, 0.0, false}});
  expect_entry(env, 0, 5, {{0.01, 6, 0.0, false}, {0.99, 0, 0.0, false}});
  expect_entry(env, 1, 2, {{1.0, 1, 50.0 / 6000.0, false}});  // room 1: every action but 4 stays
  expect_entry(env, 1, 4, {{1.0, 0, 0.0, false}});
  expect_entry(env, 3, 2, {{1.0, 3, 300.0 / 6000.0, false}});
  expect_entry(env, 3, 0, {{1.0, 0, 0.0, false}});
  expect_entry(env, 6, 5, {{1.0, 6, 1.0, false}});  // 6 000, scaled by 1/6 000
  expect_entry(env, 6, 4, {{1.0, 0, 0.0, false}});
  expect_invariants(env);
}

TEST(SixArms, StepsFollowTheTable) {
  const FiniteMdp env = env_of("sixarms");
  expect_steps_follow_table(env, 0, 1, 41);
  expect_steps_follow_table(env, 0, 4, 42);
  expect_steps_follow_table(env, 2, 1, 43);
}

// ---- cliff: Gymnasium's CliffWalking ----------------------------------------------------

TEST(Cliff, Table) {
  const FiniteMdp env = env_of("cliff");
  EXPECT_EQ(env.num_states(), 48);
  EXPECT_EQ(env.initial_state().index, 36);  // (3, 0)
  EXPECT_EQ(env.goal(), (Cell{11, 3}));
  EXPECT_EQ(env.reward_bounds().min, -100.0);
  EXPECT_EQ(env.reward_bounds().max, -1.0);
  expect_entry(env, 36, 0, {{1.0, 24, -1.0, false}});      // up
  expect_entry(env, 36, 1, {{1.0, 36, -100.0, false}});    // right: the cliff, back to the start
  expect_entry(env, 36, 3, {{1.0, 36, -1.0, false}});      // left at the wall stays
  expect_entry(env, 25, 2, {{1.0, 36, -100.0, false}});    // down from (2, 1) into the cliff
  expect_entry(env, 35, 2, {{1.0, 47, -1.0, true}});       // down from (2, 11) onto the goal
  expect_entry(env, 0, 0, {{1.0, 0, -1.0, false}});        // up at the top edge
  expect_invariants(env);

  // slip 0.2: intended 0.8 + 0.2/4, each other direction 0.2/4.
  const FiniteMdp slippery = env_of("cliff", {{"slip", 0.2}});
  expect_entry(slippery, 36, 1, {{0.85, 36, -100.0, false}, {0.05, 24, -1.0, false}, {0.10, 36, -1.0, false}});
  expect_entry(slippery, 35, 2, {{0.85, 47, -1.0, true}, {0.05, 23, -1.0, false}, {0.05, 35, -1.0, false},
                                 {0.05, 34, -1.0, false}});
  expect_invariants(slippery);
}

TEST(Cliff, StepsFollowTheTable) {
  const FiniteMdp env = env_of("cliff", {{"slip", 0.2}});
  expect_steps_follow_table(env, 36, 1, 51);
  expect_steps_follow_table(env, 35, 2, 52);
  expect_steps_follow_table(env, 13, 0, 53);
}

// ---- corridor: docs/PLANNERS.md ------------------------------------------------------------

TEST(Corridor, Table) {
  const FiniteMdp env = env_of("corridor");
  EXPECT_EQ(env.num_states(), 20);
  EXPECT_EQ(env.initial_state().index, 0);
  EXPECT_EQ(env.time_limit(), 150);
  EXPECT_EQ(env.reward_bounds().min, -1.0);
  EXPECT_EQ(env.reward_bounds().max, 10.0);
  expect_entry(env, 0, 0, {{1.0, 0, -1.0, false}});  // the wall: a sure self-loop
  expect_entry(env, 0, 1, {{0.8, 1, -1.0, false}, {0.2, 0, -1.0, false}});
  expect_entry(env, 7, 0, {{1.0, 6, -1.0, false}});
  expect_entry(env, 18, 1, {{0.8, 19, 10.0, true}, {0.2, 17, -1.0, false}});
  expect_entry(env, 19, 0, {{1.0, 19, 0.0, true}});
  expect_invariants(env);
  const FiniteMdp loose = env_of("corridor", {{"reward_min", -2.0}, {"cells", 5}, {"push", 0.5}});
  EXPECT_EQ(loose.reward_bounds().min, -2.0);
  expect_entry(loose, 3, 1, {{0.5, 4, 10.0, true}, {0.5, 2, -1.0, false}});
}

TEST(Corridor, StepsFollowTheTable) {
  const FiniteMdp env = env_of("corridor");
  expect_steps_follow_table(env, 0, 1, 61);
  expect_steps_follow_table(env, 18, 1, 62);
}

// ---- FiniteMdp's own checks --------------------------------------------------------------

FiniteMdpSpec two_states() {
  FiniteMdpSpec spec;
  spec.name = "test";
  spec.table = {{{{0.5, 1, 0.0, false}, {0.5, 0, 1.0, false}}}, {{{1.0, 1, 0.0, true}}}};
  spec.bounds = {0.0, 1.0};
  return spec;
}

TEST(FiniteMdp, StateCountIsTheStartAndTheStatesNonTerminalStepsEnterFromThere) {
  // By hand from each layout: the cells an episode can stand on.
  EXPECT_EQ(env_of("riverswim").state_count(), 6U);  // all six, none terminal
  EXPECT_EQ(env_of("sixarms").state_count(), 7U);    // the centre and the six rooms
  EXPECT_EQ(env_of("frozenlake").state_count(), 11U);  // 16 cells less the 4 holes and the goal (entered terminally)
  EXPECT_EQ(env_of("frozenlake", {{"slippery", false}}).state_count(), 11U);
  EXPECT_EQ(env_of("gambler", {{"goal", 16}, {"start", 5}}).state_count(), 15U);  // capitals 1..15; 0 and 16 end it
  EXPECT_EQ(env_of("cliff").state_count(), 37U);     // 48 cells less the 10 of the cliff (never entered) and the goal
  EXPECT_EQ(env_of("corridor").state_count(), 19U);  // 20 cells less the goal
  // The same count as aags::solve's, an enumeration of its own (terminal successors not
  // expanded, nor counted unless a non-terminal transition reaches them too).
  for (const char* name : {"riverswim", "sixarms", "frozenlake", "gambler", "cliff", "corridor"}) {
    const FiniteMdp env = env_of(name);
    EXPECT_EQ(env.state_count(), solve(env, env.initial_state()).states) << name;
  }
  // A cell the start cannot reach does not count: here the holes wall the start in.
  EXPECT_EQ(env_of("frozenlake", {{"map", nlohmann::json::array({"SHF", "HFG"})}}).state_count(), 1U);
}

TEST(FiniteMdp, RejectsABadTable) {
  EXPECT_NO_THROW(FiniteMdp{two_states()});
  FiniteMdpSpec sum = two_states();
  sum.table[0][0][0].probability = 0.4;
  EXPECT_THAT([&] { FiniteMdp{sum}; }, ::testing::ThrowsMessage<InvalidArgument>(HasSubstr("test table[0][0] probabilities = 0.9")));
  FiniteMdpSpec reward = two_states();
  reward.table[0][0][1].reward = 2.0;
  EXPECT_THAT([&] { FiniteMdp{reward}; }, ::testing::ThrowsMessage<InvalidArgument>(HasSubstr("test table[0][0][1].reward = 2")));
  FiniteMdpSpec next = two_states();
  next.table[1][0][0].next = 2;
  EXPECT_THAT([&] { FiniteMdp{next}; }, ::testing::ThrowsMessage<InvalidArgument>(HasSubstr("test table[1][0][0].next = 2")));
  FiniteMdpSpec empty = two_states();
  empty.table[1].clear();
  EXPECT_THAT([&] { FiniteMdp{empty}; }, ::testing::ThrowsMessage<InvalidArgument>(HasSubstr("test table[1]")));
  FiniteMdpSpec start = two_states();
  start.start = 2;
  EXPECT_THAT([&] { FiniteMdp{start}; }, ::testing::ThrowsMessage<InvalidArgument>(HasSubstr("test start = 2")));
}

TEST(FiniteMdp, MergesDuplicateOutcomesAndChecksTransitionsArguments) {
  FiniteMdpSpec spec = two_states();
  spec.table[0][0] = {{0.25, 1, 0.0, false}, {0.5, 0, 1.0, false}, {0.25, 1, 0.0, false}};
  const FiniteMdp env(spec);
  ASSERT_EQ(env.outcomes(0, 0).size(), 2U);
  EXPECT_EQ(env.outcomes(0, 0)[0].next, 1);  // in the order of first appearance
  EXPECT_DOUBLE_EQ(env.outcomes(0, 0)[0].probability, 0.5);
  EXPECT_THROW(env.transitions(FiniteState{2}, 0), InvalidArgument);
  EXPECT_THROW(env.transitions(FiniteState{0}, 1), InvalidArgument);
}

// ---- Config errors: the key, the value and what is allowed -------------------------------

void expect_error(const std::string& name, const json& config, const std::vector<std::string>& parts) {
  try {
    make_env(name, config);
    ADD_FAILURE() << name << " accepted " << config.dump();
  } catch (const InvalidArgument& error) {
    for (const std::string& part : parts) EXPECT_THAT(error.what(), HasSubstr(part)) << config.dump();
  }
}

TEST(Textbook, ConfigErrorsNameTheKeyTheValueAndWhatIsAllowed) {
  expect_error("frozenlake", {{"map", "5x5"}}, {"frozenlake env-config: map = \"5x5\" is invalid", "\"4x4\", \"8x8\""});
  expect_error("frozenlake", {{"map", {"SF", "G"}}}, {"map = [\"SF\",\"G\"] is invalid", "rows of equal length"});
  expect_error("frozenlake", {{"map", {"SF", "FF"}}}, {"map = [\"SF\",\"FF\"]", "at least one G"});
  expect_error("frozenlake", {{"map", {"SG", "SF"}}}, {"map = ", "exactly one S (found 2)"});
  expect_error("frozenlake", {{"map", {"SX", "FG"}}}, {"map = ", "only the letters S, F, H, G (row 0 column 1)"});
  expect_error("frozenlake", {{"map", json::array()}}, {"map = []", "at least one row"});
  expect_error("frozenlake", {{"map", 4}}, {"map = 4 is invalid", "a list of rows"});
  expect_error("frozenlake", {{"time_limit", 0}}, {"time_limit = 0 is invalid"});
  expect_error("frozenlake", {{"is_slippery", true}}, {"is_slippery = true is invalid: unknown key", "allowed keys: map, slippery, time_limit, seed"});
  expect_error("gambler", {{"p_heads", 1.0}}, {"gambler env-config: p_heads = 1 is invalid: must be in (0, 1)"});
  expect_error("gambler", {{"p_heads", 0}}, {"p_heads = 0 is invalid: must be in (0, 1)"});
  expect_error("gambler", {{"start", 0}}, {"start = 0 is invalid: expected a capital in 1..goal-1 = 1..99"});
  expect_error("gambler", {{"goal", 10}, {"start", 10}}, {"start = 10 is invalid", "1..9"});
  expect_error("gambler", {{"goal", 1}}, {"goal = 1 is invalid: must be in 2..1000"});
  expect_error("riverswim", {{"states", 1}}, {"riverswim env-config: states = 1 is invalid: must be in 2..4096"});
  expect_error("sixarms", {{"time_limit", -3}}, {"sixarms env-config: time_limit = -3 is invalid: must be >= 1"});
  expect_error("cliff", {{"slip", 1.5}}, {"cliff env-config: slip = 1.5 is invalid: must be in [0, 1]"});
  expect_error("corridor", {{"reward_min", -0.5}}, {"corridor env-config: reward_min = -0.5 is invalid: must be finite and <= -1"});
  expect_error("corridor", {{"push", 1.0}}, {"push = 1 is invalid: must be in [0, 1)"});
  expect_error("corridor", {{"cells", 1}}, {"cells = 1 is invalid: must be in 2..4096"});
}

}  // namespace
}  // namespace aags
