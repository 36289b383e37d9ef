// Tests of the AAGS planner (include/aags/planners/aags.hpp; docs/ALGORITHMS.md §6, paper Alg. 2).
#include "aags/planners/aags.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "aags/env/sailing.hpp"
#include "aags/error.hpp"
#include "aags/interrupt.hpp"
#include "paper_rules.hpp"
#include "same_decision.hpp"
#include "test_models.hpp"
#include "value_iteration_oracle.hpp"

namespace aags {
namespace {

using testing::CountedModel;
using testing::CountingModel;
using testing::GridModel;
using testing::GridState;
using testing::HashCollider;
using testing::TabularModel;
using testing::TabularOutcome;

// ---- Config ---------------------------------------------------------------------------

template <class F>
std::string invalid_message(F&& f) {
  try {
    f();
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "<no InvalidArgument thrown>";
}

TEST(AagsConfig, DefaultsArePaperValuesAndValid) {
  const AagsConfig c;
  EXPECT_EQ(c.gamma, 0.95);
  EXPECT_EQ(c.epsilon, 0.2);
  EXPECT_EQ(c.confidence, 0.9);
  EXPECT_EQ(c.budget, 500u);
  EXPECT_EQ(c.horizon, 50);
  EXPECT_EQ(c.k_max, 12);
  EXPECT_FALSE(c.reuse_graph);
  EXPECT_NO_THROW(c.validate());
}

TEST(AagsConfig, ValidateNamesTheBadField) {
  const auto with = [](auto mutate) {
    AagsConfig c;
    mutate(c);
    return invalid_message([&] { c.validate(); });
  };
  EXPECT_NE(with([](AagsConfig& c) { c.alpha = -0.1; }).find("alpha"), std::string::npos);
  EXPECT_NE(with([](AagsConfig& c) { c.alpha = 1.5; }).find("alpha"), std::string::npos);
  EXPECT_NE(with([](AagsConfig& c) { c.gamma = 1.0; }).find("gamma"), std::string::npos);
  EXPECT_NE(with([](AagsConfig& c) { c.gamma = 0.0; }).find("gamma"), std::string::npos);
  EXPECT_NE(with([](AagsConfig& c) { c.epsilon = 0.0; }).find("epsilon"), std::string::npos);
  EXPECT_NE(with([](AagsConfig& c) { c.epsilon = 1.01; }).find("epsilon"), std::string::npos);
  EXPECT_NE(with([](AagsConfig& c) { c.confidence = 1.0; }).find("confidence"), std::string::npos);
  EXPECT_NE(with([](AagsConfig& c) { c.confidence = 0.0; }).find("confidence"), std::string::npos);
  EXPECT_NE(with([](AagsConfig& c) { c.budget = 0; }).find("budget"), std::string::npos);
  EXPECT_NE(with([](AagsConfig& c) { c.horizon = 0; }).find("horizon"), std::string::npos);
  EXPECT_NE(with([](AagsConfig& c) { c.k_max = 1; }).find("k_max"), std::string::npos);
  EXPECT_NE(with([](AagsConfig& c) { c.k_max = 17; }).find("k_max"), std::string::npos);
  EXPECT_NE(with([](AagsConfig& c) { c.max_nodes = 0; }).find("max_nodes"), std::string::npos);
  EXPECT_NE(with([](AagsConfig& c) { c.dist2belief = "lp"; }).find("dist2belief"), std::string::npos);
  EXPECT_NE(with([](AagsConfig& c) { c.confidence_model = "magic"; }).find("magic"), std::string::npos);
  EXPECT_NE(with([](AagsConfig& c) { c.max_idle_trajectories = 0; }).find("max_idle_trajectories"), std::string::npos);
  EXPECT_NE(with([](AagsConfig& c) { c.alpha = NAN; }).find("alpha"), std::string::npos);
  EXPECT_EQ(with([](AagsConfig& c) { c.alpha = 1.0; }), "<no InvalidArgument thrown>");
  EXPECT_EQ(with([](AagsConfig& c) { c.epsilon = 1.0; }), "<no InvalidArgument thrown>");
}

TEST(AagsConfig, FromJsonOverridesDefaultsAndRejectsUnknownKeys) {
  const AagsConfig c = AagsConfig::from_json(nlohmann::json::parse(
      R"({"alpha": 0.25, "budget": 1000, "horizon": 10, "confidence_model": "hoeffding", "reuse_graph": true,
          "dist2belief": "pinv", "seed": 7})"));
  EXPECT_EQ(c.alpha, 0.25);
  EXPECT_EQ(c.budget, 1000u);
  EXPECT_EQ(c.horizon, 10);
  EXPECT_EQ(c.confidence_model, "hoeffding");
  EXPECT_TRUE(c.reuse_graph);
  EXPECT_EQ(c.dist2belief, "pinv");
  EXPECT_EQ(c.seed, 7u);
  EXPECT_EQ(c.gamma, 0.95);  // untouched default

  const std::string unknown = invalid_message([] { AagsConfig::from_json(nlohmann::json::parse(R"({"alfa": 1})")); });
  EXPECT_NE(unknown.find("alfa"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("alpha"), std::string::npos) << unknown;  // lists the allowed keys
  EXPECT_NE(unknown.find("max_idle_trajectories"), std::string::npos) << unknown;

  EXPECT_NE(invalid_message([] { AagsConfig::from_json(nlohmann::json::parse(R"({"budget": "many"})")); }).find("budget"),
            std::string::npos);
  EXPECT_NE(invalid_message([] { AagsConfig::from_json(nlohmann::json::parse(R"({"horizon": 2.5})")); }).find("horizon"),
            std::string::npos);
  EXPECT_NE(invalid_message([] { AagsConfig::from_json(nlohmann::json::parse(R"({"alpha": 2})")); }).find("alpha"),
            std::string::npos);
  EXPECT_NE(invalid_message([] { AagsConfig::from_json(nlohmann::json::parse("[1, 2]")); }).find("object"),
            std::string::npos);

  AagsConfig round;
  round.alpha = 0.75;
  round.max_nodes = 1234;
  const AagsConfig back = AagsConfig::from_json(round.to_json());
  EXPECT_EQ(back.alpha, 0.75);
  EXPECT_EQ(back.max_nodes, 1234u);
}

// ---- Helpers --------------------------------------------------------------------------

// The paper's rules (profile paper): these tests check Alg. 2 as specified; the consistent
// profile, the default, has its own tests at the end (AagsConsistent).
AagsConfig small_config(double alpha, std::uint64_t budget, int horizon) {
  AagsConfig c = AagsConfig::from_json(nlohmann::json{{"profile", "paper"}});
  c.alpha = alpha;
  c.budget = budget;
  c.horizon = horizon;
  c.gamma = 0.9;
  c.seed = 11;
  return c;
}

// The oracle's value iteration on the planner's own final graph, with the planner's rule for
// a* (the first action whose H is within the planner's tolerance of the greatest).
// node_bound selects the oracle's node rule; with released_node_init or released_horizon_leaf
// a node none of whose actions is sampled keeps the value it was given (pinned in the
// oracle at the planner's; the direct tests below check those values).
template <class Planner>
testing::OracleResult oracle_for(const Planner& planner) {
  const AagsConfig& c = planner.config();
  Dist2Belief d2b(c.dist2belief_options(), ConfidenceModel::from_name(c.confidence_model), std::nullopt,
                  c.belief_rules());
  const testing::OracleMdp mdp = testing::graph_to_oracle_mdp(planner.graph());
  const testing::OracleNodeBound rule = c.node_bound == "max"       ? testing::OracleNodeBound::kMax
                                        : c.node_bound == "sampled" ? testing::OracleNodeBound::kSampled
                                                                    : testing::OracleNodeBound::kHurwicz;
  std::vector<std::optional<Interval>> fixed(planner.graph().size());
  if (c.released_node_init || c.released_horizon_leaf) {
    for (NodeId n = 1; n < planner.graph().size(); ++n) fixed[n] = planner.node_bounds(n);  // root: never pinned
  }
  return testing::hurwicz_value_iteration(mdp, d2b, c.alpha, c.gamma, planner.v_min(), planner.v_max(), 1e-13,
                                          200000, planner.tolerance(), rule, fixed,
                                          c.belief == "imprecise_dirichlet" ? c.idm_strength : 0.0);
}

// A ring of `size` states, two actions: action a moves 1 + a or 2 + a cells on (probability
// 1/2 each), reward `reward`, reward bounds [0, 1], nothing terminal (python/bench_overhead.py's
// model). With reward 1/2 and α = 1/2, L + U = V_min + V_max holds at every fixed point by
// symmetry, so H = (V_min + V_max)/2 for every action: all actions tie in exact arithmetic.
TabularModel make_ring(int size, double reward) {
  std::vector<std::vector<std::vector<testing::TabularOutcome>>> table(static_cast<std::size_t>(size));
  for (int s = 0; s < size; ++s) {
    for (int a = 0; a < 2; ++a) {
      table[static_cast<std::size_t>(s)].push_back(
          {{0.5, (s + 1 + a) % size, reward, false}, {0.5, (s + 2 + a) % size, reward, false}});
    }
  }
  return TabularModel(std::move(table), {0.0, 1.0});
}

// Checks every node and every edge of the final graph against the oracle. With the drift
// below τ(s) at every node (each node's parents were computed with children values that
// are at most 2τ away), the error of a policy-consistent approximate fixed point is at
// most 2·γ/(1-γ)·max τ.
template <class Planner>
void expect_matches_oracle(const Planner& planner, double slack_factor = 1.0) {
  const testing::OracleResult oracle = oracle_for(planner);
  ASSERT_TRUE(oracle.converged);
  const auto& graph = planner.graph();
  const double gamma = planner.config().gamma;
  double max_tau = 0.0;
  for (NodeId n = 0; n < graph.size(); ++n) max_tau = std::max(max_tau, planner.node_threshold(n));
  const double bound = slack_factor * 2.0 * gamma / (1.0 - gamma) * max_tau + 1e-9;
  const NodeId root = planner.root();
  if (std::getenv("AAGS_TEST_VERBOSE") != nullptr) {
    std::printf("max tau %.3g bound %.3g |dL| %.3g |dU| %.3g\n", max_tau, bound,
                std::abs(planner.node_bounds(root).lower - oracle.lower[root]),
                std::abs(planner.node_bounds(root).upper - oracle.upper[root]));
  }
  EXPECT_NEAR(planner.node_bounds(root).lower, oracle.lower[root], bound);
  EXPECT_NEAR(planner.node_bounds(root).upper, oracle.upper[root], bound);
  for (NodeId n = 0; n < graph.size(); ++n) {
    // Nodes off every trajectory since creation keep V_min / V_max, like the oracle's.
    EXPECT_NEAR(planner.node_bounds(n).lower, oracle.lower[n], bound) << "node " << n;
    EXPECT_NEAR(planner.node_bounds(n).upper, oracle.upper[n], bound) << "node " << n;
  }
}

// ---- Exact oracle ---------------------------------------------------------------------

class AagsOracle : public ::testing::TestWithParam<double> {};

TEST_P(AagsOracle, ExactPropagationReachesTheFixedPointOnAStochasticCyclicMdp) {
  const TabularModel model = testing::make_stochastic();
  AagsConfig c = small_config(GetParam(), 400, 8);
  c.beta_scale = 0.0;  // threshold = tolerance only
  c.tolerance = 1e-11;
  AagsPlanner planner(model, c);
  const Decision d = planner.plan(0);
  EXPECT_EQ(d.nodes, 3u);
  EXPECT_GT(d.samples, 20u);
  EXPECT_EQ(planner.statistics().propagation_cutoffs, 0u);
  expect_matches_oracle(planner);
  // The bound 2γ/(1-γ)·τ is 2e-10 here: the backpropagation computes the fixed point.
  const auto oracle = oracle_for(planner);
  EXPECT_NEAR(planner.node_bounds(0).lower, oracle.lower[0], 1e-8);
  EXPECT_NEAR(planner.node_bounds(0).upper, oracle.upper[0], 1e-8);
  for (std::size_t a = 0; a < 2; ++a) {
    const Interval q = planner.edge_bounds(planner.graph().edge_id(0, a));
    EXPECT_NEAR(q.lower, oracle.q_lower[0][a], 1e-8);
    EXPECT_NEAR(q.upper, oracle.q_upper[0][a], 1e-8);
    EXPECT_EQ(d.actions[a].lower, q.lower);
    EXPECT_EQ(d.actions[a].upper, q.upper);
    EXPECT_DOUBLE_EQ(d.actions[a].value, hurwicz(q, GetParam()));
  }
}

// beta_scale 0: exact to 2γ/(1-γ)·1e-9; beta_scale 1: the paper's β, within its bound.
TEST_P(AagsOracle, GridBoundsMatchTheFixedPoint) {
  const GridModel model(4, 4, {3, 3});
  for (double beta_scale : {0.0, 1.0}) {
    AagsConfig c = small_config(GetParam(), 300, 10);
    c.beta_scale = beta_scale;
    AagsPlanner planner(model, c);
    planner.plan(GridState{0, 0});
    expect_matches_oracle(planner);
  }
}

TEST_P(AagsOracle, ChainBoundsMatchTheFixedPoint) {
  const TabularModel model = testing::make_chain(5, 0.2);
  for (double beta_scale : {0.0, 1.0}) {
    AagsConfig c = small_config(GetParam(), 500, 6);
    c.beta_scale = beta_scale;
    AagsPlanner planner(model, c);
    planner.plan(0);
    expect_matches_oracle(planner);
  }
}

INSTANTIATE_TEST_SUITE_P(Alphas, AagsOracle, ::testing::Values(0.0, 0.3, 0.5, 1.0));

// The belief-function variants (confidence_outcomes, belief, released_frame,
// released_intervals; docs/PLANNERS.md) change only which belief function an edge's counts
// give, so the oracle (built with the same rules) must still be met exactly. released_merge
// bins by value, not by counts: the oracle's count-keyed belief functions do not apply to it
// (its own test is in belief_variants_test.cpp).
struct BeliefVariant {
  const char* name;
  const char* json;
};
class AagsOracleVariant : public ::testing::TestWithParam<std::tuple<double, BeliefVariant>> {};

TEST_P(AagsOracleVariant, StochasticCyclicMdpMatchesTheFixedPoint) {
  const auto& [alpha, variant] = GetParam();
  const TabularModel model = testing::make_stochastic();
  AagsConfig c = AagsConfig::parameters().from_json(nlohmann::json::parse(variant.json), testing::paper_rules());
  c.alpha = alpha;
  c.budget = 400;
  c.horizon = 8;
  c.gamma = 0.9;
  c.seed = 11;
  c.beta_scale = 0.0;
  c.tolerance = 1e-11;
  AagsPlanner planner(model, c);
  planner.plan(0);
  expect_matches_oracle(planner);
}

INSTANTIATE_TEST_SUITE_P(
    Variants, AagsOracleVariant,
    ::testing::Combine(
        ::testing::Values(0.0, 0.5, 1.0),
        ::testing::Values(BeliefVariant{"calibrated_two", R"({"confidence_model": "calibrated"})"},
                          BeliefVariant{"calibrated_k_max", R"({"confidence_model": "calibrated", "confidence_outcomes": "k_max"})"},
                          BeliefVariant{"calibrated_observed", R"({"confidence_model": "calibrated", "confidence_outcomes": "observed"})"},
                          BeliefVariant{"fixed_confidence", R"({"belief": "fixed_confidence"})"},
                          BeliefVariant{"fixed_confidence_hoeffding", R"({"belief": "fixed_confidence", "confidence_model": "hoeffding"})"},
                          BeliefVariant{"released_frame", R"({"released_frame": true})"},
                          BeliefVariant{"released_frame_intervals_pinv", R"({"released_frame": true, "released_intervals": true, "dist2belief": "pinv"})"})),
    [](const auto& info) {
      return std::string(std::get<1>(info.param).name) + "_alpha" +
             std::to_string(static_cast<int>(std::get<0>(info.param) * 10));
    });

// ---- Chain: unique optimal first action ------------------------------------------------

TEST(Aags, FindsTheUniqueOptimalFirstActionOnTheChain) {
  // Chain of length 4, quit pays 0.2 now, advancing pays 1 after 4 steps: Q*(0, advance) =
  // γ³ = 0.729 > 0.2 = Q*(0, quit) (γ = 0.9), checked against the true MDP below.
  const TabularModel model = testing::make_chain(4, 0.2);
  const auto q = model.optimal_q(0.9);
  ASSERT_GT(q[0][1], q[0][0]);
  for (double alpha : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      AagsConfig c = small_config(alpha, 500, 10);
      c.seed = seed;
      AagsPlanner planner(model, c);
      const Decision d = planner.plan(0);
      EXPECT_EQ(d.action, 1) << "alpha " << alpha << " seed " << seed;
      EXPECT_EQ(d.actions.size(), 2u);
    }
  }
}

// ---- Attitude ---------------------------------------------------------------------------

// Root 0: action 0 pays 0.5 for sure; action 1 leads to Y (reward 0), where the one action
// pays 1 or 0 with probability 1/2. Every pair is deterministic except Y's.
TabularModel make_deep_attitude() {
  std::vector<std::vector<std::vector<testing::TabularOutcome>>> table(5);
  table[0].push_back({{1.0, 1, 0.5, true}});
  table[0].push_back({{1.0, 2, 0.0, false}});
  table[1].push_back({{1.0, 1, 0.0, true}});
  table[2].push_back({{0.5, 3, 1.0, true}, {0.5, 4, 0.0, true}});
  table[3].push_back({{1.0, 3, 0.0, true}});
  table[4].push_back({{1.0, 4, 0.0, true}});
  return TabularModel(std::move(table), {0.0, 1.0});
}

TEST(Aags, AttitudeSwitchPointMatchesTheHandDerivation) {
  // Hand derivation (docs/ALGORITHMS.md §3 steps 4, 5, 7, V_min = 0, V_max = W = 1/(1-γ)): a deterministic pair
  // sampled N times has one outcome with Bel = 1 - ε/2, the frame gets the rest, then
  // discounting by c = conf(ε, N): with c' = c(1 - ε/2),
  //   Q⁻ = c'·v,     Q⁺ = c'·v + (1 - c')·W.
  // Y's pair with counts (n₁, n₀), p = n₁/N in [ε/2, 1-ε/2] (no clipping), k = 2: m{1} =
  // c(p-ε/2), m{0} = c(1-p-ε/2), m{1,0} = cε, frame 1 - c:
  //   L(Y) = c·(p - ε/2),   U(Y) = c·(p + ε/2) + (1 - c)·W.
  // With H₀ = H₁ ⇔ (1-α)(Q⁻₀ - Q⁻₁) = α(Q⁺₁ - Q⁺₀): α* = d⁻ / (d⁻ + d⁺), d⁻ = Q⁻₀ - Q⁻₁,
  // d⁺ = Q⁺₁ - Q⁺₀. Below α* the known action wins, above it the ambiguous one.
  const TabularModel model = make_deep_attitude();
  const double gamma = 0.9, epsilon = 0.2, w = 1.0 / (1.0 - gamma);
  const ConfidenceModel conf = ConfidenceModel::from_name("logistic");

  std::vector<std::uint64_t> reference_counts;
  double alpha_star = -1.0;
  int switches = 0;
  Action previous = 0;
  for (int i = 0; i <= 100; ++i) {
    const double alpha = i / 100.0;
    AagsConfig c = small_config(alpha, 200, 5);
    c.gamma = gamma;
    c.epsilon = epsilon;
    AagsPlanner planner(model, c);
    const Decision d = planner.plan(0);
    const auto& g = planner.graph();
    const NodeId y = g.find(2);
    ASSERT_NE(y, kNoNode);
    const Edge& root0 = g.edge(0, 0);
    const Edge& root1 = g.edge(0, 1);
    const Edge& ey = g.edge(y, 0);
    // The search does not depend on α here (argmax Q⁺ never looks at α, and the only
    // α-dependent node bound, L(Y)/U(Y), comes from Y's single action).
    const std::vector<std::uint64_t> counts = {root0.count, root1.count, ey.count, ey.successors.at(0).count};
    ASSERT_EQ(ey.successors.size(), 2u);
    if (reference_counts.empty()) reference_counts = counts;
    ASSERT_EQ(counts, reference_counts);
    ASSERT_EQ(ey.successors.size(), 2u);

    const double c0 = conf.confidence(epsilon, static_cast<double>(root0.count), 1) * (1 - epsilon / 2);
    const double c1 = conf.confidence(epsilon, static_cast<double>(root1.count), 1) * (1 - epsilon / 2);
    const double cy = conf.confidence(epsilon, static_cast<double>(ey.count), 2);
    std::uint64_t n_high = 0;
    for (const Successor& o : ey.successors) n_high += o.node == g.find(3) ? o.count : 0;
    const double p = static_cast<double>(n_high) / static_cast<double>(ey.count);
    ASSERT_GE(p, epsilon / 2);
    ASSERT_LE(p, 1 - epsilon / 2);
    const double ly = cy * (p - epsilon / 2), uy = cy * (p + epsilon / 2) + (1 - cy) * w;
    const double q0_lo = c0 * 0.5, q0_hi = c0 * 0.5 + (1 - c0) * w;
    const double q1_lo = c1 * gamma * ly, q1_hi = c1 * gamma * uy + (1 - c1) * w;
    EXPECT_NEAR(d.actions[0].lower, q0_lo, 1e-9);
    EXPECT_NEAR(d.actions[0].upper, q0_hi, 1e-9);
    EXPECT_NEAR(d.actions[1].lower, q1_lo, 1e-9);
    EXPECT_NEAR(d.actions[1].upper, q1_hi, 1e-9);
    // The design: the known action has the better lower bound, the ambiguous one the better upper.
    ASSERT_GT(q0_lo, q1_lo);
    ASSERT_GT(q1_hi, q0_hi);
    const double star = (q0_lo - q1_lo) / ((q0_lo - q1_lo) + (q1_hi - q0_hi));
    if (alpha_star < 0) alpha_star = star;
    ASSERT_NEAR(star, alpha_star, 1e-12);
    if (std::abs(alpha - alpha_star) > 1e-9) {
      EXPECT_EQ(d.action, alpha < alpha_star ? 0 : 1) << "alpha " << alpha;
    }
    if (i > 0 && d.action != previous) ++switches;
    previous = d.action;
  }
  if (std::getenv("AAGS_TEST_VERBOSE") != nullptr) {
    std::printf("alpha* %.4f counts %lu %lu %lu %lu\n", alpha_star, (unsigned long)reference_counts[0],
                (unsigned long)reference_counts[1], (unsigned long)reference_counts[2], (unsigned long)reference_counts[3]);
  }
  EXPECT_EQ(switches, 1);  // monotone in α: robust → known, optimistic → ambiguous
  EXPECT_GT(alpha_star, 0.0);
  EXPECT_LT(alpha_star, 1.0);
}

// ---- Budget, termination, determinism, identity ------------------------------------------

TEST(Aags, BudgetIsNeverExceededAndEveryModelCallIsCounted) {
  const CountingModel<TabularModel> model(testing::make_stochastic());
  const CountingModel<GridModel> grid(GridModel(6, 6, {5, 5}));
  for (std::uint64_t budget : {1u, 2u, 7u, 50u, 333u}) {
    for (double alpha : {0.0, 0.5, 1.0}) {
      AagsConfig c = small_config(alpha, budget, 7);
      c.confidence_model = "hoeffding";  // many samples needed: the budget binds
      model.reset_calls();
      AagsPlanner planner(model, c);
      const Decision d = planner.plan(0);
      EXPECT_EQ(d.samples, model.calls());
      EXPECT_LE(d.samples, budget);
      EXPECT_EQ(d.samples, budget);  // nothing becomes known this fast with Hoeffding
      grid.reset_calls();
      AagsPlanner grid_planner(grid, c);
      const Decision dg = grid_planner.plan(GridState{0, 0});
      EXPECT_EQ(dg.samples, grid.calls());
      EXPECT_LE(dg.samples, budget);
    }
  }
}

TEST(Aags, TerminatesOnACyclicGridOnceEverythingIsKnown) {
  // 4×4 deterministic grid with a stay action, no terminal state, an unbounded budget:
  // the search must end by itself. Each of the 16·5 pairs needs N(ε, c_req, 1) samples to
  // become known and is never sampled from the model afterwards.
  const CountingModel<GridModel> model(GridModel(4, 4, {3, 0}));
  AagsConfig c = small_config(0.5, 1'000'000'000, 30);
  AagsPlanner planner(model, c);
  const Decision d = planner.plan(GridState{0, 0});
  const std::uint64_t needed = *ConfidenceModel::from_name(c.confidence_model).samples_needed(c.epsilon, c.confidence, 1);
  EXPECT_TRUE(planner.statistics().stopped_idle);
  EXPECT_LE(d.samples, 16 * 5 * needed);
  EXPECT_EQ(d.samples, model.calls());
  EXPECT_LE(d.nodes, 16u);
  EXPECT_EQ(d.action, 3);  // from (0,0) only east reaches the goal (3,0) in 3 steps
  expect_matches_oracle(planner);
}

// Actions tied up to rounding: a* must not follow the rounding. Before a* took ties within
// the tolerance, L and U jumped between the tied actions' bounds at each recomputation and
// every backpropagation pass ran to its cap (64·nodes + 1024 recomputations).
TEST(Aags, ActionsTiedUpToRoundingLetThePropagationSettle) {
  const TabularModel model = make_ring(20, 0.5);
  AagsConfig c = small_config(0.5, 400, 20);
  c.gamma = 0.95;
  AagsPlanner planner(model, c);
  const Decision d = planner.plan(0);
  EXPECT_EQ(d.nodes, 20u);
  EXPECT_EQ(d.samples, 400u);
  EXPECT_EQ(planner.statistics().propagation_cutoffs, 0u);
  // Settled passes stop long before the cap: a few recomputations per node and trajectory.
  EXPECT_LT(planner.statistics().recomputations, 20 * d.trajectories * d.nodes);
  const auto oracle = oracle_for(planner);
  ASSERT_TRUE(oracle.converged);
  for (std::size_t a = 0; a < 2; ++a) {
    const Interval q = planner.edge_bounds(planner.graph().edge_id(0, a));
    EXPECT_NEAR(hurwicz(q, 0.5), 0.5 * (planner.v_min() + planner.v_max()), 1e-9);  // the tie
  }
  expect_matches_oracle(planner);
  // With the reward off the midpoint the H values differ and nothing changes.
  const TabularModel off_midpoint = make_ring(20, 0.3);
  AagsPlanner off(off_midpoint, c);
  off.plan(0);
  EXPECT_EQ(off.statistics().propagation_cutoffs, 0u);
  expect_matches_oracle(off);
}

TEST(Aags, SameSeedGivesIdenticalDecisionsAndStatistics) {
  const TabularModel model = testing::make_stochastic();
  const auto run = [&](std::uint64_t seed) {
    AagsConfig c = small_config(0.4, 120, 6);
    c.seed = seed;
    AagsPlanner planner(model, c);
    std::vector<Decision> decisions;
    for (int s : {0, 1, 2, 0}) decisions.push_back(planner.plan(s));
    return decisions;
  };
  const auto a = run(5), b = run(5);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].action, b[i].action);
    EXPECT_EQ(a[i].samples, b[i].samples);
    EXPECT_EQ(a[i].nodes, b[i].nodes);
    EXPECT_EQ(a[i].trajectories, b[i].trajectories);
    ASSERT_EQ(a[i].actions.size(), b[i].actions.size());
    for (std::size_t j = 0; j < a[i].actions.size(); ++j) {
      EXPECT_EQ(a[i].actions[j].lower, b[i].actions[j].lower);
      EXPECT_EQ(a[i].actions[j].upper, b[i].actions[j].upper);
      EXPECT_EQ(a[i].actions[j].count, b[i].actions[j].count);
    }
  }
  // Decisions 0 and 3 plan from the same state with different derived seeds.
  const auto c = run(6);
  bool any_difference = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t j = 0; j < a[i].actions.size(); ++j) any_difference |= a[i].actions[j].count != c[i].actions[j].count;
  }
  EXPECT_TRUE(any_difference);
}

TEST(Aags, StatesWithCollidingHashesStayDistinct) {
  // Every state of the collider hashes to 42: a graph keyed by hash would merge them.
  const TabularModel plain = testing::make_stochastic();
  const HashCollider<TabularModel> colliding(plain);
  AagsConfig c = small_config(0.5, 200, 6);
  AagsPlanner a(plain, c);
  AagsPlanner b(colliding, c);
  const Decision da = a.plan(0);
  const Decision db = b.plan({0});
  EXPECT_EQ(db.nodes, 3u);
  EXPECT_EQ(da.nodes, db.nodes);
  EXPECT_EQ(da.action, db.action);
  EXPECT_EQ(da.samples, db.samples);
  for (std::size_t j = 0; j < da.actions.size(); ++j) {
    EXPECT_EQ(da.actions[j].lower, db.actions[j].lower);
    EXPECT_EQ(da.actions[j].count, db.actions[j].count);
  }
}

TEST(Aags, NodeLimitStopsTheSearchAndIsReported) {
  const CountingModel<GridModel> model(GridModel(10, 10, {9, 9}));
  AagsConfig c = small_config(0.5, 500, 20);
  c.max_nodes = 3;
  AagsPlanner planner(model, c);
  const Decision d = planner.plan(GridState{5, 5});
  EXPECT_TRUE(d.node_limit_reached);
  EXPECT_EQ(d.nodes, 3u);
  EXPECT_LT(d.samples, 500u);
  EXPECT_EQ(d.samples, model.calls());
}

TEST(Aags, ReusedGraphKeepsItsCounts) {
  const TabularModel model = testing::make_stochastic();
  AagsConfig c = small_config(0.5, 10, 4);
  c.confidence_model = "hoeffding";
  c.reuse_graph = true;
  AagsPlanner planner(model, c);
  const Decision first = planner.plan(0);
  const Decision second = planner.plan(0);
  const std::uint64_t total_first = first.actions[0].count + first.actions[1].count;
  const std::uint64_t total_second = second.actions[0].count + second.actions[1].count;
  EXPECT_GT(total_second, total_first);
  c.reuse_graph = false;
  AagsPlanner fresh(model, c);
  fresh.plan(0);
  const Decision again = fresh.plan(0);
  EXPECT_LE(again.actions[0].count + again.actions[1].count, 10u);
}


// Keeping the Q⁻, Q⁺ of edges whose inputs have not changed (edge_is_clean) must leave the
// search exactly as recomputing every edge at every backup: the same decisions and every
// node's and edge's bounds bit for bit, over consecutive decisions with and without
// reuse_graph, on models with cycles and self-loops (stochastic), merges (ring), a
// deterministic grid and sailing (edges of up to 16 outcomes, merged into K_max cells).
template <class Model, class State>
void expect_keeping_clean_edges_changes_nothing(const Model& model, AagsConfig c, const std::vector<State>& starts) {
  for (const bool reuse : {false, true}) {
    c.reuse_graph = reuse;
    AagsPlanner keeping(model, c), recomputing(model, c);
    recomputing.set_keep_clean_edges(false);
    std::uint64_t kept = 0;
    for (const State& s : starts) {
      const Decision a = keeping.plan(s), b = recomputing.plan(s);
      testing::expect_same_decision(a, b);
      kept += keeping.statistics().edges_kept;
      EXPECT_EQ(recomputing.statistics().edges_kept, 0u);
      EXPECT_EQ(keeping.statistics().recomputations, recomputing.statistics().recomputations);
      const auto& ga = keeping.graph();
      ASSERT_EQ(ga.size(), recomputing.graph().size());
      for (NodeId n = 0; n < ga.size(); ++n) {
        ASSERT_EQ(keeping.node_bounds(n).lower, recomputing.node_bounds(n).lower) << "node " << n;
        ASSERT_EQ(keeping.node_bounds(n).upper, recomputing.node_bounds(n).upper) << "node " << n;
        ASSERT_EQ(keeping.node_threshold(n), recomputing.node_threshold(n)) << "node " << n;
        for (std::size_t i = 0; i < ga.num_actions(n); ++i) {
          const EdgeId e = ga.edge_id(n, i);
          ASSERT_EQ(keeping.edge_bounds(e).lower, recomputing.edge_bounds(e).lower) << "edge " << e;
          ASSERT_EQ(keeping.edge_bounds(e).upper, recomputing.edge_bounds(e).upper) << "edge " << e;
        }
      }
    }
    EXPECT_GT(kept, 0u) << "no edge was kept: the comparison would show nothing";
  }
}

TEST(Aags, KeepingCleanEdgesChangesNoBound) {
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    AagsConfig c = small_config(0.4, 400, 8);
    c.seed = seed;
    expect_keeping_clean_edges_changes_nothing(testing::make_stochastic(), c, std::vector<int>{0, 1, 2, 0});
    expect_keeping_clean_edges_changes_nothing(make_ring(12, 0.5), c, std::vector<int>{0, 5, 5});
    c.budget = 600;
    c.horizon = 20;
    expect_keeping_clean_edges_changes_nothing(GridModel(6, 6, {5, 5}), c,
                                               std::vector<GridState>{{0, 0}, {2, 3}, {2, 3}});
  }
  SailingConfig sailing;  // the paper's 40 × 40
  sailing.seed = 4;
  const Sailing env(sailing);
  AagsConfig c = small_config(0.5, 8000, 50);
  c.gamma = 0.95;
  Rng rng(9);
  const SailingState next = env.step(env.initial_state(), 0, rng).next;
  expect_keeping_clean_edges_changes_nothing(env, c, std::vector<SailingState>{env.initial_state(), next});
}

// ---- Variants (config keys node_bound, expand, recommend, released_*, profile) --------

TEST(AagsConfig, VariantKeysDefaultToThePaperAndTheReleasedProfileSetsItsRules) {
  const AagsConfig d;  // the default profile, consistent: the paper's search variants
  EXPECT_EQ(d.node_bound, "hurwicz");
  EXPECT_EQ(d.expand, "optimistic");
  EXPECT_EQ(d.recommend, "hurwicz");
  EXPECT_EQ(d.profile, "consistent");
  EXPECT_EQ(d.belief, "imprecise_dirichlet");
  EXPECT_EQ(d.known, "never");
  EXPECT_EQ(d.tie_break, "dominance");
  EXPECT_EQ(d.frame_value, "states");
  EXPECT_FALSE(d.released_node_init || d.released_horizon_leaf || d.released_delta || d.released_propagation ||
               d.released_known);

  const AagsConfig r = AagsConfig::from_json(nlohmann::json::parse(R"({"profile": "released"})"));
  EXPECT_EQ(r.profile, "released");
  EXPECT_TRUE(r.released_node_init && r.released_horizon_leaf && r.released_delta && r.released_propagation &&
              r.released_known);
  EXPECT_EQ(r.alpha, d.alpha);  // keys outside the profile keep their defaults
  // The released rules rest on the paper's belief functions and known pairs, whatever the default.
  EXPECT_EQ(r.belief, "fixed_epsilon");
  EXPECT_EQ(r.known, "count");
  EXPECT_EQ(r.tie_break, "first");
  EXPECT_EQ(r.frame_value, "range");
  EXPECT_EQ(AagsConfig::from_json(nlohmann::json{{"profile", "paper"}}).frame_value, "range");

  // Explicit keys override the profile, whatever their order in the object.
  const AagsConfig o =
      AagsConfig::from_json(nlohmann::json::parse(R"({"released_delta": false, "profile": "released", "alpha": 0})"));
  EXPECT_FALSE(o.released_delta);
  EXPECT_TRUE(o.released_known);
  EXPECT_EQ(o.alpha, 0.0);

  // "paper" resets every key a profile sets, then the explicit keys apply.
  AagsConfig base;
  base.released_known = true;
  const AagsConfig p = AagsConfig::parameters().from_json(nlohmann::json::parse(R"({"profile": "paper"})"), base);
  EXPECT_FALSE(p.released_known);

  // to_json round-trips, profile and overrides included.
  for (const AagsConfig& c : {d, r, o}) EXPECT_EQ(AagsConfig::from_json(c.to_json()).to_json(), c.to_json());

  EXPECT_NE(invalid_message([] { AagsConfig::from_json(nlohmann::json::parse(R"({"profile": "relased"})")); })
                .find("released"),
            std::string::npos);
  for (const char* bad : {R"({"node_bound": "min"})", R"({"expand": "greedy"})", R"({"recommend": "robust"})"}) {
    const std::string message = invalid_message([&] { AagsConfig::from_json(nlohmann::json::parse(bad)); });
    EXPECT_NE(message.find(nlohmann::json::parse(bad).begin().key()), std::string::npos) << message;
  }
  // The profile key's doc lists what each profile sets.
  for (const auto& row : AagsConfig::parameters().describe()) {
    if (row["name"] == "profile") {
      EXPECT_NE(row["doc"].get<std::string>().find("released_propagation = true"), std::string::npos) << row["doc"];
    }
  }
}

TEST(AagsConfig, ReleasedKnownThresholdIsTheReleasedNumSamples) {
  // AOGS.num_samples({"epsilon": 0.2, "delta": 0.1}) evaluated in Python: 17.63555725750801.
  EXPECT_NEAR(AagsConfig{}.released_known_threshold(), 17.63555725750801, 1e-12);
  AagsConfig c;
  c.confidence = 0.99;
  EXPECT_GT(c.released_known_threshold(), 17.64);
}

// The variants whose graph is still an approximate fixed point of their Bellman operator
// (released_propagation is not: tested directly below).
class AagsVariantOracle : public ::testing::TestWithParam<std::tuple<const char*, double>> {
 protected:
  AagsConfig config(double alpha, std::uint64_t budget, int horizon) const {
    return AagsConfig::parameters().from_json(nlohmann::json::parse(std::get<0>(GetParam())),
                                              small_config(alpha, budget, horizon));
  }
};

TEST_P(AagsVariantOracle, StochasticCyclicMdp) {
  const TabularModel model = testing::make_stochastic();
  AagsConfig c = config(std::get<1>(GetParam()), 400, 8);
  c.beta_scale = 0.0;
  c.tolerance = 1e-11;
  AagsPlanner planner(model, c);
  planner.plan(0);
  expect_matches_oracle(planner);
}

TEST_P(AagsVariantOracle, Grid) {
  const GridModel model(4, 4, {3, 3});
  for (double beta_scale : {0.0, 1.0}) {
    AagsConfig c = config(std::get<1>(GetParam()), 300, 10);
    c.beta_scale = beta_scale;
    AagsPlanner planner(model, c);
    planner.plan(GridState{0, 0});
    expect_matches_oracle(planner);
  }
}

TEST_P(AagsVariantOracle, Chain) {
  const TabularModel model = testing::make_chain(5, 0.2);
  AagsConfig c = config(std::get<1>(GetParam()), 500, 6);
  AagsPlanner planner(model, c);
  planner.plan(0);
  expect_matches_oracle(planner);
}

// Its root edges collect more than K_max outcomes: dist2belief's beliefs merge them into
// K_max cells, the IDM's are exact for any k (the oracle computes those from Walley's definition).
TEST_P(AagsVariantOracle, FreshTreeWithHorizonLeaves) {
  const testing::FreshTree model;
  AagsConfig c = config(std::get<1>(GetParam()), 60, 4);
  c.beta_scale = 0.0;
  AagsPlanner planner(model, c);
  planner.plan(0);
  expect_matches_oracle(planner);
}

INSTANTIATE_TEST_SUITE_P(
    Variants, AagsVariantOracle,
    ::testing::Combine(::testing::Values(R"({"node_bound": "sampled"})", R"({"node_bound": "max"})",
                                         R"({"expand": "all_first"})", R"({"recommend": "conditioned"})",
                                         R"({"released_node_init": true})", R"({"released_horizon_leaf": true})",
                                         R"({"released_delta": true})", R"({"released_known": true})",
                                         R"({"node_bound": "sampled", "expand": "all_first", "released_node_init": true,
                                             "released_horizon_leaf": true, "released_known": true})",
                                         // The consistent profile's beliefs: AAGS's closed-form IDM
                                         // backup against the oracle's focal sets of dist2belief's IDM.
                                         R"({"known": "never", "belief": "imprecise_dirichlet"})",
                                         R"({"belief": "imprecise_dirichlet", "idm_strength": 0.5})"),
                       ::testing::Values(0.0, 0.5, 1.0)));

// Root 0 with three actions, γ = 1/2 (V = [0, 2]): action 0 pays R_max = 1 into state 1,
// actions 1 and 2 pay 0 into states 2, 3; states 1-3 loop on themselves with reward 0. With
// horizon 1 the children stay vacuous, so Q⁺(0, a0) = 1 + γ·V_max = V_max after a sample:
// argmax Q⁺ ties it with the unsampled actions.
TabularModel make_rmax_root() {
  std::vector<std::vector<std::vector<testing::TabularOutcome>>> table(4);
  table[0] = {{{1.0, 1, 1.0, false}}, {{1.0, 2, 0.0, false}}, {{1.0, 3, 0.0, false}}};
  for (int s = 1; s <= 3; ++s) table[static_cast<std::size_t>(s)] = {{{1.0, s, 0.0, false}}};
  return TabularModel(std::move(table), {0.0, 1.0});
}

TEST(AagsVariants, AllFirstSamplesEveryRootActionOnceBeforeRepeating) {
  const TabularModel model = make_rmax_root();
  int optimistic_repeats = 0;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    AagsConfig c = small_config(0.5, 3, 1);
    c.gamma = 0.5;
    c.seed = seed;
    c.expand = "all_first";
    const Decision first = AagsPlanner(model, c).plan(0);
    for (const auto& a : first.actions) EXPECT_EQ(a.count, 1u) << "seed " << seed;
    c.expand = "optimistic";
    const Decision optimistic = AagsPlanner(model, c).plan(0);
    optimistic_repeats += optimistic.actions[0].count > 1 ? 1 : 0;
  }
  EXPECT_GT(optimistic_repeats, 0);  // the tie at V_max lets argmax Q⁺ repeat action 0
}

TEST(AagsVariants, AllFirstNeverRepeatsAnActionOfANodeWithAnUnsampledOne) {
  const GridModel model(4, 4, {3, 3});
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    AagsConfig c = small_config(0.5, 300, 10);
    c.gamma = 0.5;
    c.seed = seed;
    c.expand = "all_first";
    AagsPlanner planner(model, c);
    planner.plan(GridState{2, 3});  // next to the goal: stepping onto it pays R_max
    const auto& g = planner.graph();
    for (NodeId n = 0; n < g.size(); ++n) {
      std::uint64_t least = UINT64_MAX, most = 0;
      for (std::size_t a = 0; a < g.num_actions(n); ++a) {
        least = std::min(least, g.edge(n, a).count);
        most = std::max(most, g.edge(n, a).count);
      }
      if (most >= 2) {
        EXPECT_GE(least, 1u) << "node " << n << " seed " << seed;
      }
    }
  }
}

TEST(AagsVariants, SampledNodeBoundNeverTakesAnUnsampledActionWhenOneIsSampled) {
  const GridModel model(4, 4, {3, 3});
  int vacuous_hurwicz = 0;
  for (const char* rule : {"hurwicz", "sampled"}) {
    AagsConfig c = small_config(0.5, 300, 10);
    c.node_bound = rule;
    AagsPlanner planner(model, c);
    planner.plan(GridState{0, 0});
    const auto& g = planner.graph();
    for (NodeId n = 0; n < g.size(); ++n) {
      bool any_sampled = false;
      for (std::size_t a = 0; a < g.num_actions(n); ++a) any_sampled = any_sampled || g.edge(n, a).count > 0;
      if (!any_sampled) continue;
      const bool unsampled_star = g.edge(n, planner.chosen_action(n)).count == 0;
      if (std::string(rule) == "sampled") {
        EXPECT_FALSE(unsampled_star) << "node " << n;
      } else {
        vacuous_hurwicz += unsampled_star ? 1 : 0;
      }
    }
  }
  // At α = 1/2 an unsampled action's H = (V_min + V_max)/2 beats a sampled step paying 0:
  // the paper's rule takes it (and the node stays at [V_min, V_max]).
  EXPECT_GT(vacuous_hurwicz, 0);
}

TEST(AagsVariants, MaxNodeBoundIsTheGreatestLowerAndUpperEdgeBound) {
  const TabularModel model = testing::make_stochastic();
  for (double alpha : {0.0, 1.0}) {
    AagsConfig c = small_config(alpha, 200, 8);
    c.node_bound = "max";
    AagsPlanner planner(model, c);
    planner.plan(0);
    for (NodeId n = 0; n < planner.graph().size(); ++n) {
      double lower = -INFINITY, upper = -INFINITY;
      for (std::size_t a = 0; a < planner.graph().num_actions(n); ++a) {
        const Interval q = planner.edge_bounds(planner.graph().edge_id(n, a));
        lower = std::max(lower, q.lower);
        upper = std::max(upper, q.upper);
      }
      EXPECT_EQ(planner.node_bounds(n).lower, lower);
      EXPECT_EQ(planner.node_bounds(n).upper, upper);
    }
  }
}

// Two sure terminal actions paying 0.5 and 0.6. Their k = 1 belief functions keep frame
// mass that falls with N, so H of the less-sampled one is pulled towards the frame's value;
// conditioned on the observed outcome each is worth its reward exactly, whatever N and α.
TEST(AagsVariants, ConditionedRecommendationIsTheObservedValueWhateverTheCount) {
  std::vector<std::vector<std::vector<testing::TabularOutcome>>> table(3);
  table[0] = {{{1.0, 1, 0.5, true}}, {{1.0, 2, 0.6, true}}};
  table[1] = {{{1.0, 1, 0.0, true}}};
  table[2] = {{{1.0, 2, 0.0, true}}};
  const TabularModel model(std::move(table), {0.0, 1.0});
  int hurwicz_picks_worse = 0;
  for (double alpha : {0.0, 0.5, 1.0}) {
    for (std::uint64_t budget = 2; budget <= 12; ++budget) {
      AagsConfig c = small_config(alpha, budget, 1);
      c.recommend = "conditioned";
      const Decision d = AagsPlanner(model, c).plan(0);
      ASSERT_GT(d.actions[0].count, 0u);
      ASSERT_GT(d.actions[1].count, 0u);
      EXPECT_DOUBLE_EQ(d.actions[0].value, 0.5);
      EXPECT_DOUBLE_EQ(d.actions[1].value, 0.6);
      EXPECT_EQ(d.action, 1);
      c.recommend = "hurwicz";
      hurwicz_picks_worse += AagsPlanner(model, c).plan(0).action == 0 ? 1 : 0;
    }
  }
  EXPECT_GT(hurwicz_picks_worse, 0);  // H rewards the smaller count at α = 1
  // An unsampled action ranks below every sampled one: V_min - (V_max - V_min).
  AagsConfig c = small_config(1.0, 1, 1);
  c.recommend = "conditioned";
  const Decision d = AagsPlanner(model, c).plan(0);
  const std::size_t unsampled = d.actions[0].count == 0 ? 0 : 1;
  EXPECT_DOUBLE_EQ(d.actions[unsampled].value, -10.0);  // V = [0, 10] at γ = 0.9
  EXPECT_EQ(d.action, d.actions[1 - unsampled].action);
}

// Root 0 with one action to state 1 or 2 (probability 1/2 each), reward 0.5; states 1, 2
// loop on themselves. Horizon 1: the children are never expanded.
TEST(AagsVariants, ReleasedNodeInitChildStartsAtTheParentEdgeBounds) {
  std::vector<std::vector<std::vector<testing::TabularOutcome>>> table(3);
  table[0] = {{{0.5, 1, 0.5, false}, {0.5, 2, 0.5, false}}};
  table[1] = {{{1.0, 1, 0.0, false}}};
  table[2] = {{{1.0, 2, 0.0, false}}};
  const TabularModel model(std::move(table), {0.0, 1.0});
  int checked = 0;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    for (bool released : {false, true}) {
      AagsConfig c = small_config(0.5, 1, 1);
      c.seed = seed;
      c.released_node_init = released;
      AagsPlanner one(model, c);
      one.plan(0);
      const Interval edge_after_first = one.edge_bounds(one.graph().edge_id(0, 0));
      c.budget = 2;  // the same first sample (same seed), then a second one
      AagsPlanner two(model, c);
      two.plan(0);
      if (two.graph().size() < 3) continue;  // both samples reached the same state
      const Interval second_child = two.node_bounds(2);
      const Interval expected = released ? edge_after_first : Interval{two.v_min(), two.v_max()};
      EXPECT_EQ(second_child.lower, expected.lower) << "seed " << seed;
      EXPECT_EQ(second_child.upper, expected.upper) << "seed " << seed;
      // The first child was created by an unsampled edge: [V_min, V_max] either way.
      EXPECT_EQ(two.node_bounds(1).lower, two.v_min());
      checked += released ? 1 : 0;
    }
  }
  EXPECT_GT(checked, 3);
}

TEST(AagsVariants, ReleasedHorizonLeafIsWorthItsLastRewardForever) {
  const testing::FreshTree model;
  for (bool released : {false, true}) {
    AagsConfig c = small_config(0.5, 3, 3);  // one trajectory of 3 steps: nodes 0 → 1 → 2 → 3
    c.released_horizon_leaf = released;
    AagsPlanner planner(model, c);
    planner.plan(0);
    const auto& g = planner.graph();
    ASSERT_EQ(g.size(), 4u);
    double reward = NAN;  // of the step into node 3
    for (std::size_t a = 0; a < g.num_actions(2); ++a) {
      for (const Successor& o : g.edge(2, a).successors) {
        if (o.node == 3) reward = o.mean_reward;
      }
    }
    ASSERT_TRUE(reward == 0.25 || reward == 0.75);
    const double v = released ? reward / (1.0 - 0.9) : planner.v_min();
    EXPECT_DOUBLE_EQ(planner.node_bounds(3).lower, v);
    EXPECT_DOUBLE_EQ(planner.node_bounds(3).upper, released ? v : planner.v_max());
  }
}

TEST(AagsVariants, ReleasedDeltaFixesTheThresholdAtItsFloor) {
  const TabularModel model = testing::make_stochastic();
  AagsConfig c = small_config(0.3, 200, 8);
  c.released_delta = true;
  AagsPlanner planner(model, c);
  planner.plan(0);
  const double tau = (1.0 - c.gamma) / c.gamma * 0.1;
  for (NodeId n = 0; n < planner.graph().size(); ++n) EXPECT_DOUBLE_EQ(planner.node_threshold(n), tau);
}

TEST(AagsVariants, ReleasedKnownIsMoreThan17Point64SamplesWhateverK) {
  const TabularModel model = testing::make_stochastic();
  AagsConfig c = small_config(0.5, 2000, 8);
  c.released_known = true;
  AagsPlanner planner(model, c);
  planner.plan(0);
  int known = 0;
  for (EdgeId e = 0; e < planner.graph().num_edges(); ++e) {
    EXPECT_EQ(planner.known(e), planner.graph().edge(e).count >= 18) << "edge " << e;
    known += planner.known(e) ? 1 : 0;
  }
  EXPECT_GT(known, 0);
}

// FreshTree, horizon 4, budget 40: ten trajectories of five distinct nodes, each node's only
// parent is the one that created it. The released rule recomputes each once per
// trajectory (51 recomputations with the root's first), in a random order, and a node
// never queues its creator: the root is not brought to the fixed point, the default is.
TEST(AagsVariants, ReleasedPropagationVisitsEachTrajectoryNodeOnceInARandomOrder) {
  const testing::FreshTree model;
  int off_fixed_point = 0;
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    AagsConfig c = small_config(0.5, 40, 4);
    c.seed = seed;
    c.beta_scale = 0.0;
    c.released_propagation = true;
    AagsPlanner planner(model, c);
    const Decision d = planner.plan(0);
    ASSERT_EQ(d.trajectories, 10u);
    EXPECT_EQ(planner.statistics().recomputations, 51u);
    const auto oracle = oracle_for(planner);
    if (std::abs(planner.node_bounds(0).lower - oracle.lower[0]) > 1e-6 ||
        std::abs(planner.node_bounds(0).upper - oracle.upper[0]) > 1e-6) {
      ++off_fixed_point;
    }
    c.released_propagation = false;
    AagsPlanner exact(model, c);
    exact.plan(0);
    expect_matches_oracle(exact);
  }
  EXPECT_GT(off_fixed_point, 0);
}

// The released code keeps no Q per edge: the recommendation recomputes each root action's
// expectations from the children's bounds as they are after the last pass. In a single
// random-order pass the root is often recomputed before its child, so its stored edge values
// (and its own L, U) are stale; the decision's Q⁻, Q⁺ must be the fresh ones, computed here
// from the final node bounds with the oracle's focal-set expectation.
TEST(AagsVariants, ReleasedPropagationRecommendsFromTheChildrensCurrentBounds) {
  const testing::FreshTree model;
  int stale_root = 0;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    AagsConfig c = small_config(0.5, 40, 4);
    c.seed = seed;
    c.released_propagation = true;
    c.released_node_init = true;
    AagsPlanner planner(model, c);
    const Decision d = planner.plan(0);
    Dist2Belief d2b(c.dist2belief_options(), ConfidenceModel::from_name(c.confidence_model), std::nullopt,
                    c.belief_rules());
    const auto& graph = planner.graph();
    bool root_matches_a_fresh_edge = false;
    for (std::size_t a = 0; a < graph.num_actions(planner.root()); ++a) {
      const Edge& e = graph.edge(planner.root(), a);
      ASSERT_GT(e.count, 0u);
      std::vector<std::uint64_t> counts;
      std::vector<double> lower, upper;
      for (const Successor& o : e.successors) {
        counts.push_back(o.count);
        lower.push_back(o.mean_reward + c.gamma * planner.node_bounds(o.node).lower);
        upper.push_back(o.mean_reward + c.gamma * planner.node_bounds(o.node).upper);
      }
      const Interval q = testing::focal_expectation(d2b(counts), lower, upper, planner.v_min(), planner.v_max());
      EXPECT_NEAR(d.actions[a].lower, q.lower, 1e-12) << "seed " << seed << " action " << a;
      EXPECT_NEAR(d.actions[a].upper, q.upper, 1e-12) << "seed " << seed << " action " << a;
      root_matches_a_fresh_edge = root_matches_a_fresh_edge || (std::abs(planner.node_bounds(0).lower - q.lower) < 1e-12 &&
                                                                std::abs(planner.node_bounds(0).upper - q.upper) < 1e-12);
    }
    stale_root += root_matches_a_fresh_edge ? 0 : 1;
  }
  EXPECT_GT(stale_root, 0);  // the case the rule is for: the root's last backup saw a stale child
}

}  // namespace
}  // namespace aags

namespace aags {
namespace {

// ---- The consistent profile (docs/ALGORITHMS.md §10) -----------------------------------

AagsConfig consistent_config(double alpha, std::uint64_t budget, int horizon, std::uint64_t seed = 11) {
  AagsConfig base = small_config(alpha, budget, horizon);
  base.seed = seed;
  return AagsConfig::parameters().from_json(nlohmann::json{{"profile", "consistent"}}, base);
}

TEST(AagsConsistent, ProfileSetsItsRulesAndExplicitKeysOverrideThem) {
  const AagsConfig c = AagsConfig::from_json(nlohmann::json{{"profile", "consistent"}});
  EXPECT_EQ(c.known, "never");
  EXPECT_EQ(c.belief, "imprecise_dirichlet");
  EXPECT_EQ(c.tie_break, "dominance");
  EXPECT_EQ(c.frame_value, "states");
  const AagsConfig paper = AagsConfig::from_json(nlohmann::json{{"profile", "paper"}});
  EXPECT_EQ(paper.known, "count");
  EXPECT_EQ(paper.belief, "fixed_epsilon");
  EXPECT_EQ(paper.tie_break, "first");
  const AagsConfig mixed = AagsConfig::from_json(nlohmann::json{{"profile", "consistent"}, {"known", "count"}});
  EXPECT_EQ(mixed.known, "count");
  EXPECT_EQ(mixed.belief, "imprecise_dirichlet");
  EXPECT_THROW(AagsConfig::from_json(nlohmann::json{{"known", "sometimes"}}), InvalidArgument);
  EXPECT_THROW(AagsConfig::from_json(nlohmann::json{{"tie_break", "random"}}), InvalidArgument);
  EXPECT_THROW(AagsConfig::from_json(nlohmann::json{{"frame_value", "graph"}}), InvalidArgument);
  EXPECT_THROW(AagsConfig::from_json(nlohmann::json{{"expand", "lucb"}}), InvalidArgument);
}

TEST(AagsConsistent, EdgeBoundsAreWalleysLowerAndUpperExpectationsByHand) {
  // One step, both actions terminal: Q⁻ = (Σ n_i r_i + s·V_min)/(N + s), Q⁺ with V_max.
  const TabularModel model = testing::make_attitude(0.55, 1.0, 0.0, 0.6);
  AagsConfig c = consistent_config(0.5, 300, 1);
  const double s = c.idm_strength;
  AagsPlanner planner(model, c);
  const Decision d = planner.plan(0);
  const double v_max = 1.0 / (1.0 - c.gamma);
  for (std::size_t a = 0; a < 2; ++a) {
    const Edge& e = planner.graph().edge(planner.graph().edge_id(0, a));
    ASSERT_GT(e.count, 0U);
    double sum = 0.0;
    for (const Successor& o : e.successors) sum += static_cast<double>(o.count) * o.mean_reward;
    const double n = static_cast<double>(e.count);
    EXPECT_NEAR(d.actions[a].lower, sum / (n + s), 1e-12) << a;
    EXPECT_NEAR(d.actions[a].upper, (sum + s * v_max) / (n + s), 1e-12) << a;
    EXPECT_NEAR(d.diagnostics.frame_mass_root[a], s / (n + s), 1e-15);
  }
}

TEST(AagsConsistent, EveryStepCallsTheModelSoTheSearchSpendsItsBudget) {
  const TabularModel model = testing::make_stochastic();
  for (double alpha : {0.0, 0.5, 1.0}) {
    AagsPlanner consistent(model, consistent_config(alpha, 5000, 8));
    const Decision d = consistent.plan(0);
    EXPECT_EQ(d.samples, 5000U);
    EXPECT_EQ(d.stop_reason, StopReason::budget);
    EXPECT_EQ(d.diagnostics.known_edges, 0U);
    EXPECT_EQ(consistent.statistics().empirical_steps, 0U);
    // The paper's rules on the same model: every pair known after a few dozen calls, then idle.
    AagsPlanner paper(model, small_config(alpha, 5000, 8));
    const Decision p = paper.plan(0);
    EXPECT_EQ(p.stop_reason, StopReason::idle);
    EXPECT_LT(p.samples, 1000U);
  }
}

TEST(AagsConsistent, RootIntervalsShrinkWithTheBudgetAndTheDecisionBecomesOptimalAtEveryAlpha) {
  // Consistency: on a cyclic stochastic MDP with exact Q*, more samples give narrower root
  // intervals around Q*, and the first decision is the optimal action at every α.
  const TabularModel model = testing::make_stochastic();
  const double gamma = 0.9;
  const auto q = model.optimal_q(gamma);
  const std::size_t best = q[0][1] > q[0][0] ? 1 : 0;
  ASSERT_GT(std::abs(q[0][1] - q[0][0]), 0.05);
  for (double alpha : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    double previous_width = INFINITY;
    for (std::uint64_t budget : {300U, 3000U, 30000U}) {
      AagsPlanner planner(model, consistent_config(alpha, budget, 20));
      const Decision d = planner.plan(0);
      double width = 0.0;
      for (const ActionStatistics& a : d.actions) width = std::max(width, a.upper - a.lower);
      EXPECT_LT(width, previous_width) << "alpha " << alpha << " budget " << budget;
      previous_width = width;
      if (budget == 30000U) {
        EXPECT_EQ(static_cast<std::size_t>(d.action), best) << "alpha " << alpha;
        for (std::size_t a = 0; a < 2; ++a) {
          // Within the frame's share of the range, s/(N + s)·(V_max - V_min), plus the
          // sampling error of the empirical model (0.15 of a Q* range of ~5).
          EXPECT_LT(d.actions[a].lower, q[0][a] + 0.15) << "alpha " << alpha << " a " << a;
          EXPECT_GT(d.actions[a].upper, q[0][a] - 0.15) << "alpha " << alpha << " a " << a;
          EXPECT_LT(d.actions[a].upper - d.actions[a].lower, 1.0) << "alpha " << alpha << " a " << a;
        }
      }
    }
  }
}

// ---- frame_value = states and expand = leader_challenger (docs/PLANNERS.md) ----------------

AagsConfig with_keys(const AagsConfig& c, const nlohmann::json& keys) { return AagsConfig::parameters().from_json(keys, c); }

TEST(AagsFrameValue, WithoutACountOrUntilEveryStateIsMetStatesIsTheRangeRuleBitForBit) {
  // make_stochastic declares no count; declared with one state too many, the search never
  // meets them all. Either way the phantoms stay at V_min, V_max: the same search exactly.
  const TabularModel plain = testing::make_stochastic();
  const CountedModel one_too_many(testing::make_stochastic(), 4);
  for (double alpha : {0.0, 0.5, 1.0}) {
    const AagsConfig states = consistent_config(alpha, 2000, 20);  // the profile's rule
    ASSERT_EQ(states.frame_value, "states");
    const AagsConfig range = with_keys(states, {{"frame_value", "range"}});
    AagsPlanner reference(plain, range);
    const Decision r = reference.plan(0);
    AagsPlanner no_count(plain, states);
    AagsPlanner unmet(one_too_many, states);
    for (const Decision& d : {no_count.plan(0), unmet.plan(0)}) {
      ASSERT_EQ(d.actions.size(), r.actions.size());
      EXPECT_EQ(d.action, r.action) << alpha;
      for (std::size_t a = 0; a < d.actions.size(); ++a) {
        EXPECT_EQ(d.actions[a].lower, r.actions[a].lower) << alpha;
        EXPECT_EQ(d.actions[a].upper, r.actions[a].upper) << alpha;
        EXPECT_EQ(d.actions[a].count, r.actions[a].count) << alpha;
      }
    }
  }
}

TEST(AagsFrameValue, OnceEveryStateIsMetThePhantomsAreTheMetStatesExtremeBoundsByHand) {
  // All three states of make_stochastic declared and met: every sampled edge's bounds are
  // Walley's expectations with the phantoms F⁻ = R_min + γ·min(0, min_s L(s)) and
  // F⁺ = R_max + γ·max(0, max_s U(s)), computed here from the final node bounds (the search
  // settles them to a fixed point at its end).
  const CountedModel model(testing::make_stochastic(), 3);
  for (double alpha : {0.0, 0.5, 1.0}) {
    AagsConfig c = consistent_config(alpha, 3000, 20);
    c.beta_scale = 0.0;
    AagsPlanner planner(model, c);
    const Decision d = planner.plan(0);
    const auto& graph = planner.graph();
    ASSERT_EQ(graph.size(), 3U);
    double lowest = 0.0, highest = 0.0;
    for (NodeId n = 0; n < 3; ++n) {
      lowest = std::min(lowest, planner.node_bounds(n).lower);
      highest = std::max(highest, planner.node_bounds(n).upper);
    }
    const double v_max = 1.0 / (1.0 - c.gamma);
    const double f_lower = std::clamp(0.0 + c.gamma * lowest, 0.0, v_max);
    const double f_upper = std::clamp(1.0 + c.gamma * highest, 0.0, v_max);
    EXPECT_LT(f_upper, 0.9 * v_max) << alpha;  // learnt: well inside the range
    const double s = c.idm_strength;
    for (NodeId n = 0; n < 3; ++n) {
      for (std::size_t a = 0; a < graph.num_actions(n); ++a) {
        const EdgeId edge = graph.edge_id(n, a);
        const Edge& e = graph.edge(edge);
        ASSERT_GT(e.count, 0U);
        double lower = 0.0, upper = 0.0;
        for (const Successor& o : e.successors) {
          lower += static_cast<double>(o.count) * (o.mean_reward + c.gamma * planner.node_bounds(o.node).lower);
          upper += static_cast<double>(o.count) * (o.mean_reward + c.gamma * planner.node_bounds(o.node).upper);
        }
        const double weight = static_cast<double>(e.count) + s;
        EXPECT_NEAR(planner.edge_bounds(edge).lower, (lower + s * f_lower) / weight, 1e-7) << alpha << " " << n << " " << a;
        EXPECT_NEAR(planner.edge_bounds(edge).upper, (upper + s * f_upper) / weight, 1e-7) << alpha << " " << n << " " << a;
      }
    }
    // The search spends its root samples on the better action sooner: its interval is
    // narrower than under the range rule at the same budget, the other's upper bound falls
    // below the better one's Q* with fewer samples; both still hold Q* within the tolerance
    // of the consistency test above.
    AagsPlanner range(model, with_keys(consistent_config(alpha, 3000, 20), {{"frame_value", "range"}}));
    const Decision r = range.plan(0);
    const auto q = model.optimal_q(c.gamma);
    ASSERT_GT(q[0][1], q[0][0]);
    EXPECT_LT(d.actions[1].upper - d.actions[1].lower, r.actions[1].upper - r.actions[1].lower) << alpha;
    EXPECT_LT(d.actions[0].count, r.actions[0].count) << alpha;
    EXPECT_EQ(d.action, 1) << alpha;
    for (std::size_t a = 0; a < 2; ++a) {
      EXPECT_LT(d.actions[a].lower, q[0][a] + 0.15) << alpha;
      EXPECT_GT(d.actions[a].upper, q[0][a] - 0.15) << alpha;
    }
  }
}

// CountedModel that requests an interrupt at its `trigger`-th step (0: never).
class InterruptingModel : public CountedModel {
 public:
  InterruptingModel(TabularModel model, std::size_t count, std::uint64_t trigger)
      : CountedModel(std::move(model), count), trigger_(trigger) {}
  Transition<int> step(const int& s, Action a, Rng& rng) const {
    if (++calls_ == trigger_) request_interrupt();
    return CountedModel::step(s, a, rng);
  }

 private:
  std::uint64_t trigger_;
  mutable std::uint64_t calls_ = 0;
};

TEST(AagsFrameValue, AnInterruptCutsTheFinalSettlingShort) {
  // The same search twice, the second interrupted at its last sample: the phantoms were
  // learnt during it, so its end settles them, to the fixed point normally and for one sweep
  // over the nodes after the interrupt (the decision returns within the anytime guarantee).
  const AagsConfig c = consistent_config(0.5, 3000, 20);
  const InterruptingModel quiet(testing::make_stochastic(), 3, 0);
  const InterruptingModel loud(testing::make_stochastic(), 3, 3000);
  AagsPlanner settled(quiet, c);
  const Decision full = settled.plan(0);
  AagsPlanner cut(loud, c);
  const Decision early = cut.plan(0);
  clear_interrupt();
  EXPECT_EQ(full.stop_reason, StopReason::budget);
  EXPECT_EQ(early.stop_reason, StopReason::interrupted);
  EXPECT_EQ(early.samples, full.samples);
  EXPECT_LT(settled.phantom_values().upper, 9.0);  // learnt (V_max = 10)
  // One sweep (3 nodes) against at least two: the sweep that moved nothing ends the settling.
  EXPECT_GE(settled.statistics().recomputations, cut.statistics().recomputations + 3);
  for (const ActionStatistics& x : early.actions) EXPECT_LE(x.lower, x.upper);
}

TEST(AagsLeaderChallenger, SamplesTheWiderOfLeaderAndChallengerSoTwoTerminalArmsSplitEvenly) {
  // Both root actions end the episode, so under the IDM an edge's interval is
  // s·(V_max − V_min)/(N + s) wide whatever its rewards: the wider is the less sampled, and
  // the root's samples split evenly (within one). The optimistic rule (argmax Q⁺) gives most
  // of them to the better arm: Q⁺ = r̄ + s·(V_max − r̄)/(N + s) are equal near N = 40 and 260.
  const TabularModel model = testing::make_attitude(0.2, 1.0, 0.0, 0.6);
  for (double alpha : {0.0, 0.5, 1.0}) {
    const AagsConfig optimistic = consistent_config(alpha, 300, 1);
    AagsPlanner lc(model, with_keys(optimistic, {{"expand", "leader_challenger"}}));
    const Decision d = lc.plan(0);
    EXPECT_LE(std::max(d.actions[0].count, d.actions[1].count) - std::min(d.actions[0].count, d.actions[1].count), 1U)
        << alpha;
    AagsPlanner plain(model, optimistic);
    const Decision p = plain.plan(0);
    EXPECT_GT(p.actions[1].count, p.actions[0].count + 100) << alpha;
  }
}

TEST(AagsLeaderChallenger, BelowTheRootTheTrajectoryIsOptimisticAsBefore) {
  // With one root action the leader and the challenger are the same: the search is the
  // optimistic one's, count for count. Root 0 steps into make_stochastic (renumbered 1..3).
  const TabularModel stochastic = testing::make_stochastic();
  std::vector<std::vector<std::vector<TabularOutcome>>> table;
  table.push_back({{{1.0, 2, 0.5, false}}});
  for (int s = 0; s < 3; ++s) {
    table.emplace_back();
    for (Action a = 0; a < 2; ++a) {
      std::vector<TabularOutcome> outcomes = stochastic.outcomes(s, a);
      for (TabularOutcome& o : outcomes) o.next += 1;
      table.back().push_back(outcomes);
    }
  }
  const TabularModel model(std::move(table), {0.0, 1.0});
  const AagsConfig optimistic = consistent_config(1.0, 1500, 10);
  AagsPlanner lc(model, with_keys(optimistic, {{"expand", "leader_challenger"}}));
  AagsPlanner plain(model, optimistic);
  lc.plan(0);
  plain.plan(0);
  ASSERT_EQ(lc.graph().size(), plain.graph().size());
  for (NodeId n = 0; n < lc.graph().size(); ++n) {
    for (std::size_t a = 0; a < lc.graph().num_actions(n); ++a) {
      EXPECT_EQ(lc.graph().edge(n, a).count, plain.graph().edge(n, a).count) << n << " " << a;
    }
  }
}

}  // namespace
}  // namespace aags
