// make_env (aags/env/factory.hpp): names, defaults (docs/ALGORITHMS.md §8), every key's type and range
// checks with messages naming the key, the value and what is allowed, and seeding.
#include "aags/env/factory.hpp"

#include <map>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "aags/error.hpp"

namespace aags {
namespace {

using nlohmann::json;
using ::testing::AllOf;
using ::testing::HasSubstr;

std::string error_of(std::string_view name, const json& config) {
  try {
    make_env(name, config);
  } catch (const InvalidArgument& error) {
    return error.what();
  }
  return "no error";
}

TEST(MakeEnv, SailingDefaultsAreTheDesignConstants) {
  const AnyEnvironment any = make_env("sailing");
  ASSERT_TRUE(std::holds_alternative<Sailing>(any));
  const Sailing& env = std::get<Sailing>(any);
  const SailingConfig& c = env.config();
  EXPECT_EQ(c.width, 40);
  EXPECT_EQ(c.height, 40);
  EXPECT_DOUBLE_EQ(c.wind_change_prob, 0.1);
  EXPECT_EQ(c.rudder, Rudder::broken);
  EXPECT_FALSE(c.goal_terminal);
  EXPECT_EQ(c.time_limit, 100);
  EXPECT_FALSE(c.initial_wind.has_value());
  EXPECT_DOUBLE_EQ(c.rewards.reef_reward, -400.0);
  EXPECT_DOUBLE_EQ(c.rewards.goal_reward, 1100.0);
  EXPECT_DOUBLE_EQ(c.rewards.step_cost, 0.01);
  EXPECT_DOUBLE_EQ(c.rewards.shoal_penalty, 0.1);
  EXPECT_EQ(c.rewards.shoal_width, 10);
  EXPECT_DOUBLE_EQ(c.rewards.goal_radius, 5.0);
  EXPECT_DOUBLE_EQ(c.rewards.near_goal_bonus, 1000.0);
}

TEST(MakeEnv, SailingKeysAreRead) {
  const json config = {{"size", {30, 20}},      {"wind_change_prob", 0.25}, {"initial_wind", 3},
                       {"rudder", "symmetric"}, {"goal_terminal", true},   {"time_limit", 50},
                       {"start", {4, 5, 6}},    {"goal", {7, 8}},          {"reef_reward", -100},
                       {"goal_reward", 50.5},   {"step_cost", 0.5},        {"shoal_penalty", 1},
                       {"shoal_width", 3},      {"goal_radius", 2.5},      {"near_goal_bonus", 10},
                       {"seed", 99}};
  const Sailing env = std::get<Sailing>(make_env("sailing", config));
  const SailingConfig& c = env.config();
  EXPECT_EQ(c.width, 30);
  EXPECT_EQ(c.height, 20);
  EXPECT_DOUBLE_EQ(c.wind_change_prob, 0.25);
  EXPECT_EQ(c.initial_wind, 3);
  EXPECT_EQ(c.rudder, Rudder::symmetric);
  EXPECT_TRUE(c.goal_terminal);
  EXPECT_EQ(c.time_limit, 50);
  EXPECT_EQ(env.initial_state().pose(), (Pose{4, 5, 6}));
  EXPECT_EQ(env.goal(), (Cell{7, 8}));
  EXPECT_DOUBLE_EQ(c.rewards.reef_reward, -100.0);
  EXPECT_DOUBLE_EQ(c.rewards.goal_reward, 50.5);
  EXPECT_DOUBLE_EQ(c.rewards.step_cost, 0.5);
  EXPECT_DOUBLE_EQ(c.rewards.shoal_penalty, 1.0);
  EXPECT_EQ(c.rewards.shoal_width, 3);
  EXPECT_DOUBLE_EQ(c.rewards.goal_radius, 2.5);
  EXPECT_DOUBLE_EQ(c.rewards.near_goal_bonus, 10.0);
  EXPECT_EQ(c.seed, 99U);
  // Bounds follow the constants: min(reef, goal, shaping low), max(reef, goal, bonus - cost).
  EXPECT_DOUBLE_EQ(env.reward_bounds().min, -100.0);
  EXPECT_DOUBLE_EQ(env.reward_bounds().max, 50.5);
  // to_json gives back keys make_env accepts, reproducing the same problem.
  const Sailing again = std::get<Sailing>(make_env("sailing", env.to_json()));
  EXPECT_EQ(again.initial_state(), env.initial_state());
  EXPECT_EQ(again.goal(), env.goal());
  EXPECT_EQ(again.to_json(), env.to_json());
  // "size": N is an N x N grid.
  EXPECT_EQ(std::get<Sailing>(make_env("sailing", {{"size", 12}})).cells(), 144);
}

TEST(MakeEnv, SeedFixesTheRandomPartsStreamByStream) {
  const Sailing a = std::get<Sailing>(make_env("sailing", {{"seed", 5}}));
  const Sailing b = std::get<Sailing>(make_env("sailing", {{"seed", 5}}));
  const Sailing c = std::get<Sailing>(make_env("sailing", {{"seed", 6}}));
  EXPECT_EQ(a.initial_state(), b.initial_state());
  EXPECT_EQ(a.goal(), b.goal());
  EXPECT_FALSE(a.initial_state() == c.initial_state());
  // Giving the start does not change the goal or the wind drawn from the same seed.
  const Sailing d = std::get<Sailing>(make_env("sailing", {{"seed", 5}, {"start", {1, 1, 1}}}));
  EXPECT_EQ(d.goal(), a.goal());
  for (int cell = 0; cell < a.cells(); ++cell) ASSERT_EQ(d.initial_state().wind(cell), a.initial_state().wind(cell));
}

TEST(MakeEnv, GridDefaults) {
  const GridWorld world = std::get<GridWorld>(make_env("grid_world"));
  EXPECT_EQ(world.config().width, 50);
  EXPECT_EQ(world.config().height, 50);
  EXPECT_DOUBLE_EQ(world.config().slip_prob, 0.1);
  EXPECT_FALSE(world.trap().has_value());
  const GridWorld tunnel = std::get<GridWorld>(make_env("grid_tunnel"));
  EXPECT_EQ(tunnel.config().width, 35);
  EXPECT_EQ(tunnel.config().height, 11);
  EXPECT_EQ(tunnel.goal(), (Cell{10, 5}));
  EXPECT_EQ(tunnel.initial_state(), (GridState{25, 5}));
  EXPECT_EQ(tunnel.trap(), (Cell{27, 5}));
  EXPECT_TRUE(tunnel.config().goal_terminal);
  EXPECT_FALSE(std::get<GridWorld>(make_env("grid_tunnel", {{"goal_terminal", false}})).config().goal_terminal);
  const GridWorld custom =
      std::get<GridWorld>(make_env("grid_tunnel", {{"trap", {20, 3}}, {"trap_radius", 2}, {"slip_prob", 0.5}}));
  EXPECT_EQ(custom.trap(), (Cell{20, 3}));
  EXPECT_DOUBLE_EQ(custom.config().trap_radius, 2.0);
  EXPECT_DOUBLE_EQ(custom.config().slip_prob, 0.5);
  EXPECT_EQ(custom.goal(), (Cell{10, 5}));  // the rest keeps the tunnel's defaults
}

TEST(MakeEnv, UnknownNameAndUnknownKey) {
  EXPECT_THAT(error_of("sailng", json::object()),
              AllOf(HasSubstr("env = sailng"), HasSubstr("sailing, grid_world, grid_tunnel"),
                    HasSubstr("did you mean \"sailing\"")));
  EXPECT_THAT(error_of("sailing", {{"wind_prob", 0.1}}),
              AllOf(HasSubstr("wind_prob = 0.1"), HasSubstr("unknown key"), HasSubstr("wind_change_prob")));
  EXPECT_THAT(error_of("sailing", {{"rudr", "broken"}}), HasSubstr("did you mean \"rudder\""));
  EXPECT_THAT(error_of("sailing", {{"wind_change_probability", 0.1}}), HasSubstr("did you mean \"wind_change_prob\""));
  EXPECT_THAT(error_of("grid_world", {{"slip", 0.1}}), HasSubstr("did you mean \"slip_prob\""));
  EXPECT_THAT(error_of("sailing", {{"zzzzzzzz", 1}}), AllOf(HasSubstr("unknown key"), ::testing::Not(HasSubstr("did you mean"))));
  // A key of another environment is unknown here.
  EXPECT_THAT(error_of("sailing", {{"slip_prob", 0.1}}), HasSubstr("slip_prob = 0.1 is invalid: unknown key"));
  EXPECT_THAT(error_of("sailing", json::array({1, 2})), HasSubstr("expected a JSON object"));
}

TEST(MakeEnv, WrongTypes) {
  EXPECT_THAT(error_of("sailing", {{"size", "big"}}), AllOf(HasSubstr("size = \"big\""), HasSubstr("[W, H]")));
  EXPECT_THAT(error_of("sailing", {{"size", {10, 10, 10}}}), HasSubstr("size = [10,10,10]"));
  EXPECT_THAT(error_of("sailing", {{"size", 10.5}}), HasSubstr("size = 10.5"));
  EXPECT_THAT(error_of("sailing", {{"wind_change_prob", "0.1"}}), AllOf(HasSubstr("wind_change_prob"), HasSubstr("expected a number")));
  EXPECT_THAT(error_of("sailing", {{"goal_terminal", 1}}), AllOf(HasSubstr("goal_terminal = 1"), HasSubstr("true or false")));
  EXPECT_THAT(error_of("sailing", {{"rudder", "left"}}), AllOf(HasSubstr("rudder = \"left\""), HasSubstr("symmetric")));
  EXPECT_THAT(error_of("sailing", {{"initial_wind", "north"}}), AllOf(HasSubstr("initial_wind"), HasSubstr("random")));
  EXPECT_THAT(error_of("sailing", {{"start", {1, 2}}}), AllOf(HasSubstr("start = [1,2]"), HasSubstr("[x, y, heading]")));
  EXPECT_THAT(error_of("sailing", {{"goal", {1.5, 2}}}), HasSubstr("goal = 1.5"));
  EXPECT_THAT(error_of("sailing", {{"seed", -1}}), AllOf(HasSubstr("seed = -1"), HasSubstr("non-negative")));
  EXPECT_THAT(error_of("sailing", {{"time_limit", 1e12}}), HasSubstr("time_limit"));
  EXPECT_THAT(error_of("grid_world", {{"trap", "here"}}), HasSubstr("trap = \"here\""));
}

TEST(MakeEnv, OutOfRangeValues) {
  EXPECT_THAT(error_of("sailing", {{"wind_change_prob", 1.5}}),
              AllOf(HasSubstr("sailing env-config: wind_change_prob = 1.5"), HasSubstr("[0, 1]")));
  EXPECT_THAT(error_of("sailing", {{"size", 65}}), AllOf(HasSubstr("size = 65x65"), HasSubstr("4096")));
  EXPECT_THAT(error_of("sailing", {{"size", 1}}), HasSubstr("size = 1"));
  EXPECT_THAT(error_of("sailing", {{"initial_wind", 8}}), AllOf(HasSubstr("initial_wind = 8"), HasSubstr("[0, 7]")));
  EXPECT_THAT(error_of("sailing", {{"start", {40, 0, 0}}}), AllOf(HasSubstr("start[0] (x) = 40"), HasSubstr("[0, 39]")));
  EXPECT_THAT(error_of("sailing", {{"start", {0, 0, 9}}}), HasSubstr("start[2] (heading) = 9"));
  EXPECT_THAT(error_of("sailing", {{"size", {10, 20}}, {"goal", {5, 20}}}), AllOf(HasSubstr("goal[1] (y) = 20"), HasSubstr("[0, 19]")));
  EXPECT_THAT(error_of("sailing", {{"time_limit", 0}}), HasSubstr("time_limit = 0"));
  EXPECT_THAT(error_of("sailing", {{"step_cost", -1}}), HasSubstr("step_cost = -1"));
  EXPECT_THAT(error_of("sailing", {{"shoal_width", -2}}), HasSubstr("shoal_width = -2"));
  EXPECT_THAT(error_of("grid_world", {{"slip_prob", -0.1}}), HasSubstr("slip_prob = -0.1"));
  EXPECT_THAT(error_of("grid_tunnel", {{"trap", {35, 5}}}), AllOf(HasSubstr("trap[0] (x) = 35"), HasSubstr("[0, 34]")));
  EXPECT_THAT(error_of("grid_tunnel", {{"goal_radius", 0}}), HasSubstr("goal_radius = 0"));
  EXPECT_THAT(error_of("grid_world", {{"size", {0, 5}}}), HasSubstr("size = 0"));
}

TEST(MakeEnv, VisitInstantiatesPerConcreteType) {
  // The pattern the CLI and the runner use: the visitor sees the concrete type.
  for (std::string_view name : environment_names()) {
    const AnyEnvironment any = make_env(name);
    const int actions = std::visit(
        [](const auto& env) { return static_cast<int>(std::ranges::distance(env.actions(env.initial_state()))); }, any);
    // The textbook environments: their start states' actions (the gambler's 25 stakes at capital 25).
    const std::map<std::string_view, int> textbook = {{"frozenlake", 4}, {"gambler", 25}, {"riverswim", 2},
                                                      {"sixarms", 6},    {"cliff", 4},    {"corridor", 2}};
    const auto it = textbook.find(name);
    EXPECT_EQ(actions, it != textbook.end() ? it->second : name == "sailing" ? 3 : 5) << name;
  }
}

}  // namespace
}  // namespace aags
