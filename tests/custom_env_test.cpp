// The user-environment example (examples/custom_env/cliff_walk.hpp) compiled in the main
// build: it satisfies the concepts, behaves as its comment says, and plugs into the AAGS
// planner and the episode tracker unchanged.
#include "../examples/custom_env/cliff_walk.hpp"

#include <gtest/gtest.h>

#include "aags/planners/aags.hpp"

namespace {

using example::CliffWalk;

TEST(CustomEnvExample, StepsAsDocumented) {
  const CliffWalk env{.length = 5, .slip = 0.0};
  aags::Rng rng(1);
  auto t = env.step({1}, -1, rng);
  EXPECT_EQ(t.next.x, 0);
  EXPECT_DOUBLE_EQ(t.reward, -10.0);
  EXPECT_FALSE(t.terminal);
  EXPECT_TRUE(env.on_reef(t.next));
  t = env.step({0}, -1, rng);  // clamped at the cliff
  EXPECT_EQ(t.next.x, 0);
  t = env.step({3}, +1, rng);
  EXPECT_EQ(t.next.x, 4);
  EXPECT_DOUBLE_EQ(t.reward, 10.0);
  EXPECT_TRUE(t.terminal);
  t = env.step({2}, +1, rng);
  EXPECT_DOUBLE_EQ(t.reward, -1.0);
}

TEST(CustomEnvExample, SlipReversesTheMoveAtRateSlip) {
  const CliffWalk env{.length = 12, .slip = 0.2};
  aags::Rng rng(2);
  int reversed = 0;
  for (int i = 0; i < 20000; ++i) reversed += env.step({5}, +1, rng).next.x == 4;
  EXPECT_NEAR(reversed / 20000.0, 0.2, 0.015);  // sd 0.0028
}

TEST(CustomEnvExample, TrackerAndPlannerAcceptTheUserType) {
  const CliffWalk env{.length = 6, .slip = 0.0};
  aags::EpisodeTracker<CliffWalk> tracker(env, env.initial_state());
  aags::Rng rng(3);
  CliffWalk::State s = env.initial_state();
  for (int i = 0; i < 4; ++i) {
    const auto t = env.step(s, +1, rng);
    tracker.record(t);
    s = t.next;
  }
  EXPECT_EQ(tracker.metrics().first_step_at_goal, 4);
  EXPECT_DOUBLE_EQ(tracker.metrics().total_reward, -3.0 + 10.0);
  EXPECT_DOUBLE_EQ(tracker.metrics().initial_distance, 4.0);

  aags::AagsConfig config;
  config.budget = 50;
  config.horizon = 10;
  aags::AagsPlanner<CliffWalk> planner(env, config);
  const aags::Decision decision = planner.plan(env.initial_state());
  EXPECT_TRUE(decision.action == -1 || decision.action == +1);
  EXPECT_LE(decision.samples, 50U);
}

}  // namespace
