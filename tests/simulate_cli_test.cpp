// `aags simulate` through the built binary (AAGS_CLI_PATH): the JSON lines of docs/ENVIRONMENTS.md,
// values checked against the environment library and hand computation, the text output,
// determinism of seeds, and user errors (exit 2, one line on stderr, nothing on stdout).
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "aags/env/factory.hpp"

#include "cli_runner.hpp"

namespace aags {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

using testing_cli::CliRun;
using testing_cli::json_lines;
using testing_cli::run_cli;

TEST(SimulateCli, SailingJsonLinesWithGivenActions) {
  const CliRun run = run_cli(
      "simulate --env sailing --env-config "
      "'{\"goal\":[20,20],\"start\":[17,20,6],\"initial_wind\":0,\"wind_change_prob\":0}' "
      "--actions 0,0,0,1 --json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err, "");
  const std::vector<json> lines = json_lines(run.out);
  ASSERT_EQ(lines.size(), 6U);  // t = 0, four steps, summary
  EXPECT_EQ(lines[0], (json{{"t", 0}, {"x", 17}, {"y", 20}, {"heading", 6}, {"goal", {20, 20}}}));
  // Step 1 to (18,20), d = 2: -0.01 - √2 (wind) - (√2 - 1) (goal direction) + 1000·(1 - 4/25).
  const double s2 = std::sqrt(2.0);
  EXPECT_EQ(lines[1]["t"], 1);
  EXPECT_EQ(lines[1]["action"], 0);
  EXPECT_EQ(lines[1]["x"], 18);
  EXPECT_EQ(lines[1]["y"], 20);
  EXPECT_EQ(lines[1]["heading"], 6);
  EXPECT_NEAR(lines[1]["reward"].get<double>(), -0.01 - s2 - (s2 - 1) + 840.0, 1e-9);
  EXPECT_EQ(lines[1]["reef"], false);
  EXPECT_DOUBLE_EQ(lines[1]["distance"].get<double>(), 2.0);
  EXPECT_EQ(lines[1]["terminal"], false);
  EXPECT_DOUBLE_EQ(lines[3]["reward"].get<double>(), 1100.0);  // at the goal (20,20), not terminal
  EXPECT_EQ(lines[3]["terminal"], false);
  // Step 4: action 1 turns to heading 7 = (1,-1), (21,19).
  EXPECT_EQ(lines[4]["heading"], 7);
  EXPECT_EQ(lines[4]["x"], 21);
  EXPECT_EQ(lines[4]["y"], 19);
  const json& summary = lines[5].at("summary");
  EXPECT_EQ(summary["steps"], 4);
  EXPECT_EQ(summary["first_step_at_goal"], 3);
  EXPECT_EQ(summary["reef_steps"], 0);
  EXPECT_DOUBLE_EQ(summary["initial_distance"].get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(summary["min_distance"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(summary["final_distance"].get<double>(), s2);
  double total = 0.0;
  for (int t = 1; t <= 4; ++t) total += lines[t]["reward"].get<double>();
  EXPECT_NEAR(summary["total_reward"].get<double>(), total, 1e-9);
}

TEST(SimulateCli, RandomActionsRunTheTimeLimitAndMatchTheLibrary) {
  const CliRun run = run_cli("simulate --env sailing --seed 4 --json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::vector<json> lines = json_lines(run.out);
  ASSERT_EQ(lines.size(), 102U);  // time limit 100
  // The environment's seed defaults to --seed: same start and goal as make_env with seed 4.
  const Sailing env = std::get<Sailing>(make_env("sailing", {{"seed", 4}}));
  EXPECT_EQ(lines[0]["x"], env.initial_state().x());
  EXPECT_EQ(lines[0]["y"], env.initial_state().y());
  EXPECT_EQ(lines[0]["heading"], env.initial_state().heading());
  EXPECT_EQ(lines[0]["goal"], (json{env.goal().x, env.goal().y}));
  // Replaying the printed actions gives the printed trajectory (dynamics seed derived from 4).
  std::string actions;
  int reefs = 0;
  for (int t = 1; t <= 100; ++t) {
    const int a = lines[t]["action"];
    EXPECT_TRUE(a >= 0 && a <= 2);
    actions += (t > 1 ? "," : "") + std::to_string(a);
    reefs += lines[t]["reef"].get<bool>();
  }
  EXPECT_EQ(lines[101]["summary"]["reef_steps"], reefs);
  const CliRun replay = run_cli("simulate --env sailing --seed 4 --json --actions " + actions);
  ASSERT_EQ(replay.exit_code, 0) << replay.err;
  EXPECT_EQ(replay.out, run.out);
  // Same arguments, same output; another seed, another episode.
  EXPECT_EQ(run_cli("simulate --env sailing --seed 4 --json").out, run.out);
  EXPECT_NE(run_cli("simulate --env sailing --seed 5 --json").out, run.out);
}

TEST(SimulateCli, GridTunnelStepsJsonAndTerminalStop) {
  const CliRun run = run_cli("simulate --env grid_tunnel --steps 3 --json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::vector<json> lines = json_lines(run.out);
  ASSERT_EQ(lines.size(), 5U);
  EXPECT_EQ(lines[0], (json{{"t", 0}, {"x", 25}, {"y", 5}, {"goal", {10, 5}}}));
  EXPECT_FALSE(lines[1].contains("heading"));
  EXPECT_FALSE(lines[1].contains("reef"));
  // Walking west into the goal from (12,5): two steps, the second is terminal and ends it.
  const CliRun to_goal =
      run_cli("simulate --env grid_tunnel --env-config '{\"start\":[12,5]}' --actions 1,1,1,1 --json");
  ASSERT_EQ(to_goal.exit_code, 0) << to_goal.err;
  const std::vector<json> goal_lines = json_lines(to_goal.out);
  ASSERT_EQ(goal_lines.size(), 4U);
  EXPECT_NEAR(goal_lines[1]["reward"].get<double>(), 1.0 - 1.0 / 25.0, 1e-12);
  EXPECT_EQ(goal_lines[2]["terminal"], true);
  EXPECT_EQ(goal_lines[3]["summary"]["first_step_at_goal"], 2);
  EXPECT_EQ(goal_lines[3]["summary"]["terminal"], true);
}

TEST(SimulateCli, TextOutputHasATableAndForGridsAPicture) {
  const CliRun run = run_cli("simulate --env grid_tunnel --actions 1,1,2");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("start (25, 5), goal (10, 5)"));
  EXPECT_THAT(run.out, HasSubstr("distance"));
  // Row y = 6 (4th line from the top of 11) ends at (23,6); row y = 5 has G, the path and T.
  EXPECT_THAT(run.out, HasSubstr("..........G............**S.T......."));
  EXPECT_THAT(run.out, HasSubstr(".......................@..........."));
  const CliRun sailing = run_cli("simulate --env sailing --steps 2");
  ASSERT_EQ(sailing.exit_code, 0) << sailing.err;
  EXPECT_THAT(sailing.out, HasSubstr("heading"));
  EXPECT_THAT(sailing.out, HasSubstr("reef steps"));
}

TEST(SimulateCli, ConfigFromAFile) {
  const std::string path = ::testing::TempDir() + "simulate_cli_test_config.json";
  std::ofstream(path) << R"({"size": [12, 7], "start": [1, 1], "goal": [3, 1], "slip_prob": 0})";
  const CliRun run = run_cli("simulate --env grid_world --env-config " + path + " --actions 3,3 --json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::vector<json> lines = json_lines(run.out);
  ASSERT_EQ(lines.size(), 4U);
  EXPECT_EQ(lines[2]["x"], 3);
  EXPECT_EQ(lines[2]["terminal"], true);
}

void expect_user_error(const std::string& arguments, const std::string& message) {
  const CliRun run = run_cli(arguments);
  EXPECT_EQ(run.exit_code, 2) << arguments;
  EXPECT_EQ(run.out, "") << arguments;
  EXPECT_THAT(run.err, HasSubstr(message)) << arguments;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
}

TEST(SimulateCli, UserErrorsExitTwoWithNothingOnStdout) {
  expect_user_error("simulate --env sailng", "did you mean \"sailing\"");
  expect_user_error("simulate --env sailing --env-config '{\"wind_change_prob\": 2}'", "wind_change_prob = 2");
  expect_user_error("simulate --env sailing --env-config '{\"rudr\": \"broken\"}'", "did you mean \"rudder\"");
  expect_user_error("simulate --env sailing --env-config '{bad json'", "--env-config");
  expect_user_error("simulate --env sailing --env-config /no/such/file.json", "/no/such/file.json");
  expect_user_error("simulate --env sailing --actions 0,3 --json", "element 2 (3) is not an action of sailing; allowed: 0, 1, 2");
  expect_user_error("simulate --env sailing --env-config '{\"rudder\":\"symmetric\"}' --actions 2",
                    "allowed: -1, 0, 1");
  expect_user_error("simulate --env grid_world --actions 1,x", "--actions");
  expect_user_error("simulate --env sailing --steps 0", "--steps = 0");
  expect_user_error("simulate --env sailing --steps 2 --actions 0", "not both");
  expect_user_error("simulate --env sailing --seed -3", "--seed = -3");
  expect_user_error("simulate", "--env");
}

}  // namespace
}  // namespace aags
