// Numerical edge cases and resource limits of the three planners: AAGS, GBOP and UCT
// on small models with γ close to 1, rewards of mixed huge and tiny magnitude, R_min = R_max,
// a single action, a terminal root, and a node cap (max_nodes).
//
// Invariants checked after every search: every node and edge bound of AAGS and GBOP is finite
// and ordered (L <= U) and lies in [V_min, V_max] up to rounding; every per-action statistic of
// the Decision is finite with lower <= value <= upper; the chosen action is one of the root's.
// Exact values where they are known analytically:
//   * R_min = R_max = R, nothing terminal: every return is Σ γ^t R = R/(1-γ) = V_min = V_max,
//     so every bound of AAGS and GBOP equals R/(1-γ) (their graph values are infinite-horizon).
//   * UCT on a chain that ends after exactly T steps, every step paying R, rollout >= T and a
//     budget that is a multiple of T: every simulation has exactly T steps (truncated at the
//     terminal), so every tried root action has Q = Σ_{t<T} γ^t R = R(1-γ^T)/(1-γ).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "aags/error.hpp"
#include "aags/planners/aags.hpp"
#include "aags/planners/gbop.hpp"
#include "aags/planners/uct.hpp"
#include "test_models.hpp"
#include "paper_rules.hpp"

namespace aags {
namespace {

using testing::TabularModel;
using testing::TabularOutcome;
using Table = std::vector<std::vector<std::vector<TabularOutcome>>>;

const double kGammaBelowOne = std::nextafter(1.0, 0.0);  // the largest γ the configs allow

// ---- Models ---------------------------------------------------------------------------

// A ring of `size` states with `actions` actions, nothing terminal: action a moves 1 + a or
// 2 + a cells (probability 1/2 each); every step pays `reward`.
TabularModel make_ring(int size, int actions, double reward, RewardBounds bounds) {
  Table table(static_cast<std::size_t>(size));
  for (int s = 0; s < size; ++s) {
    for (int a = 0; a < actions; ++a) {
      table[static_cast<std::size_t>(s)].push_back(
          {{0.5, (s + 1 + a) % size, reward, false}, {0.5, (s + 2 + a) % size, reward, false}});
    }
  }
  return TabularModel(std::move(table), bounds);
}

// Rewards of scale `big` and `tiny` in one cyclic stochastic model, reward bounds ±big:
//   state 0: a0 "quit": terminal, reward tiny;   a1: to state 1, reward -tiny
//   state 1: a0: terminal with reward big w.p. 1/2, else back to 0 with reward tiny;
//            a1: to state 2 with reward -big w.p. 1/5, else to 1 with reward tiny
//   state 2: a0: to 0 with reward -big/2;   a1: stays, reward tiny
// From state 0, a1 is worth about γ·big/2 and a0 only `tiny`: every planner that values the
// expectation (UCT) or sits between the bounds (AAGS, α = 1/2, with V_min = -V_max) prefers a1.
TabularModel make_mixed(double big, double tiny) {
  Table table(3);
  table[0] = {{{1.0, 0, tiny, true}}, {{1.0, 1, -tiny, false}}};
  table[1] = {{{0.5, 1, big, true}, {0.5, 0, tiny, false}}, {{0.2, 2, -big, false}, {0.8, 1, tiny, false}}};
  table[2] = {{{1.0, 0, -big / 2, false}}, {{1.0, 2, tiny, false}}};
  return TabularModel(std::move(table), {-big, big});
}

// A chain 0 → 1 → … → length, terminal at the end, every step paying `reward`; `actions`
// actions per state, all moving on.
TabularModel make_constant_chain(int length, int actions, double reward) {
  Table table(static_cast<std::size_t>(length) + 1);
  for (int s = 0; s < length; ++s) {
    for (int a = 0; a < actions; ++a) table[static_cast<std::size_t>(s)].push_back({{1.0, s + 1, reward, s + 1 == length}});
  }
  table[static_cast<std::size_t>(length)].push_back({{1.0, length, reward, true}});  // never reached
  return TabularModel(std::move(table), {reward, reward});
}

// State 0 has no action: a terminal root. State 1 (unreachable) keeps the table non-trivial.
TabularModel make_terminal_root() {
  Table table(2);
  table[1] = {{{1.0, 1, 0.5, false}}};
  return TabularModel(std::move(table), {0.0, 1.0});
}

// An unbounded random walk on the integers: every step is a new state with probability ~1,
// so without a cap the graph grows with the budget.
struct Walk {
  using State = std::uint64_t;
  std::vector<Action> actions(const State&) const { return {0, 1, 2}; }
  Transition<State> step(const State& s, Action a, Rng& rng) const {  // (unsigned: wraps, no overflow)
    return {s * 0x9E3779B97F4A7C15ULL + static_cast<State>(a) * 1000 + rng.integer(1000) + 1, rng.uniform(), false};
  }
  RewardBounds reward_bounds() const { return {0.0, 1.0}; }
};

// ---- Invariant checks -------------------------------------------------------------------

bool finite(double x) { return std::isfinite(x); }

// Rounding slack for "within [V_min, V_max]": a few ulps of the largest magnitude.
double slack(double v_min, double v_max) { return 1e-12 * std::max({std::abs(v_min), std::abs(v_max), 1.0}); }

void expect_decision_sane(const Decision& d, const std::vector<Action>& root_actions, std::uint64_t budget) {
  EXPECT_LE(d.samples, budget);
  ASSERT_EQ(d.actions.size(), root_actions.size());
  if (!root_actions.empty()) {
    EXPECT_NE(std::find(root_actions.begin(), root_actions.end(), d.action), root_actions.end())
        << "action " << d.action;
  }
  for (const ActionStatistics& a : d.actions) {
    EXPECT_TRUE(finite(a.lower) && finite(a.upper) && finite(a.value))
        << "action " << a.action << ": " << a.lower << " " << a.value << " " << a.upper;
    EXPECT_LE(a.lower, a.upper) << "action " << a.action;
    // H = (1-α)L + αU lies in [L, U] up to the rounding of that sum (L = U = 3 and α = 0.3:
    // 0.7·3 + 0.3·3 is not exactly 3).
    const double ulps = 4 * std::numeric_limits<double>::epsilon() * std::max(std::abs(a.lower), std::abs(a.upper));
    EXPECT_GE(a.value, a.lower - ulps) << "action " << a.action;
    EXPECT_LE(a.value, a.upper + ulps) << "action " << a.action;
  }
}

// Every node and edge of a graph planner (AAGS, GBOP): finite, ordered, and within the range
// of discounted returns [min(0, V_min), max(0, V_max)] (0: an episode may end early).
template <class Planner>
void expect_graph_sane(const Planner& planner) {
  const auto& graph = planner.graph();
  const double lo = std::min(0.0, planner.v_min()) - slack(planner.v_min(), planner.v_max());
  const double hi = std::max(0.0, planner.v_max()) + slack(planner.v_min(), planner.v_max());
  for (NodeId n = 0; n < graph.size(); ++n) {
    const Interval b = planner.node_bounds(n);
    ASSERT_TRUE(finite(b.lower) && finite(b.upper)) << "node " << n << ": " << b.lower << " " << b.upper;
    EXPECT_LE(b.lower, b.upper) << "node " << n;
    EXPECT_GE(b.lower, lo) << "node " << n;
    EXPECT_LE(b.upper, hi) << "node " << n;
    for (std::size_t a = 0; a < graph.num_actions(n); ++a) {
      const Interval q = planner.edge_bounds(graph.edge_id(n, a));
      ASSERT_TRUE(finite(q.lower) && finite(q.upper)) << "edge " << n << "/" << a << ": " << q.lower << " " << q.upper;
      EXPECT_LE(q.lower, q.upper) << "edge " << n << "/" << a;
      EXPECT_GE(q.lower, lo) << "edge " << n << "/" << a;
      EXPECT_LE(q.upper, hi) << "edge " << n << "/" << a;
    }
  }
}

// The shared part of the three planners' configs: a fixed seed and horizon.
template <class Config>
Config base_config(double gamma, std::uint64_t budget) {
  Config c;
  c.gamma = gamma;
  c.budget = budget;
  c.horizon = 30;
  c.seed = 5;
  return c;
}

AagsConfig aags_config(double alpha, double gamma, std::uint64_t budget) {
  AagsConfig c = testing::paper_rules(base_config<AagsConfig>(gamma, budget));
  c.alpha = alpha;
  return c;
}
GbopConfig gbop_config(double gamma, std::uint64_t budget) { return base_config<GbopConfig>(gamma, budget); }
UctConfig uct_config(double gamma, std::uint64_t budget) { return base_config<UctConfig>(gamma, budget); }

// Runs all three planners (AAGS at α = 0, 1/2, 1) from `root` and checks the invariants;
// returns the decisions in the order AAGS α=0, α=1/2, α=1, GBOP, UCT.
std::vector<Decision> plan_all_and_check(const TabularModel& model, int root, double gamma, std::uint64_t budget) {
  std::vector<Decision> decisions;
  const std::vector<Action> root_actions = model.actions(root);
  for (double alpha : {0.0, 0.5, 1.0}) {
    SCOPED_TRACE("AAGS alpha " + std::to_string(alpha));
    AagsPlanner planner(model, aags_config(alpha, gamma, budget));
    decisions.push_back(planner.plan(root));
    expect_decision_sane(decisions.back(), root_actions, budget);
    expect_graph_sane(planner);
  }
  {
    SCOPED_TRACE("GBOP");
    GbopPlanner planner(model, gbop_config(gamma, budget));
    decisions.push_back(planner.plan(root));
    expect_decision_sane(decisions.back(), root_actions, budget);
    expect_graph_sane(planner);
  }
  {
    SCOPED_TRACE("UCT");
    UctPlanner planner(model, uct_config(gamma, budget));
    decisions.push_back(planner.plan(root));
    expect_decision_sane(decisions.back(), root_actions, budget);
    for (const ActionStatistics& a : decisions.back().actions) {
      EXPECT_EQ(a.lower, a.value);
      EXPECT_EQ(a.upper, a.value);
    }
  }
  return decisions;
}

// ---- γ close to 1 ---------------------------------------------------------------------

class NearOneGamma : public ::testing::TestWithParam<double> {};

TEST_P(NearOneGamma, StochasticCyclicModelStaysFiniteAndOrdered) {
  SCOPED_TRACE("gamma " + std::to_string(GetParam()));
  plan_all_and_check(testing::make_stochastic(), 0, GetParam(), 300);
}

TEST_P(NearOneGamma, RingWithTiedActionsStaysFiniteAndOrdered) {
  plan_all_and_check(make_ring(12, 2, 0.5, {0.0, 1.0}), 0, GetParam(), 300);
}

TEST_P(NearOneGamma, ChainStaysFiniteAndUctFindsItsOptimalFirstAction) {
  // Q*(0, advance) = γ^4 > 0.2 = Q*(0, quit) for every γ here. (The graph planners' choice
  // is not asserted: as γ → 1 their bounds are dominated by the phantom mass times V_max.)
  const TabularModel model = testing::make_chain(5, 0.2);
  const std::vector<Decision> d = plan_all_and_check(model, 0, GetParam(), 400);
  EXPECT_EQ(d[4].action, 1);  // UCT
}

INSTANTIATE_TEST_SUITE_P(Gammas, NearOneGamma, ::testing::Values(0.99, 0.999, 1.0 - 1e-6, kGammaBelowOne));

// ---- Mixed huge and tiny magnitudes ------------------------------------------------------

struct Magnitudes {
  double big;
  double tiny;
  double gamma;
};

class MixedMagnitudes : public ::testing::TestWithParam<Magnitudes> {};

TEST_P(MixedMagnitudes, BoundsStayFiniteOrderedAndTheJackpotWins) {
  const Magnitudes m = GetParam();
  SCOPED_TRACE("big " + std::to_string(m.big) + " tiny " + std::to_string(m.tiny) + " gamma " + std::to_string(m.gamma));
  const TabularModel model = make_mixed(m.big, m.tiny);
  const std::vector<Decision> d = plan_all_and_check(model, 0, m.gamma, 400);
  EXPECT_EQ(d[1].action, 1);  // AAGS, α = 1/2 (see make_mixed)
  // UCT's exploration constant is absolute (c = 8): at reward scales far above it UCB1 is
  // greedy and one early bad return of a1 can lock it out, so its choice is checked with c
  // on the reward scale, where UCB1 behaves the same at every scale.
  UctConfig c = uct_config(m.gamma, 400);
  c.c = 8 * m.big;
  UctPlanner uct(model, c);
  const Decision du = uct.plan(0);
  expect_decision_sane(du, {0, 1}, 400);
  EXPECT_EQ(du.action, 1);
}

INSTANTIATE_TEST_SUITE_P(Scales, MixedMagnitudes,
                         ::testing::Values(Magnitudes{1e12, 1e-12, 0.95}, Magnitudes{1e12, 1e-12, 0.999},
                                           Magnitudes{1e300, 1e-300, 0.95}, Magnitudes{1e300, 1e-300, 0.999},
                                           Magnitudes{1e300, 1e-12, 1.0 - 1e-6}));

// Huge bounds propagate without running every pass to its cap: changes below the rounding
// of such bounds are not changes (tol has a floor of 1e-14·max|V|).
TEST(MixedMagnitudes, HugeBoundsLetThePropagationSettle) {
  const TabularModel model = make_mixed(1e300, 1e-300);
  AagsPlanner aags(model, aags_config(0.5, 0.999, 400));
  aags.plan(0);
  EXPECT_EQ(aags.statistics().propagation_cutoffs, 0u);
  GbopPlanner gbop(model, gbop_config(0.999, 400));
  gbop.plan(0);
  EXPECT_EQ(gbop.statistics().propagation_cutoffs, 0u);
  EXPECT_TRUE(gbop.statistics().final_converged);
}

// R/(1-γ) must be a finite double: an overflow is refused with a message naming gamma.
TEST(MixedMagnitudes, OverflowingValueBoundsAreRefused) {
  const TabularModel model = make_mixed(1e300, 1e-300);
  const double gamma = 1.0 - 1e-10;  // 1e300 / 1e-10 = 1e310 > DBL_MAX
  const auto message = [](auto&& construct) {
    try {
      construct();
    } catch (const InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string("<no InvalidArgument>");
  };
  for (const std::string& m :
       {message([&] { AagsPlanner p(model, aags_config(0.5, gamma, 10)); }),
        message([&] { GbopPlanner p(model, gbop_config(gamma, 10)); }),
        message([&] { UctPlanner p(model, uct_config(gamma, 10)); })}) {
    EXPECT_NE(m.find("gamma"), std::string::npos) << m;
    EXPECT_NE(m.find("reward_bounds"), std::string::npos) << m;
  }
  // Non-finite or reversed reward bounds are refused too.
  const TabularModel reversed(Table{{{{1.0, 0, 0.0, false}}}}, {1.0, 0.0});
  const TabularModel infinite(Table{{{{1.0, 0, 0.0, false}}}}, {0.0, INFINITY});
  EXPECT_NE(message([&] { AagsPlanner p(reversed, aags_config(0.5, 0.9, 10)); }).find("reward_bounds"), std::string::npos);
  EXPECT_NE(message([&] { GbopPlanner p(infinite, gbop_config(0.9, 10)); }).find("reward_bounds"), std::string::npos);
  EXPECT_NE(message([&] { UctPlanner p(infinite, uct_config(0.9, 10)); }).find("reward_bounds"), std::string::npos);
}

// ---- R_min = R_max ----------------------------------------------------------------------

class ConstantReward : public ::testing::TestWithParam<double> {};

TEST_P(ConstantReward, GraphBoundsAreExactlyTheDiscountedValue) {
  const double reward = GetParam();
  for (double gamma : {0.9, 0.999}) {
    const double v = reward / (1.0 - gamma);
    const double tol = 1e-12 * std::max(std::abs(v), 1.0);
    for (int actions : {1, 2}) {
      const TabularModel model = make_ring(7, actions, reward, {reward, reward});
      SCOPED_TRACE("gamma " + std::to_string(gamma) + " actions " + std::to_string(actions));
      const std::vector<Decision> d = plan_all_and_check(model, 0, gamma, 200);
      for (std::size_t p = 0; p < 4; ++p) {  // AAGS ×3, GBOP
        for (const ActionStatistics& a : d[p].actions) {
          EXPECT_NEAR(a.lower, v, tol);
          EXPECT_NEAR(a.upper, v, tol);
          EXPECT_NEAR(a.value, v, tol);
        }
      }
      AagsPlanner aags(model, aags_config(0.3, gamma, 200));
      aags.plan(0);
      GbopPlanner gbop(model, gbop_config(gamma, 200));
      gbop.plan(0);
      for (NodeId n = 0; n < aags.graph().size(); ++n) {
        EXPECT_NEAR(aags.node_bounds(n).lower, v, tol);
        EXPECT_NEAR(aags.node_bounds(n).upper, v, tol);
      }
      for (NodeId n = 0; n < gbop.graph().size(); ++n) {
        EXPECT_NEAR(gbop.node_bounds(n).lower, v, tol);
        EXPECT_NEAR(gbop.node_bounds(n).upper, v, tol);
      }
    }
  }
}

TEST_P(ConstantReward, UctValueIsTheReturnTruncatedAtTheTerminal) {
  const double reward = GetParam();
  constexpr int kLength = 6;
  for (double gamma : {0.9, 0.999, kGammaBelowOne}) {
    double expected = 0.0;  // Σ_{t<T} γ^t R
    for (int t = kLength - 1; t >= 0; --t) expected = reward + gamma * expected;
    for (int actions : {1, 2}) {
      const TabularModel model = make_constant_chain(kLength, actions, reward);
      UctConfig c = uct_config(gamma, 60 * kLength);  // a multiple of T: no simulation is cut short
      c.rollout = 25;
      UctPlanner planner(model, c);
      const Decision d = planner.plan(0);
      EXPECT_EQ(d.samples, 60u * kLength);
      EXPECT_EQ(d.trajectories, 60u);
      for (const ActionStatistics& a : d.actions) {
        EXPECT_GT(a.count, 0u);
        EXPECT_NEAR(a.value, expected, 1e-12 * std::max(std::abs(expected), 1.0))
            << "gamma " << gamma << " actions " << actions;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Rewards, ConstantReward, ::testing::Values(0.7, -3.0, 0.0, 1e12));

// ---- Single action, terminal root ----------------------------------------------------

TEST(SingleAction, EveryPlannerReturnsTheOnlyAction) {
  for (double gamma : {0.95, 0.999}) {
    const std::vector<Decision> ring = plan_all_and_check(make_ring(9, 1, 0.25, {0.0, 1.0}), 0, gamma, 200);
    const std::vector<Decision> chain = plan_all_and_check(make_constant_chain(4, 1, 0.5), 0, gamma, 200);
    for (const auto* decisions : {&ring, &chain}) {
      for (const Decision& d : *decisions) {
        EXPECT_EQ(d.action, 0);
        ASSERT_EQ(d.actions.size(), 1u);
        EXPECT_GT(d.actions[0].count, 0u);
      }
    }
  }
}

// A root without actions: no sample, no action statistics, bounds 0, and the search ends
// (GBOP used to loop forever here: no trajectory ever called the model).
TEST(TerminalRoot, NothingIsSampledAndTheSearchEnds) {
  const TabularModel model = make_terminal_root();
  for (double gamma : {0.95, kGammaBelowOne}) {
    const std::vector<Decision> d = plan_all_and_check(model, 0, gamma, 100);
    for (const Decision& decision : d) {
      EXPECT_EQ(decision.samples, 0u);
      EXPECT_TRUE(decision.actions.empty());
      EXPECT_EQ(decision.nodes, 1u);
    }
    AagsPlanner aags(model, aags_config(0.5, gamma, 100));
    aags.plan(0);
    EXPECT_EQ(aags.node_bounds(aags.root()).lower, 0.0);
    EXPECT_EQ(aags.node_bounds(aags.root()).upper, 0.0);
    GbopPlanner gbop(model, gbop_config(gamma, 100));
    gbop.plan(0);
    EXPECT_EQ(gbop.node_bounds(gbop.root()).lower, 0.0);
    EXPECT_EQ(gbop.node_bounds(gbop.root()).upper, 0.0);
  }
}

// ---- Resource limits: max_nodes -----------------------------------------------------

// On the unbounded walk the graph / tree grows with the budget; with max_nodes it stops at
// the cap and says so. The uncapped runs show that the cap is what stops the growth.
TEST(NodeCap, AagsStopsAtTheCapAndSaysSo) {
  const Walk walk;
  for (std::uint64_t cap : {1u, 2u, 9u, 40u}) {
    AagsConfig c = aags_config(0.5, 0.95, 2000);
    c.max_nodes = cap;
    c.reuse_graph = true;  // a kept graph must stay under the cap as well
    AagsPlanner planner(walk, c);
    for (int decision = 0; decision < 3; ++decision) {
      const Decision d = planner.plan(decision);
      EXPECT_TRUE(d.node_limit_reached) << "cap " << cap;
      EXPECT_LE(d.nodes, cap);
      EXPECT_LE(planner.graph().size(), cap);
      EXPECT_LT(d.samples, 2000u);
      expect_decision_sane(d, {0, 1, 2}, 2000);
    }
  }
  AagsPlanner uncapped(walk, aags_config(0.5, 0.95, 2000));
  const Decision d = uncapped.plan(0);
  EXPECT_FALSE(d.node_limit_reached);
  EXPECT_GT(d.nodes, 1000u);
}

TEST(NodeCap, GbopStopsAtTheCapAndSaysSo) {
  const Walk walk;
  for (std::uint64_t cap : {1u, 2u, 9u, 40u}) {
    GbopConfig c = gbop_config(0.95, 2000);
    c.max_nodes = cap;
    c.reuse_graph = true;
    GbopPlanner planner(walk, c);
    for (int decision = 0; decision < 3; ++decision) {
      const Decision d = planner.plan(decision);
      EXPECT_TRUE(d.node_limit_reached) << "cap " << cap;
      EXPECT_LE(d.nodes, cap);
      EXPECT_LE(planner.graph().size(), cap);
      EXPECT_LT(d.samples, 2000u);
      expect_decision_sane(d, {0, 1, 2}, 2000);
    }
  }
  GbopPlanner uncapped(walk, gbop_config(0.95, 2000));
  const Decision d = uncapped.plan(0);
  EXPECT_FALSE(d.node_limit_reached);
  EXPECT_GT(d.nodes, 1000u);
}

// UCT keeps spending its budget at the cap (new successors are evaluated by rollouts but not
// stored), so the tree stops growing while the search goes on.
TEST(NodeCap, UctStopsGrowingAtTheCapAndSaysSo) {
  const Walk walk;
  for (std::uint64_t cap : {1u, 2u, 9u, 40u}) {
    UctConfig c = uct_config(0.95, 2000);
    c.max_nodes = cap;
    UctPlanner planner(walk, c);
    const Decision d = planner.plan(0);
    EXPECT_TRUE(d.node_limit_reached) << "cap " << cap;
    EXPECT_LE(d.nodes, cap);
    EXPECT_LE(planner.graph().size(), cap);
    EXPECT_EQ(d.samples, 2000u);
    expect_decision_sane(d, {0, 1, 2}, 2000);
  }
  UctPlanner uncapped(walk, uct_config(0.95, 2000));
  const Decision d = uncapped.plan(0);
  EXPECT_FALSE(d.node_limit_reached);
  EXPECT_GT(d.nodes, 40u);
}

}  // namespace
}  // namespace aags
