// Anytime planning (include/aags/planners/search_clock.hpp): every planner's max_seconds
// beside its budget, the interrupt request (aags/interrupt.hpp), and the Decision's
// stop_reason. No assertion on wall time: the models below make the outcome certain by a
// margin of orders of magnitude (a model that sleeps 1 ms per step cannot spend a budget of
// 10⁶ in 0.05 s), and the rest compares searches with each other.
#include <chrono>
#include <ostream>
#include <cstdint>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "aags/error.hpp"
#include "aags/interrupt.hpp"
#include "aags/planners/aags.hpp"
#include "aags/planners/decision_json.hpp"
#include "aags/planners/gbop.hpp"
#include "aags/planners/uct.hpp"

#include "same_decision.hpp"
#include "test_models.hpp"
#include "paper_rules.hpp"

namespace aags {

void PrintTo(StopReason reason, std::ostream* os) { *os << to_string(reason); }

namespace {

using testing::CountingRing;

// A counter that never returns to a state (every sample is a new successor, as on sailing),
// two actions, reward 0.25 or 0.75 by a coin; optionally sleeping in every step.
class Counter {
 public:
  using State = std::uint64_t;
  explicit Counter(std::chrono::microseconds sleep = std::chrono::microseconds(0)) : sleep_(sleep) {}
  std::vector<Action> actions(const State&) const { return {0, 1}; }
  Transition<State> step(const State& s, Action a, Rng& rng) const {
    if (sleep_.count() > 0) std::this_thread::sleep_for(sleep_);
    return {2 * s + 1 + static_cast<State>(a), rng.uniform() < 0.5 ? 0.25 : 0.75, false};
  }
  RewardBounds reward_bounds() const { return {0.0, 1.0}; }

 private:
  std::chrono::microseconds sleep_;
};

// A root without actions.
struct Stuck {
  using State = int;
  std::vector<Action> actions(const State&) const { return {}; }
  Transition<State> step(const State& s, Action, Rng&) const { return {s, 0.0, false}; }
  RewardBounds reward_bounds() const { return {0.0, 1.0}; }
};

template <class Config>
Config with(std::uint64_t budget, double max_seconds = 0.0, std::uint64_t seed = 7) {
  Config config;
  config.budget = budget;
  config.max_seconds = max_seconds;
  config.seed = seed;
  config.horizon = 10;
  return config;
}

// Every planner type, for typed tests.
template <class M>
struct AagsOn {
  using Config = AagsConfig;
  using Planner = AagsPlanner<M>;
};
template <class M>
struct GbopOn {
  using Config = GbopConfig;
  using Planner = GbopPlanner<M>;
};
template <class M>
struct UctOn {
  using Config = UctConfig;
  using Planner = UctPlanner<M>;
};

template <template <class> class P>
struct PlannerKind {
  template <class M>
  using On = P<M>;
};

template <class Kind>
class Anytime : public ::testing::Test {
 protected:
  void TearDown() override { clear_interrupt(); }
};
using Kinds = ::testing::Types<PlannerKind<AagsOn>, PlannerKind<GbopOn>, PlannerKind<UctOn>>;
TYPED_TEST_SUITE(Anytime, Kinds);

TYPED_TEST(Anytime, TheBudgetEndsASearchWithoutATimeLimit) {
  using P = typename TypeParam::template On<Counter>;
  const Counter model;
  typename P::Planner planner(model, with<typename P::Config>(400));
  const Decision d = planner.plan(0);
  EXPECT_EQ(d.stop_reason, StopReason::budget);
  EXPECT_EQ(d.samples, 400u);
}

TYPED_TEST(Anytime, MaxSecondsEndsASearchOfASlowModelBeforeItsBudget) {
  using P = typename TypeParam::template On<Counter>;
  const Counter model(std::chrono::microseconds(1000));  // 1 ms per step
  typename P::Planner planner(model, with<typename P::Config>(1'000'000, 0.05));
  const Decision d = planner.plan(0);
  EXPECT_EQ(d.stop_reason, StopReason::max_seconds);
  EXPECT_GE(d.samples, 1u);  // at least one trajectory
  // 10⁶ steps of 1 ms each would take 1000 s: far fewer were spent.
  EXPECT_LT(d.samples, 1'000'000u);
}

TYPED_TEST(Anytime, AnUnreachedTimeLimitChangesNothing) {
  // max_seconds = 0 (no limit) and a limit far beyond the search give the same search: the
  // clock checks draw nothing and change no bound.
  using P = typename TypeParam::template On<CountingRing>;
  const CountingRing model(20);
  typename P::Planner unlimited(model, with<typename P::Config>(3000, 0.0, 11));
  typename P::Planner limited(model, with<typename P::Config>(3000, 1e6, 11));
  for (int decision = 0; decision < 3; ++decision) {
    const Decision a = unlimited.plan(decision);
    const Decision b = limited.plan(decision);
    aags::testing::expect_same_decision(a, b);
  }
}

TYPED_TEST(Anytime, AnInterruptRequestedBeforeTheSearchStopsItAfterOneTrajectory) {
  using P = typename TypeParam::template On<Counter>;
  const Counter model;
  typename P::Planner planner(model, with<typename P::Config>(1'000'000));
  request_interrupt();
  const Decision d = planner.plan(0);
  EXPECT_EQ(d.stop_reason, StopReason::interrupted);
  EXPECT_EQ(d.trajectories, 1u);
  EXPECT_GE(d.samples, 1u);
  EXPECT_EQ(d.actions.size(), 2u);  // a decision all the same, with its statistics
  EXPECT_TRUE(interrupt_requested());  // sticky until cleared
  clear_interrupt();
  const Decision after = planner.plan(0);  // AAGS may end idle here: the counter's rewards are learnt
  EXPECT_NE(after.stop_reason, StopReason::interrupted);
  EXPECT_GT(after.trajectories, 1u);
}

TYPED_TEST(Anytime, AnInterruptFromAnotherThreadStopsARunningSearch) {
  // The model sleeps 100 µs per step: the budget of 10⁶ would take 100 s; the interrupt
  // comes 20 ms into the search.
  using P = typename TypeParam::template On<Counter>;
  const Counter model(std::chrono::microseconds(100));
  typename P::Planner planner(model, with<typename P::Config>(1'000'000));
  std::thread interrupter([] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    request_interrupt();
  });
  const Decision d = planner.plan(0);
  interrupter.join();
  EXPECT_EQ(d.stop_reason, StopReason::interrupted);
  EXPECT_LT(d.samples, 1'000'000u);
}

TYPED_TEST(Anytime, ARootWithoutActionsIsNotSearched) {
  using P = typename TypeParam::template On<Stuck>;
  const Stuck model;
  typename P::Planner planner(model, with<typename P::Config>(100));
  const Decision d = planner.plan(0);
  EXPECT_EQ(d.stop_reason, StopReason::terminal_root);
  EXPECT_EQ(d.samples, 0u);
}

TYPED_TEST(Anytime, NegativeMaxSecondsIsRefusedNamingTheKey) {
  using Config = typename TypeParam::template On<Counter>::Config;
  try {
    Config::from_json(nlohmann::json{{"max_seconds", -1}});
    FAIL() << "max_seconds = -1 accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("max_seconds = -1"), std::string::npos) << e.what();
  }
  EXPECT_EQ(Config::from_json(nlohmann::json{{"max_seconds", 2.5}}).max_seconds, 2.5);
  EXPECT_EQ(Config{}.max_seconds, 0.0);  // absent: no time limit
}

TEST(AnytimeStopReasons, AagsStopsIdleWhenEverythingIsKnown) {
  // A ring of 3 states is learnt long before a budget of 10⁶: the search ends idle.
  const CountingRing model(3);
  AagsPlanner<CountingRing> planner(model, testing::paper_rules(with<AagsConfig>(1'000'000)));  // paper: known pairs
  const Decision d = planner.plan(0);
  EXPECT_EQ(d.stop_reason, StopReason::idle);
  EXPECT_LT(d.samples, 1'000'000u);
}

TEST(AnytimeStopReasons, TheGraphPlannersStopAtTheNodeLimit) {
  const Counter model;
  AagsConfig aags = with<AagsConfig>(10'000);
  aags.max_nodes = 50;
  GbopConfig gbop = with<GbopConfig>(10'000);
  gbop.max_nodes = 50;
  EXPECT_EQ(AagsPlanner<Counter>(model, aags).plan(0).stop_reason, StopReason::node_limit);
  EXPECT_EQ(GbopPlanner<Counter>(model, gbop).plan(0).stop_reason, StopReason::node_limit);
  // UCT goes on without storing new nodes (rollouts from them): its budget ends it.
  UctConfig uct = with<UctConfig>(10'000);
  uct.max_nodes = 50;
  const Decision d = UctPlanner<Counter>(model, uct).plan(0);
  EXPECT_TRUE(d.node_limit_reached);
  EXPECT_EQ(d.stop_reason, StopReason::budget);
}

TEST(AnytimeStopReasons, DecisionJsonNamesTheStopReason) {
  const Counter model;
  Decision d = AagsPlanner<Counter>(model, with<AagsConfig>(100)).plan(0);
  EXPECT_EQ(to_json(d).at("stop_reason"), "budget");
  for (const auto& [reason, name] : std::vector<std::pair<StopReason, const char*>>{
           {StopReason::budget, "budget"},
           {StopReason::max_seconds, "max_seconds"},
           {StopReason::idle, "idle"},
           {StopReason::node_limit, "node_limit"},
           {StopReason::interrupted, "interrupted"},
           {StopReason::terminal_root, "terminal_root"}}) {
    d.stop_reason = reason;
    EXPECT_EQ(to_json(d).at("stop_reason"), name);
    EXPECT_EQ(to_string(reason), name);
  }
}

}  // namespace
}  // namespace aags
