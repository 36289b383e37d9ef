// Tests of the GBOP planner (include/aags/planners/gbop.hpp; docs/ALGORITHMS.md §7).
#include "aags/planners/gbop.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "aags/env/sailing.hpp"
#include "aags/env/textbook.hpp"
#include "aags/error.hpp"
#include "same_decision.hpp"
#include "test_models.hpp"
#include "value_iteration_oracle.hpp"

namespace aags {
namespace {

using testing::CountingModel;
using testing::GridModel;
using testing::GridState;
using testing::TabularModel;
using testing::TabularOutcome;

template <class F>
std::string invalid_message(F&& f) {
  try {
    f();
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "<no InvalidArgument thrown>";
}

TEST(GbopConfig, ValidationAndJson) {
  EXPECT_NO_THROW(GbopConfig{}.validate());
  const auto with = [](auto mutate) {
    GbopConfig c;
    mutate(c);
    return invalid_message([&] { c.validate(); });
  };
  EXPECT_NE(with([](GbopConfig& c) { c.gamma = 1.0; }).find("gamma"), std::string::npos);
  EXPECT_NE(with([](GbopConfig& c) { c.gamma = -0.5; }).find("gamma"), std::string::npos);
  EXPECT_NE(with([](GbopConfig& c) { c.budget = 0; }).find("budget"), std::string::npos);
  EXPECT_NE(with([](GbopConfig& c) { c.horizon = 0; }).find("horizon"), std::string::npos);
  EXPECT_NE(with([](GbopConfig& c) { c.max_nodes = 0; }).find("max_nodes"), std::string::npos);

  const GbopConfig c = GbopConfig::from_json(nlohmann::json::parse(R"({"budget": 77, "horizon": 3, "seed": 9})"));
  EXPECT_EQ(c.budget, 77u);
  EXPECT_EQ(c.horizon, 3);
  EXPECT_EQ(c.seed, 9u);
  EXPECT_EQ(c.gamma, 0.95);
  const std::string unknown = invalid_message([] { GbopConfig::from_json(nlohmann::json::parse(R"({"alpha": 0.5})")); });
  EXPECT_NE(unknown.find("alpha"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("reuse_graph"), std::string::npos) << unknown;
  EXPECT_NE(invalid_message([] { GbopConfig::from_json(nlohmann::json::parse(R"({"gamma": "high"})")); }).find("gamma"),
            std::string::npos);
  EXPECT_EQ(GbopConfig::from_json(c.to_json()).budget, 77u);
}

GbopConfig small_config(std::uint64_t budget, int horizon, std::uint64_t seed = 3) {
  GbopConfig c;
  c.gamma = 0.9;
  c.budget = budget;
  c.horizon = horizon;
  c.seed = seed;
  return c;
}

// Value iteration with KL-ball bounds on the planner's final graph, radius log(n)/N(s,a).
template <class Planner>
void expect_matches_kl_oracle(const Planner& planner) {
  const testing::OracleMdp mdp = testing::graph_to_oracle_mdp(planner.graph());
  const double beta = std::log(static_cast<double>(planner.graph_samples()));
  const auto oracle = testing::kl_value_iteration(
      mdp, [&](std::uint64_t count) { return beta / static_cast<double>(count); }, planner.config().gamma,
      planner.v_min(), planner.v_max());
  ASSERT_TRUE(oracle.converged);
  EXPECT_TRUE(planner.statistics().final_converged);
  // Final value iteration to 1e-9 of a γ-contraction: within γ/(1-γ)·1e-9 of the fixed point.
  const double bound = 1e-7;
  for (NodeId n = 0; n < planner.graph().size(); ++n) {
    EXPECT_NEAR(planner.node_bounds(n).lower, oracle.lower[n], bound) << "node " << n;
    EXPECT_NEAR(planner.node_bounds(n).upper, oracle.upper[n], bound) << "node " << n;
    for (std::size_t a = 0; a < planner.graph().num_actions(n); ++a) {
      const Interval q = planner.edge_bounds(planner.graph().edge_id(n, a));
      EXPECT_NEAR(q.lower, oracle.q_lower[n][a], bound);
      EXPECT_NEAR(q.upper, oracle.q_upper[n][a], bound);
    }
  }
}

TEST(Gbop, BoundsAreTheKlFixedPointOnAStochasticCyclicMdp) {
  const TabularModel model = testing::make_stochastic();
  GbopPlanner planner(model, small_config(300, 8));
  const Decision d = planner.plan(0);
  EXPECT_EQ(d.nodes, 3u);
  EXPECT_EQ(planner.graph_samples(), 300u);
  expect_matches_kl_oracle(planner);
  for (std::size_t a = 0; a < 2; ++a) {
    EXPECT_LE(d.actions[a].lower, d.actions[a].upper);
    EXPECT_EQ(d.actions[a].value, d.actions[a].lower);
  }
}

TEST(Gbop, BoundsAreTheKlFixedPointOnACyclicGridAndTheChain) {
  const GridModel grid(4, 4, {3, 3});
  GbopPlanner grid_planner(grid, small_config(400, 10));
  grid_planner.plan(GridState{0, 0});
  expect_matches_kl_oracle(grid_planner);
  const TabularModel chain = testing::make_chain(5, 0.2);
  GbopPlanner chain_planner(chain, small_config(200, 6));
  chain_planner.plan(0);
  expect_matches_kl_oracle(chain_planner);
}

TEST(Gbop, OneSampleGivesTheEmpiricalBackup) {
  // Budget 1: one pair sampled once, n = 1, radius log(1)/1 = 0, so the ball is {p̂}: the
  // sampled action's Q⁺ = Q⁻ = its reward + γ·(bound of the successor), the other keeps
  // [V_min, V_max] = [0, 10]. Chain: quit pays 0.2 (terminal): Q = 0.2; advance reaches an
  // unexpanded node: Q⁻ = 0 + 0.9·0, Q⁺ = 0 + 0.9·10 = 9.
  const TabularModel chain = testing::make_chain(4, 0.2);
  for (std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    GbopPlanner planner(chain, small_config(1, 5, seed));
    const Decision d = planner.plan(0);
    ASSERT_EQ(d.samples, 1u);
    const std::size_t sampled = d.actions[0].count == 1 ? 0 : 1;
    const std::size_t other = 1 - sampled;
    EXPECT_EQ(d.actions[other].count, 0u);
    EXPECT_EQ(d.actions[other].lower, 0.0);
    EXPECT_DOUBLE_EQ(d.actions[other].upper, 10.0);
    if (sampled == 0) {
      EXPECT_NEAR(d.actions[0].lower, 0.2, 1e-12);
      EXPECT_NEAR(d.actions[0].upper, 0.2, 1e-12);
      EXPECT_EQ(d.action, 0);  // argmax Q⁻: 0.2 > 0
    } else {
      EXPECT_NEAR(d.actions[1].lower, 0.0, 1e-12);
      EXPECT_NEAR(d.actions[1].upper, 9.0, 1e-12);
    }
  }
}

TEST(Gbop, FindsTheUniqueOptimalFirstActionOnTheChain) {
  const TabularModel model = testing::make_chain(4, 0.2);
  ASSERT_GT(model.optimal_q(0.9)[0][1], model.optimal_q(0.9)[0][0]);
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    GbopPlanner planner(model, small_config(500, 10, seed));
    EXPECT_EQ(planner.plan(0).action, 1) << "seed " << seed;
  }
}

TEST(Gbop, EveryStepCallsTheModelAndTheBudgetIsExact) {
  const CountingModel<TabularModel> model(testing::make_stochastic());
  const CountingModel<GridModel> grid(GridModel(5, 5, {4, 4}));
  for (std::uint64_t budget : {1u, 3u, 10u, 99u, 250u}) {
    model.reset_calls();
    GbopPlanner planner(model, small_config(budget, 7));
    const Decision d = planner.plan(0);
    EXPECT_EQ(d.samples, budget);
    EXPECT_EQ(model.calls(), budget);
    EXPECT_EQ(d.trajectories, (budget + 6) / 7);  // no terminal state: full-length trajectories
    grid.reset_calls();
    GbopPlanner grid_planner(grid, small_config(budget, 7));
    EXPECT_EQ(grid_planner.plan(GridState{2, 2}).samples, budget);
    EXPECT_EQ(grid.calls(), budget);
  }
}

TEST(Gbop, SameSeedGivesIdenticalDecisionsAndStatistics) {
  const TabularModel model = testing::make_stochastic();
  const auto run = [&](std::uint64_t seed) {
    GbopPlanner planner(model, small_config(150, 6, seed));
    std::vector<Decision> out;
    for (int s : {0, 2, 1}) out.push_back(planner.plan(s));
    return out;
  };
  const auto a = run(8), b = run(8);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].action, b[i].action);
    EXPECT_EQ(a[i].samples, b[i].samples);
    EXPECT_EQ(a[i].nodes, b[i].nodes);
    EXPECT_EQ(a[i].trajectories, b[i].trajectories);
    for (std::size_t j = 0; j < a[i].actions.size(); ++j) {
      EXPECT_EQ(a[i].actions[j].lower, b[i].actions[j].lower);
      EXPECT_EQ(a[i].actions[j].upper, b[i].actions[j].upper);
      EXPECT_EQ(a[i].actions[j].count, b[i].actions[j].count);
    }
  }
}

TEST(Gbop, NodeLimitIsReported) {
  const GridModel model(10, 10, {9, 9});
  GbopConfig c = small_config(300, 20);
  c.max_nodes = 4;
  GbopPlanner planner(model, c);
  const Decision d = planner.plan(GridState{5, 5});
  EXPECT_TRUE(d.node_limit_reached);
  EXPECT_EQ(d.nodes, 4u);
  EXPECT_LT(d.samples, 300u);
}

// ---- Edges of many outcomes (their problems kept as moments, gbop.hpp) ------------------

// A root whose two actions each lead to one of `width` states uniformly (overlapping ranges,
// so states have one or two root parents); each state ends or moves to one of three hubs,
// which end. Root edges collect hundreds of outcomes, and a hub's change reaches the root
// through hundreds of states. With thousands of states a root edge's successors are mostly
// sampled once, so their lower bounds all lie near V_min (a radius of log n), and the root's
// lower values spread by the rewards only. Rewards in [0, 1], declared bounds [-10, 1]: as on
// sailing (V in [-7607, 20906], the root's lower values within 8 of each other), V_min lies
// far from them, which is where the moments' series applies (kl_ball.hpp).
TabularModel make_wide(int width) {
  const int states = width + width / 2, hub = states + 1, end = hub + 3;  // `end`: after a terminal step
  std::vector<std::vector<std::vector<TabularOutcome>>> table(static_cast<std::size_t>(end) + 1);
  std::vector<TabularOutcome> first, second;
  for (int i = 1; i <= width; ++i) first.push_back({1.0 / width, i, 0.1 + 0.8 * (i % 7) / 6.0, false});
  for (int i = width / 2 + 1; i <= states; ++i) second.push_back({1.0 / width, i, 0.05 * (i % 11) / 10.0, false});
  table[0] = {first, second};
  for (int i = 1; i <= states; ++i) {
    table[static_cast<std::size_t>(i)] = {{{0.5, hub + i % 3, 0.6, false}, {0.5, end, (i % 3) / 2.0, true}},
                                          {{1.0, end, 0.2 + 0.6 * ((i * 13) % 10) / 9.0, true}}};
  }
  for (int h = 0; h < 3; ++h) {
    table[static_cast<std::size_t>(hub + h)] = {{{0.7, end, 0.1 * h, true}, {0.3, end, 1.0, true}}, {{1.0, end, 0.5, true}}};
  }
  return TabularModel(std::move(table), {-10.0, 1.0});
}

// Both ways of an edge of many outcomes are taken: the series for the lower problem (values
// near V_min + the rewards, V_min far below), the direct solver on the cached values for the
// upper one (values within 1 of V_max).
TEST(Gbop, EdgesOfManyOutcomesKeepTheKlFixedPoint) {
  const TabularModel model = make_wide(2000);
  GbopPlanner planner(model, small_config(5000, 3));
  planner.plan(0);
  EXPECT_GE(planner.graph().edge(0, 0).successors.size(), 4 * GbopPlanner<TabularModel>::kIncrementalOutcomes);
  EXPECT_GT(planner.statistics().moment_solves, 1000u);
  EXPECT_GT(planner.statistics().moment_fallbacks, 1000u);
  expect_matches_kl_oracle(planner);
}

// The moments' bounds are the direct solver's to its rounding: with them on and off, the same
// trajectories (decisions, samples, nodes) and every bound within 1e-12 of the values' scale,
// over two decisions that reuse the graph on the wide model (the second continues the first's
// edges and moments), and one decision on 40 × 40 sailing (root edges of ~300 outcomes).
template <class M>
void expect_moments_give_the_direct_bounds(const M& model, GbopConfig config, const std::vector<typename M::State>& roots) {
  config.reuse_graph = true;
  GbopPlanner with(model, config), without(model, config);
  without.set_incremental_large_edges(false);
  const double scale = std::max(std::abs(with.v_min()), std::abs(with.v_max()));
  std::uint64_t moment_solves = 0;
  for (const auto& root : roots) {
    const Decision a = with.plan(root), b = without.plan(root);
    moment_solves += with.statistics().moment_solves;
    ASSERT_EQ(a.action, b.action);
    ASSERT_EQ(a.samples, b.samples);
    ASSERT_EQ(a.nodes, b.nodes);
    ASSERT_EQ(a.trajectories, b.trajectories);
    EXPECT_EQ(without.statistics().moment_solves, 0u);
    for (NodeId n = 0; n < with.graph().size(); ++n) {
      ASSERT_NEAR(with.node_bounds(n).lower, without.node_bounds(n).lower, 1e-12 * scale) << "node " << n;
      ASSERT_NEAR(with.node_bounds(n).upper, without.node_bounds(n).upper, 1e-12 * scale) << "node " << n;
      for (std::size_t e = 0; e < with.graph().num_actions(n); ++e) {
        const EdgeId id = with.graph().edge_id(n, e);
        ASSERT_NEAR(with.edge_bounds(id).lower, without.edge_bounds(id).lower, 1e-12 * scale) << "node " << n;
        ASSERT_NEAR(with.edge_bounds(id).upper, without.edge_bounds(id).upper, 1e-12 * scale) << "node " << n;
      }
    }
  }
  EXPECT_GT(moment_solves, 0u);
}

TEST(Gbop, EdgesOfManyOutcomesGiveTheDirectSolversBounds) {
  expect_moments_give_the_direct_bounds(make_wide(2000), small_config(5000, 3), std::vector<int>{0, 0});
  SailingConfig sailing;  // the paper's 40 × 40
  sailing.seed = 4;
  const Sailing env(sailing);
  GbopConfig c;
  c.budget = 50000;
  c.horizon = 50;
  expect_moments_give_the_direct_bounds(env, c, std::vector<SailingState>{env.initial_state()});
}


// Keeping the KL problems whose inputs have not changed since the node's previous backup in
// the same epoch of n (header: the clean rule) must leave the search exactly as solving every
// problem at every backup: the same decisions, the same number of recomputations and every
// node's and edge's bounds bit for bit, over consecutive decisions with and without
// reuse_graph, on models with cycles and self-loops (stochastic), a node without actions
// reached by a non-terminal step (the corridor variant below), a deterministic cyclic grid,
// and sailing (a tree: nothing to keep beyond the root's re-backups).
template <class Model, class State>
void expect_keeping_clean_problems_changes_nothing(const Model& model, GbopConfig c, const std::vector<State>& starts) {
  for (const bool reuse : {false, true}) {
    c.reuse_graph = reuse;
    GbopPlanner keeping(model, c), solving(model, c);
    solving.set_keep_clean_edges(false);
    std::uint64_t kept = 0;
    for (const State& s : starts) {
      const Decision a = keeping.plan(s), b = solving.plan(s);
      testing::expect_same_decision(a, b);
      kept += keeping.statistics().problems_kept;
      EXPECT_EQ(solving.statistics().problems_kept, 0u);
      EXPECT_EQ(keeping.statistics().recomputations, solving.statistics().recomputations);
      EXPECT_EQ(keeping.statistics().final_sweeps, solving.statistics().final_sweeps);
      const auto& g = keeping.graph();
      ASSERT_EQ(g.size(), solving.graph().size());
      for (NodeId n = 0; n < g.size(); ++n) {
        ASSERT_EQ(keeping.node_bounds(n).lower, solving.node_bounds(n).lower) << "node " << n;
        ASSERT_EQ(keeping.node_bounds(n).upper, solving.node_bounds(n).upper) << "node " << n;
        for (std::size_t i = 0; i < g.num_actions(n); ++i) {
          const EdgeId e = g.edge_id(n, i);
          ASSERT_EQ(keeping.edge_bounds(e).lower, solving.edge_bounds(e).lower) << "edge " << e;
          ASSERT_EQ(keeping.edge_bounds(e).upper, solving.edge_bounds(e).upper) << "edge " << e;
        }
      }
    }
    EXPECT_GT(kept, 0u) << "no problem was kept: the comparison would show nothing";
  }
}

// A corridor whose goal is entered by a non-terminal step and has no actions: its bounds go
// from [V_min, V_max] to [0, 0] outside GBOP's backups (the skeleton's recompute).
class OpenGoalCorridor {
 public:
  using State = int;
  std::vector<Action> actions(const State& s) const {
    if (s == 5) return {};
    return {0, 1};
  }
  Transition<State> step(const State& s, Action a, Rng& rng) const {
    const int next = a == 1 && rng.uniform() < 0.7 ? s + 1 : std::max(0, s - 1);
    return {next, next == 5 ? 1.0 : 0.1, false};
  }
  RewardBounds reward_bounds() const { return {0.0, 1.0}; }
};

TEST(Gbop, KeepingCleanProblemsChangesNoBound) {
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    GbopConfig c = small_config(600, 8, seed);
    expect_keeping_clean_problems_changes_nothing(testing::make_stochastic(), c, std::vector<int>{0, 1, 2, 0});
    expect_keeping_clean_problems_changes_nothing(OpenGoalCorridor{}, c, std::vector<int>{0, 3, 4});
    expect_keeping_clean_problems_changes_nothing(testing::WindyCorridor(8), c, std::vector<int>{0, 2});
    c.horizon = 20;
    expect_keeping_clean_problems_changes_nothing(GridModel(5, 5, {4, 4}), c,
                                                  std::vector<GridState>{{0, 0}, {2, 3}, {2, 3}});
  }
  // The textbook environments at the paper's parameters and budget 10³ (their first decision
  // is where the rule keeps most, docs/BENCHMARKS.md "Small models").
  for (const auto& [name, config] : {std::pair<const char*, nlohmann::json>{"frozenlake", nlohmann::json::object()},
                                     {"gambler", {{"goal", 16}, {"start", 5}}},
                                     {"riverswim", nlohmann::json::object()},
                                     {"sixarms", nlohmann::json::object()},
                                     {"cliff", {{"slip", 0.1}}},
                                     {"corridor", nlohmann::json::object()}}) {
    SCOPED_TRACE(name);
    const FiniteMdp env = make_textbook(name, config);
    GbopConfig c;
    c.budget = 1000;
    expect_keeping_clean_problems_changes_nothing(env, c, std::vector<FiniteState>{env.initial_state(), env.initial_state()});
  }
  SailingConfig sailing;  // the paper's 40 × 40
  sailing.seed = 4;
  const Sailing env(sailing);
  GbopConfig c;
  c.budget = 3000;
  Rng rng(9);
  const SailingState next = env.step(env.initial_state(), 0, rng).next;
  expect_keeping_clean_problems_changes_nothing(env, c, std::vector<SailingState>{env.initial_state(), next});
}

}  // namespace
}  // namespace aags
