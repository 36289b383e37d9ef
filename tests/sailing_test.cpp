// Sailing dynamics (docs/ALGORITHMS.md §8) by hand-computed cases with a constant wind field and
// p_wind = 0, then the wind process by fixed-seed statistics, determinism and the state's
// equality and hash.
#include "aags/env/sailing.hpp"

#include <cmath>
#include <unordered_set>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "aags/env/factory.hpp"
#include "aags/error.hpp"

namespace aags {
namespace {

static_assert(Environment<Sailing>);

constexpr double kSqrt2 = 1.4142135623730951;

// 40x40, goal (20,20), every wind cell 0 = (0,-1) and never changing.
SailingConfig calm_config() {
  SailingConfig config;
  config.goal = Cell{20, 20};
  config.start = Pose{15, 15, 0};
  config.initial_wind = 0;
  config.wind_change_prob = 0.0;
  return config;
}

SailingState at(const Sailing& env, Pose pose) {
  SailingState state = env.initial_state();
  state.set_pose(pose);
  return state;
}

Transition<SailingState> step_from(const Sailing& env, Pose pose, Action action) {
  Rng rng(0);
  return env.step(at(env, pose), action, rng);
}

TEST(Sailing, BrokenRudderHeadingArithmeticIsMod8) {
  const Sailing env(calm_config());
  const std::vector<Action> expected_actions = {0, 1, 2};
  EXPECT_EQ(std::vector<Action>(env.actions(env.initial_state()).begin(), env.actions(env.initial_state()).end()),
            expected_actions);
  EXPECT_EQ(step_from(env, {20, 10, 3}, 0).next.heading(), 3);
  EXPECT_EQ(step_from(env, {20, 10, 3}, 1).next.heading(), 4);
  EXPECT_EQ(step_from(env, {20, 10, 3}, 2).next.heading(), 5);
  EXPECT_EQ(step_from(env, {20, 10, 6}, 2).next.heading(), 0);
  EXPECT_EQ(step_from(env, {20, 10, 7}, 1).next.heading(), 0);
  EXPECT_EQ(step_from(env, {20, 10, 7}, 2).next.heading(), 1);  // the released code gave 0
}

TEST(Sailing, SymmetricRudderHeadingArithmeticIsMod8) {
  SailingConfig config = calm_config();
  config.rudder = Rudder::symmetric;
  const Sailing env(config);
  const std::vector<Action> expected_actions = {-1, 0, 1};
  EXPECT_EQ(std::vector<Action>(env.actions(env.initial_state()).begin(), env.actions(env.initial_state()).end()),
            expected_actions);
  EXPECT_EQ(step_from(env, {20, 10, 0}, -1).next.heading(), 7);
  EXPECT_EQ(step_from(env, {20, 10, 7}, 1).next.heading(), 0);
  EXPECT_EQ(step_from(env, {20, 10, 4}, -1).next.heading(), 3);
  EXPECT_EQ(step_from(env, {20, 10, 4}, 0).next.heading(), 4);
}

TEST(Sailing, MovesAlongTheNewHeadingVector) {
  const Sailing env(calm_config());
  // Headings 0..7 -> (0,-1) (-1,-1) (-1,0) (-1,1) (0,1) (1,1) (1,0) (1,-1).
  const int dx[8] = {0, -1, -1, -1, 0, 1, 1, 1};
  const int dy[8] = {-1, -1, 0, 1, 1, 1, 0, -1};
  for (int h = 0; h < 8; ++h) {
    const auto t = step_from(env, {25, 12, h}, 0);
    EXPECT_EQ(t.next.x(), 25 + dx[h]) << "heading " << h;
    EXPECT_EQ(t.next.y(), 12 + dy[h]) << "heading " << h;
  }
  // Turning first: heading 5 + 2 = 7 moves by (1,-1).
  const auto t = step_from(env, {25, 12, 5}, 2);
  EXPECT_EQ(t.next.pose(), (Pose{26, 11, 7}));
}

TEST(Sailing, StaysPutAtTheBorderButTurns) {
  const Sailing env(calm_config());
  // West edge heading west: would leave, stays at (0,20); heading still 2; on a reef.
  auto t = step_from(env, {0, 20, 2}, 0);
  EXPECT_EQ(t.next.pose(), (Pose{0, 20, 2}));
  EXPECT_DOUBLE_EQ(t.reward, -400.0);
  // Corner (39,39), heading 4 + 1 = 5 = (1,1): leaves, stays, heading 5.
  t = step_from(env, {39, 39, 4}, 1);
  EXPECT_EQ(t.next.pose(), (Pose{39, 39, 5}));
  // South edge, heading 7 + 0 = (1,-1) from (10,0): leaves through y = -1, stays.
  t = step_from(env, {10, 0, 7}, 0);
  EXPECT_EQ(t.next.pose(), (Pose{10, 0, 7}));
}

TEST(Sailing, ReefRewardOnEveryEdgeAndNotTerminal) {
  const Sailing env(calm_config());
  EXPECT_DOUBLE_EQ(step_from(env, {1, 20, 2}, 0).reward, -400.0);   // to x' = 0
  EXPECT_DOUBLE_EQ(step_from(env, {38, 20, 6}, 0).reward, -400.0);  // to x' = 39
  EXPECT_DOUBLE_EQ(step_from(env, {20, 1, 0}, 0).reward, -400.0);   // to y' = 0
  EXPECT_DOUBLE_EQ(step_from(env, {20, 38, 4}, 0).reward, -400.0);  // to y' = 39
  EXPECT_FALSE(step_from(env, {1, 20, 2}, 0).terminal);
  EXPECT_TRUE(env.on_reef(step_from(env, {1, 20, 2}, 0).next));
  EXPECT_FALSE(env.on_reef(step_from(env, {2, 20, 2}, 0).next));  // x' = 1
}

TEST(Sailing, GoalRewardAndTerminalOption) {
  Sailing env(calm_config());
  auto t = step_from(env, {19, 20, 6}, 0);  // to (20,20)
  EXPECT_EQ(env.position(t.next), (Cell{20, 20}));
  EXPECT_DOUBLE_EQ(t.reward, 1100.0);
  EXPECT_FALSE(t.terminal);  // [R] not terminal by default
  SailingConfig config = calm_config();
  config.goal_terminal = true;
  const Sailing terminal_env(config);
  EXPECT_TRUE(step_from(terminal_env, {19, 20, 6}, 0).terminal);
  EXPECT_FALSE(step_from(terminal_env, {18, 20, 6}, 0).terminal);
  // A goal on a reef pays the reef reward (the reef case comes first).
  config = calm_config();
  config.goal = Cell{0, 20};
  const Sailing reef_goal(config);
  EXPECT_DOUBLE_EQ(step_from(reef_goal, {1, 20, 2}, 0).reward, -400.0);
}

// The released SailingEnv._update_heading: h + a > 7 gives 0, h + a < 0 gives 7.
TEST(Sailing, ReleasedHeadingWrapSendsEveryOverflowToZero) {
  SailingConfig config = calm_config();
  config.heading_wrap = HeadingWrap::released;
  const Sailing env(config);
  EXPECT_EQ(step_from(env, {20, 10, 3}, 2).next.heading(), 5);
  EXPECT_EQ(step_from(env, {20, 10, 6}, 2).next.heading(), 0);
  EXPECT_EQ(step_from(env, {20, 10, 7}, 1).next.heading(), 0);
  EXPECT_EQ(step_from(env, {20, 10, 7}, 2).next.heading(), 0);  // mod 8 gives 1
  // ... and the boat moves along heading 0 = (0,-1).
  EXPECT_EQ(step_from(env, {20, 10, 7}, 2).next.x(), 20);
  EXPECT_EQ(step_from(env, {20, 10, 7}, 2).next.y(), 9);
  config.rudder = Rudder::symmetric;
  const Sailing symmetric(config);
  EXPECT_EQ(step_from(symmetric, {20, 10, 0}, -1).next.heading(), 7);
  EXPECT_EQ(step_from(symmetric, {20, 10, 7}, 1).next.heading(), 0);
}

// wind_penalty weighs the wind term only: the example of ShapingTermsWorkedExamples
// (wind mismatch √2) at weights 0 and 2.5, and the bound R_min of the shaping case.
TEST(Sailing, WindPenaltyWeighsTheWindTermOnly) {
  SailingConfig config = calm_config();
  config.rewards.wind_penalty = 0.0;
  const Sailing no_wind(config);
  EXPECT_NEAR(step_from(no_wind, {15, 15, 0}, 2).reward, -0.01 - 2.2743917659498427, 1e-12);
  EXPECT_NEAR(step_from(no_wind, {15, 20, 6}, 0).reward, -0.01 - (kSqrt2 - 1) + 360.0, 1e-12);
  config.rewards.wind_penalty = 2.5;
  const Sailing heavy(config);
  EXPECT_NEAR(step_from(heavy, {15, 15, 0}, 2).reward, -0.01 - 2.5 * kSqrt2 - 2.2743917659498427, 1e-12);
  // Bounds: the shaping case can reach -step_cost - (1 + w)·2√2 - shoal_penalty.
  config.rewards.reef_reward = -1.0;
  config.rewards.wind_penalty = 3.0;
  EXPECT_DOUBLE_EQ(Sailing(config).reward_bounds().min, -0.01 - 4.0 * 2.0 * kSqrt2 - 0.1);
  config.rewards.wind_penalty = 0.0;
  EXPECT_DOUBLE_EQ(Sailing(config).reward_bounds().min, -0.01 - 2.0 * kSqrt2 - 0.1);
}

TEST(Sailing, ShapingTermsWorkedExamples) {
  const Sailing env(calm_config());
  // (15,15) heading 0, action 2 -> h' = 2 = (-1,0), p' = (14,15), goal - p' = (6,5), d = √61.
  // -0.01 - ||(0,-1) - (-1,0)|| - ||(6,5)·√2/√61 - (-1,0)|| = -0.01 - √2 - 2.2743917659498427
  EXPECT_NEAR(step_from(env, {15, 15, 0}, 2).reward, -0.01 - kSqrt2 - 2.2743917659498427, 1e-12);
  EXPECT_NEAR(step_from(env, {15, 15, 0}, 2).reward, -3.698605328322938, 1e-12);
  // Near-goal bonus: (15,20) heading 6 -> (16,20), d = 4: goal direction (√2,0) vs (1,0)
  // differs by √2 - 1; wind (0,-1) vs (1,0) by √2; bonus 1000·(1 - 16/25) = 360.
  EXPECT_NEAR(step_from(env, {15, 20, 6}, 0).reward, -0.01 - kSqrt2 - (kSqrt2 - 1) + 360.0, 1e-12);
  EXPECT_NEAR(step_from(env, {15, 20, 6}, 0).reward, 358.1615728752538, 1e-12);
  // Diagonal: (16,16) heading 5 -> (17,17), d = 3√2, heading exactly towards the goal;
  // wind (0,-1) vs (1,1) differs by √5; bonus 1000·(1 - 18/25) = 280.
  EXPECT_NEAR(step_from(env, {16, 16, 5}, 0).reward, 277.75393202250007, 1e-9);
  // d = 5 exactly: bonus 1000·(1 - 1) = 0. (25,20) from (26,20) heading 2 = (-1,0), towards the goal.
  EXPECT_NEAR(step_from(env, {26, 20, 2}, 0).reward, -0.01 - kSqrt2 - (kSqrt2 - 1), 1e-12);
}

TEST(Sailing, WindTermUsesTheDepartureCellBeforeTheUpdate) {
  const Sailing env(calm_config());
  SailingState state = at(env, {15, 20, 6});
  state.set_wind(env.cell_index({15, 20}), 6);  // departure cell: wind (1,0) = the new heading
  Rng rng(0);
  const auto t = env.step(state, 0, rng);
  // Wind mismatch 0 now; the arrival cell (16,20) still has wind 0 and must not matter.
  EXPECT_NEAR(t.reward, -0.01 - (kSqrt2 - 1) + 360.0, 1e-12);
  EXPECT_NEAR(t.reward, 359.5757864376269, 1e-12);
  EXPECT_EQ(t.next.wind(env.cell_index({15, 20})), 6);  // p_wind = 0: the field is unchanged
}

TEST(Sailing, ShoalBandEdges) {
  const Sailing env(calm_config());
  // x' < 10 or x' > W - 10 = 30 (and the same for y): 9 and 31 are shoals, 10 and 30 are not.
  for (int v : {1, 9, 31, 38}) {
    EXPECT_TRUE(env.in_shoals({v, 20})) << v;
    EXPECT_TRUE(env.in_shoals({20, v})) << v;
  }
  for (int v : {10, 20, 30}) {
    EXPECT_FALSE(env.in_shoals({v, 20})) << v;
    EXPECT_FALSE(env.in_shoals({20, v})) << v;
  }
  // The penalty in a reward: (10,20) heading 2 -> (9,20): d = 11, goal direction (√2,0) vs
  // (-1,0) differs by √2 + 1, wind by √2, shoal -0.1.
  EXPECT_NEAR(step_from(env, {10, 20, 2}, 0).reward, -0.01 - kSqrt2 - (kSqrt2 + 1) - 0.1, 1e-12);
  EXPECT_NEAR(step_from(env, {11, 20, 2}, 0).reward, -0.01 - kSqrt2 - (kSqrt2 + 1), 1e-12);
}

TEST(Sailing, RewardBoundsAreTheDesignConstants) {
  const Sailing env(calm_config());
  EXPECT_DOUBLE_EQ(env.reward_bounds().min, -400.0);
  EXPECT_DOUBLE_EQ(env.reward_bounds().max, 1100.0);
}

TEST(Sailing, RewardsStayWithinTheBoundsOnRandomEpisodes) {
  SailingConfig config;
  config.seed = 3;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    config.seed = seed;
    const Sailing env(config);
    Rng rng(seed);
    SailingState s = env.initial_state();
    for (int t = 0; t < 100; ++t) {
      const auto tr = env.step(s, static_cast<Action>(rng.integer(3)), rng);
      ASSERT_GE(tr.reward, env.reward_bounds().min);
      ASSERT_LE(tr.reward, env.reward_bounds().max);
      s = tr.next;
    }
  }
}

// Counts, over `steps` steps of a 40x40 field, the cells that changed and by how much.
struct WindStatistics {
  long long changed = 0, plus_one = 0, minus_one = 0, other = 0;
  std::vector<double> per_step;
  std::vector<int> per_cell;
};

WindStatistics wind_statistics(double p_wind, int steps, std::uint64_t seed) {
  SailingConfig config;
  config.wind_change_prob = p_wind;
  config.seed = seed;
  const Sailing env(config);
  WindStatistics stats;
  stats.per_cell.assign(env.cells(), 0);
  Rng rng(seed);
  SailingState s = env.initial_state();
  for (int t = 0; t < steps; ++t) {
    const auto next = env.step(s, 1, rng).next;
    int changed_now = 0;
    for (int c = 0; c < env.cells(); ++c) {
      const int diff = (next.wind(c) - s.wind(c) + 8) % 8;
      if (diff == 0) continue;
      ++changed_now;
      ++stats.per_cell[c];
      if (diff == 1) {
        ++stats.plus_one;
      } else if (diff == 7) {
        ++stats.minus_one;
      } else {
        ++stats.other;
      }
    }
    stats.changed += changed_now;
    stats.per_step.push_back(changed_now);
    s = next;
  }
  return stats;
}

TEST(SailingWind, FractionChangedIsPWindAndTurnsAreSymmetric) {
  constexpr int kSteps = 2000;
  const WindStatistics stats = wind_statistics(0.1, kSteps, 11);
  const double cells = 1600.0 * kSteps;
  // Fraction of cell-steps that change: sd sqrt(0.09 / 3.2e6) = 1.7e-4.
  EXPECT_NEAR(stats.changed / cells, 0.1, 0.001);
  EXPECT_EQ(stats.other, 0);  // every change is by ±1
  // +1 among changes: ~320000 changes, sd 8.8e-4.
  EXPECT_NEAR(stats.plus_one / double(stats.changed), 0.5, 0.005);
  // The count per step is Binomial(1600, 0.1): variance 144 (relative sd of the estimate 3.2%).
  double mean = 0.0, var = 0.0;
  for (double k : stats.per_step) mean += k;
  mean /= kSteps;
  for (double k : stats.per_step) var += (k - mean) * (k - mean);
  var /= kSteps - 1;
  EXPECT_NEAR(var, 144.0, 144.0 * 0.16);
  // Every cell changes at rate 0.1: per-cell count ~ Binomial(2000, 0.1), mean 200, sd 13.4;
  // the extremes of 1600 cells stay within 6 sd.
  for (int c = 0; c < 1600; ++c) {
    ASSERT_GT(stats.per_cell[c], 200 - 80) << "cell " << c;
    ASSERT_LT(stats.per_cell[c], 200 + 80) << "cell " << c;
  }
}

TEST(SailingWind, ExtremeProbabilities) {
  const WindStatistics none = wind_statistics(0.0, 50, 1);
  EXPECT_EQ(none.changed, 0);
  const WindStatistics all = wind_statistics(1.0, 50, 1);
  EXPECT_EQ(all.changed, 1600 * 50);
  EXPECT_EQ(all.other, 0);
  EXPECT_NEAR(all.plus_one / double(all.changed), 0.5, 0.01);  // sd 0.0018
}

TEST(Sailing, InitialWindIsUniformAndSeeded) {
  SailingConfig config;
  config.seed = 5;
  const Sailing env(config);
  std::array<int, 8> counts{};
  for (int c = 0; c < env.cells(); ++c) ++counts[env.initial_state().wind(c)];
  double chi2 = 0.0;
  for (int k : counts) chi2 += (k - 200.0) * (k - 200.0) / 200.0;
  EXPECT_LT(chi2, 30.0);  // 7 degrees of freedom: P(X > 30) < 1e-4
  config.initial_wind = 3;
  const Sailing constant(config);
  for (int c = 0; c < constant.cells(); ++c) ASSERT_EQ(constant.initial_state().wind(c), 3);
}

// initial_wind as a whole field: H rows of W directions, row y holding x = 0..W-1, so the
// wind of cell (x, y) is rows[y][x] and the trace's "wind" string lists the rows in order.
TEST(Sailing, InitialWindRowsAreIndexedByYThenX) {
  const nlohmann::json rows = {{0, 1, 2}, {3, 4, 5}};  // W = 3, H = 2
  const Sailing env = std::get<Sailing>(make_env("sailing", {{"size", {3, 2}}, {"initial_wind", rows}}));
  for (int y = 0; y < 2; ++y) {
    for (int x = 0; x < 3; ++x) EXPECT_EQ(env.initial_state().wind(env.cell_index({x, y})), 3 * y + x) << x << "," << y;
  }
  EXPECT_EQ(env.state_json(env.initial_state()).at("wind"), "012345");
  EXPECT_EQ(env.to_json().at("initial_wind"), rows);  // the form it was given
  // The string form is the trace's "wind" itself.
  const Sailing same = std::get<Sailing>(make_env("sailing", {{"size", {3, 2}}, {"initial_wind", "012345"}}));
  EXPECT_EQ(same.initial_state(), env.initial_state());
  EXPECT_EQ(same.to_json().at("initial_wind"), "012345");
}

// A recorded state fed back as start + initial_wind is that state exactly (== compares
// every wind cell), here a random field after some steps of wind change.
TEST(Sailing, RecordedStateFedBackIsTheSameState) {
  const Sailing env = std::get<Sailing>(make_env("sailing", {{"size", {12, 9}}, {"seed", 4}, {"wind_change_prob", 0.3}}));
  Rng rng(11);
  SailingState state = env.initial_state();
  for (int t = 0; t < 5; ++t) state = env.step(state, t % 3, rng).next;
  const nlohmann::json recorded = env.state_json(state);
  const nlohmann::json pose = {recorded.at("x"), recorded.at("y"), recorded.at("heading")};
  const Sailing replay = std::get<Sailing>(make_env(
      "sailing", {{"size", {12, 9}}, {"seed", 4}, {"wind_change_prob", 0.3}, {"start", pose}, {"initial_wind", recorded.at("wind")}}));
  EXPECT_EQ(replay.initial_state(), state);
  EXPECT_NE(env.initial_state(), state);  // the steps did change the state
  // The rows form of the same field gives the same state.
  nlohmann::json rows = nlohmann::json::array();
  for (int y = 0; y < 9; ++y) {
    nlohmann::json row = nlohmann::json::array();
    for (int x = 0; x < 12; ++x) row.push_back(state.wind(env.cell_index({x, y})));
    rows.push_back(row);
  }
  const Sailing from_rows = std::get<Sailing>(
      make_env("sailing", {{"size", {12, 9}}, {"seed", 4}, {"start", pose}, {"initial_wind", rows}}));
  EXPECT_EQ(from_rows.initial_state(), state);
}

std::string sailing_error(const nlohmann::json& config) {
  try {
    make_env("sailing", config);
  } catch (const InvalidArgument& error) {
    return error.what();
  }
  return "no error";
}

TEST(Sailing, InitialWindFieldErrorsNameTheShapeAndTheValue) {
  using ::testing::AllOf;
  using ::testing::HasSubstr;
  const nlohmann::json grid = {3, 2};
  // Wrong shape: rows for another grid, a ragged row, a flat list, a string of the wrong length.
  EXPECT_THAT(sailing_error({{"size", grid}, {"initial_wind", {{0, 1, 2}, {3, 4, 5}, {6, 7, 0}}}}),
              AllOf(HasSubstr("initial_wind = 3 rows of 3 directions is invalid"),
                    HasSubstr("expected 2 rows (y = 0..1) of 3 directions (x = 0..2) for the 3x2 grid")));
  EXPECT_THAT(sailing_error({{"size", grid}, {"initial_wind", {{0, 1}, {3, 4}}}}),
              HasSubstr("initial_wind = 2 rows of 2 directions is invalid: expected 2 rows"));
  EXPECT_THAT(sailing_error({{"size", grid}, {"initial_wind", {{0, 1, 2}, {3, 4}}}}),
              AllOf(HasSubstr("initial_wind[1] = [3,4] is invalid"), HasSubstr("row of 3 directions")));
  EXPECT_THAT(sailing_error({{"size", grid}, {"initial_wind", {0, 1, 2, 3, 4, 5}}}),
              AllOf(HasSubstr("initial_wind = [0,1,2,3,4,5] is invalid"), HasSubstr("expected H rows")));
  EXPECT_THAT(sailing_error({{"size", grid}, {"initial_wind", nlohmann::json::array()}}),
              HasSubstr("initial_wind = [] is invalid: expected H rows"));
  EXPECT_THAT(sailing_error({{"size", grid}, {"initial_wind", "01234"}}),
              AllOf(HasSubstr("initial_wind = a string of 5 digits is invalid"),
                    HasSubstr("expected W·H = 6 digits 0..7 (cell y·W + x) for the 3x2 grid")));
  EXPECT_THAT(sailing_error({{"size", grid}, {"initial_wind", ""}}), HasSubstr("initial_wind = \"\" is invalid"));
  // Values outside 0..7.
  EXPECT_THAT(sailing_error({{"size", grid}, {"initial_wind", {{0, 1, 2}, {3, 8, 5}}}}),
              HasSubstr("initial_wind[1][1] = 8 is invalid: expected an integer in [0, 7]"));
  EXPECT_THAT(sailing_error({{"size", grid}, {"initial_wind", {{0, -1, 2}, {3, 4, 5}}}}),
              HasSubstr("initial_wind[0][1] = -1 is invalid: expected an integer in [0, 7]"));
  EXPECT_THAT(sailing_error({{"size", grid}, {"initial_wind", "012385"}}),
              AllOf(HasSubstr("initial_wind = \"012385\" is invalid"), HasSubstr("character 4 is '8'")));
  // Non-integers.
  EXPECT_THAT(sailing_error({{"size", grid}, {"initial_wind", {{0, 1, 2}, {3, 4.5, 5}}}}),
              HasSubstr("initial_wind[1][1] = 4.5 is invalid: expected an integer direction 0..7"));
  EXPECT_THAT(sailing_error({{"size", grid}, {"initial_wind", {{0, "1", 2}, {3, 4, 5}}}}),
              HasSubstr("initial_wind[0][1] = \"1\" is invalid: expected an integer direction 0..7"));
  EXPECT_THAT(sailing_error({{"size", grid}, {"initial_wind", {{0, nullptr, 2}, {3, 4, 5}}}}),
              HasSubstr("initial_wind[0][1] = null is invalid"));
  EXPECT_THAT(sailing_error({{"size", grid}, {"initial_wind", 2.5}}),
              AllOf(HasSubstr("initial_wind = 2.5 is invalid"), HasSubstr("H rows of W directions")));
  // Set in C++: a field one cell short of the grid is refused before anything reads it.
  SailingConfig short_field;
  short_field.width = 3;
  short_field.height = 2;
  short_field.initial_wind_field = {0, 1, 2, 3, 4};
  short_field.initial_wind_row_length = 3;
  EXPECT_THROW(Sailing{short_field}, InvalidArgument);
  // A field of the right shape is accepted, whatever the order of the keys.
  EXPECT_EQ(sailing_error({{"initial_wind", {{7, 7, 7}, {0, 0, 0}}}, {"size", grid}}), "no error");
}

TEST(Sailing, SameSeedSameTrajectory) {
  SailingConfig config;
  config.seed = 21;
  const Sailing a(config), b(config);
  EXPECT_EQ(a.initial_state(), b.initial_state());
  EXPECT_EQ(a.goal(), b.goal());
  Rng ra(77), rb(77), rc(78);
  SailingState sa = a.initial_state(), sb = b.initial_state(), sc = a.initial_state();
  bool diverged = false;
  for (int t = 0; t < 100; ++t) {
    const Action action = t % 3;
    const auto ta = a.step(sa, action, ra), tb = b.step(sb, action, rb), tc = a.step(sc, action, rc);
    ASSERT_EQ(ta.next, tb.next);
    ASSERT_EQ(ta.reward, tb.reward);
    diverged = diverged || !(ta.next == tc.next);
    sa = ta.next, sb = tb.next, sc = tc.next;
  }
  EXPECT_TRUE(diverged);  // another dynamics seed gives other winds
}

TEST(SailingState, OneWindCellDifferenceBreaksEqualityAndChangesTheHash) {
  SailingConfig config;
  config.seed = 2;
  const Sailing env(config);
  const SailingState base = env.initial_state();
  const std::hash<SailingState> hash;
  SailingState copy = base;
  EXPECT_EQ(copy, base);
  EXPECT_EQ(hash(copy), hash(base));
  std::unordered_set<std::size_t> hashes = {hash(base)};
  for (int c = 0; c < env.cells(); ++c) {
    SailingState changed = base;
    changed.turn_wind(c, 1);
    ASSERT_FALSE(changed == base) << "cell " << c;
    hashes.insert(hash(changed));
    changed.turn_wind(c, -1);
    ASSERT_EQ(changed, base);
    ASSERT_EQ(hash(changed), hash(base));
  }
  EXPECT_EQ(hashes.size(), 1601U);  // no collision among the 1601 states
  SailingState moved = base;
  moved.set_pose({base.x(), base.y(), (base.heading() + 1) % 8});
  EXPECT_FALSE(moved == base);
  EXPECT_NE(hash(moved), hash(base));
}

TEST(SailingState, PackingRoundTripsEveryDirectionInEveryCell) {
  SailingState state({0, 0, 0}, SailingState::kMaxCells);
  for (int c = 0; c < SailingState::kMaxCells; ++c) state.set_wind(c, (c * 5 + c / 21) % 8);
  for (int c = 0; c < SailingState::kMaxCells; ++c) ASSERT_EQ(state.wind(c), (c * 5 + c / 21) % 8) << c;
  state.turn_wind(20, -1);  // last cell of a word
  EXPECT_EQ(state.wind(20), ((20 * 5) % 8 + 7) % 8);
  EXPECT_EQ(state.wind(21), (21 * 5 + 1) % 8);  // neighbour in the next word untouched
}

TEST(SailingEpisode, TrackerComputesTheMetrics) {
  const Sailing env(calm_config());
  // From (17,20) heading 6 towards the goal (20,20), along y = 20; then on past it.
  SailingState s = at(env, {17, 20, 6});
  EpisodeTracker<Sailing> tracker(env, s);
  Rng rng(0);
  double total = 0.0;
  for (int t = 0; t < 5; ++t) {
    const auto tr = env.step(s, 0, rng);
    total += tr.reward;
    tracker.record(tr);
    s = tr.next;
  }
  const EpisodeMetrics& m = tracker.metrics();
  EXPECT_DOUBLE_EQ(m.initial_distance, 3.0);
  EXPECT_DOUBLE_EQ(m.min_distance, 0.0);
  EXPECT_DOUBLE_EQ(m.final_distance, 2.0);  // (22,20)
  ASSERT_TRUE(m.first_step_at_goal.has_value());
  EXPECT_EQ(*m.first_step_at_goal, 3);
  EXPECT_EQ(m.steps, 5);
  EXPECT_EQ(m.reef_steps, 0);
  EXPECT_DOUBLE_EQ(m.total_reward, total);
  // Reef steps count the steps whose s' is on a reef: two steps west from (2,20).
  SailingState r = at(env, {2, 20, 2});
  EpisodeTracker<Sailing> reef_tracker(env, r);
  for (int t = 0; t < 3; ++t) {
    const auto tr = env.step(r, 0, rng);
    reef_tracker.record(tr);
    r = tr.next;
  }
  EXPECT_EQ(reef_tracker.metrics().reef_steps, 2);  // (1,20) no, (0,20) yes, stays (0,20) yes
  EXPECT_FALSE(reef_tracker.metrics().first_step_at_goal.has_value());
}

}  // namespace
}  // namespace aags
