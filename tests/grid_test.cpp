// GridWorld and GridTunnel (docs/ALGORITHMS.md §8): moves, borders, terminal goal, the reward cases by
// hand, the slip frequency by a fixed-seed count, determinism and the episode metrics.
#include "aags/env/grid_world.hpp"

#include <vector>

#include <gtest/gtest.h>

namespace aags {
namespace {

static_assert(Environment<GridWorld>);

GridConfig open_grid() {
  GridConfig config;
  config.width = 20;
  config.height = 20;
  config.slip_prob = 0.0;
  config.start = Cell{5, 5};
  config.goal = Cell{10, 10};
  return config;
}

Transition<GridState> step_from(const GridWorld& env, Cell from, Action action) {
  Rng rng(0);
  return env.step({from.x, from.y}, action, rng);
}

TEST(GridWorld, ActionsMoveSouthWestNorthEastOrStay) {
  const GridWorld env(open_grid());
  const auto actions = env.actions(env.initial_state());
  EXPECT_EQ(std::vector<Action>(actions.begin(), actions.end()), (std::vector<Action>{0, 1, 2, 3, 4}));
  EXPECT_EQ(step_from(env, {5, 5}, 0).next, (GridState{5, 4}));  // S
  EXPECT_EQ(step_from(env, {5, 5}, 1).next, (GridState{4, 5}));  // W
  EXPECT_EQ(step_from(env, {5, 5}, 2).next, (GridState{5, 6}));  // N
  EXPECT_EQ(step_from(env, {5, 5}, 3).next, (GridState{6, 5}));  // E
  EXPECT_EQ(step_from(env, {5, 5}, 4).next, (GridState{5, 5}));  // stay
}

TEST(GridWorld, LeavingTheGridStays) {
  const GridWorld env(open_grid());
  EXPECT_EQ(step_from(env, {0, 0}, 0).next, (GridState{0, 0}));
  EXPECT_EQ(step_from(env, {0, 0}, 1).next, (GridState{0, 0}));
  EXPECT_EQ(step_from(env, {19, 19}, 2).next, (GridState{19, 19}));
  EXPECT_EQ(step_from(env, {19, 19}, 3).next, (GridState{19, 19}));
}

TEST(GridWorld, RewardCasesAndTerminalGoal) {
  const GridWorld env(open_grid());
  // Goal (10,10): reaching it pays 1 - 0 = 1 and ends the episode.
  auto t = step_from(env, {9, 10}, 3);
  EXPECT_DOUBLE_EQ(t.reward, 1.0);
  EXPECT_TRUE(t.terminal);
  // d = 3 -> 1 - 9/25 = 0.64; d = √(16+9) = 5 is not < 5 -> -0.01; d = √17 -> 1 - 17/25.
  t = step_from(env, {12, 10}, 3);  // to (13,10)
  EXPECT_DOUBLE_EQ(t.reward, 0.64);
  EXPECT_FALSE(t.terminal);
  EXPECT_DOUBLE_EQ(step_from(env, {13, 13}, 3).reward, -0.01);  // to (14,13)
  EXPECT_NEAR(step_from(env, {13, 10}, 2).reward, 1.0 - 10.0 / 25.0, 1e-12);  // to (13,11): d = √10
}

TEST(GridWorld, GoalNotTerminalPaysEveryStepOnIt) {
  GridConfig config = open_grid();
  config.goal_terminal = false;
  const GridWorld env(config);
  // Arriving pays 1 and the episode goes on; standing on the goal ("stay") pays 1 again.
  auto t = step_from(env, {9, 10}, 3);
  EXPECT_DOUBLE_EQ(t.reward, 1.0);
  EXPECT_FALSE(t.terminal);
  t = step_from(env, {10, 10}, 4);
  EXPECT_EQ(t.next, (GridState{10, 10}));
  EXPECT_DOUBLE_EQ(t.reward, 1.0);
  EXPECT_FALSE(t.terminal);
  // The tunnel with this key: the goal (1 per step) is worth more than the trap (0.49 per step).
  GridConfig tunnel = grid_tunnel_config();
  tunnel.goal_terminal = false;
  const GridWorld tunnel_env(tunnel);
  EXPECT_DOUBLE_EQ(step_from(tunnel_env, {10, 5}, 4).reward, 1.0);
  EXPECT_FALSE(step_from(tunnel_env, {10, 5}, 4).terminal);
  EXPECT_NEAR(step_from(tunnel_env, {27, 5}, 4).reward, 0.49, 1e-12);
}

TEST(GridWorld, RewardAtDistanceRootTen) {
  const GridWorld env(open_grid());
  // (13,11): goal - p' = (-3,-1), d² = 10 -> 1 - 10/25 = 0.6.
  EXPECT_NEAR(env.reward({13, 11}), 0.6, 1e-12);
  EXPECT_NEAR(env.reward({14, 11}), 1.0 - 17.0 / 25.0, 1e-12);
  EXPECT_DOUBLE_EQ(env.reward({15, 10}), -0.01);  // d = 5
}

TEST(GridWorld, SlipFrequencyIsP) {
  GridConfig config = open_grid();
  config.slip_prob = 0.1;
  const GridWorld env(config);
  Rng rng(123);
  constexpr int kSteps = 40000;
  int stayed = 0;
  for (int i = 0; i < kSteps; ++i) stayed += env.step({3, 3}, 2, rng).next == GridState{3, 3};
  // sd sqrt(0.09 / 40000) = 0.0015.
  EXPECT_NEAR(stayed / double(kSteps), 0.1, 0.0075);
}

TEST(GridWorld, SameSeedSameTrajectory) {
  GridConfig config = open_grid();
  config.slip_prob = 0.3;
  const GridWorld env(config);
  Rng a(5), b(5);
  GridState sa = env.initial_state(), sb = env.initial_state();
  for (int t = 0; t < 200; ++t) {
    sa = env.step(sa, t % 5, a).next;
    sb = env.step(sb, t % 5, b).next;
    ASSERT_EQ(sa, sb);
  }
}

TEST(GridWorld, RandomStartAndGoalFollowTheSeed) {
  GridConfig config;  // 50x50, start and goal absent
  config.seed = 1;
  const GridWorld a(config), b(config);
  EXPECT_EQ(a.initial_state(), b.initial_state());
  EXPECT_EQ(a.goal(), b.goal());
  int differing = 0;
  for (std::uint64_t seed = 2; seed < 12; ++seed) {
    config.seed = seed;
    const GridWorld c(config);
    differing += !(c.goal() == a.goal()) || !(c.initial_state() == a.initial_state());
  }
  EXPECT_GE(differing, 9);
}

TEST(GridTunnel, PaperLayoutAndTrapReward) {
  const GridWorld env(grid_tunnel_config());
  EXPECT_EQ(env.initial_state(), (GridState{25, 5}));
  EXPECT_EQ(env.goal(), (Cell{10, 5}));
  ASSERT_TRUE(env.trap().has_value());
  EXPECT_EQ(*env.trap(), (Cell{27, 5}));
  EXPECT_DOUBLE_EQ(env.config().slip_prob, 0.0);
  // d_trap = 1: -0.01 + (1 - 1/25)/2 = 0.47; d_trap = 4: -0.01 + (1 - 16/25)/2 = 0.17.
  EXPECT_NEAR(env.reward({26, 5}), 0.47, 1e-12);
  EXPECT_NEAR(env.reward({23, 5}), 0.17, 1e-12);
  EXPECT_NEAR(env.reward({27, 5}), 0.49, 1e-12);
  // d_trap = 5 is outside; d to goal = 7: -0.01. Near the goal: d = 4 -> 0.36.
  EXPECT_DOUBLE_EQ(env.reward({22, 5}), -0.01);
  EXPECT_NEAR(env.reward({14, 5}), 0.36, 1e-12);
  EXPECT_DOUBLE_EQ(env.reward_bounds().min, -0.01);
  EXPECT_DOUBLE_EQ(env.reward_bounds().max, 1.0);
  // Moving west from the start, once the agent is within 5 of the goal the goal case pays.
  EXPECT_NEAR(step_from(env, {25, 5}, 1).reward, -0.01 + (1.0 - 9.0 / 25.0) / 2.0, 1e-12);
}

TEST(GridTunnel, TrapCaseComesFirst) {
  GridConfig config = grid_tunnel_config();
  config.trap = Cell{12, 5};  // both within 5: the trap wins
  const GridWorld env(config);
  // (11,5): d_trap = 1 -> 0.47 although d = 1 would pay 0.96.
  EXPECT_NEAR(env.reward({11, 5}), 0.47, 1e-12);
}

TEST(GridEpisode, TrackerMetricsOnAStraightPath) {
  const GridWorld env(open_grid());
  GridState s{6, 10};
  EpisodeTracker<GridWorld> tracker(env, s);
  Rng rng(0);
  double total = 0.0;
  for (int t = 0; t < 4; ++t) {
    const auto tr = env.step(s, 3, rng);
    tracker.record(tr);
    total += tr.reward;
    s = tr.next;
    if (tr.terminal) break;
  }
  const EpisodeMetrics& m = tracker.metrics();
  EXPECT_EQ(m.steps, 4);
  EXPECT_TRUE(m.terminal);
  EXPECT_DOUBLE_EQ(m.initial_distance, 4.0);
  EXPECT_DOUBLE_EQ(m.final_distance, 0.0);
  ASSERT_TRUE(m.first_step_at_goal);
  EXPECT_EQ(*m.first_step_at_goal, 4);
  EXPECT_EQ(m.reef_steps, 0);
  // 1 - 9/25, 1 - 4/25, 1 - 1/25, 1.
  EXPECT_NEAR(total, (16.0 + 21.0 + 24.0 + 25.0) / 25.0, 1e-12);
  EXPECT_NEAR(m.total_reward, total, 1e-12);
}

}  // namespace
}  // namespace aags
