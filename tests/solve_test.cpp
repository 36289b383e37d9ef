// aags::solve (aags/solve.hpp) against values computed by hand: a two-state chain (closed
// forms of both stationary policies, the random policy's linear equation), a one-step
// bandit, a terminal successor that must not be expanded; the gambler of Sutton & Barto
// (Example 4.3) against bold play, which Dubins & Savage (1965, "How to Gamble If You Must")
// prove optimal for subfair coins (p_heads < 1/2) at γ = 1; and every error.
#include <cmath>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "aags/env/textbook.hpp"
#include "aags/error.hpp"
#include "aags/solve.hpp"

namespace {

using aags::Action;
using aags::InvalidArgument;
using aags::Outcome;
using aags::RewardBounds;
using aags::SolveOptions;
using aags::Solution;
using testing::AllOf;
using testing::ElementsAre;
using testing::HasSubstr;

// An explicit model given by a function (state, action) -> outcomes; states are ints.
class FunctionModel {
 public:
  using State = int;
  using Table = std::function<std::vector<Outcome<int>>(int, Action)>;
  FunctionModel(std::function<std::vector<Action>(int)> actions, Table table, RewardBounds bounds)
      : actions_(std::move(actions)), table_(std::move(table)), bounds_(bounds) {}

  std::vector<Action> actions(const State& s) const { return actions_(s); }
  aags::Transition<State> step(const State& s, Action a, aags::Rng& rng) const {
    const auto outcomes = table_(s, a);
    double u = rng.uniform();
    for (const auto& o : outcomes) {
      if ((u -= o.probability) < 0) return {o.next, o.reward, o.terminal};
    }
    return {outcomes.back().next, outcomes.back().reward, outcomes.back().terminal};
  }
  aags::RewardBounds reward_bounds() const { return bounds_; }
  std::vector<Outcome<int>> transitions(const State& s, Action a) const {
    ++calls[s];
    return table_(s, a);
  }
  mutable std::map<int, int> calls;  // transitions() calls per state

 private:
  std::function<std::vector<Action>(int)> actions_;
  Table table_;
  RewardBounds bounds_;
};
static_assert(aags::ExplicitModel<FunctionModel>);

auto two_actions = [](int) { return std::vector<Action>{0, 1}; };

// State 0 (A): action 0 "stay" pays 1 and stays; action 1 "go" pays 0 and reaches B with
// probability 0.8, else stays in A. State 1 (B): one action, pays 2 and stays.
FunctionModel chain() {
  return FunctionModel(
      [](int s) { return s == 0 ? std::vector<Action>{0, 1} : std::vector<Action>{0}; },
      [](int s, Action a) -> std::vector<Outcome<int>> {
        if (s == 1) return {{1.0, 1, 2.0, false}};
        if (a == 0) return {{1.0, 0, 1.0, false}};
        return {{0.8, 1, 0.0, false}, {0.2, 0, 0.0, false}};
      },
      {0.0, 2.0});
}

TEST(Solve, TwoStateChainMatchesClosedForms) {
  for (const double gamma : {0.4, 0.9, 0.99}) {
    SCOPED_TRACE(gamma);
    const Solution s = aags::solve(chain(), 0, {.gamma = gamma});
    // V(B) = 2/(1-γ). A has two stationary policies: stay, V = 1/(1-γ); go,
    // V = γ(0.8 V(B) + 0.2 V) => V = 0.8 γ V(B) / (1 - 0.2 γ). V*(A) is the larger.
    const double vb = 2.0 / (1.0 - gamma);
    const double stay = 1.0 / (1.0 - gamma);
    const double go = 0.8 * gamma * vb / (1.0 - 0.2 * gamma);
    const double v = std::max(stay, go);
    const double tol = 1e-8 * (1 + v);
    EXPECT_NEAR(s.value, v, tol);
    ASSERT_EQ(s.q.size(), 2u);
    EXPECT_THAT(s.actions, ElementsAre(0, 1));
    EXPECT_NEAR(s.q[0], 1.0 + gamma * v, tol);
    EXPECT_NEAR(s.q[1], gamma * (0.8 * vb + 0.2 * v), tol);
    EXPECT_THAT(s.optimal, ElementsAre(go > stay ? 1 : 0));
    // Random policy: R = ½(1 + γR) + ½γ(0.8 V(B) + 0.2 R)  =>  R = (½ + 0.4γ V(B)) / (1 - 0.6γ).
    const double r = (0.5 + 0.4 * gamma * vb) / (1.0 - 0.6 * gamma);
    EXPECT_NEAR(s.random_value, r, tol);
    EXPECT_NEAR(s.random_q[0], 1.0 + gamma * r, tol);
    EXPECT_NEAR(s.random_q[1], gamma * (0.8 * vb + 0.2 * r), tol);
    EXPECT_EQ(s.states, 2u);
    EXPECT_LT(s.residual, 1e-10);
    EXPECT_GT(s.iterations, 1);
  }
  // The two regimes are both exercised: stay is optimal at γ = 0.4, go at 0.9.
  EXPECT_THAT(aags::solve(chain(), 0, {.gamma = 0.4}).optimal, ElementsAre(0));
  EXPECT_THAT(aags::solve(chain(), 0, {.gamma = 0.9}).optimal, ElementsAre(1));
}

TEST(Solve, StartingInTheAbsorbingStateSeesOneState) {
  const Solution s = aags::solve(chain(), 1, {.gamma = 0.9});
  EXPECT_EQ(s.states, 1u);
  EXPECT_NEAR(s.value, 20.0, 1e-8);
  EXPECT_NEAR(s.random_value, 20.0, 1e-8);
}

// One decision, every action ends the episode: Q = expected reward, γ plays no part.
TEST(Solve, OneStepBandit) {
  const FunctionModel bandit(
      [](int) { return std::vector<Action>{0, 1, 2}; },
      [](int, Action a) -> std::vector<Outcome<int>> {
        if (a == 0) return {{0.3, 1, 1.0, true}, {0.7, 2, 0.0, true}};
        if (a == 1) return {{0.6, 1, 1.0, true}, {0.4, 2, 0.0, true}};
        return {{1.0, 3, 0.6, true}};
      },
      {0.0, 1.0});
  for (const double gamma : {0.5, 0.95, 1.0}) {
    const Solution s = aags::solve(bandit, 0, {.gamma = gamma});
    EXPECT_DOUBLE_EQ(s.value, 0.6);
    EXPECT_THAT(s.q, ElementsAre(0.3, 0.6, 0.6));
    EXPECT_THAT(s.optimal, ElementsAre(1, 2));  // a tie: both listed
    EXPECT_DOUBLE_EQ(s.random_value, 0.5);
    EXPECT_EQ(s.states, 1u);  // the terminal successors 1, 2, 3 are not states of the MDP
    EXPECT_EQ(bandit.calls.count(1) + bandit.calls.count(2) + bandit.calls.count(3), 0u);
  }
}

// A terminal transition's successor is not expanded, even if the state has a broken table;
// the same state reached by a non-terminal transition is.
TEST(Solve, TerminalSuccessorIsNotExpanded) {
  const auto table = [](bool reach_nonterminal) {
    return [reach_nonterminal](int s, Action a) -> std::vector<Outcome<int>> {
      if (s == 0 && a == 0) return {{1.0, 7, 1.0, true}};                  // into 7, terminal
      if (s == 0) return {{1.0, reach_nonterminal ? 7 : 0, 0.0, false}};  // into 7, or stay
      return {{0.5, 7, 0.0, false}};                                       // 7: broken (sums to 0.5)
    };
  };
  const FunctionModel terminal_only(two_actions, table(false), {0.0, 1.0});
  const Solution s = aags::solve(terminal_only, 0, {.gamma = 0.9});
  EXPECT_EQ(s.states, 1u);
  EXPECT_EQ(terminal_only.calls.count(7), 0u);
  // Q(0, 0) = 1 (then the episode ends, V(7) is not added); Q(0, 1) = γ V*(0) = 0.9.
  EXPECT_THAT(s.q, ElementsAre(1.0, testing::DoubleNear(0.9, 1e-9)));
  // Random: R = ½·1 + ½·0.9 R  =>  R = 0.5/0.55.
  EXPECT_NEAR(s.random_value, 0.5 / 0.55, 1e-9);

  const FunctionModel reached(two_actions, table(true), {0.0, 1.0});
  EXPECT_THAT([&] { aags::solve(reached, 0, {.gamma = 0.9}); },
              testing::ThrowsMessage<InvalidArgument>(HasSubstr("transitions(state 7, action 0)")));
}

// ---- The gambler (Sutton & Barto 2018, Example 4.3) ------------------------------------
// Capital s in 1..goal-1, stake 1..min(s, goal-s); heads (p) wins the stake, tails loses it;
// reward 1 on reaching the goal; 0 and the goal end the episode.
FunctionModel gambler(int goal, double p) {
  return FunctionModel(
      [goal](int s) {
        std::vector<Action> stakes;
        for (int stake = 1; stake <= std::min(s, goal - s); ++stake) stakes.push_back(stake);
        return stakes;
      },
      [goal, p](int s, Action stake) -> std::vector<Outcome<int>> {
        const int up = s + stake, down = s - stake;
        return {{p, up, up == goal ? 1.0 : 0.0, up == goal}, {1 - p, down, 0.0, down == 0}};
      },
      {0.0, 1.0});
}

// Bold play (stake min(s, goal - s)) with discount γ: the reward 1 on reaching the goal is
// discounted by γ^(bets before the last one):
//   s = goal/2:   B(s) = p
//   s < goal/2:   B(s) = p·γ·B(2s)                    (tails: ruin)
//   s > goal/2:   B(s) = p + (1-p)·γ·B(2s - goal)     (B(0) = 0)
// evaluated by its own fixed-point iteration over the doubling map (it cycles for a goal
// that is not a power of 2), independent of aags::solve.
std::vector<double> bold_play(int goal, double p, double gamma) {
  std::vector<double> b(static_cast<std::size_t>(goal + 1), 0.0);
  for (int sweep = 0; sweep < 100000; ++sweep) {
    double change = 0;
    for (int s = 1; s < goal; ++s) {
      const double before = b[static_cast<std::size_t>(s)];
      double& v = b[static_cast<std::size_t>(s)];
      if (2 * s == goal) v = p;
      else if (2 * s < goal) v = p * gamma * b[static_cast<std::size_t>(2 * s)];
      else v = p + (1 - p) * gamma * b[static_cast<std::size_t>(2 * s - goal)];
      change = std::max(change, std::abs(v - before));
    }
    if (change < 1e-15) break;
  }
  return b;
}

TEST(Solve, GamblerEqualsBoldPlayForSubfairCoins) {
  // Dubins & Savage: for p < 1/2 bold play maximises the probability of reaching the goal,
  // i.e. V* at γ = 1. Goal 100 is the book's figure 4.3 (p = 0.4); goal 16 the truth suite's.
  for (const int goal : {16, 100}) {
    for (const double p : {0.25, 0.4}) {
      SCOPED_TRACE(::testing::Message() << "goal " << goal << ", p " << p);
      const std::vector<double> bold = bold_play(goal, p, 1.0);
      for (const int start : {1, 5, goal / 2 - 1, goal / 2 + 3, goal - 1}) {
        const Solution s = aags::solve(gambler(goal, p), start, {.gamma = 1.0});
        EXPECT_NEAR(s.value, bold[static_cast<std::size_t>(start)], 1e-9) << "start " << start;
        EXPECT_NEAR(s.value, s.q[static_cast<std::size_t>(std::min(start, goal - start) - 1)], 1e-9)
            << "bold stake is optimal from " << start;
      }
      // The optimal stake at goal/2 is goal/2, and it is the only one.
      const Solution half = aags::solve(gambler(goal, p), goal / 2, {.gamma = 1.0});
      EXPECT_THAT(half.optimal, ElementsAre(goal / 2));
      EXPECT_NEAR(half.value, p, 1e-12);
      EXPECT_EQ(half.states, static_cast<std::size_t>(goal - 1));  // every capital 1..goal-1 is reached (goal 16, 100)
    }
  }
}

// At γ < 1 the instance: goal 16, p = 0.4, start 5. Bold play from 5 stakes 5 (to
// 10), then 6 (to 16 or 4), from 4 stakes 4 (to 8), from 8 stakes 8:
//   B(8) = p, B(4) = pγB(8), B(10) = p + (1-p)γB(4), B(5) = pγB(10).
// Bold play is the fastest way to the goal as well as the likeliest, and value iteration
// finds it optimal here: V*(s) = B(s) for every s. It is not the only optimal first stake:
// stake 3 (to 8 or 2) is worth γ[p·B(8) + (1-p)·B(2)] = γp²(1 + (1-p)pγ²) = B(5) exactly, the
// kind of tie behind the spikes of Sutton & Barto's Figure 4.3.
TEST(Solve, GamblerGoal16AtGamma095IsBoldPlay) {
  const double p = 0.4, g = 0.95;
  const double b8 = p, b4 = p * g * b8, b10 = p + (1 - p) * g * b4, b5 = p * g * b10;
  const Solution s = aags::solve(gambler(16, p), 5, {.gamma = g});
  EXPECT_NEAR(s.value, b5, 1e-9);
  const double b2 = p * g * b4;
  EXPECT_NEAR(g * (p * b8 + (1 - p) * b2), b5, 1e-15);
  EXPECT_THAT(s.optimal, ElementsAre(3, 5));
  EXPECT_EQ(s.actions.size(), 5u);
  const std::vector<double> bold = bold_play(16, p, g);
  EXPECT_NEAR(bold[5], b5, 1e-15);  // the recursion agrees with the hand expansion
  for (int start = 1; start < 16; ++start) {
    EXPECT_NEAR(aags::solve(gambler(16, p), start, {.gamma = g}).value, bold[static_cast<std::size_t>(start)], 1e-9)
        << "start " << start;
  }
  EXPECT_THAT(aags::solve(gambler(16, p), 8, {.gamma = g}).optimal, ElementsAre(8));
}

// The built-in gambler (aags/env/textbook.hpp; action a stakes a + 1) against the same truth.
TEST(Solve, BuiltInGamblerEqualsBoldPlay) {
  for (const int goal : {16, 64}) {
    const std::vector<double> bold = bold_play(goal, 0.4, 1.0);
    for (int start = 1; start < goal; start += 3) {
      const aags::FiniteMdp env = aags::make_textbook("gambler", {{"goal", goal}, {"p_heads", 0.4}, {"start", start}});
      const Solution s = aags::solve(env, env.initial_state(), {.gamma = 1.0});
      EXPECT_NEAR(s.value, bold[static_cast<std::size_t>(start)], 1e-9) << "goal " << goal << ", start " << start;
      EXPECT_EQ(s.actions.size(), static_cast<std::size_t>(std::min(start, goal - start)));
    }
    const aags::FiniteMdp half = aags::make_textbook("gambler", {{"goal", goal}, {"p_heads", 0.4}, {"start", goal / 2}});
    EXPECT_THAT(aags::solve(half, half.initial_state(), {.gamma = 1.0}).optimal, ElementsAre(goal / 2 - 1));
  }
}

// The random policy's value on the gambler with goal 4 at γ = 1, by hand. Stakes: 1 in
// {1, 3}, {1, 2} in 2. R(1) = p R(2); R(3) = p + (1-p) R(2);
// R(2) = ½ [p R(3) + (1-p) R(1)] + ½ p   (stake 2: heads wins, tails ruins)
//      = ½ [p² + p(1-p) R(2) + (1-p) p R(2)] + ½ p  =>  R(2) = (p² + p)/2 / (1 - p(1-p)).
TEST(Solve, GamblerRandomPolicyByHand) {
  const double p = 0.4;
  const double r2 = (p * p + p) / 2 / (1 - p * (1 - p));
  const Solution s = aags::solve(gambler(4, p), 2, {.gamma = 1.0});
  EXPECT_NEAR(s.random_value, r2, 1e-10);
  EXPECT_NEAR(aags::solve(gambler(4, p), 1, {.gamma = 1.0}).random_value, p * r2, 1e-10);
  EXPECT_NEAR(aags::solve(gambler(4, p), 3, {.gamma = 1.0}).random_value, p + (1 - p) * r2, 1e-10);
  EXPECT_EQ(s.states, 3u);
}

// ---- Errors ----------------------------------------------------------------------------

FunctionModel one_action(std::vector<Outcome<int>> outcomes, RewardBounds bounds = {0.0, 1.0}) {
  return FunctionModel([](int) { return std::vector<Action>{0, 3}; },
                       [outcomes](int s, Action a) -> std::vector<Outcome<int>> {
                         if (s == 0 && a == 0) return {{1.0, 4, 0.0, false}};
                         if (s == 4 && a == 3) return outcomes;
                         return {{1.0, s, 0.0, true}};
                       },
                       bounds);
}

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(SolveErrors, ProbabilitiesMustSumToOne) {
  const std::string message = error_of([] { aags::solve(one_action({{0.5, 1, 0.0, false}, {0.4, 2, 0.0, false}}), 0); });
  EXPECT_THAT(message, AllOf(HasSubstr("sum of the probabilities of transitions(state 4, action 3)"),
                             HasSubstr("= 0.9"), HasSubstr("expected 1 (within 1e-9)")));
  // Within 1e-9 is accepted, beyond it is not.
  EXPECT_NO_THROW(aags::solve(one_action({{0.5, 1, 0.0, true}, {0.5 - 5e-10, 2, 0.0, true}}), 0));
  EXPECT_THROW(aags::solve(one_action({{0.5, 1, 0.0, true}, {0.5 - 2e-9, 2, 0.0, true}}), 0), InvalidArgument);
  EXPECT_THAT(error_of([] { aags::solve(one_action({}), 0); }),
              AllOf(HasSubstr("transitions(state 4, action 3) = []"), HasSubstr("at least one outcome")));
}

TEST(SolveErrors, NegativeOrNanProbability) {
  EXPECT_THAT(error_of([] { aags::solve(one_action({{0.5, 1, 0.0, true}, {-0.5, 2, 0.0, true}, {1.0, 3, 0.0, true}}), 0); }),
              AllOf(HasSubstr("probability of outcome 1 of transitions(state 4, action 3) = -0.5"),
                    HasSubstr("[0, 1]")));
  EXPECT_THAT(error_of([] { aags::solve(one_action({{NAN, 1, 0.0, true}}), 0); }),
              HasSubstr("probability of outcome 0 of transitions(state 4, action 3) = nan"));
}

TEST(SolveErrors, RewardOutsideBounds) {
  EXPECT_THAT(error_of([] { aags::solve(one_action({{1.0, 1, 1.5, true}}), 0); }),
              AllOf(HasSubstr("reward of outcome 0 of transitions(state 4, action 3) = 1.5"),
                    HasSubstr("reward_bounds() = [0, 1]")));
  EXPECT_THAT(error_of([] { aags::solve(one_action({{1.0, 1, -0.25, true}}, {-0.2, 1.0}), 0); }),
              HasSubstr("reward of outcome 0 of transitions(state 4, action 3) = -0.25"));
  EXPECT_THAT(error_of([] { aags::solve(one_action({{1.0, 1, NAN, true}}), 0); }), HasSubstr("= nan"));
}

TEST(SolveErrors, MaxStates) {
  // A chain 0 -> 1 -> 2 -> ... that never ends.
  const FunctionModel endless([](int) { return std::vector<Action>{0}; },
                              [](int s, Action) -> std::vector<Outcome<int>> { return {{1.0, s + 1, 0.0, false}}; },
                              {0.0, 1.0});
  const std::string message = error_of([&] { aags::solve(endless, 0, {.max_states = 50}); });
  EXPECT_THAT(message, AllOf(HasSubstr("max_states = 50 is invalid"), HasSubstr("51 found"), HasSubstr("raise the cap")));
  // Exactly at the cap is fine: the gambler of goal 16 has 15 states.
  EXPECT_EQ(aags::solve(gambler(16, 0.4), 5, {.gamma = 1.0, .max_states = 15}).states, 15u);
  EXPECT_THAT(error_of([] { aags::solve(gambler(16, 0.4), 5, {.gamma = 1.0, .max_states = 14}); }),
              AllOf(HasSubstr("max_states = 14"), HasSubstr("15 found")));
}

TEST(SolveErrors, Options) {
  for (const double gamma : {0.0, -0.5, 1.0 + 1e-12, 2.0, double(NAN)}) {
    EXPECT_THAT(error_of([&] { aags::solve(chain(), 0, {.gamma = gamma}); }),
                AllOf(HasSubstr("gamma = "), HasSubstr("(0, 1]")))
        << gamma;
  }
  EXPECT_THAT(error_of([] { aags::solve(chain(), 0, {.tolerance = 0.0}); }), HasSubstr("tolerance = 0"));
  EXPECT_THAT(error_of([] { aags::solve(chain(), 0, {.tolerance = INFINITY}); }), HasSubstr("tolerance = inf"));
  EXPECT_THAT(error_of([] { aags::solve(chain(), 0, {.max_states = 0}); }), HasSubstr("max_states = 0"));
  EXPECT_THAT(error_of([] { aags::solve(chain(), 0, {.max_iterations = 0}); }), HasSubstr("max_iterations = 0"));
}

TEST(SolveErrors, GammaOneWithoutEndDoesNotConverge) {
  // The chain never ends and pays 1 or 2 per step: V = ∞ at γ = 1.
  const std::string message = error_of([] { aags::solve(chain(), 0, {.gamma = 1.0, .max_iterations = 2000}); });
  EXPECT_THAT(message, AllOf(HasSubstr("max_iterations = 2000 is invalid"), HasSubstr("value iteration did not reach"),
                             HasSubstr("after 2000 sweeps"), HasSubstr("use gamma < 1")));
  // At γ < 1 a cap too small for the tolerance says so.
  EXPECT_THAT(error_of([] { aags::solve(chain(), 0, {.gamma = 0.99, .max_iterations = 10}); }),
              AllOf(HasSubstr("max_iterations = 10"), HasSubstr("raise max_iterations")));
}

TEST(Solve, GammaOneWithALoopThatIsLeft) {
  // Action 0 ends the episode with reward 1, action 1 loops with reward 0: at γ = 1 the
  // loop has no finite-horizon end, yet every return is bounded, so both iterations converge.
  const FunctionModel loop(two_actions,
                           [](int, Action a) -> std::vector<Outcome<int>> {
                             if (a == 0) return {{1.0, 1, 1.0, true}};
                             return {{1.0, 0, 0.0, false}};
                           },
                           {0.0, 1.0});
  const Solution s = aags::solve(loop, 0, {.gamma = 1.0});
  EXPECT_DOUBLE_EQ(s.value, 1.0);
  EXPECT_NEAR(s.random_value, 1.0, 1e-9);  // R = ½ + ½ R: the loop is left with probability 1
  EXPECT_THAT(s.optimal, ElementsAre(0, 1));  // looping first is as good at γ = 1
}

TEST(SolveErrors, StateWithoutActions) {
  const FunctionModel dead([](int s) { return s == 0 ? std::vector<Action>{0} : std::vector<Action>{}; },
                           [](int, Action) -> std::vector<Outcome<int>> { return {{1.0, 2, 0.0, false}}; },
                           {0.0, 1.0});
  EXPECT_THAT(error_of([&] { aags::solve(dead, 0); }),
              AllOf(HasSubstr("actions(state 2) = []"), HasSubstr("at least one action")));
}

// States without operator<< are named by their order of discovery.
struct Opaque {
  int v = 0;
  friend bool operator==(const Opaque&, const Opaque&) = default;
};
}  // namespace
template <>
struct std::hash<Opaque> {
  std::size_t operator()(const Opaque& o) const noexcept { return std::hash<int>{}(o.v); }
};
namespace {
struct OpaqueModel {
  using State = Opaque;
  std::vector<Action> actions(const State&) const { return {0}; }
  aags::Transition<State> step(const State& s, Action, aags::Rng&) const { return {s, 0.0, true}; }
  RewardBounds reward_bounds() const { return {0.0, 1.0}; }
  std::vector<Outcome<State>> transitions(const State& s, Action) const {
    if (s.v < 2) return {{1.0, Opaque{s.v + 1}, 0.0, false}};
    return {{1.0, s, 2.0, true}};
  }
};
TEST(SolveErrors, OpaqueStatesAreNamedByDiscoveryOrder) {
  EXPECT_THAT(error_of([] { aags::solve(OpaqueModel{}, Opaque{0}); }),
              HasSubstr("reward of outcome 0 of transitions(state #2, action 0) = 2"));
}

}  // namespace
