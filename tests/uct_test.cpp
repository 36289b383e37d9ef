// Tests of UCT (include/aags/planners/uct.hpp) on the hand-written MDPs of test_models.hpp:
// hand-computed statistics of tiny searches, the optimal first action of a chain, budget
// accounting checked by an independent call counter, determinism, closed-loop tree
// structure, and fixed-seed statistical checks of the mean estimates with tolerances of four
// standard errors.
#include "aags/planners/uct.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "aags/error.hpp"
#include "test_models.hpp"

namespace aags {
namespace {

using testing::CountingModel;
using testing::GridModel;
using testing::GridState;
using testing::make_attitude;
using testing::make_chain;
using testing::TabularModel;

constexpr std::size_t kQuit = 0;
constexpr std::size_t kAdvance = 1;

UctConfig config_with(double c, std::uint64_t budget, int rollout, int horizon, std::uint64_t seed = 1) {
  UctConfig config;
  config.c = c;
  config.budget = budget;
  config.rollout = rollout;
  config.horizon = horizon;
  config.seed = seed;
  return config;
}

std::uint64_t total_root_count(const Decision& d) {
  std::uint64_t total = 0;
  for (const auto& a : d.actions) total += a.count;
  return total;
}

TEST(Uct, FindsTheUniqueOptimalFirstActionOfAChain) {
  // Chain of length 4: quitting pays 0.5 now, advancing pays γ³ = 0.857 later.
  const TabularModel chain = make_chain(4, 0.5);
  for (std::uint64_t seed : {1, 2, 3, 4, 5}) {
    UctPlanner<TabularModel> planner(chain, config_with(1.0, 2000, 25, 10, seed));
    const Decision d = planner.plan(0);
    EXPECT_EQ(d.action, static_cast<Action>(kAdvance)) << seed;
    // Quitting is deterministic and terminal: its mean is exactly its reward.
    EXPECT_DOUBLE_EQ(d.actions[kQuit].value, 0.5);
    EXPECT_GT(d.actions[kAdvance].count, d.actions[kQuit].count);
    // The advance estimate approaches Q* = γ³ from below (rollouts and exploration only lose).
    EXPECT_LE(d.actions[kAdvance].value, std::pow(0.95, 3) + 1e-12);
    EXPECT_GT(d.actions[kAdvance].value, 0.5);
  }
}

TEST(Uct, BudgetOfOneHandComputed) {
  // One call: the root's only simulation tries one action; a new child gets no rollout
  // (no budget left), so the advance estimate is its reward 0 and quitting's is 0.5.
  const TabularModel chain = make_chain(3, 0.5);
  UctPlanner<TabularModel> planner(chain, config_with(1.0, 1, 25, 10));
  const Decision d = planner.plan(0);
  EXPECT_EQ(d.samples, 1u);
  EXPECT_EQ(d.trajectories, 1u);
  EXPECT_EQ(d.nodes, 2u);
  EXPECT_EQ(total_root_count(d), 1u);
  const std::size_t tried = d.actions[kQuit].count == 1 ? kQuit : kAdvance;
  EXPECT_DOUBLE_EQ(d.actions[tried].value, tried == kQuit ? 0.5 : 0.0);
  EXPECT_EQ(d.action, static_cast<Action>(tried));  // the only tried action
  const std::size_t other = 1 - tried;
  EXPECT_EQ(d.actions[other].count, 0u);
  EXPECT_DOUBLE_EQ(d.actions[other].value, chain.reward_bounds().min / (1.0 - 0.95));
}

TEST(Uct, UntriedActionsComeFirst) {
  // A one-step problem with two terminal actions: a budget of 2 tries each once.
  const TabularModel bandit = make_attitude(0.5, 1.0, 0.0, 0.5);
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    UctPlanner<TabularModel> planner(bandit, config_with(8.0, 2, 25, 10, seed));
    const Decision d = planner.plan(0);
    EXPECT_EQ(d.actions[0].count, 1u);
    EXPECT_EQ(d.actions[1].count, 1u);
    EXPECT_EQ(d.trajectories, 2u);
  }
}

TEST(Uct, HorizonCutsTheTree) {
  // Horizon 1 and no rollout: advancing is worth its immediate reward 0, quitting 0.5.
  const TabularModel chain = make_chain(3, 0.5);
  UctPlanner<TabularModel> planner(chain, config_with(1.0, 200, 0, 1));
  const Decision d = planner.plan(0);
  EXPECT_EQ(d.action, static_cast<Action>(kQuit));
  EXPECT_DOUBLE_EQ(d.actions[kAdvance].value, 0.0);
  EXPECT_DOUBLE_EQ(d.actions[kQuit].value, 0.5);
  EXPECT_EQ(d.nodes, 3u);  // the root and one child per action
  EXPECT_EQ(d.trajectories, 200u);
}

TEST(Uct, RolloutReturnIsDiscountedAndUnbiased) {
  // Chain of length 2, horizon 1: after advancing (reward 0) a random rollout quits
  // (reward 0.2) or advances (reward 1) with probability ½ each, then ends. So every advance
  // sample is γ·0.2 or γ·1 and Q(root, advance) → γ·0.6 = 0.54.
  const TabularModel chain = make_chain(2, 0.2);
  UctConfig config = config_with(100.0, 20000, 5, 1, 7);
  config.gamma = 0.9;
  UctPlanner<TabularModel> planner(chain, config);
  const Decision d = planner.plan(0);
  const double n = static_cast<double>(d.actions[kAdvance].count);
  ASSERT_GT(n, 1000.0);
  const double standard_error = 0.9 * 0.4 / std::sqrt(n);  // each sample is 0.54 ± 0.36
  EXPECT_NEAR(d.actions[kAdvance].value, 0.54, 4.0 * standard_error);
  EXPECT_DOUBLE_EQ(d.actions[kQuit].value, 0.2);
  EXPECT_EQ(d.samples, 20000u);
}

TEST(Uct, BanditMeanConvergesToTheTrueMean) {
  // One step: known arm 0.5, ambiguous arm 1 w.p. 0.7 else 0 (mean 0.7, the better one).
  const TabularModel bandit = make_attitude(0.5, 1.0, 0.0, 0.7);
  UctPlanner<TabularModel> planner(bandit, config_with(1.0, 20000, 25, 10, 3));
  const Decision d = planner.plan(0);
  EXPECT_EQ(d.action, 1);
  EXPECT_DOUBLE_EQ(d.actions[0].value, 0.5);
  const double n = static_cast<double>(d.actions[1].count);
  EXPECT_GT(n, 0.9 * 20000);  // UCB1 spends O(log n) samples on the worse arm
  EXPECT_NEAR(d.actions[1].value, 0.7, 4.0 * std::sqrt(0.7 * 0.3 / n));
  EXPECT_EQ(d.actions[1].lower, d.actions[1].value);
  EXPECT_EQ(d.actions[1].upper, d.actions[1].value);
}

TEST(Uct, NeverExceedsTheBudgetIncludingRollouts) {
  const TabularModel chain = make_chain(6, 0.1);
  const GridModel grid(6, 6, {5, 5});
  for (std::uint64_t budget : {1, 2, 3, 7, 26, 100, 1001}) {
    CountingModel<TabularModel> counted_chain(chain);
    UctPlanner<CountingModel<TabularModel>> chain_planner(counted_chain, config_with(2.0, budget, 25, 50));
    const Decision d = chain_planner.plan(0);
    EXPECT_EQ(counted_chain.calls(), d.samples);
    EXPECT_LE(d.samples, budget);

    CountingModel<GridModel> counted_grid(grid);
    UctPlanner<CountingModel<GridModel>> grid_planner(counted_grid, config_with(8.0, budget, 25, 50));
    const Decision g = grid_planner.plan(GridState{0, 0});
    // The grid never terminates, so every simulation can spend: the whole budget is used.
    EXPECT_EQ(counted_grid.calls(), budget);
    EXPECT_EQ(g.samples, budget);
  }
}

TEST(Uct, NodeLimitStopsGrowthNotSearch) {
  const GridModel grid(6, 6, {5, 5});
  CountingModel<GridModel> counted(grid);
  UctConfig config = config_with(8.0, 3000, 25, 50);
  config.max_nodes = 10;
  UctPlanner<CountingModel<GridModel>> planner(counted, config);
  const Decision d = planner.plan(GridState{0, 0});
  EXPECT_TRUE(d.node_limit_reached);
  EXPECT_EQ(d.nodes, 10u);
  EXPECT_EQ(d.samples, 3000u);
  EXPECT_EQ(counted.calls(), 3000u);
  config.max_nodes = 1'000'000;
  UctPlanner<CountingModel<GridModel>> unlimited(counted, config);
  EXPECT_FALSE(unlimited.plan(GridState{0, 0}).node_limit_reached);
}

TEST(Uct, SameSeedSameDecisionAndStatistics) {
  const TabularModel stochastic = testing::make_stochastic();
  auto run = [&](std::uint64_t seed) {
    UctPlanner<TabularModel> planner(stochastic, config_with(1.0, 3000, 25, 20, seed));
    Decision first = planner.plan(0);
    Decision second = planner.plan(1);  // decision 1: reseeded from derive_seed(seed, {1, ·})
    return std::pair{first, second};
  };
  auto same = [](const Decision& a, const Decision& b) {
    if (a.action != b.action || a.samples != b.samples || a.nodes != b.nodes || a.trajectories != b.trajectories ||
        a.actions.size() != b.actions.size()) {
      return false;
    }
    for (std::size_t i = 0; i < a.actions.size(); ++i) {
      if (a.actions[i].count != b.actions[i].count || a.actions[i].value != b.actions[i].value) return false;
    }
    return true;
  };
  const auto [a1, a2] = run(42);
  const auto [b1, b2] = run(42);
  EXPECT_TRUE(same(a1, b1));
  EXPECT_TRUE(same(a2, b2));
  int differing = 0;
  for (std::uint64_t seed = 100; seed < 105; ++seed) differing += same(run(seed).first, a1) ? 0 : 1;
  EXPECT_GT(differing, 0);  // the seed does matter
}

TEST(Uct, ClosedLoopTreeDoesNotMergeHistories) {
  // A 1×1 grid: every action stays in the only cell. Each (root, action) has one child,
  // reused by every later sample (the tree's lookup by (edge, state)), and the five
  // children are different nodes holding the same state (no merging across histories).
  const GridModel grid(1, 1, {0, 0});
  UctPlanner<GridModel> planner(grid, config_with(1.0, 500, 0, 1));
  const Decision d = planner.plan(GridState{0, 0});
  const auto& tree = planner.graph();
  std::set<NodeId> children;
  for (std::size_t a = 0; a < 5; ++a) {
    const Edge& e = tree.edge(planner.root(), a);
    ASSERT_EQ(e.successors.size(), 1u);
    const NodeId c = e.successors[0].node;
    EXPECT_EQ(tree.state(c), (GridState{0, 0}));
    EXPECT_EQ(e.successors[0].count, planner.edge_visits(tree.edge_id(planner.root(), a)));  // every sample found it
    children.insert(c);
    EXPECT_DOUBLE_EQ(planner.edge_mean(tree.edge_id(planner.root(), a)), 1.0);  // every step ends on the goal
  }
  EXPECT_EQ(children.size(), 5u);
  EXPECT_EQ(d.nodes, 6u);
}

TEST(Uct, StochasticSuccessorsBecomeSiblings) {
  // make_stochastic: (0, a0) leads to state 0 or 1; both become children of that edge.
  const TabularModel stochastic = testing::make_stochastic();
  UctPlanner<TabularModel> planner(stochastic, config_with(1.0, 400, 0, 1));
  planner.plan(0);
  const auto& tree = planner.graph();
  const Edge& e = tree.edge(planner.root(), 0);
  std::set<int> states;
  for (const Successor& c : e.successors) states.insert(tree.state(c.node));
  EXPECT_EQ(states, (std::set<int>{0, 1}));
  EXPECT_EQ(e.successors.size(), 2u);
  // Horizon 1, no rollout: Q(0, a0) is the mean immediate reward 0.5·0.2 + 0.5·0 = 0.1.
  const EdgeId e0 = tree.edge_id(planner.root(), 0);
  const double n = static_cast<double>(planner.edge_visits(e0));
  EXPECT_NEAR(planner.edge_mean(e0), 0.1, 4.0 * 0.1 / std::sqrt(n));
}

TEST(UctConfig, ValidatesEveryField) {
  auto invalid = [](auto mutate) {
    UctConfig config;
    mutate(config);
    return [config] { config.validate(); };
  };
  EXPECT_NO_THROW(UctConfig{}.validate());
  EXPECT_THROW(invalid([](UctConfig& c) { c.c = -1.0; })(), InvalidArgument);
  EXPECT_THROW(invalid([](UctConfig& c) { c.c = std::nan(""); })(), InvalidArgument);
  EXPECT_THROW(invalid([](UctConfig& c) { c.gamma = 0.0; })(), InvalidArgument);
  EXPECT_THROW(invalid([](UctConfig& c) { c.gamma = 1.0; })(), InvalidArgument);
  EXPECT_THROW(invalid([](UctConfig& c) { c.budget = 0; })(), InvalidArgument);
  EXPECT_THROW(invalid([](UctConfig& c) { c.rollout = -1; })(), InvalidArgument);
  EXPECT_THROW(invalid([](UctConfig& c) { c.horizon = 0; })(), InvalidArgument);
  EXPECT_THROW(invalid([](UctConfig& c) { c.max_nodes = 0; })(), InvalidArgument);
  const TabularModel chain = make_chain(3, 0.5);
  UctConfig bad;
  bad.gamma = 1.5;
  EXPECT_THROW(UctPlanner<TabularModel>(chain, bad), InvalidArgument);
}

TEST(UctConfig, FromJson) {
  const UctConfig config = UctConfig::from_json(
      nlohmann::json{{"c", 2.5}, {"gamma", 0.9}, {"budget", 100}, {"rollout", 3}, {"horizon", 7}, {"seed", 9}});
  EXPECT_EQ(config.c, 2.5);
  EXPECT_EQ(config.gamma, 0.9);
  EXPECT_EQ(config.budget, 100u);
  EXPECT_EQ(config.rollout, 3);
  EXPECT_EQ(config.horizon, 7);
  EXPECT_EQ(config.seed, 9u);
  EXPECT_EQ(config.max_nodes, UctConfig{}.max_nodes);
  const UctConfig round_trip = UctConfig::from_json(config.to_json());
  EXPECT_EQ(round_trip.to_json(), config.to_json());

  try {
    UctConfig::from_json(nlohmann::json{{"exploration", 1.0}});
    FAIL() << "unknown key accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("exploration"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("rollout"));  // the allowed keys are listed
  }
  EXPECT_THROW(UctConfig::from_json(nlohmann::json{{"budget", "many"}}), InvalidArgument);
  EXPECT_THROW(UctConfig::from_json(nlohmann::json{{"budget", 1.5}}), InvalidArgument);
  EXPECT_THROW(UctConfig::from_json(nlohmann::json{{"gamma", 1.0}}), InvalidArgument);
  EXPECT_THROW(UctConfig::from_json(nlohmann::json::array()), InvalidArgument);
}

}  // namespace
}  // namespace aags
