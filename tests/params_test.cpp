// The parameter tables (aags/params.hpp) of every planner and environment, against
// independent truth: the paper's and docs' defaults written out by hand, every range
// boundary with its exact message, unknown keys, wrong types, round trips, and the
// generated .pyi stub and doc tables being current.
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "aags/env/factory.hpp"
#include "aags/error.hpp"
#include "aags/experiment/study.hpp"
#include "aags/parameter_catalogue.hpp"
#include "aags/planners/aags_config.hpp"
#include "aags/planners/gbop_config.hpp"
#include "aags/planners/uct_config.hpp"
#include "cli_runner.hpp"

namespace aags {
namespace {

using nlohmann::json;

// from_json of the table called `table` ("aags", ..., "grid_tunnel"), back to JSON.
json resolve(const std::string& table, const json& config) {
  if (table == "aags") return AagsConfig::from_json(config).to_json();
  if (table == "gbop") return GbopConfig::from_json(config).to_json();
  if (table == "uct") return UctConfig::from_json(config).to_json();
  if (table == "sailing") return SailingConfig::parameters().to_json(sailing_config_from_json(config));
  return GridConfig::parameters().to_json(
      grid_config_from_json(config, table == "grid_tunnel" ? grid_tunnel_config() : GridConfig{}, table));
}

// The message of from_json, or "" when it accepts `config`.
std::string error_of(const std::string& table, const json& config) {
  try {
    resolve(table, config);
  } catch (const InvalidArgument& error) {
    return error.what();
  }
  return "";
}

// The defaults: paper Table I / §V and docs/PLANNERS.md, docs/ENVIRONMENTS.md, written
// out by hand (every key, so a key added without a default here fails).
const std::vector<std::pair<std::string, json>> kDefaults = {
    {"aags", {{"alpha", 0.5}, {"gamma", 0.95}, {"value_bounds", nullptr}, {"epsilon", 0.2}, {"confidence", 0.9}, {"budget", 500},
              {"max_seconds", 0.0}, {"horizon", 50}, {"confidence_model", "logistic"}, {"k_max", 12}, {"dist2belief", "nonneg"},
              {"confidence_outcomes", "two"}, {"belief", "imprecise_dirichlet"}, {"released_frame", false},
              {"released_intervals", false}, {"released_merge", false},
              {"seed", 0}, {"max_nodes", 1000000}, {"reuse_graph", false}, {"max_idle_trajectories", 50},
              {"beta_scale", 1.0}, {"tolerance", 1e-9}, {"node_bound", "hurwicz"}, {"expand", "optimistic"},
              {"recommend", "hurwicz"}, {"released_node_init", false}, {"released_horizon_leaf", false},
              {"released_delta", false}, {"released_propagation", false}, {"released_known", false},
              {"idm_strength", 2.0}, {"frame_value", "states"}, {"known", "never"}, {"tie_break", "dominance"},
              {"profile", "consistent"}}},
    {"gbop", {{"gamma", 0.95}, {"value_bounds", nullptr}, {"budget", 500}, {"max_seconds", 0.0}, {"horizon", 50}, {"seed", 0}, {"max_nodes", 1000000},
              {"reuse_graph", false}, {"tolerance", 1e-9}}},
    {"uct", {{"c", 8.0}, {"gamma", 0.95}, {"value_bounds", nullptr}, {"budget", 500}, {"max_seconds", 0.0}, {"rollout", 25}, {"horizon", 50}, {"seed", 0},
             {"max_nodes", 1000000}}},
    {"sailing", {{"size", {40, 40}}, {"wind_change_prob", 0.1}, {"initial_wind", "random"}, {"rudder", "broken"},
                 {"heading_wrap", "mod8"}, {"goal_terminal", false}, {"time_limit", 100}, {"start", nullptr}, {"goal", nullptr},
                 {"reef_reward", -400.0}, {"goal_reward", 1100.0}, {"step_cost", 0.01}, {"wind_penalty", 1.0}, {"shoal_penalty", 0.1},
                 {"shoal_width", 10}, {"goal_radius", 5.0}, {"near_goal_bonus", 1000.0}, {"seed", 0}}},
    {"grid_world", {{"size", {50, 50}}, {"slip_prob", 0.1}, {"start", nullptr}, {"goal", nullptr}, {"trap", nullptr},
                    {"trap_radius", 5.0}, {"goal_radius", 5.0}, {"step_cost", 0.01}, {"goal_terminal", true}, {"time_limit", 100}, {"seed", 0}}},
    {"grid_tunnel", {{"size", {35, 11}}, {"slip_prob", 0.0}, {"start", {25, 5}}, {"goal", {10, 5}}, {"trap", {27, 5}},
                     {"trap_radius", 5.0}, {"goal_radius", 5.0}, {"step_cost", 0.01}, {"goal_terminal", true}, {"time_limit", 100}, {"seed", 0}}},
};

TEST(ParameterTables, DefaultsAreThePapersValues) {
  for (const auto& [table, expected] : kDefaults) {
    SCOPED_TRACE(table);
    EXPECT_EQ(resolve(table, json::object()), expected);
    // The description carries the same defaults, every key once.
    const json& described = parameter_table(table).parameters;
    ASSERT_EQ(described.size(), expected.size());
    for (const json& p : described) {
      EXPECT_EQ(p["default"], expected.at(p["name"].get<std::string>())) << p["name"];
      EXPECT_FALSE(p["doc"].get<std::string>().empty()) << p["name"];
      EXPECT_FALSE(p["type"].get<std::string>().empty()) << p["name"];
    }
  }
}

TEST(ParameterTables, KeysInTableOrder) {
  auto names = [](const std::string& table) {
    std::vector<std::string> out;
    for (const json& p : parameter_table(table).parameters) out.push_back(p["name"]);
    return out;
  };
  EXPECT_THAT(names("uct"),
              ::testing::ElementsAre("c", "gamma", "value_bounds", "budget", "max_seconds", "rollout", "horizon", "seed",
                                     "max_nodes"));
  EXPECT_THAT(names("gbop"), ::testing::ElementsAre("gamma", "value_bounds", "budget", "max_seconds", "horizon", "seed", "max_nodes",
                                                    "reuse_graph", "tolerance"));
  EXPECT_THAT(names("grid_world"), ::testing::ElementsAre("size", "slip_prob", "start", "goal", "trap", "trap_radius",
                                                          "goal_radius", "step_cost", "goal_terminal", "time_limit", "seed"));
}

struct Boundary {
  std::string table;
  json config;
  std::string message;  // "" = accepted
};

// Each range's ends: the value on the allowed side is accepted, the one beyond (or an open
// end itself) is rejected with exactly this message.
const std::vector<Boundary> kBoundaries = {
    {"aags", {{"alpha", 0}}, ""},
    {"aags", {{"alpha", 1}}, ""},
    {"aags", {{"alpha", -0.5}}, "aags config: alpha = -0.5 is invalid: must be in [0, 1]"},
    {"aags", {{"alpha", 1.5}}, "aags config: alpha = 1.5 is invalid: must be in [0, 1]"},
    {"aags", {{"gamma", 0}}, "aags config: gamma = 0 is invalid: must be in (0, 1)"},
    {"aags", {{"gamma", 1}}, "aags config: gamma = 1 is invalid: must be in (0, 1)"},
    {"aags", {{"gamma", 0.5}}, ""},
    {"aags", {{"epsilon", 0}}, "aags config: epsilon = 0 is invalid: must be in (0, 1]"},
    {"aags", {{"epsilon", 1}}, ""},
    {"aags", {{"confidence", 0}}, "aags config: confidence = 0 is invalid: must be in (0, 1)"},
    {"aags", {{"confidence", 1}}, "aags config: confidence = 1 is invalid: must be in (0, 1)"},
    {"aags", {{"budget", 0}}, "aags config: budget = 0 is invalid: must be >= 1"},
    {"aags", {{"budget", 1}}, ""},
    {"aags", {{"max_seconds", 0}}, ""},
    {"aags", {{"max_seconds", 0.001}}, ""},
    {"aags", {{"max_seconds", -0.5}}, "aags config: max_seconds = -0.5 is invalid: must be finite and >= 0"},
    {"gbop", {{"max_seconds", -1}}, "gbop config: max_seconds = -1 is invalid: must be finite and >= 0"},
    {"uct", {{"max_seconds", -1}}, "uct config: max_seconds = -1 is invalid: must be finite and >= 0"},
    {"uct", {{"max_seconds", 30}}, ""},
    {"aags", {{"horizon", 0}}, "aags config: horizon = 0 is invalid: must be >= 1"},
    {"aags", {{"horizon", 1}}, ""},
    {"aags", {{"k_max", 1}}, "aags config: k_max = 1 is invalid: must be in 2..16"},
    {"aags", {{"k_max", 2}}, ""},
    {"aags", {{"k_max", 16}}, ""},
    {"aags", {{"k_max", 17}}, "aags config: k_max = 17 is invalid: must be in 2..16"},
    {"aags", {{"max_nodes", 0}}, "aags config: max_nodes = 0 is invalid: must be in 1..4294967294"},
    {"aags", {{"max_nodes", 4294967294ULL}}, ""},
    {"aags", {{"max_nodes", 4294967295ULL}}, "aags config: max_nodes = 4294967295 is invalid: must be in 1..4294967294"},
    {"aags", {{"max_idle_trajectories", 0}}, "aags config: max_idle_trajectories = 0 is invalid: must be >= 1"},
    {"aags", {{"max_idle_trajectories", 1}}, ""},
    {"aags", {{"beta_scale", 0}}, ""},
    {"aags", {{"beta_scale", -0.5}}, "aags config: beta_scale = -0.5 is invalid: must be finite and >= 0"},
    {"aags", {{"tolerance", 0}}, "aags config: tolerance = 0 is invalid: must be finite and > 0"},
    {"aags", {{"tolerance", 1e-300}}, ""},
    {"aags", {{"confidence_model", "papr"}},
     "aags config: confidence_model = papr is invalid: expected one of paper, logistic, hoeffding, calibrated (did you "
     "mean \"paper\"?)"},
    {"aags", {{"confidence_model", "calibrated"}}, ""},
    {"aags", {{"dist2belief", "pinv"}}, ""},
    {"aags", {{"dist2belief", "pinvv"}}, "aags config: dist2belief = pinvv is invalid: expected one of nonneg, pinv (did you mean \"pinv\"?)"},
    {"aags", {{"seed", -1}}, "aags config: seed = -1 is invalid: expected a non-negative integer"},
    {"aags", {{"seed", 18446744073709551615ULL}}, ""},
    {"uct", {{"c", 0}}, ""},
    {"uct", {{"c", -0.5}}, "uct config: c = -0.5 is invalid: must be finite and >= 0"},
    {"uct", {{"rollout", 0}}, ""},
    {"uct", {{"rollout", -1}}, "uct config: rollout = -1 is invalid: must be >= 0"},
    {"uct", {{"max_nodes", 0}}, "uct config: max_nodes = 0 is invalid: must be in 1..4294967294"},
    {"gbop", {{"gamma", 1}}, "gbop config: gamma = 1 is invalid: must be in (0, 1)"},
    {"gbop", {{"tolerance", 0}}, "gbop config: tolerance = 0 is invalid: must be finite and > 0"},
    {"sailing", {{"wind_change_prob", 0}}, ""},
    {"sailing", {{"wind_change_prob", 1}}, ""},
    {"sailing", {{"wind_change_prob", 1.5}}, "sailing env-config: wind_change_prob = 1.5 is invalid: must be in [0, 1]"},
    {"sailing", {{"size", 2}}, ""},
    {"sailing", {{"size", 1}}, "sailing env-config: size = 1 is invalid: expected a width >= 2"},
    {"sailing", {{"size", {64, 64}}}, ""},
    {"sailing", {{"size", {64, 65}}}, "sailing env-config: size = 64x65 is invalid: expected width * height <= 4096"},
    {"sailing", {{"initial_wind", 7}}, ""},
    {"sailing", {{"initial_wind", 8}}, "sailing env-config: initial_wind = 8 is invalid: expected an integer in [0, 7]"},
    {"sailing", {{"initial_wind", "calm"}},
     "sailing env-config: initial_wind = \"calm\" is invalid: expected \"random\", a direction 0..7 for every cell, H "
     "rows of W directions or a string of W·H digits 0..7 (character 0 is 'c')"},
    {"sailing", {{"time_limit", 0}}, "sailing env-config: time_limit = 0 is invalid: must be >= 1"},
    {"sailing", {{"step_cost", 0}}, ""},
    {"sailing", {{"step_cost", -0.5}}, "sailing env-config: step_cost = -0.5 is invalid: must be finite and >= 0"},
    {"sailing", {{"shoal_width", -1}}, "sailing env-config: shoal_width = -1 is invalid: must be >= 0"},
    {"sailing", {{"rudder", "brokn"}},
     "sailing env-config: rudder = \"brokn\" is invalid: expected one of broken, symmetric (did you mean \"broken\"?)"},
    {"sailing", {{"start", {39, 39, 7}}}, ""},
    {"sailing", {{"start", {40, 0, 0}}}, "sailing env-config: start[0] (x) = 40 is invalid: expected an integer in [0, 39]"},
    {"sailing", {{"start", {0, 0, 8}}}, "sailing env-config: start[2] (heading) = 8 is invalid: expected an integer in [0, 7]"},
    {"sailing", {{"size", {10, 20}}, {"goal", {5, 20}}},
     "sailing env-config: goal[1] (y) = 20 is invalid: expected an integer in [0, 19]"},
    {"grid_world", {{"size", 1}}, ""},
    {"grid_world", {{"size", 0}}, "grid_world env-config: size = 0 is invalid: expected a width >= 1"},
    {"grid_world", {{"slip_prob", -0.5}}, "grid_world env-config: slip_prob = -0.5 is invalid: must be in [0, 1]"},
    {"grid_world", {{"trap_radius", 0}}, "grid_world env-config: trap_radius = 0 is invalid: must be finite and > 0"},
    {"grid_world", {{"goal", {49, 49}}}, ""},
    {"grid_world", {{"goal", {50, 0}}}, "grid_world env-config: goal[0] (x) = 50 is invalid: expected an integer in [0, 49]"},
    {"grid_tunnel", {{"trap", {35, 5}}}, "grid_tunnel env-config: trap[0] (x) = 35 is invalid: expected an integer in [0, 34]"},
};

TEST(ParameterTables, RangeBoundariesAcceptedOrRejectedWithTheExactMessage) {
  for (const Boundary& b : kBoundaries) {
    EXPECT_EQ(error_of(b.table, b.config), b.message) << b.table << " " << b.config.dump();
  }
}

TEST(ParameterTables, ValidateOnTheStructNamesTheField) {
  AagsConfig aags;
  aags.alpha = 2;
  EXPECT_THAT([&] { aags.validate(); }, ::testing::ThrowsMessage<InvalidArgument>("alpha = 2 is invalid: must be in [0, 1]"));
  UctConfig uct;
  uct.c = std::numeric_limits<double>::infinity();
  EXPECT_THAT([&] { uct.validate(); }, ::testing::ThrowsMessage<InvalidArgument>("c = inf is invalid: must be finite and >= 0"));
  SailingConfig sailing;
  sailing.rewards.reef_reward = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT([&] { const Sailing env(sailing); }, ::testing::ThrowsMessage<InvalidArgument>("reef_reward = nan is invalid: must be finite"));
}

TEST(ParameterTables, UnknownKeysListTheAllowedOnesAndSuggestTheNearest) {
  EXPECT_EQ(error_of("aags", {{"alpah", 0.5}}),
            "aags config: alpah = 0.5 is invalid: unknown key; allowed keys: alpha, gamma, value_bounds, epsilon, confidence, budget, "
            "max_seconds, horizon, confidence_model, k_max, dist2belief, confidence_outcomes, belief, idm_strength, "
            "released_frame, released_intervals, released_merge, seed, max_nodes, reuse_graph, max_idle_trajectories, "
            "beta_scale, tolerance, node_bound, expand, recommend, frame_value, known, tie_break, released_node_init, "
            "released_horizon_leaf, released_delta, released_propagation, released_known, profile (did you mean \"alpha\"?)");
  EXPECT_EQ(error_of("uct", {{"rolout", 5}}),
            "uct config: rolout = 5 is invalid: unknown key; allowed keys: c, gamma, value_bounds, budget, max_seconds, rollout, "
            "horizon, seed, max_nodes (did you mean \"rollout\"?)");
  EXPECT_EQ(error_of("grid_tunnel", {{"zzzzzzzz", 1}}),
            "grid_tunnel env-config: zzzzzzzz = 1 is invalid: unknown key; allowed keys: size, slip_prob, start, goal, "
            "trap, trap_radius, goal_radius, step_cost, goal_terminal, time_limit, seed");
  // The study reader uses the same check for its own keys.
  const json study = {{"env", "grid_world"}, {"trails", 3}, {"trials", 1}, {"master_seed", 0},
                      {"planners", {{{"planner", "uct"}}}}};
  EXPECT_THAT([&] { experiment::StudyConfig::from_json(study); },
              ::testing::ThrowsMessage<InvalidArgument>(
                  "trails = 3 is invalid: unknown key; allowed keys: env, env_config, trials, steps, mode, master_seed, "
                  "gamma, planners, description, start (did you mean \"trials\"?)"));
}

TEST(ParameterTables, WrongTypesAndNonObjects) {
  EXPECT_EQ(error_of("aags", {{"budget", "10"}}), "aags config: budget = \"10\" is invalid: expected an integer");
  EXPECT_EQ(error_of("aags", {{"budget", 5e2}}), "");  // an integral float is an integer
  EXPECT_EQ(error_of("aags", {{"horizon", 2.5}}), "aags config: horizon = 2.5 is invalid: expected an integer");
  EXPECT_EQ(error_of("aags", {{"alpha", "high"}}), "aags config: alpha = \"high\" is invalid: expected a number");
  EXPECT_EQ(error_of("aags", {{"reuse_graph", 1}}), "aags config: reuse_graph = 1 is invalid: expected true or false");
  EXPECT_EQ(error_of("aags", {{"dist2belief", 1}}), "aags config: dist2belief = 1 is invalid: expected a string");
  EXPECT_EQ(error_of("aags", {{"horizon", 3e9}}),
            "aags config: horizon = 3000000000.0 is invalid: expected an integer within the range of int");
  EXPECT_THAT(error_of("uct", json::array({1})),
              ::testing::StartsWith("uct config = [1] is invalid: expected a JSON object with keys among: c, gamma"));
  EXPECT_EQ(error_of("sailing", {{"start", {1, 2}}}),
            "sailing env-config: start = [1,2] is invalid: expected [x, y, heading] with integers");
  EXPECT_EQ(error_of("grid_world", {{"trap", {1, "2"}}}),
            "grid_world env-config: trap = \"2\" is invalid: expected [x, y] with integer x and y");
}

// Every key set to a value other than its default survives from_json -> to_json.
TEST(ParameterTables, RoundTrip) {
  const std::vector<std::pair<std::string, json>> cases = {
      {"aags", {{"alpha", 0.25}, {"gamma", 0.9}, {"value_bounds", {-1.0, 2.0}}, {"epsilon", 0.5}, {"confidence", 0.8}, {"budget", 77},
                {"max_seconds", 1.5}, {"horizon", 9}, {"confidence_model", "paper"}, {"k_max", 5}, {"dist2belief", "pinv"},
                {"confidence_outcomes", "observed"}, {"belief", "fixed_confidence"}, {"released_frame", false},
                {"released_intervals", false}, {"released_merge", true}, {"seed", 42},
                {"max_nodes", 1234}, {"reuse_graph", true}, {"max_idle_trajectories", 3}, {"beta_scale", 0.0},
                {"tolerance", 1e-6}, {"node_bound", "max"}, {"expand", "all_first"}, {"recommend", "conditioned"},
                {"released_node_init", true}, {"released_horizon_leaf", false}, {"released_delta", true},
                {"released_propagation", true}, {"released_known", true}, {"idm_strength", 0.5}, {"known", "never"},
                {"tie_break", "dominance"}, {"frame_value", "range"}, {"profile", "released"}}},
      // fixed_confidence excludes the released frame and intervals: those set here.
      {"aags", {{"alpha", 0.5}, {"gamma", 0.95}, {"value_bounds", {-3.0, 4.5}}, {"epsilon", 0.2}, {"confidence", 0.9}, {"budget", 500},
                {"max_seconds", 0.0}, {"horizon", 50}, {"confidence_model", "logistic"}, {"k_max", 12}, {"dist2belief", "nonneg"},
                {"confidence_outcomes", "k_max"}, {"belief", "fixed_epsilon"}, {"released_frame", true},
                {"released_intervals", true}, {"released_merge", false}, {"seed", 0}, {"max_nodes", 1000000},
                {"reuse_graph", false}, {"max_idle_trajectories", 50}, {"beta_scale", 1.0}, {"tolerance", 1e-9},
                {"node_bound", "hurwicz"}, {"expand", "optimistic"}, {"recommend", "hurwicz"},
                {"released_node_init", false}, {"released_horizon_leaf", false}, {"released_delta", false},
                {"released_propagation", false}, {"released_known", false}, {"idm_strength", 2.0}, {"known", "count"},
                {"tie_break", "first"}, {"frame_value", "range"}, {"profile", "paper"}}},
      {"gbop", {{"gamma", 0.5}, {"value_bounds", nullptr}, {"budget", 3}, {"max_seconds", 0.25}, {"horizon", 4}, {"seed", 5}, {"max_nodes", 6}, {"reuse_graph", true},
                {"tolerance", 0.125}}},
      {"uct", {{"c", 0.5}, {"gamma", 0.5}, {"value_bounds", {0.0, 1.0}}, {"budget", 3}, {"max_seconds", 2.0}, {"rollout", 0}, {"horizon", 4}, {"seed", 5}, {"max_nodes", 6}}},
      {"sailing", {{"size", {12, 10}}, {"wind_change_prob", 0.5}, {"initial_wind", 3}, {"rudder", "symmetric"},
                   {"heading_wrap", "released"}, {"goal_terminal", true}, {"time_limit", 7}, {"start", {1, 2, 3}}, {"goal", {4, 5}},
                   {"reef_reward", -1.0}, {"goal_reward", 2.0}, {"step_cost", 0.5}, {"wind_penalty", 0.0}, {"shoal_penalty", 0.25},
                   {"shoal_width", 2}, {"goal_radius", 3.0}, {"near_goal_bonus", 4.0}, {"seed", 99}}},
      {"grid_world", {{"size", {7, 3}}, {"slip_prob", 0.5}, {"start", {1, 1}}, {"goal", {6, 2}}, {"trap", {3, 1}},
                      {"trap_radius", 2.0}, {"goal_radius", 1.5}, {"step_cost", 0.0}, {"goal_terminal", false}, {"time_limit", 9}, {"seed", 1}}},
  };
  for (const auto& [table, config] : cases) {
    EXPECT_EQ(resolve(table, config), config) << table;
    EXPECT_EQ(resolve(table, resolve(table, config)), config) << table;
  }
  // null stands for an absent optional (a drawn start, no trap).
  EXPECT_EQ(resolve("grid_tunnel", {{"trap", nullptr}})["trap"], nullptr);
  EXPECT_EQ(resolve("sailing", {{"initial_wind", "random"}})["initial_wind"], "random");
}

// The resolved environment configs keep their record format: a trap-less grid has no trap keys.
// Profiles (params::Profiles) on a table of its own: a profile's values apply before the
// JSON's keys, every key a profile sets is reset first, and the table refuses a profile
// that sets a key it does not have.
struct Toy {
  int a = 1;
  bool b = false;
  std::string mode = "plain";
  static const params::Table<Toy>& table() {
    using namespace params;
    static const Table<Toy> t("toy config",
                              {number("a", &Toy::a, any(), "a"), flag("b", &Toy::b, "b"),
                               choice("mode", &Toy::mode, {"plain", "fancy", "bold"}, "profile")},
                              {}, Profiles{"mode", {{"plain", json::object()}, {"fancy", {{"a", 5}, {"b", true}}},
                                                    {"bold", {{"a", 9}}}}});
    return t;
  }
};

TEST(ParameterTables, ProfilesApplyBeforeExplicitKeysAndRoundTrip) {
  const Toy fancy = Toy::table().from_json({{"mode", "fancy"}});
  EXPECT_EQ(fancy.a, 5);
  EXPECT_TRUE(fancy.b);
  const Toy overridden = Toy::table().from_json({{"b", false}, {"mode", "fancy"}});
  EXPECT_EQ(overridden.a, 5);
  EXPECT_FALSE(overridden.b);
  // "bold" sets a only, but b (set by another profile) is reset to its default first.
  const Toy bold = Toy::table().from_json({{"mode", "bold"}}, fancy);
  EXPECT_EQ(bold.a, 9);
  EXPECT_FALSE(bold.b);
  EXPECT_EQ(Toy::table().from_json({{"mode", "plain"}}, fancy).a, 1);
  for (const Toy& t : {fancy, overridden, bold}) {
    EXPECT_EQ(Toy::table().to_json(Toy::table().from_json(Toy::table().to_json(t))), Toy::table().to_json(t));
  }
  EXPECT_THAT([] { Toy::table().from_json({{"mode", "fanci"}}); },
              ::testing::ThrowsMessage<InvalidArgument>(::testing::HasSubstr("did you mean \"fancy\"")));
  EXPECT_THAT([] { Toy::table().from_json({{"mode", 3}}); },
              ::testing::ThrowsMessage<InvalidArgument>(::testing::HasSubstr("mode = 3")));
  EXPECT_NE(Toy::table().describe()[2]["doc"].get<std::string>().find("`fancy`: a = 5, b = true"), std::string::npos);
  EXPECT_THAT(
      [] {
        params::Table<Toy> bad("bad", {params::number("a", &Toy::a, params::any(), "a"),
                                       params::choice("mode", &Toy::mode, {"x"}, "profile")},
                               {}, params::Profiles{"mode", {{"x", {{"c", 1}}}}});
      },
      ::testing::ThrowsMessage<InvalidArgument>(::testing::HasSubstr("sets c, which is not a row")));
}

TEST(ParameterTables, EnvironmentToJsonKeepsTheRecordFormat) {
  const json grid = std::visit([](const auto& e) { return e.to_json(); }, make_env("grid_world", {{"seed", 3}}));
  EXPECT_FALSE(grid.contains("trap"));
  EXPECT_FALSE(grid.contains("trap_radius"));
  EXPECT_TRUE(grid["start"].is_array());
  const json sailing = std::visit([](const auto& e) { return e.to_json(); }, make_env("sailing", {{"seed", 3}}));
  // 18 keys: the 16 of the paper's env and heading_wrap, wind_penalty (the released code as it runs).
  EXPECT_EQ(sailing.size(), 18U);
  EXPECT_TRUE(sailing["start"].is_array());
  EXPECT_EQ(sailing["initial_wind"], "random");
  // ... and read back as the same problem.
  EXPECT_EQ(std::visit([](const auto& e) { return e.to_json(); }, make_env("sailing", sailing)), sailing);
}

// ---- The generated regions of the .pyi stub and the docs -------------------------------

const std::vector<std::string> kGeneratedFiles = {"python/aags.pyi", "docs/PLANNERS.md", "docs/ENVIRONMENTS.md",
                                                  "docs/PYTHON.md"};

TEST(GeneratedParameterDocs, AreCurrent) {
  std::string files;
  for (const std::string& f : kGeneratedFiles) files += " " + std::string(AAGS_SOURCE_DIR) + "/" + f;
  const testing_cli::CliRun run = testing_cli::run_cli("params --check" + files);
  EXPECT_EQ(run.exit_code, 0) << run.err;
}

std::string read_source_file(const std::string& path) {
  std::ifstream in(std::string(AAGS_SOURCE_DIR) + "/" + path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The lines of `text` between the line naming the generated region `spec` ("pyi-init aags")
// and the next "END GENERATED"; nullopt when there is no such region.
std::optional<std::string> generated_region(const std::string& text, const std::string& spec) {
  const std::string begin = "BEGIN GENERATED aags params: " + spec + " ";
  const auto at = text.find(begin);
  if (at == std::string::npos) return std::nullopt;
  const auto body = text.find('\n', at);
  const auto end = text.find("END GENERATED", body);
  if (body == std::string::npos || end == std::string::npos) return std::nullopt;
  return text.substr(body, end - body);
}

// What is missing from `text` for `table`: its region `<what> <table>`, or the keys the region
// does not name (each key written as `prefix key suffix`). Empty when every key is there.
std::vector<std::string> undocumented_keys(const TableDescription& table, const std::string& text, const std::string& what,
                                           const std::string& prefix, const std::string& suffix) {
  const std::optional<std::string> region = generated_region(text, what + " " + table.name);
  if (!region) return {"no region \"" + what + " " + table.name + "\""};
  std::vector<std::string> missing;
  for (const json& p : table.parameters) {
    const std::string key = p["name"].get<std::string>();
    if (region->find(prefix + key + suffix) == std::string::npos) missing.push_back(key);
  }
  return missing;
}

// Every key of every parameter table (the tables themselves, not the generator's output) is
// in the Python docs and in the stub's __init__ of its class: a key added to a table fails
// here until both are regenerated, and a table without a region in either fails too.
TEST(GeneratedParameterDocs, EveryKeyIsInThePythonDocsAndTheStub) {
  const std::string python_doc = read_source_file("docs/PYTHON.md");
  const std::string stub = read_source_file("python/aags.pyi");
  const std::vector<TableDescription> tables = parameter_catalogue();
  ASSERT_EQ(tables.size(), 12U);  // 3 planners, sailing, the two grids, 6 textbook environments
  for (const TableDescription& table : tables) {
    EXPECT_THAT(undocumented_keys(table, python_doc, "doc-keys", "`", "="), ::testing::IsEmpty())
        << table.name << " in docs/PYTHON.md";
    EXPECT_THAT(undocumented_keys(table, stub, "pyi-init", "\n        ", ": "), ::testing::IsEmpty())
        << table.name << " in python/aags.pyi";
  }
}

TEST(GeneratedParameterDocs, AKeyMissingFromTheDocsIsFound) {
  const TableDescription& uct = parameter_table("uct");
  const std::string python_doc = read_source_file("docs/PYTHON.md");
  ASSERT_THAT(undocumented_keys(uct, python_doc, "doc-keys", "`", "="), ::testing::IsEmpty());
  std::string without_rollout = python_doc;
  const auto region = python_doc.find("doc-keys uct ");
  const auto at = python_doc.find("`rollout=", region);
  ASSERT_NE(at, std::string::npos);
  without_rollout.replace(at, 9, "`rollouts=");
  EXPECT_THAT(undocumented_keys(uct, without_rollout, "doc-keys", "`", "="), ::testing::ElementsAre("rollout"));
  EXPECT_THAT(undocumented_keys(uct, "no regions at all", "doc-keys", "`", "="),
              ::testing::ElementsAre("no region \"doc-keys uct\""));
}

TEST(GeneratedParameterDocs, AStaleRegionFailsWithTheRegenerationCommand) {
  const std::filesystem::path copy = std::filesystem::path(::testing::TempDir()) / "params_test_PLANNERS.md";
  std::string doc = read_source_file("docs/PLANNERS.md");
  const std::string row = "| `alpha` | `0.5` |";
  const auto at = doc.find(row);
  ASSERT_NE(at, std::string::npos) << "the generated AAGS table of docs/PLANNERS.md has no alpha row";
  doc.replace(at, row.size(), "| `alpha` | `0.7` |");
  std::ofstream(copy) << doc;

  const testing_cli::CliRun stale = testing_cli::run_cli("params --check " + copy.string());
  EXPECT_EQ(stale.exit_code, 2);
  EXPECT_THAT(stale.err, ::testing::HasSubstr("out of date; regenerate with: build/aags params --update python/aags.pyi "
                                              "docs/PLANNERS.md docs/ENVIRONMENTS.md docs/PYTHON.md"));
  const testing_cli::CliRun update = testing_cli::run_cli("params --update " + copy.string());
  EXPECT_EQ(update.exit_code, 0) << update.err;
  EXPECT_EQ(testing_cli::run_cli("params --check " + copy.string()).exit_code, 0);
  std::filesystem::remove(copy);
}

}  // namespace
}  // namespace aags
