// Studies of mode "decisions" and the report's --reference / --pair-by end to end through
// the `aags` binary, on smoke-sized studies (docs/EXPERIMENTS.md "First decisions",
// "Studies over any key"), and the progress line's end on a terminal.
#include <fcntl.h>
#include <pty.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "aags/error.hpp"
#include "aags/experiment/runner.hpp"
#include "aags/experiment/study.hpp"
#include "cli_runner.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using testing::HasSubstr;

namespace {

using aags::testing_cli::read_file;

class DecisionsStudy : public aags::testing_cli::ScratchTest {
 protected:
  DecisionsStudy() : ScratchTest("aags_decisions_test_") {}
  aags::testing_cli::CliRun aags(const std::vector<std::string>& args) {
    return aags::testing_cli::run_cli_argv(args, [] {});
  }
  // configs/smoke.json as a study of first decisions over `trials` trials.
  json smoke_decisions(int trials) {
    json config = json::parse(read_file(std::string(AAGS_SOURCE_DIR) + "/configs/smoke.json"));
    config.erase("steps");
    config["mode"] = "decisions";
    config["trials"] = trials;
    return config;
  }

};

// The records without the wall times (the only fields that depend on the machine).
std::multiset<std::string> record_set(const fs::path& dir) {
  std::multiset<std::string> set;
  for (json record : aags::experiment::read_trials(dir)) {
    record.erase("decision_seconds");
    record["decision"].erase("seconds");
    set.insert(record.dump());
  }
  return set;
}

TEST(StudyMode, DecisionsResolvesStepsToOneAndRoundTrips) {
  const json input = {{"env", "sailing"},
                      {"env_config", {{"size", 8}}},
                      {"trials", 2},
                      {"master_seed", 1},
                      {"mode", "decisions"},
                      {"planners", {{{"planner", "uct"}}}}};
  const auto config = aags::experiment::StudyConfig::from_json(input);
  EXPECT_EQ(config.mode, aags::experiment::StudyMode::decisions);
  EXPECT_EQ(config.steps, 1);
  EXPECT_EQ(config.to_json()["mode"], "decisions");
  EXPECT_EQ(aags::experiment::StudyConfig::from_json(config.to_json()).to_json(), config.to_json());
  json one = input;
  one["steps"] = 1;
  EXPECT_EQ(aags::experiment::StudyConfig::from_json(one).steps, 1);
  // An episodes study's resolved config has no "mode" (its config.json is what it always was).
  json episodes = input;
  episodes.erase("mode");
  EXPECT_FALSE(aags::experiment::StudyConfig::from_json(episodes).to_json().contains("mode"));
  episodes["mode"] = "episodes";
  EXPECT_FALSE(aags::experiment::StudyConfig::from_json(episodes).to_json().contains("mode"));
}

TEST(StudyMode, ErrorsNameTheFieldTheValueAndWhatIsAllowed) {
  json input = {{"env", "sailing"}, {"trials", 2}, {"master_seed", 1}, {"planners", {{{"planner", "uct"}}}}};
  input["mode"] = "decision";
  try {
    aags::experiment::StudyConfig::from_json(input);
    FAIL();
  } catch (const aags::InvalidArgument& error) {
    EXPECT_THAT(error.what(), HasSubstr("mode = \"decision\" is invalid: expected \"episodes\""));
    EXPECT_THAT(error.what(), HasSubstr("or \"decisions\""));
  }
  input["mode"] = "decisions";
  input["steps"] = 100;
  try {
    aags::experiment::StudyConfig::from_json(input);
    FAIL();
  } catch (const aags::InvalidArgument& error) {
    EXPECT_THAT(error.what(), HasSubstr("steps = 100 is invalid: mode \"decisions\" makes one decision and one step per "
                                        "trial: omit \"steps\" or give 1"));
  }
}

TEST_F(DecisionsStudy, RecordsHoldTheFirstDecisionOfTheEpisode) {
  const fs::path config = write_config("decisions.json", smoke_decisions(12));
  const fs::path dir = scratch_ / "decisions";
  const auto run = aags({"experiment", config.string(), "--out", dir.string(), "--threads", "2", "--quiet"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(json::parse(run.out)["jobs"], 36);
  EXPECT_EQ(json::parse(read_file(dir / "config.json"))["mode"], "decisions");

  // The oracle: the same entries in whole episodes, whose traces' first actions are the
  // first decisions (same start state, same planner seed, a fresh planner).
  json episodes = json::parse(read_file(std::string(AAGS_SOURCE_DIR) + "/configs/smoke.json"));
  episodes["trials"] = 12;
  const fs::path whole = scratch_ / "episodes";
  ASSERT_EQ(aags({"experiment", write_config("episodes.json", episodes).string(), "--out", whole.string(),
                  "--record-episodes", "--quiet"})
                .exit_code,
            0);
  std::set<int> actions_seen;
  const auto records = aags::experiment::read_trials(dir);
  ASSERT_EQ(records.size(), 36u);
  for (const json& record : records) {
    EXPECT_EQ(record["steps"], 1);
    EXPECT_EQ(record["decisions"], 1);
    const json& decision = record.at("decision");
    EXPECT_EQ(decision["samples"], record["samples"]["total"]);
    EXPECT_LE(decision["samples"].get<int>(), 40);
    EXPECT_EQ(decision["diagnostics"]["root_counts"].size(), decision["actions"].size());
    const std::string name = "trial-" + std::to_string(record["trial"].get<int>()) + "_" +
                             aags::experiment::label_slug(record["label"]) + ".json";
    const json trace = json::parse(read_file(whole / "episodes" / name));
    EXPECT_EQ(decision["action"], trace["actions"][0]) << name;
    actions_seen.insert(decision["action"].get<int>());
  }
  EXPECT_GE(actions_seen.size(), 2u);  // a benchmark whose answers all agree would be no test

  // The same records with one thread, and from shards merged.
  const fs::path one = scratch_ / "one", s0 = scratch_ / "s0", s1 = scratch_ / "s1", merged = scratch_ / "merged";
  ASSERT_EQ(aags({"experiment", config.string(), "--out", one.string(), "--threads", "1", "--quiet"}).exit_code, 0);
  ASSERT_EQ(aags({"experiment", config.string(), "--out", s0.string(), "--shard", "0/2", "--quiet"}).exit_code, 0);
  ASSERT_EQ(aags({"experiment", config.string(), "--out", s1.string(), "--shard", "1/2", "--quiet"}).exit_code, 0);
  ASSERT_EQ(aags({"merge", merged.string(), s0.string(), s1.string()}).exit_code, 0);
  EXPECT_EQ(record_set(one), record_set(dir));
  EXPECT_EQ(record_set(merged), record_set(dir));
  EXPECT_EQ(read_file(merged / "config.json"), read_file(dir / "config.json"));
  // Resumed after a partial run: the rest only, the same records.
  const fs::path resumed = scratch_ / "resumed";
  ASSERT_EQ(aags({"experiment", config.string(), "--out", resumed.string(), "--shard", "0/2", "--quiet"}).exit_code, 0);
  const auto rest = aags({"experiment", config.string(), "--out", resumed.string(), "--resume", "--quiet"});
  ASSERT_EQ(rest.exit_code, 0) << rest.err;
  EXPECT_EQ(json::parse(rest.out)["skipped"], 18);
  EXPECT_EQ(record_set(resumed), record_set(dir));
  // An episodes study is not resumed as a decisions study.
  const auto mixed = aags({"experiment", write_config("episodes12.json", episodes).string(), "--out", dir.string(),
                           "--resume", "--quiet"});
  EXPECT_EQ(mixed.exit_code, 2);
  EXPECT_THAT(mixed.err, HasSubstr("differs"));
}

TEST_F(DecisionsStudy, ReportAgreementCountsTheRecords) {
  const fs::path config = write_config("decisions.json", smoke_decisions(30));
  const fs::path dir = scratch_ / "decisions";
  ASSERT_EQ(aags({"experiment", config.string(), "--out", dir.string(), "--quiet"}).exit_code, 0);
  const auto report = aags({"report", dir.string(), "--reference", "UCT", "--json", "--csv"});
  ASSERT_EQ(report.exit_code, 0) << report.err;
  const json summary = json::parse(report.out);
  EXPECT_EQ(summary["reference"], "UCT");

  // Counted here from trials.jsonl: label -> trial -> first action.
  std::map<std::string, std::map<int, int>> action;
  for (const json& record : aags::experiment::read_trials(dir)) {
    action[record["label"]][record["trial"]] = record["decision"]["action"];
  }
  ASSERT_EQ(summary["entries"].size(), 3u);
  for (const json& entry : summary["entries"]) {
    const auto& mine = action[entry["label"]];
    const auto& ref = action["UCT"];
    int agreed = 0;
    std::map<int, double> p_mine, p_ref;
    for (const auto& [trial, a] : mine) {
      agreed += a == ref.at(trial) ? 1 : 0;
      p_mine[a] += 1.0 / 30;
      p_ref[ref.at(trial)] += 1.0 / 30;
    }
    double chance = 0.0;
    for (const auto& [a, p] : p_mine) chance += p * (p_ref.count(a) ? p_ref.at(a) : 0.0);
    const json& agreement = entry.at("agreement");
    EXPECT_EQ(agreement["compared"], 30);
    EXPECT_EQ(agreement["agreed"], agreed) << entry["label"];
    EXPECT_DOUBLE_EQ(agreement["rate"]["mean"].get<double>(), agreed / 30.0);
    EXPECT_NEAR(agreement["chance"].get<double>(), chance, 1e-12);
    EXPECT_LE(agreement["rate"]["low"].get<double>(), agreed / 30.0);
    EXPECT_GE(agreement["rate"]["high"].get<double>(), agreed / 30.0);
  }
  EXPECT_EQ(summary["entries"][0]["agreement"]["agreed"], 30);  // the reference with itself
  const std::string csv = read_file(dir / "summary.csv");
  EXPECT_THAT(csv.substr(0, csv.find('\n')), testing::EndsWith(",agreement,agreement_low,agreement_high,chance,kappa"));

  // An unknown reference: exit 2, the value and the labels named, nothing on stdout.
  const auto bad = aags({"report", dir.string(), "--reference", "UTC"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_TRUE(bad.out.empty());
  EXPECT_THAT(bad.err, HasSubstr("--reference = UTC is invalid: expected the label of an entry: \"UCT\", \"AAGS "
                                 "alpha=0\", \"AAGS alpha=1\" (did you mean \"UCT\"?)"));
}

TEST_F(DecisionsStudy, PairByComparesEachBudgetWithTheBaselineAtThatBudget) {
  json config = json::parse(read_file(std::string(AAGS_SOURCE_DIR) + "/configs/smoke.json"));
  for (json& entry : config["planners"]) {
    entry["params"].erase("budget");
    entry["sweep"]["budget"] = {20, 60};
  }
  const fs::path dir = scratch_ / "budgets";
  ASSERT_EQ(aags({"experiment", write_config("budgets.json", config).string(), "--out", dir.string(), "--quiet"}).exit_code,
            0);
  const auto report = aags({"report", dir.string(), "--baseline", "UCT", "--pair-by", "budget", "--json"});
  ASSERT_EQ(report.exit_code, 0) << report.err;
  const json summary = json::parse(report.out);
  EXPECT_EQ(summary["pair_by"], "budget");
  // The paired differences computed here from trials.jsonl.
  std::map<std::string, std::map<int, double>> reward;
  for (const json& record : aags::experiment::read_trials(dir)) reward[record["label"]][record["trial"]] = record["total_reward"];
  std::vector<std::string> labels;
  for (const json& entry : summary["entries"]) {
    const std::string label = entry["label"];
    labels.push_back(label);
    const std::string budget = label.substr(label.rfind('=') + 1);
    const std::string baseline = "UCT budget=" + budget;
    EXPECT_EQ(entry["baseline"], baseline);
    double sum = 0.0;
    for (const auto& [trial, r] : reward[label]) sum += r - reward[baseline].at(trial);
    EXPECT_NEAR(entry["reward_difference"]["mean"].get<double>(), sum / 4.0, 1e-9) << label;
  }
  EXPECT_EQ(labels, (std::vector<std::string>{"UCT budget=20", "UCT budget=60", "AAGS alpha=0 budget=20",
                                              "AAGS alpha=0 budget=60", "AAGS alpha=1 budget=20", "AAGS alpha=1 budget=60"}));
  // AAGS alpha=0 at 60 is compared with UCT at 60, not at 20: the two differ.
  EXPECT_NE(reward["UCT budget=20"], reward["UCT budget=60"]);

  const auto bad = aags({"report", dir.string(), "--pair-by", "budgte"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("--pair-by = budgte is invalid: no entry has this key in its params"));
  EXPECT_THAT(bad.err, HasSubstr("(did you mean \"budget\"?)"));
}

// Runs `args` with stderr on a pseudo-terminal (the progress line's terminal form) and
// stdout in a file; returns what the terminal received. `in_child` runs before the exec.
template <class InChild>
std::string run_on_terminal(const std::vector<std::string>& args, const fs::path& out, InChild in_child, int* exit_code) {
  int master = -1, slave = -1;
  if (::openpty(&master, &slave, nullptr, nullptr, nullptr) != 0) return "openpty failed";
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644), 1);
    ::dup2(slave, 2);
    ::close(master);
    in_child();
    std::string program = AAGS_CLI_PATH;
    std::vector<std::string> copy = args;
    std::vector<char*> argv = {program.data()};
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(program.c_str(), argv.data());
    _exit(127);
  }
  ::close(slave);
  std::string text;
  char buffer[4096];
  for (ssize_t n; (n = ::read(master, buffer, sizeof buffer)) > 0;) text.append(buffer, static_cast<std::size_t>(n));
  ::close(master);  // read() ends with EIO once the child has closed the terminal
  int status = 0;
  ::waitpid(pid, &status, 0);
  *exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return text;
}

TEST_F(DecisionsStudy, TheProgressLineIsEndedBeforeAnythingElseIsPrinted) {
  json config = json::parse(read_file(std::string(AAGS_SOURCE_DIR) + "/configs/smoke.json"));
  const fs::path path = write_config("smoke.json", config);
  int code = -1;
  const std::string terminal = run_on_terminal({"experiment", path.string(), "--out", (scratch_ / "ok").string()},
                                               scratch_ / "out.txt", [] {}, &code);
  ASSERT_EQ(code, 0) << terminal;
  EXPECT_THAT(terminal, HasSubstr("12/12 jobs"));
  ASSERT_FALSE(terminal.empty());
  EXPECT_EQ(terminal.back(), '\n');  // the JSON summary on stdout starts a line of its own
  EXPECT_EQ(json::parse(read_file(scratch_ / "out.txt"))["run"], 12);

  // A run that fails after its progress line was shown (trials.jsonl over a file-size
  // limit; jobs of ~0.1 s, so the line is up after 0.2 s): the error starts a line.
  for (json& entry : config["planners"]) entry["params"]["budget"] = 8000;
  config["trials"] = 20;
  const fs::path slow = write_config("slow.json", config);
  const std::string failed = run_on_terminal(
      {"experiment", slow.string(), "--out", (scratch_ / "full").string(), "--threads", "1"}, scratch_ / "out2.txt",
      [] {
        ::signal(SIGXFSZ, SIG_IGN);
        rlimit cap{};
        ::getrlimit(RLIMIT_FSIZE, &cap);
        cap.rlim_cur = 8000;  // config.json fits, trials.jsonl fails after a few records
        ::setrlimit(RLIMIT_FSIZE, &cap);
      },
      &code);
  EXPECT_EQ(code, 2) << failed;
  const std::size_t error = failed.find("aags: error:");
  ASSERT_NE(error, std::string::npos) << failed;
  EXPECT_TRUE(error == 0 || failed[error - 1] == '\n') << failed;
  EXPECT_THAT(failed, HasSubstr("File too large"));
}

}  // namespace
