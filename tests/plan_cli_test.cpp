// `aags plan` and `aags run` through the built binary (AAGS_CLI_PATH): the JSON shapes,
// agreement with the library (same seed scheme, same decision, same episode), flag overrides, and
// user errors (exit 2, one line on stderr naming the problem, nothing on stdout).
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "aags/experiment/episode_runner.hpp"
#include "aags/experiment/runner.hpp"
#include "aags/experiment/study.hpp"
#include "aags/planners/planner_registry.hpp"

#include "cli_runner.hpp"

namespace aags {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

using testing_cli::CliRun;
using testing_cli::json_lines;
using testing_cli::run_cli;

const std::string kGrid =
    "--env grid_world --env-config '{\"size\":7,\"start\":[1,3],\"goal\":[4,3],\"slip_prob\":0,\"goal_radius\":1,"
    "\"time_limit\":12}'";

TEST(PlanCli, JsonShapeForEveryPlanner) {
  for (const char* planner : {"aags", "gbop", "uct"}) {
    const CliRun run = run_cli("plan " + kGrid + " --planner " + planner + " --budget 300 --json");
    ASSERT_EQ(run.exit_code, 0) << planner << ": " << run.err;
    EXPECT_EQ(run.err, "");
    const std::vector<json> lines = json_lines(run.out);
    ASSERT_EQ(lines.size(), 1u);
    const json& d = lines[0];
    for (const char* key : {"action", "samples", "nodes", "trajectories", "seconds", "actions"}) {
      EXPECT_TRUE(d.contains(key)) << planner << " " << key;
    }
    EXPECT_LE(d.at("samples").get<int>(), 300);
    ASSERT_EQ(d.at("actions").size(), 5u);  // S, W, N, E, stay
    for (std::size_t a = 0; a < 5; ++a) {
      const json& entry = d.at("actions")[a];
      EXPECT_EQ(entry.at("action"), static_cast<int>(a));
      for (const char* key : {"lower", "upper", "value", "count"}) EXPECT_TRUE(entry.contains(key)) << key;
      EXPECT_LE(entry.at("lower").get<double>(), entry.at("upper").get<double>());
      if (std::string(planner) == "uct") {
        EXPECT_EQ(entry.at("lower"), entry.at("upper"));
        EXPECT_EQ(entry.at("value"), entry.at("upper"));
      }
    }
  }
}

TEST(PlanCli, JsonHasTheDiagnosticsObject) {
  // Every planner's decision carries "diagnostics" with the six keys of DecisionDiagnostics;
  // what a planner lacks is null (a number) or [] (a list).
  for (const char* planner : {"aags", "gbop", "uct"}) {
    const CliRun run = run_cli("plan " + kGrid + " --planner " + planner + " --budget 300 --json");
    ASSERT_EQ(run.exit_code, 0) << planner << ": " << run.err;
    const json d = json_lines(run.out).at(0);
    ASSERT_TRUE(d.contains("diagnostics")) << planner;
    const json& diag = d.at("diagnostics");
    std::vector<std::string> keys;
    for (const auto& [key, value] : diag.items()) keys.push_back(key);
    EXPECT_THAT(keys, ::testing::UnorderedElementsAre("root_counts", "max_depth", "vacuous_fraction", "known_edges",
                                                      "h_margin", "frame_mass_root"))
        << planner;
    ASSERT_EQ(diag.at("root_counts").size(), 5u);
    std::uint64_t root_samples = 0;
    for (std::size_t a = 0; a < 5; ++a) {
      EXPECT_EQ(diag.at("root_counts")[a], d.at("actions")[a].at("count"));
      root_samples += diag.at("root_counts")[a].get<std::uint64_t>();
    }
    EXPECT_GT(root_samples, 0u);
    EXPECT_GE(diag.at("max_depth").get<int>(), 1);
    EXPECT_TRUE(diag.at("known_edges").is_number_unsigned());
    const double margin = diag.at("h_margin").get<double>();
    EXPECT_GE(margin, 0.0);
    if (std::string(planner) == "uct") {
      EXPECT_TRUE(diag.at("vacuous_fraction").is_null());
      EXPECT_EQ(diag.at("frame_mass_root"), json::array());
    } else {
      const double vacuous = diag.at("vacuous_fraction").get<double>();
      EXPECT_GE(vacuous, 0.0);
      EXPECT_LE(vacuous, 1.0);
      EXPECT_LE(margin, 1.0);
      EXPECT_EQ(diag.at("frame_mass_root").size(), std::string(planner) == "aags" ? 5u : 0u);
    }
  }
}

TEST(PlanCli, AgreesWithTheLibrary) {
  // `plan --seed S`: episode 0 of `run --seed S`, i.e. trial 0 of a study with master seed S
  // and the planner's name as label (planner_options.hpp).
  const CliRun run = run_cli("plan --env sailing --seed 5 --planner uct --budget 200 --json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const json cli = json_lines(run.out).at(0);
  const experiment::TrialSeeds seeds = experiment::trial_seeds(5, 0, "uct");
  const AnyEnvironment env = make_env("sailing", {{"seed", seeds.trial}});
  const Decision d = plan_from_start(env, "uct", {{"budget", 200}, {"seed", seeds.planner}});
  EXPECT_EQ(cli.at("action"), d.action);
  EXPECT_EQ(cli.at("samples"), d.samples);
  EXPECT_EQ(cli.at("nodes"), d.nodes);
  EXPECT_EQ(cli.at("trajectories"), d.trajectories);
  for (std::size_t a = 0; a < d.actions.size(); ++a) {
    EXPECT_DOUBLE_EQ(cli.at("actions")[a].at("value").get<double>(), d.actions[a].value);
    EXPECT_EQ(cli.at("actions")[a].at("count"), d.actions[a].count);
  }
}

TEST(PlanCli, FlagsOverrideTheConfig) {
  const CliRun run = run_cli("plan " + kGrid + " --planner uct --planner-config '{\"budget\": 50, \"c\": 2}' "
                             "--budget 77 --json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(json_lines(run.out).at(0).at("samples"), 77);  // UCT spends its whole budget here
}

TEST(PlanCli, TextOutput) {
  const CliRun run = run_cli("plan " + kGrid + " --planner gbop --budget 100");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("gbop on grid_world"));
  EXPECT_THAT(run.out, HasSubstr("lower"));
  EXPECT_THAT(run.out, HasSubstr("<-"));
}

TEST(RunCli, OneJsonLinePerEpisode) {
  const CliRun run = run_cli("run " + kGrid + " --planner uct --planner-config '{\"c\": 5, \"rollout\": 5}' "
                             "--budget 300 --episodes 3 --seed 9 --json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err, "");  // stderr is not a terminal here: no progress line
  const std::vector<json> lines = json_lines(run.out);
  ASSERT_EQ(lines.size(), 3u);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const json& e = lines[i];
    EXPECT_EQ(e.at("episode"), i);
    // The study's seeds (study.hpp): trial i of master seed 9, entry label "uct".
    const experiment::TrialSeeds seeds = experiment::trial_seeds(9, static_cast<int>(i), "uct");
    EXPECT_EQ(e.at("seeds"), json({{"trial", seeds.trial}, {"env_steps", seeds.env_steps}, {"planner", seeds.planner}}));
    EXPECT_EQ(seeds.trial, derive_seed(9, {i}));
    EXPECT_EQ(e.at("planner"), "uct");
    EXPECT_EQ(e.at("planner_config").at("budget"), 300);
    EXPECT_EQ(e.at("planner_config").at("seed"), seeds.planner);
    for (const char* key : {"total_reward", "steps", "reef_steps", "initial_distance", "final_distance",
                            "min_distance", "first_step_at_goal", "terminal", "decisions"}) {
      EXPECT_TRUE(e.contains(key)) << key;
    }
    EXPECT_EQ(e.at("decisions"), e.at("steps"));
    EXPECT_LE(e.at("steps").get<int>(), 12);
    EXPECT_DOUBLE_EQ(e.at("initial_distance").get<double>(), 3.0);
    // The decision statistics in the schema of a study record.
    const json& seconds = e.at("decision_seconds");
    EXPECT_LE(seconds.at("median").get<double>(), seconds.at("max").get<double>());
    EXPECT_LE(e.at("samples").at("per_decision_max").get<int>(), 300);
    EXPECT_LE(e.at("samples").at("total").get<int>(), 300 * e.at("steps").get<int>());
  }
  // The same command gives the same episodes (timings aside).
  const std::vector<json> again = json_lines(
      run_cli("run " + kGrid + " --planner uct --planner-config '{\"c\": 5, \"rollout\": 5}' "
              "--budget 300 --episodes 3 --seed 9 --json")
          .out);
  ASSERT_EQ(again.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(again[i].at("total_reward"), lines[i].at("total_reward"));
    EXPECT_EQ(again[i].at("steps"), lines[i].at("steps"));
  }
}

// One seed scheme: episode i of `aags run --seed S --planner P` is trial i of a study with
// master seed S and an entry labelled P (its record, timing aside).
TEST(RunCli, EpisodesAreTheTrialsOfTheEquivalentStudy) {
  const CliRun run = run_cli("run --env sailing --env-config '{\"size\": 10, \"time_limit\": 20}' --planner gbop "
                             "--budget 60 --episodes 2 --seed 7 --json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::vector<json> lines = json_lines(run.out);
  ASSERT_EQ(lines.size(), 2u);
  const experiment::StudyConfig study = experiment::StudyConfig::from_json(
      {{"env", "sailing"}, {"env_config", {{"size", 10}, {"time_limit", 20}}}, {"trials", 2}, {"master_seed", 7},
       {"planners", {{{"label", "gbop"}, {"planner", "gbop"}, {"params", {{"budget", 60}}}}}}});
  for (int i = 0; i < 2; ++i) {
    const json record = experiment::run_job(study, i, 0, false, nullptr);
    const json& line = lines[static_cast<std::size_t>(i)];
    EXPECT_EQ(line.at("seeds"), record.at("seeds"));
    EXPECT_EQ(line.at("planner_config"), record.at("params"));
    for (const char* key : {"total_reward", "steps", "reef_steps", "initial_distance", "final_distance",
                            "min_distance", "first_step_at_goal", "terminal", "decisions", "samples"}) {
      EXPECT_EQ(line.at(key), record.at(key)) << key << " of episode " << i;
    }
  }
}

TEST(RunCli, TextOutput) {
  const CliRun run = run_cli("run " + kGrid + " --planner aags --alpha 0 --budget 200 --episodes 2");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  std::istringstream lines(run.out);
  int count = 0;
  for (std::string line; std::getline(lines, line); ++count) {
    EXPECT_THAT(line, HasSubstr("episode " + std::to_string(count + 1) + "/2"));
    EXPECT_THAT(line, HasSubstr("ms/decision"));
  }
  EXPECT_EQ(count, 2);
}

TEST(PlanCli, BadParametersExitTwo) {
  struct Case {
    std::string arguments;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"plan " + kGrid + " --planner aags --alpha 1.5", "alpha"},
      {"plan " + kGrid + " --planner aags --planner-config '{\"gamma\": 1}'", "gamma"},
      {"plan " + kGrid + " --planner aags --planner-config '{\"epsilon\": 0}'", "epsilon"},
      {"plan " + kGrid + " --planner aags --planner-config '{\"confidence\": 1}'", "confidence"},
      {"plan " + kGrid + " --planner aags --planner-config '{\"confidence_model\": \"magic\"}'", "magic"},
      {"plan " + kGrid + " --planner gbop --budget 0", "budget"},
      {"plan " + kGrid + " --planner uct --horizon 0", "horizon"},
      {"plan " + kGrid + " --planner uct --budget many", "--budget"},
      {"plan " + kGrid + " --planner uct --alpha 0.5", "alpha"},  // UCT has no attitude
      {"plan " + kGrid + " --planner uct --planner-config '{\"explore\": 1}'", "explore"},
      {"plan " + kGrid + " --planner mcts", "mcts"},
      {"plan --env moon --planner uct", "moon"},
      {"plan " + kGrid + " --planner uct --seed -1", "--seed"},
      {"run " + kGrid + " --planner uct --episodes 0", "--episodes"},
      {"run " + kGrid + " --planner aags --alpha -0.1", "alpha"},
  };
  for (const Case& c : cases) {
    const CliRun run = run_cli(c.arguments);
    EXPECT_EQ(run.exit_code, 2) << c.arguments;
    EXPECT_EQ(run.out, "") << c.arguments;
    EXPECT_THAT(run.err, HasSubstr(c.message)) << c.arguments;
  }
  // A missing required option is CLI11's to report, also with exit 2.
  EXPECT_EQ(run_cli("plan --env sailing").exit_code, 2);
}

}  // namespace
}  // namespace aags
