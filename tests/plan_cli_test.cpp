// `aags plan` and `aags run` through the built binary (AAGS_CLI_PATH): the JSON shapes,
// agreement with the library (same seed scheme, same decision, same episode), flag overrides, and
// user errors (exit 2, one line on stderr naming the problem, nothing on stdout).
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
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
  // Every planner's decision carries "diagnostics" with the seven keys of DecisionDiagnostics;
  // what a planner lacks is null (a number) or [] (a list).
  for (const char* planner : {"aags", "gbop", "uct"}) {
    const CliRun run = run_cli("plan " + kGrid + " --planner " + planner + " --budget 300 --json");
    ASSERT_EQ(run.exit_code, 0) << planner << ": " << run.err;
    const json d = json_lines(run.out).at(0);
    ASSERT_TRUE(d.contains("diagnostics")) << planner;
    const json& diag = d.at("diagnostics");
    std::vector<std::string> keys;
    for (const auto& [key, value] : diag.items()) keys.push_back(key);
    EXPECT_THAT(keys, ::testing::UnorderedElementsAre("root_counts", "max_depth", "vacuous_fraction", "interval_width",
                                                      "known_edges", "h_margin", "frame_mass_root"))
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

// ---- Decisions over time: traces with decisions, replay from a recorded state ---------

json read_json_file(const std::string& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return json::parse(text.str());
}

std::string temp_path(const std::string& name) { return ::testing::TempDir() + "plan_cli_" + name; }

// The decision minus its wall time (the one field a replay cannot reproduce).
json without_seconds(json decision) {
  decision.erase("seconds");
  return decision;
}

const std::string kSailing =
    "--env sailing --env-config '{\"size\": 12, \"shoal_width\": 3, \"time_limit\": 10}'";

// `aags run --trace F --trace-decisions`: every step's decision, to_json(Decision), beside
// the states, actions and rewards, and what a replay needs (env, configs, seeds).
TEST(RunCli, TraceRecordsEveryStepsDecision) {
  const std::string path = temp_path("run_trace.json");
  const CliRun run = run_cli("run " + kSailing + " --planner aags --alpha 0.5 --budget 60 --seed 3 --first-episode 2 "
                             "--trace " + path + " --trace-decisions --json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::vector<json> lines = json_lines(run.out);
  ASSERT_EQ(lines.size(), 1u);
  const json& line = lines[0];
  EXPECT_EQ(line.at("episode"), 2);  // --first-episode 2: episode 2's seeds
  const experiment::TrialSeeds seeds = experiment::trial_seeds(3, 2, "aags");
  EXPECT_EQ(line.at("seeds").at("planner"), seeds.planner);
  const json trace = read_json_file(path);
  EXPECT_EQ(trace.at("env"), "sailing");
  EXPECT_EQ(trace.at("env_config"), json({{"size", 12}, {"shoal_width", 3}, {"time_limit", 10}, {"seed", seeds.trial}}));
  EXPECT_EQ(trace.at("planner"), "aags");
  EXPECT_EQ(trace.at("planner_config"), line.at("planner_config"));
  EXPECT_EQ(trace.at("seeds"), line.at("seeds"));
  EXPECT_EQ(trace.at("episode"), 2);
  const int steps = line.at("steps").get<int>();
  ASSERT_EQ(steps, 10);
  ASSERT_EQ(trace.at("states").size(), 11u);
  ASSERT_EQ(trace.at("decisions").size(), 10u);
  std::uint64_t samples = 0;
  for (int t = 0; t < steps; ++t) {
    const json& d = trace.at("decisions").at(static_cast<std::size_t>(t));
    EXPECT_EQ(d.at("action"), trace.at("actions").at(static_cast<std::size_t>(t))) << t;
    samples += d.at("samples").get<std::uint64_t>();
    ASSERT_EQ(d.at("actions").size(), 3u);  // the broken rudder's three actions
    std::uint64_t count = 0;
    for (const json& a : d.at("actions")) {
      // H = α·Q⁻ + (1 - α)·Q⁺ with α = 0.5 (docs/ALGORITHMS.md, Hurwicz criterion).
      EXPECT_NEAR(a.at("value").get<double>(), 0.5 * (a.at("lower").get<double>() + a.at("upper").get<double>()),
                  1e-9 * (1.0 + std::abs(a.at("value").get<double>())));
      count += a.at("count").get<std::uint64_t>();
    }
    // Every trajectory leaves the root once, by a counted sample or a free empirical step.
    EXPECT_LE(count, d.at("trajectories").get<std::uint64_t>()) << t;
    EXPECT_GE(count, 1u) << t;
  }
  EXPECT_EQ(samples, line.at("samples").at("total").get<std::uint64_t>());
  // Without --trace-decisions the trace is the plain one.
  const CliRun plain = run_cli("run " + kSailing + " --planner aags --alpha 0.5 --budget 60 --seed 3 --first-episode 2 "
                               "--trace " + path + " --json");
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  const json plain_trace = read_json_file(path);
  EXPECT_FALSE(plain_trace.contains("decisions"));
  EXPECT_EQ(plain_trace.at("states"), trace.at("states"));
  EXPECT_EQ(plain_trace.at("actions"), trace.at("actions"));
}

// The replayed decision at a middle step of an AAGS sailing episode is the recorded one:
// the state comes back exactly (pose and the whole wind field) and decision T draws from
// derive_seed(seed, {T, ...}) (decision_rng.hpp).
TEST(PlanCli, ReplaysTheRecordedDecisionAtAMiddleStep) {
  const std::string trace_path = temp_path("replay_trace.json");
  const CliRun run = run_cli("run " + kSailing + " --planner aags --alpha 0.25 --budget 80 --seed 5 --first-episode 1 "
                             "--trace " + trace_path + " --trace-decisions");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const json trace = read_json_file(trace_path);
  const std::size_t t = 5;  // of 10 steps
  const json& recorded = trace.at("decisions").at(t);

  const std::string graph_path = temp_path("replay_graph.json");
  const CliRun replay =
      run_cli("plan --from-trace " + trace_path + " --step 5 --graph " + graph_path + " --json");
  ASSERT_EQ(replay.exit_code, 0) << replay.err;
  const json decision = json::parse(replay.out);
  EXPECT_EQ(without_seconds(decision), without_seconds(recorded));
  EXPECT_EQ(decision.at("action"), trace.at("actions").at(t));
  // The graph's root is state T.
  const json graph = read_json_file(graph_path);
  const json& state = trace.at("states").at(t);
  const json& root = graph.at("nodes").at(graph.at("root").get<std::size_t>());
  EXPECT_EQ(root.at("state"), json({{"x", state.at("x")}, {"y", state.at("y")}, {"heading", state.at("heading")}}));
  EXPECT_EQ(graph.at("decision").at("actions"), recorded.at("actions"));

  // The same decision from the full state given as environment config keys.
  json env_config = trace.at("env_config");
  env_config["start"] = {state.at("x"), state.at("y"), state.at("heading")};
  env_config["initial_wind"] = state.at("wind");
  const CliRun by_state = run_cli("plan --env sailing --env-config '" + env_config.dump() + "' --planner aags "
                                  "--planner-config '" + trace.at("planner_config").dump() + "' --decision-index 5 --json");
  ASSERT_EQ(by_state.exit_code, 0) << by_state.err;
  EXPECT_EQ(without_seconds(json::parse(by_state.out)), without_seconds(recorded));

  // --planner-config keys override the trace's config, the rest (α = 0.25) stays:
  // H = (1 - α)·Q⁻ + α·Q⁺ with the trace's α, and the budget is the new one.
  const CliRun bigger = run_cli("plan --from-trace " + trace_path + " --step 5 --planner-config '{\"budget\": 120}' --json");
  ASSERT_EQ(bigger.exit_code, 0) << bigger.err;
  const json what_if = json::parse(bigger.out);
  EXPECT_EQ(what_if.at("samples"), 120);
  for (const json& a : what_if.at("actions")) {
    EXPECT_NEAR(a.at("value").get<double>(), 0.75 * a.at("lower").get<double>() + 0.25 * a.at("upper").get<double>(),
                1e-9 * (1.0 + std::abs(a.at("value").get<double>())));
  }
  // As decision 0 of a fresh planner (another index) the search draws other numbers.
  const CliRun first = run_cli("plan --from-trace " + trace_path + " --step 5 --decision-index 0 --json");
  ASSERT_EQ(first.exit_code, 0) << first.err;
  EXPECT_NE(json::parse(first.out).at("actions"), recorded.at("actions"));
}

// A study's recorded episode replays the same way (UCT and AAGS entries of the smoke study).
TEST(PlanCli, ReplaysADecisionOfAStudysRecordedEpisode) {
  const std::string out = temp_path("study");
  std::filesystem::remove_all(out);  // a study of an earlier run of this test
  const CliRun study = run_cli("experiment " + std::string(AAGS_SOURCE_DIR) + "/configs/smoke.json --out " + out +
                               " --trials 2 --record-episodes --trace-decisions --quiet");
  ASSERT_EQ(study.exit_code, 0) << study.err;
  for (const std::string name : {"trial-1_UCT.json", "trial-1_AAGS_alpha_1.json"}) {
    const std::string path = out + "/episodes/" + name;
    const json trace = read_json_file(path);
    ASSERT_EQ(trace.at("decisions").size(), 6u) << name;
    const CliRun replay = run_cli("plan --from-trace " + path + " --step 3 --json");
    ASSERT_EQ(replay.exit_code, 0) << replay.err;
    EXPECT_EQ(without_seconds(json::parse(replay.out)), without_seconds(trace.at("decisions").at(3))) << name;
  }
  // The record's seeds reproduce its episode: `aags run` with the study's master seed, the
  // trial as --first-episode and the entry's label as --label (params without a seed).
  json record;
  std::ifstream trials(out + "/trials.jsonl");
  for (std::string line; std::getline(trials, line);) {
    const json r = json::parse(line);
    if (r.at("trial") == 1 && r.at("label") == "AAGS alpha=1") record = r;
  }
  ASSERT_TRUE(record.is_object());
  json params = record.at("params");
  params.erase("seed");
  const std::string episode_path = temp_path("study_episode.json");
  const CliRun rerun = run_cli("run --env sailing --env-config '{\"size\": 12, \"shoal_width\": 3, \"time_limit\": 6}' "
                               "--planner aags --planner-config '" + params.dump() + "' --seed 7 --first-episode 1 "
                               "--label 'AAGS alpha=1' --trace " + episode_path + " --trace-decisions --json");
  ASSERT_EQ(rerun.exit_code, 0) << rerun.err;
  const json line = json::parse(rerun.out);
  EXPECT_EQ(line.at("seeds"), record.at("seeds"));
  EXPECT_EQ(line.at("planner_config"), record.at("params"));
  for (const char* key : {"total_reward", "steps", "reef_steps", "min_distance", "samples"}) {
    EXPECT_EQ(line.at(key), record.at(key)) << key;
  }
  const json study_trace = read_json_file(out + "/episodes/trial-1_AAGS_alpha_1.json");
  const json run_trace = read_json_file(episode_path);
  EXPECT_EQ(run_trace.at("states"), study_trace.at("states"));
  for (std::size_t t = 0; t < 6; ++t) {
    EXPECT_EQ(without_seconds(run_trace.at("decisions").at(t)), without_seconds(study_trace.at("decisions").at(t))) << t;
  }
  // Without --record-episodes, --trace-decisions is refused.
  const CliRun bad = run_cli("experiment " + std::string(AAGS_SOURCE_DIR) + "/configs/smoke.json --out " + out +
                             "-x --trace-decisions --quiet");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("--trace-decisions = set is invalid: needs --record-episodes"));
}

// Grid worlds: the trace's state is the cell; UCT's replay equals its recorded decision.
TEST(PlanCli, ReplaysAGridWorldDecision) {
  const std::string path = temp_path("grid_trace.json");
  const CliRun run = run_cli("run --env grid_world --env-config '{\"size\": 9, \"slip_prob\": 0.2, \"time_limit\": 8}' "
                             "--planner uct --budget 100 --seed 2 --trace " + path + " --trace-decisions");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const json trace = read_json_file(path);
  ASSERT_GE(trace.at("decisions").size(), 5u);
  const CliRun replay = run_cli("plan --from-trace " + path + " --step 4 --json");
  ASSERT_EQ(replay.exit_code, 0) << replay.err;
  EXPECT_EQ(without_seconds(json::parse(replay.out)), without_seconds(trace.at("decisions").at(4)));
}

TEST(PlanCli, FromTraceErrors) {
  const std::string path = temp_path("errors_trace.json");
  ASSERT_EQ(run_cli("run " + kSailing + " --planner gbop --budget 20 --trace " + path).exit_code, 0);
  json trace = read_json_file(path);
  auto write = [](const std::string& file, const json& value) { std::ofstream(file) << value.dump(); };
  const std::string no_states = temp_path("no_states.json");
  json copy = trace;
  copy.erase("states");
  write(no_states, copy);
  const std::string no_wind = temp_path("no_wind.json");
  copy = trace;
  copy["states"][2].erase("wind");
  write(no_wind, copy);
  const std::string bad_wind = temp_path("bad_wind.json");
  copy = trace;
  copy["states"][2]["wind"] = "0123";
  write(bad_wind, copy);
  struct Case {
    std::string arguments;
    std::vector<std::string> messages;
  };
  const std::vector<Case> cases = {
      {"plan --from-trace " + path + "-missing --step 1", {"--from-trace = " + path + "-missing", "cannot read"}},
      {"plan --from-trace " + path + " --step 11", {"--step = 11 is invalid", "0..10 (the trace holds states 0..10)"}},
      {"plan --from-trace " + path + " --step -1", {"--step = -1 is invalid", "0..10"}},
      {"plan --from-trace " + path, {"--step = (missing) is invalid", "0..10"}},
      {"plan --from-trace " + no_states + " --step 1", {"--from-trace = " + no_states, "holds no \"states\"",
                                                        "aags run --trace"}},
      {"plan --from-trace " + no_wind + " --step 2", {"states[2] has no \"wind\"", "whole sailing state"}},
      {"plan --from-trace " + bad_wind + " --step 2", {"--from-trace " + bad_wind + " --step 2 (the trace's env_config, --env-config and state 2): sailing env-config: "
        "initial_wind = a string of 4 digits", "144 digits"}},
      {"plan --from-trace " + path + " --step 1 --env grid_world", {"--env = grid_world is invalid",
                                                                    "is an episode of \"sailing\""}},
      {"plan --from-trace " + path + " --step 1 --seed 4", {"--seed = 4 is invalid", "cannot be combined with --from-trace"}},
      {"plan --from-trace " + path + " --step 1 --decision-index x", {"--decision-index = x is invalid"}},
      {"plan " + kGrid + " --planner uct --step 1", {"--step = 1 is invalid", "needs --from-trace"}},
      {"plan --planner uct", {"--env = (missing) is invalid", "required"}},
      {"run " + kGrid + " --planner uct --episodes 2 --trace " + path, {"--trace", "--episodes 1"}},
      {"run " + kGrid + " --planner uct --trace-decisions", {"--trace-decisions", "needs --trace FILE"}},
      {"run " + kGrid + " --planner uct --first-episode -3", {"--first-episode = -3", "whole number"}},
  };
  for (const Case& c : cases) {
    const CliRun bad = run_cli(c.arguments);
    EXPECT_EQ(bad.exit_code, 2) << c.arguments;
    EXPECT_EQ(bad.out, "") << c.arguments;
    for (const std::string& m : c.messages) EXPECT_THAT(bad.err, HasSubstr(m)) << c.arguments;
  }
  // A trace of a grid world has no wind to lose: its replay needs only x, y.
  copy = trace;
  copy["env"] = "grid_tunnel";
  copy.erase("env_config");
  copy["states"][1] = {{"x", 20}, {"y", 5}};
  copy["goal"] = {10, 5};
  const std::string tunnel = temp_path("tunnel.json");
  write(tunnel, copy);
  const CliRun ok = run_cli("plan --from-trace " + tunnel + " --step 1 --planner uct --budget 10 --json");
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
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
