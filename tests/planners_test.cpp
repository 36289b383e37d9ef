// All three planners (AAGS, GBOP, UCT) through one set of tests: each finds the unique
// optimal first action of small deterministic problems whose optimal values are known by
// hand, spends exactly the budget it is given at most, and is reproducible; plus the
// by-name registry (planner_registry.hpp) on the environments of make_env.
//
// Problems (γ = 0.95):
//   chain   0 → 1 → 2 → 3 → 4, "quit" pays 0.5 and ends, the last "advance" pays 1 and ends:
//           Q*(0, advance) = γ³ = 0.857 > Q*(0, quit) = 0.5 (test_models.hpp).
//   row     a 4×1 grid, start (0,0), goal (3,0), reward 1 per step that ends on the goal:
//           E (action 3) reaches it after 3 steps, V = γ²/(1-γ) = 18.05; S, W, N, stay all
//           stay in place and are worth γ·18.05 = 17.15 (no other action is optimal).
//   tunnel  a 4×3 grid, start (0,1), goal (3,1): again only E is optimal.
#include "aags/planners/planner_registry.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "aags/error.hpp"
#include "aags/planners/decision_json.hpp"
#include "same_decision.hpp"
#include "test_models.hpp"

namespace aags {
namespace {

using testing::CountingModel;
using testing::GridModel;
using testing::GridState;
using testing::make_chain;
using testing::TabularModel;

constexpr Action kAdvance = 1;
constexpr Action kEast = 3;

// The planner's config for these problems: γ = 0.95, the given budget, horizon and seed.
// UCT: c = 5 and rollouts of 5 steps suit these small sparse-reward problems (values in
// [0, 20]); with the paper's sailing settings (c = 8, rollout 25) UCT needs several times the
// budget here, because 25-step random rollouts in a 5-action grid almost never see the goal.
nlohmann::json config_for(const std::string& planner, std::uint64_t budget, int horizon, std::uint64_t seed) {
  nlohmann::json config = {{"gamma", 0.95}, {"budget", budget}, {"horizon", horizon}, {"seed", seed}};
  if (planner == "uct") {
    config["c"] = 5.0;
    config["rollout"] = 5;
  }
  return config;
}

// On make_env's grid world the goal is terminal and pays R_max = 1 once, while a node never
// expanded is worth up to V_max = R_max/(1-γ) = 20 to AAGS's upper bound: with α = 0.5 the
// search rightly prefers unexplored cells to the goal. α = 0 (robust) values the goal by its
// lower bound and heads for it, which is what these tests check.
nlohmann::json terminal_goal_config_for(const std::string& planner, std::uint64_t budget, int horizon,
                                        std::uint64_t seed) {
  nlohmann::json config = config_for(planner, budget, horizon, seed);
  if (planner == "aags") config["alpha"] = 0.0;
  return config;
}

class AllPlanners : public ::testing::TestWithParam<std::string> {};

TEST_P(AllPlanners, FindsTheOptimalFirstActionOnAChain) {
  const TabularModel chain = make_chain(4, 0.5);
  for (std::uint64_t seed : {1, 2, 3}) {
    const Decision d = with_named_planner(chain, GetParam(), config_for(GetParam(), 2000, 10, seed),
                                    [](auto& planner) { return planner.plan(0); });
    EXPECT_EQ(d.action, kAdvance) << GetParam() << " seed " << seed;
    EXPECT_LE(d.samples, 2000u);
  }
}

TEST_P(AllPlanners, FindsTheOptimalFirstActionOnAGridRow) {
  const GridModel row(4, 1, {3, 0});
  for (std::uint64_t seed : {1, 2, 3}) {
    const Decision d = with_named_planner(row, GetParam(), config_for(GetParam(), 3000, 20, seed),
                                    [](auto& planner) { return planner.plan(GridState{0, 0}); });
    EXPECT_EQ(d.action, kEast) << GetParam() << " seed " << seed;
  }
}

TEST_P(AllPlanners, FindsTheOptimalFirstActionInASmallGrid) {
  const GridModel grid(4, 3, {3, 1});
  for (std::uint64_t seed : {1, 2, 3}) {
    const Decision d = with_named_planner(grid, GetParam(), config_for(GetParam(), 3000, 20, seed),
                                    [](auto& planner) { return planner.plan(GridState{0, 1}); });
    EXPECT_EQ(d.action, kEast) << GetParam() << " seed " << seed;
  }
}

TEST_P(AllPlanners, NeverExceedsTheBudget) {
  const GridModel grid(5, 5, {4, 4});
  for (std::uint64_t budget : {1, 5, 64, 500}) {
    const CountingModel<GridModel> counted(grid);
    const Decision d = with_named_planner(counted, GetParam(), config_for(GetParam(), budget, 50, 7),
                                    [](auto& planner) { return planner.plan(GridState{0, 0}); });
    EXPECT_EQ(counted.calls(), d.samples) << GetParam();
    EXPECT_LE(d.samples, budget) << GetParam();
    EXPECT_EQ(d.actions.size(), 5u);
  }
}

using aags::testing::expect_same_decision;

TEST_P(AllPlanners, SameSeedSameDecision) {
  const TabularModel stochastic = testing::make_stochastic();
  auto run = [&] {
    return with_named_planner(stochastic, GetParam(), config_for(GetParam(), 300, 10, 11),
                        [](auto& planner) { return planner.plan(0); });
  };
  expect_same_decision(run(), run());
}

TEST_P(AllPlanners, ReportsConsistentRootStatistics) {
  const TabularModel chain = make_chain(4, 0.5);
  const Decision d = with_named_planner(chain, GetParam(), config_for(GetParam(), 500, 10, 3),
                                  [](auto& planner) { return planner.plan(0); });
  ASSERT_EQ(d.actions.size(), 2u);
  std::uint64_t root_counts = 0;
  for (std::size_t a = 0; a < d.actions.size(); ++a) {
    EXPECT_EQ(d.actions[a].action, static_cast<Action>(a));
    EXPECT_LE(d.actions[a].lower, d.actions[a].upper);
    root_counts += d.actions[a].count;
  }
  EXPECT_GE(root_counts, 1u);
  EXPECT_LE(root_counts, d.samples);
  EXPECT_GE(d.nodes, 1u);
  EXPECT_GE(d.trajectories, 1u);
}

TEST_P(AllPlanners, DecisionDependsOnlyOnTheSeedAndItsNumber) {
  // The one randomness contract (decision_rng.hpp): decision d draws from
  // derive_seed(seed, {d, 0}) and {d, 1}, so what the planner did before does not matter:
  // the second decision of a planner that first planned from state 1 equals the second
  // decision of one that first planned from state 0 (the graph / tree is not reused).
  const TabularModel stochastic = testing::make_stochastic();
  auto second_decision = [&](int first_state) {
    return with_named_planner(stochastic, GetParam(), config_for(GetParam(), 300, 10, 11), [&](auto& planner) {
      planner.plan(first_state);
      return planner.plan(0);
    });
  };
  expect_same_decision(second_decision(0), second_decision(1));
}

TEST_P(AllPlanners, AsksTheModelForTheActionsOfEachNewNodeOnly) {
  // A 20-state ring whose actions() returns a std::vector and counts its calls. The
  // planners store a node's actions when they create it and never ask again: over three
  // decisions (each rebuilding its graph or tree from the root), the calls equal the nodes
  // created, the root included. UCT without rollouts (rollout 0): its only other calls of
  // actions() are one per rollout step (see RolloutStepsAreUctsOnlyOtherActionCalls).
  const testing::CountingRing ring(20);
  nlohmann::json config = config_for(GetParam(), 500, 20, 5);
  if (GetParam() == "uct") config["rollout"] = 0;
  with_named_planner(ring, GetParam(), config, [&](auto& planner) {
    for (int decision = 0; decision < 3; ++decision) {
      ring.reset_calls();
      const Decision d = planner.plan(decision);
      EXPECT_EQ(ring.step_calls(), d.samples);
      EXPECT_GT(d.nodes, 1u);
      EXPECT_EQ(ring.action_calls(), d.nodes) << "decision " << decision;
    }
  });
}

INSTANTIATE_TEST_SUITE_P(Planners, AllPlanners, ::testing::Values("aags", "gbop", "uct"));

TEST(GraphPlanners, ReusedGraphAsksOnlyForTheActionsOfNewStates) {
  // reuse_graph: the second decision's root and every state already stored cost no call of
  // actions(); on a 20-state ring the graph is complete after one decision of 500 samples,
  // so later decisions ask for nothing.
  const testing::CountingRing ring(20);
  for (const std::string name : {"aags", "gbop"}) {
    nlohmann::json config = config_for(name, 500, 20, 5);
    config["reuse_graph"] = true;
    with_named_planner(ring, name, config, [&](auto& planner) {
      ring.reset_calls();
      const Decision first = planner.plan(0);
      EXPECT_EQ(ring.action_calls(), first.nodes) << name;
      EXPECT_EQ(first.nodes, 20u) << name;
      const Decision second = planner.plan(7);
      EXPECT_EQ(ring.action_calls(), second.nodes) << name;  // no new node, no new call
    });
  }
}

TEST(GraphPlanners, RolloutStepsAreUctsOnlyOtherActionCalls) {
  // With rollouts, UCT asks actions() once per new tree node and once per rollout step
  // (rollout states are not stored). Rollout steps are the model calls outside the tree,
  // and every simulation makes at least one tree step (the root has actions), so
  //   action calls <= nodes + (samples - trajectories).
  const testing::CountingRing ring(20);
  nlohmann::json config = config_for("uct", 500, 20, 5);
  config["rollout"] = 25;
  with_named_planner(ring, "uct", config, [&](auto& planner) {
    ring.reset_calls();
    const Decision d = planner.plan(0);
    EXPECT_LE(ring.action_calls(), d.nodes + d.samples - d.trajectories);
    EXPECT_GT(ring.action_calls(), d.nodes);  // the rollouts did ask
  });
}

// ---- The factory --------------------------------------------------------------------------
// ---- The registry --------------------------------------------------------------------------

TEST(PlannerRegistry, NamesAndErrors) {
  EXPECT_THAT(planner_names(), ::testing::ElementsAre("aags", "gbop", "uct"));
  const TabularModel chain = make_chain(3, 0.5);
  try {
    with_named_planner(chain, "mcts", nlohmann::json::object(), [](auto& planner) { return planner.plan(0); });
    FAIL() << "unknown planner accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("mcts"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("aags, gbop, uct"));
  }
  // Each planner checks its own keys: alpha is AAGS's, c is UCT's.
  EXPECT_NO_THROW(resolved_planner_config("aags", {{"alpha", 0.3}}));
  EXPECT_THROW(resolved_planner_config("uct", {{"alpha", 0.3}}), InvalidArgument);
  EXPECT_THROW(resolved_planner_config("gbop", {{"c", 8}}), InvalidArgument);
  EXPECT_THROW(resolved_planner_config("aags", {{"alpha", 1.5}}), InvalidArgument);
  EXPECT_THROW(resolved_planner_config("gbop", {{"horizon", 0}}), InvalidArgument);
  EXPECT_EQ(resolved_planner_config("uct", {{"budget", 7}}).at("budget"), 7);
  EXPECT_EQ(resolved_planner_config("uct", nlohmann::json::object()).at("c"), 8.0);  // the paper's default
}

TEST(PlannerRegistry, PlansOnMadeEnvironments) {
  // A grid world whose goal is 3 cells east of the start, rewarded only on arrival
  // (goal_radius 1: reward 1 at the goal, which ends the episode, −0.01 elsewhere): every
  // planner heads east (GridWorld actions 0 S, 1 W, 2 N, 3 E, 4 stay).
  const AnyEnvironment env =
      make_env("grid_world", {{"size", 9}, {"start", {2, 4}}, {"goal", {5, 4}}, {"slip_prob", 0.0}, {"goal_radius", 1.0}});
  for (const char* planner : {"aags", "gbop", "uct"}) {
    const Decision d = plan_from_start(env, planner, terminal_goal_config_for(planner, 2000, 10, 5));
    EXPECT_EQ(d.action, kEast) << planner;
    EXPECT_LE(d.samples, 2000u);
    const nlohmann::ordered_json json = to_json(d);
    EXPECT_EQ(json.at("action"), d.action);
    EXPECT_EQ(json.at("actions").size(), d.actions.size());
    EXPECT_EQ(json.at("actions")[0].at("count"), d.actions[0].count);
  }
  const AnyEnvironment sailing = make_env("sailing", {{"seed", 3}});
  const Decision d = plan_from_start(sailing, "uct", {{"budget", 200}});
  EXPECT_EQ(d.samples, 200u);
  EXPECT_EQ(d.actions.size(), 3u);  // the broken rudder: turn 0, 1 or 2
}

}  // namespace
}  // namespace aags
