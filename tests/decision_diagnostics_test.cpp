// The decision diagnostics (include/aags/planners/decision.hpp: DecisionDiagnostics) of AAGS,
// GBOP and UCT on small MDPs whose searches can be followed by hand: every field against
// values derived below from the formulas of docs/ALGORITHMS.md (dist2belief §3, the
// KL-ball bounds of §7, UCT's means), with the confidence c(ε, N, k) taken from the
// confidence model (tested in confidence_test.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "aags/confidence.hpp"
#include "aags/planners/aags.hpp"
#include "aags/planners/decision_json.hpp"
#include "aags/planners/gbop.hpp"
#include "aags/planners/uct.hpp"
#include "test_models.hpp"
#include "paper_rules.hpp"

namespace aags {
namespace {

using testing::TabularModel;

// Rewards of the two-step MDP below.
constexpr double kRa = 0.3, kRb = 0.6;  // root actions a0, a1
constexpr double kQ1 = 0.8, kQ2 = 0.2;  // the terminal step after a0 (state 1), after a1 (state 2)
constexpr double kGamma = 0.95;
constexpr double kEpsilon = 0.2;
const double kVmax = 1.0 / (1.0 - kGamma);  // V = R/(1-γ) with rewards in [0, 1]: V_min = 0

// s0 --a0 (r kRa)--> s1 --either action (r kQ1, terminal)--> s3
// s0 --a1 (r kRb)--> s2 --either action (r kQ2, terminal)--> s4
// Everything is deterministic and the two actions of s1 (of s2) are identical, so the
// searches below do not depend on how the planners break their ties. s3, s4 have no actions.
TabularModel make_two_step() {
  std::vector<std::vector<std::vector<testing::TabularOutcome>>> table(5);
  table[0] = {{{1.0, 1, kRa, false}}, {{1.0, 2, kRb, false}}};
  table[1] = {{{1.0, 3, kQ1, true}}, {{1.0, 3, kQ1, true}}};
  table[2] = {{{1.0, 4, kQ2, true}}, {{1.0, 4, kQ2, true}}};
  return TabularModel(std::move(table), {0.0, 1.0});
}

// dist2belief of one outcome seen N times (docs/ALGORITHMS.md §3, steps 1, 5, 7): the
// singleton gets c·(1 - ε/2), the frame Θ ∪ {L, U} the rest.
double single_outcome_frame(std::uint64_t n) {
  const double c = ConfidenceModel::from_name("logistic").confidence(kEpsilon, static_cast<double>(n), 1);
  return 1.0 - c * (1.0 - kEpsilon / 2.0);
}

AagsConfig aags_config(double alpha, std::uint64_t budget) {
  AagsConfig c = testing::paper_rules();
  c.alpha = alpha;
  c.gamma = kGamma;
  c.epsilon = kEpsilon;
  c.budget = budget;
  c.horizon = 5;
  c.seed = 3;
  return c;
}

// Budget 4, any α: trajectory 1 samples one root action x (both have Q⁺ = V_max) and one
// action of s_x (2 samples); afterwards Q⁺(s0, x) < V_max (the singleton's value is below
// V_max), so trajectory 2 samples the other root action y and one action of s_y. Every
// sampled edge has N = 1, k = 1: frame mass f = 1 - c(ε,1,1)(1-ε/2), g = 1 - f on the
// outcome. At s1 (s2): sampled Q = [g·q, g·q + f·V_max], the other action [0, V_max].
TEST(DecisionDiagnostics, AagsTwoStepAtAlphaHalfHandComputed) {
  const TabularModel model = make_two_step();
  AagsPlanner<TabularModel> planner(model, aags_config(0.5, 4));
  const Decision d = planner.plan(0);
  const DecisionDiagnostics& diag = d.diagnostics;
  const double f = single_outcome_frame(1), g = 1.0 - f;

  EXPECT_EQ(d.samples, 4u);
  EXPECT_EQ(diag.root_counts, (std::vector<std::uint64_t>{1, 1}));
  EXPECT_EQ(diag.max_depth, 2);  // s0 -> s_x -> terminal
  // At α = 1/2 the sampled action of s1 has H = g·q1 + f·V/2, the unsampled one V/2: it is
  // below since q1 < V/2, so a*(s1) is unsampled and [L, U](s1) = [0, V]: vacuous, and so
  // is s2. The root picks between two sampled actions: not vacuous. Expanded nodes: s0,
  // s1, s2 (s3, s4 have no actions). So 2 of 3.
  EXPECT_DOUBLE_EQ(diag.vacuous_fraction, 2.0 / 3.0);
  // Widths (U - L)/V: s1, s2 vacuous, 1 each; the root's [L, U] is a1's [Q⁻, Q⁺] (a* = a1,
  // below) = [g·r_b, g·(r_b + γV) + f·V], width (g·γ + f)·V.
  EXPECT_NEAR(diag.interval_width, (2.0 + g * kGamma + f) / 3.0, 1e-12);
  // logistic c(0.2, N, 1) >= 0.9 needs N = 16: nothing is known.
  EXPECT_EQ(diag.known_edges, 0u);
  // Root: Q⁻(a) = g·r_a (L(s_a) = 0), Q⁺(a) = g·(r_a + γV) + f·V, H = (Q⁻ + Q⁺)/2, so
  // H(a1) - H(a0) = g·(r_b - r_a).
  EXPECT_EQ(d.action, 1);
  EXPECT_NEAR(d.actions[0].value, 0.5 * (g * kRa + g * (kRa + kGamma * kVmax) + f * kVmax), 1e-12);
  EXPECT_NEAR(diag.h_margin, g * (kRb - kRa) / kVmax, 1e-12);
  ASSERT_EQ(diag.frame_mass_root.size(), 2u);
  EXPECT_NEAR(diag.frame_mass_root[0], f, 1e-12);
  EXPECT_NEAR(diag.frame_mass_root[1], f, 1e-12);
  EXPECT_NEAR(f, 0.7168, 1e-4);  // the value quoted for sailing's k = 1 edges
}

TEST(DecisionDiagnostics, AagsTwoStepAtAlphaZeroHandComputed) {
  const TabularModel model = make_two_step();
  AagsPlanner<TabularModel> planner(model, aags_config(0.0, 4));
  const Decision d = planner.plan(0);
  const DecisionDiagnostics& diag = d.diagnostics;
  const double f = single_outcome_frame(1), g = 1.0 - f;

  EXPECT_EQ(diag.root_counts, (std::vector<std::uint64_t>{1, 1}));
  EXPECT_EQ(diag.max_depth, 2);
  // At α = 0, H = Q⁻: the sampled action of s1 has g·q1 > 0, so a*(s1) is sampled and
  // L(s1) = g·q1: no expanded node is vacuous.
  EXPECT_DOUBLE_EQ(diag.vacuous_fraction, 0.0);
  // ... yet no bound is narrow: [L, U](s_i) = [g·q_i, g·q_i + f·V], width f·V; the root's is
  // a1's (h1 > h0 below) [g·(r_b + γ·L(s2)), g·(r_b + γ·U(s2)) + f·V], width (γ·g·f + f)·V.
  EXPECT_NEAR(diag.interval_width, (2.0 * f + f * (1.0 + kGamma * g)) / 3.0, 1e-12);
  EXPECT_GT(diag.interval_width, 0.7);
  EXPECT_EQ(diag.known_edges, 0u);
  // H(a) = Q⁻(s0, a) = g·(r_a + γ·g·q_a).
  const double h0 = g * (kRa + kGamma * g * kQ1), h1 = g * (kRb + kGamma * g * kQ2);
  EXPECT_NEAR(d.actions[0].value, h0, 1e-12);
  EXPECT_NEAR(d.actions[1].value, h1, 1e-12);
  EXPECT_NEAR(diag.h_margin, std::abs(h1 - h0) / kVmax, 1e-12);
  ASSERT_EQ(diag.frame_mass_root.size(), 2u);
  EXPECT_NEAR(diag.frame_mass_root[0], f, 1e-12);
  EXPECT_NEAR(diag.frame_mass_root[1], f, 1e-12);
}

TEST(DecisionDiagnostics, AagsKnownEdgesCountEveryEdgeAtItsThreshold) {
  // c_req = 0.3 is below c(0.2, 1, 1) = 0.3147: one sample makes an edge known. The search
  // is the same as at c_req = 0.9 (trajectory 2 still needs the model for the unsampled
  // root action and s_y), so the 4 sampled edges are known and the rest equals the α = 1/2 case.
  const ConfidenceModel logistic = ConfidenceModel::from_name("logistic");
  ASSERT_EQ(logistic.samples_needed(kEpsilon, 0.3, 1), std::uint64_t{1});
  const TabularModel model = make_two_step();
  AagsConfig config = aags_config(0.5, 4);
  config.confidence = 0.3;
  AagsPlanner<TabularModel> planner(model, config);
  const Decision d = planner.plan(0);
  EXPECT_EQ(d.samples, 4u);
  EXPECT_EQ(d.diagnostics.known_edges, 4u);
  EXPECT_DOUBLE_EQ(d.diagnostics.vacuous_fraction, 2.0 / 3.0);
  const double g = 1.0 - single_outcome_frame(1);
  EXPECT_NEAR(d.diagnostics.h_margin, g * (kRb - kRa) / kVmax, 1e-12);
}

TEST(DecisionDiagnostics, AagsUnsampledRootActionHasTheWholeMassOnTheFrame) {
  // Budget 2: one trajectory, one root action x sampled (which one is the seeded tie
  // break); the other's belief function is vacuous, m(Θ ∪ {L, U}) = 1.
  const TabularModel model = make_two_step();
  bool seen[2] = {false, false};
  for (std::uint64_t seed = 0; seed < 12; ++seed) {
    AagsConfig config = aags_config(0.5, 2);
    config.seed = seed;
    AagsPlanner<TabularModel> planner(model, config);
    const Decision d = planner.plan(0);
    const DecisionDiagnostics& diag = d.diagnostics;
    const double f = single_outcome_frame(1), g = 1.0 - f;
    ASSERT_EQ(diag.root_counts.size(), 2u);
    ASSERT_EQ(diag.root_counts[0] + diag.root_counts[1], 1u);
    const std::size_t x = diag.root_counts[0] == 1 ? 0 : 1;
    EXPECT_NEAR(diag.frame_mass_root[x], f, 1e-12);
    EXPECT_EQ(diag.frame_mass_root[1 - x], 1.0);
    // H(s0, x) = g·r_x + g·γV/2 + f·V/2 against V/2 for the unsampled action: the
    // difference is g·(r_x - (1-γ)V/2) = g·(r_x - 1/2).
    const double r_x = x == 0 ? kRa : kRb;
    EXPECT_NEAR(diag.h_margin, g * std::abs(r_x - 0.5) / kVmax, 1e-12);
    // s_x is vacuous (as at budget 4); the root is vacuous exactly when the unsampled
    // action wins (r_x < 1/2, i.e. x = a0): the least-sampled action sets its bounds.
    EXPECT_DOUBLE_EQ(diag.vacuous_fraction, x == 0 ? 1.0 : 0.5) << "seed " << seed;
    // Either way a1 is chosen: unsampled against a0, or sampled with r_b > 1/2.
    EXPECT_EQ(d.action, 1) << "seed " << seed;
    EXPECT_EQ(diag.max_depth, 2);
    seen[x] = true;
  }
  EXPECT_TRUE(seen[0] && seen[1]);  // both tie-break outcomes were exercised
}

TEST(DecisionDiagnostics, AagsSingleStochasticActionFrameFromTheCounts) {
  // One root action with two terminal outcomes (0.9 or 0.1, probability 1/2 each), budget
  // 6: every trajectory is one step of that action. The frame mass follows from the counts
  // (n_1, n_2) the search drew: k = 2 (both seen): every p_i = n_i/6 is within [0.1, 0.9],
  // so no interval of §3 step 1 is clipped, Eq. 6 puts ε on the pair and the frame gets
  // only the discount, 1 - c(ε, 6, 2); k = 1: 1 - c(ε, 6, 1)(1 - ε/2). One root action:
  // h_margin is 1 by definition (the choice is forced).
  std::vector<std::vector<std::vector<testing::TabularOutcome>>> table(3);
  table[0] = {{{0.5, 1, 0.9, true}, {0.5, 2, 0.1, true}}};
  const TabularModel model(std::move(table), {0.0, 1.0});
  const ConfidenceModel logistic = ConfidenceModel::from_name("logistic");
  ASSERT_GT(*logistic.samples_needed(kEpsilon, 0.9, 2), 6u);  // never known within the budget
  bool saw_two = false;
  for (std::uint64_t seed = 0; seed < 8; ++seed) {
    AagsConfig config = aags_config(0.5, 6);
    config.seed = seed;
    AagsPlanner<TabularModel> planner(model, config);
    const Decision d = planner.plan(0);
    const DecisionDiagnostics& diag = d.diagnostics;
    EXPECT_EQ(diag.root_counts, (std::vector<std::uint64_t>{6}));
    EXPECT_EQ(diag.max_depth, 1);
    EXPECT_EQ(diag.h_margin, 1.0);
    EXPECT_EQ(diag.known_edges, 0u);
    EXPECT_EQ(diag.vacuous_fraction, 0.0);  // Q⁻(s0) > 0 = V_min: the root is informed
    const std::size_t k = planner.graph().edge(planner.root(), 0).successors.size();
    const double expected = k == 2 ? 1.0 - logistic.confidence(kEpsilon, 6, 2)
                                   : 1.0 - logistic.confidence(kEpsilon, 6, 1) * (1.0 - kEpsilon / 2.0);
    ASSERT_EQ(diag.frame_mass_root.size(), 1u);
    EXPECT_NEAR(diag.frame_mass_root[0], expected, 1e-12) << "k = " << k;
    saw_two = saw_two || k == 2;
  }
  EXPECT_TRUE(saw_two);  // the k = 2 formula was exercised (each seed: probability 31/32)
}

TEST(DecisionDiagnostics, GbopTwoStepHandComputed) {
  // Same trajectories as AAGS (argmax Q⁺; after trajectory 1, Q⁺(s0, x) is a KL-ball mean
  // of r_x + γV and V_max with weight >= 1/2 on the former, below V_max). The final value
  // iteration uses n = 4 samples: radius log 4 / N = log 4 for every sampled edge, and for
  // p̂ = (1, 0) (observed, placeholder) KL(p̂ ‖ p) = -log p_1 <= log 4 gives p_1 >= 1/4:
  // Q⁻ = v/4 + (3/4)·V_min = v/4 for an observed value v. So L(s_i) = q_i/4 (max over its
  // actions), U(s_i) = V_max, and Q⁻(s0, a) = (r_a + γ·q_a/4)/4.
  const TabularModel model = make_two_step();
  GbopConfig config;
  config.gamma = kGamma;
  config.budget = 4;
  config.horizon = 5;
  config.seed = 3;
  GbopPlanner<TabularModel> planner(model, config);
  const Decision d = planner.plan(0);
  const DecisionDiagnostics& diag = d.diagnostics;
  EXPECT_EQ(diag.root_counts, (std::vector<std::uint64_t>{1, 1}));
  EXPECT_EQ(diag.max_depth, 2);
  EXPECT_EQ(diag.known_edges, 0u);             // GBOP never treats a pair as known
  EXPECT_DOUBLE_EQ(diag.vacuous_fraction, 0.0);  // L(s_i) = q_i/4 > 0
  const double h0 = (kRa + kGamma * kQ1 / 4.0) / 4.0, h1 = (kRb + kGamma * kQ2 / 4.0) / 4.0;
  EXPECT_NEAR(d.actions[0].value, h0, 1e-9);
  EXPECT_NEAR(d.actions[1].value, h1, 1e-9);
  EXPECT_NEAR(diag.h_margin, std::abs(h1 - h0) / kVmax, 1e-9);
  EXPECT_TRUE(diag.frame_mass_root.empty());  // no belief functions
}

TEST(DecisionDiagnostics, UctTwoStepHandComputed) {
  // Simulation 1: an untried root action x, the new node s_x, a rollout of one step
  // (terminal): 2 samples; simulation 2 the same for y. Q(s0, a) = r_a + γ·q_a. The tree
  // steps of each simulation: 1 (rollout steps are not tree depth).
  const TabularModel model = make_two_step();
  UctConfig config;
  config.gamma = kGamma;
  config.budget = 4;
  config.seed = 3;
  UctPlanner<TabularModel> planner(model, config);
  const Decision d = planner.plan(0);
  const DecisionDiagnostics& diag = d.diagnostics;
  EXPECT_EQ(diag.root_counts, (std::vector<std::uint64_t>{1, 1}));
  EXPECT_EQ(diag.max_depth, 1);
  EXPECT_TRUE(std::isnan(diag.vacuous_fraction));  // UCT keeps no bounds
  EXPECT_TRUE(std::isnan(diag.interval_width));
  EXPECT_EQ(diag.known_edges, 0u);
  const double h0 = kRa + kGamma * kQ1, h1 = kRb + kGamma * kQ2;
  EXPECT_EQ(d.action, 0);
  EXPECT_NEAR(diag.h_margin, (h0 - h1) / kVmax, 1e-12);
  EXPECT_TRUE(diag.frame_mass_root.empty());
}

TEST(DecisionDiagnostics, RootWithoutActions) {
  // A terminal root is not searched: nothing to count, no margin, no expanded node.
  std::vector<std::vector<std::vector<testing::TabularOutcome>>> table(1);
  const TabularModel model(std::move(table), {0.0, 1.0});
  AagsPlanner<TabularModel> aags(model, aags_config(0.5, 10));
  GbopPlanner<TabularModel> gbop(model, GbopConfig{});
  UctPlanner<TabularModel> uct(model, UctConfig{});
  for (const Decision& d : {aags.plan(0), gbop.plan(0), uct.plan(0)}) {
    EXPECT_TRUE(d.diagnostics.root_counts.empty());
    EXPECT_EQ(d.diagnostics.max_depth, 0);
    EXPECT_TRUE(std::isnan(d.diagnostics.vacuous_fraction));
    EXPECT_EQ(d.diagnostics.known_edges, 0u);
    EXPECT_TRUE(std::isnan(d.diagnostics.h_margin));
    EXPECT_TRUE(d.diagnostics.frame_mass_root.empty());
  }
}

TEST(DecisionDiagnostics, RootCountsAreTheActionStatisticsCounts) {
  // On a cyclic stochastic MDP at a larger budget, for every planner: root_counts equal the
  // per-action counts of the Decision; the margin is the gap
  // of the two largest recommendation values over V_max - V_min.
  const TabularModel model = testing::make_stochastic();
  AagsConfig ac = aags_config(0.5, 300);
  GbopConfig gc;
  gc.budget = 300;
  UctConfig uc;
  uc.budget = 300;
  AagsPlanner<TabularModel> aags(model, ac);
  GbopPlanner<TabularModel> gbop(model, gc);
  UctPlanner<TabularModel> uct(model, uc);
  for (const Decision& d : {aags.plan(0), gbop.plan(0), uct.plan(0)}) {
    ASSERT_EQ(d.diagnostics.root_counts.size(), d.actions.size());
    for (std::size_t a = 0; a < d.actions.size(); ++a) EXPECT_EQ(d.diagnostics.root_counts[a], d.actions[a].count);
    const double hi = std::max(d.actions[0].value, d.actions[1].value);
    const double lo = std::min(d.actions[0].value, d.actions[1].value);
    EXPECT_NEAR(d.diagnostics.h_margin, (hi - lo) / kVmax, 1e-12);
    EXPECT_GE(d.diagnostics.max_depth, 1);
    EXPECT_LE(d.diagnostics.max_depth, 50);
  }
}

TEST(DecisionDiagnostics, JsonHasTheDiagnosticsObject) {
  const TabularModel model = make_two_step();
  AagsPlanner<TabularModel> aags(model, aags_config(0.5, 4));
  UctConfig uc;
  uc.budget = 4;
  UctPlanner<TabularModel> uct(model, uc);
  const Decision a = aags.plan(0), u = uct.plan(0);
  const nlohmann::json ja = nlohmann::json::parse(to_json(a).dump());
  const nlohmann::json& da = ja.at("diagnostics");
  EXPECT_EQ(da.at("root_counts"), nlohmann::json::array({1, 1}));
  EXPECT_EQ(da.at("max_depth"), 2);
  EXPECT_DOUBLE_EQ(da.at("vacuous_fraction").get<double>(), 2.0 / 3.0);
  EXPECT_EQ(da.at("known_edges"), 0);
  EXPECT_DOUBLE_EQ(da.at("h_margin").get<double>(), a.diagnostics.h_margin);
  EXPECT_EQ(da.at("frame_mass_root").size(), 2u);
  EXPECT_DOUBLE_EQ(da.at("interval_width").get<double>(), a.diagnostics.interval_width);
  EXPECT_EQ(da.size(), 7u);
  // Absent quantities: null (NaN) and an empty list.
  const nlohmann::json ju = nlohmann::json::parse(to_json(u).dump());
  EXPECT_TRUE(ju.at("diagnostics").at("vacuous_fraction").is_null());
  EXPECT_TRUE(ju.at("diagnostics").at("interval_width").is_null());
  EXPECT_EQ(ju.at("diagnostics").at("frame_mass_root"), nlohmann::json::array());
  // The decision-graph file keeps its schema: its "decision" object has no diagnostics.
  EXPECT_FALSE(decision_summary_json(a).contains("diagnostics"));
}

}  // namespace
}  // namespace aags
