// The experiment runner end to end through the `aags` binary: smoke study,
// thread-count invariance, repeated SIGKILL + resume (docs/EXPERIMENTS.md "Nothing lost"), the directory
// lock, shards + merge, config validation.
#include <fcntl.h>
#include <sys/file.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "aags/error.hpp"
#include "aags/experiment/runner.hpp"
#include "aags/experiment/study.hpp"
#include "aags/rng.hpp"
#include "cli_runner.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using testing::AllOf;
using testing::HasSubstr;
using testing::StartsWith;

namespace {

struct Result {
  int exit_code = -1;
  std::string out;
  std::string err;
};

using aags::testing_cli::read_file;

// Runs the aags binary with `args` (no shell), capturing stdout and stderr.
Result run_cli(const std::vector<std::string>& args, const fs::path& scratch) {
  const fs::path out_path = scratch / "stdout.txt", err_path = scratch / "stderr.txt";
  const pid_t pid = aags::testing_cli::spawn_cli(args, out_path.string(), err_path.string());
  int status = 0;
  ::waitpid(pid, &status, 0);
  Result result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = read_file(out_path);
  result.err = read_file(err_path);
  return result;
}

// The records of a study directory with the wall-time statistics removed (the only
// fields that depend on the machine), as a sorted set of JSON texts.
std::multiset<std::string> record_set(const fs::path& dir) {
  std::multiset<std::string> set;
  std::istringstream lines(read_file(dir / "trials.jsonl"));
  for (std::string line; std::getline(lines, line);) {
    json record = json::parse(line);
    record.erase("decision_seconds");
    set.insert(record.dump());
  }
  return set;
}

class ExperimentTest : public aags::testing_cli::ScratchTest {
 protected:
  ExperimentTest() : ScratchTest("aags_experiment_test_") {}
  Result aags(const std::vector<std::string>& args) { return run_cli(args, scratch_); }

  const std::string smoke_ = std::string(AAGS_SOURCE_DIR) + "/configs/smoke.json";
};

TEST_F(ExperimentTest, SmokeStudyWritesOneCompleteRecordPerTrialAndEntry) {
  const fs::path dir = scratch_ / "smoke";
  const Result r = aags({"experiment", smoke_, "--out", dir.string(), "--threads", "2", "--record-episodes"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("12/12 jobs"));  // final progress line
  const json summary = json::parse(r.out);
  EXPECT_EQ(summary["jobs"], 12);
  EXPECT_EQ(summary["run"], 12);

  const json config = json::parse(read_file(dir / "config.json"));
  ASSERT_EQ(config["planners"].size(), 3u);  // UCT + the alpha sweep {0, 1}
  EXPECT_EQ(config["planners"][1]["label"], "AAGS alpha=0");
  EXPECT_EQ(config["planners"][2]["params"]["alpha"], 1);

  const auto records = aags::experiment::read_trials(dir);
  ASSERT_EQ(records.size(), 12u);
  std::set<std::pair<int, std::string>> keys;
  std::map<int, json> start_of_trial;
  for (const json& record : records) {
    keys.insert({record["trial"].get<int>(), record["label"].get<std::string>()});
    EXPECT_EQ(record["steps"], 6);
    EXPECT_EQ(record["decisions"], 6);
    EXPECT_LE(record["samples"]["per_decision_max"].get<int>(), 40);  // the budget of every entry
    EXPECT_GT(record["samples"]["total"].get<int>(), 0);
    EXPECT_GE(record["decision_seconds"]["max"].get<double>(), record["decision_seconds"]["median"].get<double>());
    const int trial = record["trial"];
    // Seeds follow the documented derivation (study.hpp).
    EXPECT_EQ(record["seeds"]["trial"].get<std::uint64_t>(), aags::derive_seed(7, {static_cast<std::uint64_t>(trial)}));
    EXPECT_EQ(record["params"]["seed"], record["seeds"]["planner"]);
    // Paired design: every entry of a trial meets the same start and goal.
    const json problem = {record["start"], record["goal"], record["initial_distance"]};
    if (!start_of_trial.count(trial)) start_of_trial[trial] = problem;
    EXPECT_EQ(start_of_trial[trial], problem) << "trial " << trial;
    const auto& start = record["start"];
    const auto& goal = record["goal"];
    EXPECT_DOUBLE_EQ(record["initial_distance"].get<double>(),
                     std::hypot(start[0].get<double>() - goal[0].get<double>(), start[1].get<double>() - goal[1].get<double>()));
    // Per-step trace of the episode.
    const std::string name = "trial-" + std::to_string(trial) + "_" + aags::experiment::label_slug(record["label"]) + ".json";
    const json trace = json::parse(read_file(dir / "episodes" / name));
    ASSERT_EQ(trace["states"].size(), 7u);
    EXPECT_EQ(trace["states"][0]["x"], start[0]);
    EXPECT_EQ(trace["states"][0]["wind"].get<std::string>().size(), 144u);  // 12 x 12 cells
    double total = 0.0;
    for (const json& reward : trace["rewards"]) total += reward.get<double>();
    EXPECT_NEAR(total, record["total_reward"].get<double>(), 1e-9);
  }
  EXPECT_EQ(keys.size(), 12u);
  EXPECT_EQ(start_of_trial.size(), 4u);
  // Different trials draw different problems.
  EXPECT_NE(start_of_trial[0], start_of_trial[1]);

  // Running again into the same directory without --resume is refused.
  const Result again = aags({"experiment", smoke_, "--out", dir.string()});
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_THAT(again.err, HasSubstr("--resume"));
}

TEST_F(ExperimentTest, RecordsDoNotDependOnTheThreadCount) {
  const fs::path one = scratch_ / "one", two = scratch_ / "two";
  ASSERT_EQ(aags({"experiment", smoke_, "--out", one.string(), "--threads", "1", "--quiet"}).exit_code, 0);
  ASSERT_EQ(aags({"experiment", smoke_, "--out", two.string(), "--threads", "2", "--quiet"}).exit_code, 0);
  const auto a = record_set(one), b = record_set(two);
  EXPECT_EQ(a.size(), 12u);
  EXPECT_EQ(a, b);
}

// Starts `aags experiment ...` in the background (stdout and stderr to /dev/null).
pid_t start_cli(const std::vector<std::string>& args) { return aags::testing_cli::spawn_cli(args, "/dev/null", "/dev/null"); }

// Checks what a killed run left in trials.jsonl: complete lines that parse as records, no
// (trial, label) twice, at most one partial line and only at the end. Returns the number
// of complete records.
std::size_t check_killed_records(const fs::path& dir) {
  const std::string text = read_file(dir / "trials.jsonl");
  std::set<std::pair<int, std::string>> keys;
  std::size_t begin = 0, complete = 0;
  while (begin < text.size()) {
    const std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) break;  // the partial last line of a job in flight
    const json record = json::parse(text.substr(begin, end - begin));
    EXPECT_TRUE(keys.insert({record.at("trial").get<int>(), record.at("label").get<std::string>()}).second)
        << "duplicate record " << record.dump();
    ++complete;
    begin = end + 1;
  }
  return complete;
}

// Nothing lost (docs/EXPERIMENTS.md): a study killed with SIGKILL at random moments, again and again,
// and resumed each time ends with exactly the records of an uninterrupted run.
TEST_F(ExperimentTest, RunKilledAtRandomMomentsAndResumedEqualsAnUninterruptedRun) {
  // 20 trials x 3 entries of 40 steps: long enough for kills to land mid-run.
  json config = json::parse(read_file(smoke_));
  config["trials"] = 20;
  config["steps"] = 40;
  for (json& entry : config["planners"]) entry["params"]["budget"] = 150;
  const fs::path path = write_config("kill.json", config);
  const fs::path whole = scratch_ / "whole", killed = scratch_ / "killed";
  const auto started = std::chrono::steady_clock::now();
  ASSERT_EQ(aags({"experiment", path.string(), "--out", whole.string(), "--threads", "2", "--quiet"}).exit_code, 0);
  const double whole_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  ASSERT_EQ(record_set(whole).size(), 60u);

  // Kill moments: uniform in [0, 0.2] of an uninterrupted run's wall time (fixed seed), so
  // each run gets through at most ~20% of the jobs and at least five kills land mid-run.
  aags::Rng rng(20231214);
  int kills = 0, cycles = 0;
  std::size_t records = 0;
  bool finished = false;
  while (!finished && cycles < 60) {
    ++cycles;
    const pid_t pid = start_cli({"experiment", path.string(), "--out", killed.string(), "--threads", "2", "--resume"});
    std::this_thread::sleep_for(std::chrono::duration<double>(0.2 * whole_seconds * rng.uniform()));
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    if (WIFSIGNALED(status)) {
      ++kills;
    } else {
      ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "cycle " << cycles;
      finished = true;
    }
    if (!fs::exists(killed / "trials.jsonl")) continue;  // killed before its first write
    const std::size_t now = check_killed_records(killed);
    EXPECT_GE(now, records) << "records were lost in cycle " << cycles;
    records = now;
    // A crash in the middle of a write leaves a partial last line: simulate one.
    if (kills == 1 && !finished) {
      std::ofstream(killed / "trials.jsonl", std::ios::app) << R"({"label": "UCT", "trial": 9, "total_rew)";
    }
  }
  EXPECT_GE(kills, 5) << "too few kills landed mid-run (" << cycles << " cycles)";
  std::cerr << kills << " kills in " << cycles << " cycles, " << records << " of 60 records before the last resume\n";

  const Result resumed = aags({"experiment", path.string(), "--out", killed.string(), "--threads", "2", "--resume"});
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  if (finished) {  // the last cycle had finished the study
    EXPECT_EQ(json::parse(resumed.out)["run"], 0);
  }
  const std::string text = read_file(killed / "trials.jsonl");
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 60);
  EXPECT_EQ(check_killed_records(killed), 60u);
  EXPECT_EQ(record_set(killed), record_set(whole));

  // Resuming with a different config is refused.
  config["master_seed"] = 8;
  const fs::path other = write_config("other.json", config);
  const Result refused = aags({"experiment", other.string(), "--out", killed.string(), "--resume"});
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_THAT(refused.err, HasSubstr("differs"));
  EXPECT_TRUE(refused.out.empty());
}

// A second run into a directory that a run is writing would append the same jobs twice:
// it is refused while the first holds the directory's lock.
TEST_F(ExperimentTest, ASecondRunIntoABusyDirectoryIsRefused) {
  const fs::path dir = scratch_ / "busy";
  fs::create_directories(dir);
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);  // what a running `aags experiment` holds
  const Result r = aags({"experiment", smoke_, "--out", dir.string(), "--resume", "--quiet"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("another aags experiment is running in this directory"));
  EXPECT_FALSE(fs::exists(dir / "config.json"));
  ::close(fd);
  EXPECT_EQ(aags({"experiment", smoke_, "--out", dir.string(), "--resume", "--quiet"}).exit_code, 0);
}

// A record is a function of its config only while the build's defaults stay the same: records
// written by a build with other defaults (here: a key that build did not have, and a default
// changed) are refused on resume, naming the record and the key, and nothing is written.
TEST_F(ExperimentTest, ResumeRefusesRecordsWrittenWithOtherResolvedParams) {
  const fs::path dir = scratch_ / "older";
  ASSERT_EQ(aags({"experiment", smoke_, "--out", dir.string(), "--trials", "2", "--quiet"}).exit_code, 0);
  std::vector<json> records;
  {
    std::ifstream in(dir / "trials.jsonl");
    for (std::string line; std::getline(in, line);) records.push_back(json::parse(line));
  }
  ASSERT_EQ(records.size(), 6u);
  const auto rewrite = [&](const std::vector<json>& lines) {
    std::ofstream out(dir / "trials.jsonl", std::ios::trunc);
    for (const json& r : lines) out << r.dump() << "\n";
  };
  const auto written = [&] {
    std::ifstream in(dir / "trials.jsonl");
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  // The same records resume (nothing to run).
  Result r = aags({"experiment", smoke_, "--out", dir.string(), "--trials", "2", "--resume", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("\"run\":0"));

  std::vector<json> older = records;
  json* aags_record = nullptr;
  for (json& record : older) {
    if (record.at("planner") == "aags" && record.at("trial") == 1) aags_record = &record;
  }
  ASSERT_NE(aags_record, nullptr);
  const std::string label = aags_record->at("label");
  aags_record->at("params").erase("frame_value");  // a key that build did not have
  rewrite(older);
  const std::string before = written();
  r = aags({"experiment", smoke_, "--out", dir.string(), "--trials", "2", "--resume", "--quiet"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, AllOf(HasSubstr("--resume = " + dir.string() + " is invalid"),
                           HasSubstr("the record of trial 1, label \"" + label + "\""),
                           HasSubstr("frame_value: record (absent), this build \"states\""),
                           HasSubstr("run into another directory")));
  EXPECT_EQ(written(), before);

  aags_record->at("params")["frame_value"] = "range";  // a default changed
  rewrite(older);
  r = aags({"experiment", smoke_, "--out", dir.string(), "--trials", "2", "--resume", "--quiet"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("frame_value: record \"range\", this build \"states\""));
}

TEST_F(ExperimentTest, ShardsMergedEqualTheWholeStudy) {
  const fs::path whole = scratch_ / "whole", s0 = scratch_ / "s0", s1 = scratch_ / "s1", s2 = scratch_ / "s2";
  const fs::path merged = scratch_ / "merged";
  ASSERT_EQ(aags({"experiment", smoke_, "--out", whole.string(), "--quiet"}).exit_code, 0);
  ASSERT_EQ(aags({"experiment", smoke_, "--out", s0.string(), "--shard", "0/3", "--quiet"}).exit_code, 0);
  ASSERT_EQ(aags({"experiment", smoke_, "--out", s1.string(), "--shard", "1/3", "--quiet"}).exit_code, 0);
  ASSERT_EQ(aags({"experiment", smoke_, "--out", s2.string(), "--shard", "2/3", "--quiet"}).exit_code, 0);
  // Shard 0 of 3 over trials 0..3 holds trials 0 and 3.
  std::set<int> trials;
  for (const json& record : aags::experiment::read_trials(s0)) trials.insert(record["trial"].get<int>());
  EXPECT_EQ(trials, (std::set<int>{0, 3}));

  const Result r = aags({"merge", merged.string(), s0.string(), s1.string(), s2.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["records"], 12);
  EXPECT_EQ(record_set(merged), record_set(whole));
  EXPECT_EQ(read_file(merged / "config.json"), read_file(whole / "config.json"));

  // The same shard twice: duplicate records.
  const Result twice = aags({"merge", (scratch_ / "twice").string(), s0.string(), s0.string()});
  EXPECT_EQ(twice.exit_code, 2);
  EXPECT_THAT(twice.err, HasSubstr("twice"));
  // A directory of another study.
  json config = json::parse(read_file(smoke_));
  config["master_seed"] = 99;
  const fs::path other = scratch_ / "other";
  ASSERT_EQ(aags({"experiment", write_config("o.json", config).string(), "--out", other.string(), "--shard", "1/3",
                  "--quiet"})
                .exit_code,
            0);
  const Result mixed = aags({"merge", (scratch_ / "mixed").string(), s0.string(), other.string()});
  EXPECT_EQ(mixed.exit_code, 2);
  EXPECT_THAT(mixed.err, HasSubstr("differs"));
  // A shard of the same config run by a build with another default (frame_value): refused,
  // naming the record, the key and both shards; nothing is written.
  const fs::path older = scratch_ / "s1-older";
  fs::create_directories(older);
  fs::copy_file(s1 / "config.json", older / "config.json");
  json first_changed;  // the first record the merge meets in that shard (records are in finishing order)
  {
    std::ofstream out(older / "trials.jsonl");
    for (json record : aags::experiment::read_trials(s1)) {
      if (record["planner"] == "aags") {
        record["params"]["frame_value"] = "range";
        if (first_changed.is_null()) first_changed = record;
      }
      out << record.dump() << "\n";
    }
  }
  ASSERT_FALSE(first_changed.is_null());
  const Result builds = aags({"merge", (scratch_ / "builds").string(), s0.string(), older.string(), s2.string()});
  EXPECT_EQ(builds.exit_code, 2);
  EXPECT_THAT(builds.err, AllOf(HasSubstr(older.string() + " is invalid: the record of trial " +
                                          std::to_string(first_changed["trial"].get<int>()) + ", label \"" +
                                          first_changed["label"].get<std::string>() + "\""),
                                HasSubstr("other than those of the same entry in " + s0.string()),
                                HasSubstr("frame_value: here \"range\", there \"states\""),
                                HasSubstr("shards run by builds with other defaults")));
  EXPECT_FALSE(fs::exists(scratch_ / "builds" / "config.json"));
}

TEST_F(ExperimentTest, ConfigErrorsExitTwoWithAMessageNamingTheField) {
  const json base = json::parse(read_file(smoke_));
  struct Case {
    std::string what;
    json config;
    std::vector<std::string> message;
  };
  std::vector<Case> cases;
  {
    json c = base;
    c["trails"] = c["trials"];
    c.erase("trials");
    cases.push_back({"misspelt key", c, {"trails", "did you mean \"trials\""}});
  }
  {
    json c = base;
    c["trials"] = "4";
    cases.push_back({"wrong type", c, {"trials", "\"4\"", "integer"}});
  }
  {
    json c = base;
    c["trials"] = 0;
    cases.push_back({"bad value", c, {"trials", "0"}});
  }
  {
    json c = base;
    c["planners"][1]["sweep"]["alpha"] = {0, 1.5};
    cases.push_back({"planner parameter out of range", c, {"planners[1]", "alpha", "1.5"}});
  }
  {
    json c = base;
    c["planners"][0]["planner"] = "uctt";
    cases.push_back({"unknown planner", c, {"planners[0].planner", "uctt", "aags"}});
  }
  {
    json c = base;
    c["planners"][0]["params"]["rolout"] = 5;
    cases.push_back({"unknown planner key", c, {"rolout"}});
  }
  {
    json c = base;
    c["env_config"]["seed"] = 3;
    cases.push_back({"env seed given", c, {"env_config.seed", "derived"}});
  }
  {
    json c = base;
    c["env_config"]["size"] = -3;
    cases.push_back({"bad env config", c, {"size", "-3"}});
  }
  {
    json c = base;
    c["planners"].push_back(c["planners"][0]);
    cases.push_back({"duplicate label", c, {"label", "UCT", "distinct"}});
  }
  for (const Case& c : cases) {
    const Result r = aags({"experiment", write_config("bad.json", c.config).string(), "--out", (scratch_ / "bad").string()});
    EXPECT_EQ(r.exit_code, 2) << c.what << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << c.what;
    for (const std::string& part : c.message) EXPECT_THAT(r.err, HasSubstr(part)) << c.what;
    EXPECT_FALSE(fs::exists(scratch_ / "bad" / "config.json")) << c.what;
  }
  const Result shard = aags({"experiment", smoke_, "--out", (scratch_ / "x").string(), "--shard", "3/3"});
  EXPECT_EQ(shard.exit_code, 2);
  EXPECT_THAT(shard.err, HasSubstr("--shard"));
}

// The library names its own inputs (the RunOptions members, as Python's keywords), never the
// command line's flags; the command line passes its flags (tested in cli_validation_test).
TEST_F(ExperimentTest, LibraryMessagesNameTheRunOptionsFields) {
  const ::aags::experiment::StudyConfig config = ::aags::experiment::StudyConfig::from_json(json::parse(std::ifstream(smoke_)));
  const auto message_of = [&](const ::aags::experiment::RunOptions& options) -> std::string {
    try {
      ::aags::experiment::run_study(config, options);
    } catch (const ::aags::InvalidArgument& error) {
      return error.what();
    }
    return "(no error)";
  };
  ::aags::experiment::RunOptions options;
  options.progress = false;
  options.out_dir = scratch_ / "study";
  options.threads = 5000;
  EXPECT_THAT(message_of(options), StartsWith("threads = 5000 is invalid"));
  options.threads = 1;
  options.shard_index = 3, options.shard_count = 3;
  EXPECT_THAT(message_of(options), StartsWith("shard = 3/3 is invalid"));
  EXPECT_THAT([] {
    try {
      ::aags::experiment::parse_shard("1/0");
    } catch (const ::aags::InvalidArgument& error) {
      return std::string(error.what());
    }
    return std::string();
  }(), StartsWith("shard = 1/0 is invalid"));
  options.shard_index = 0, options.shard_count = 1;
  options.out_dir = "";
  EXPECT_THAT(message_of(options), StartsWith("out_dir = \"\" is invalid"));
  options.out_dir = scratch_ / "study";
  ASSERT_EQ(message_of(options), "(no error)");
  EXPECT_THAT(message_of(options), AllOf(StartsWith("out_dir = " + options.out_dir.string() + " is invalid"),
                                         HasSubstr("use resume or another directory")));
  ::aags::experiment::StudyConfig other = config;
  other.master_seed += 1;
  options.resume = true;
  try {
    ::aags::experiment::run_study(other, options);
    ADD_FAILURE() << "resumed another study";
  } catch (const ::aags::InvalidArgument& error) {
    EXPECT_THAT(error.what(), StartsWith("resume = " + options.out_dir.string() + " is invalid"));
  }
  // A front end's names replace the library's in every message.
  options.resume = false;
  options.names = {.out_dir = "--out", .resume = "--resume", .shard = "--shard", .threads = "--threads"};
  EXPECT_THAT(message_of(options), AllOf(StartsWith("--out = "), HasSubstr("use --resume or another directory")));
}

// An output that cannot be written is an IoError (Python: OSError), not an InvalidArgument:
// a file-size limit (RLIMIT_FSIZE, as in cli_validation_test) stands in for a full disk, in
// a child process so the limit does not reach this one.
TEST_F(ExperimentTest, ARecordThatCannotBeWrittenIsAnIoError) {
  const ::aags::experiment::StudyConfig config = ::aags::experiment::StudyConfig::from_json(json::parse(std::ifstream(smoke_)));
  const fs::path dir = scratch_ / "limited";
  const fs::path report = scratch_ / "report.txt";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::string outcome = "no error";
    {
      std::ofstream(report) << "";  // created before the limit
      signal(SIGXFSZ, SIG_IGN);
      rlimit cap{};
      getrlimit(RLIMIT_FSIZE, &cap);
      cap.rlim_cur = 2000;  // config.json and two records fit
      setrlimit(RLIMIT_FSIZE, &cap);
      ::aags::experiment::RunOptions options;
      options.out_dir = dir;
      options.threads = 1;
      options.progress = false;
      try {
        ::aags::experiment::run_study(config, options);
      } catch (const ::aags::IoError& error) {
        outcome = std::string("IoError: ") + error.what();
      } catch (const std::exception& error) {
        outcome = std::string("other: ") + error.what();
      }
      std::ofstream(report) << outcome.substr(0, 1000);  // below the limit
    }
    _exit(0);
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  std::ifstream in(report);
  const std::string outcome((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_THAT(outcome, StartsWith("IoError: out_dir = " + dir.string() + " is invalid: cannot append to " +
                                  (dir / "trials.jsonl").string() + ": File too large"));
}

TEST(StudyConfig, SweepsExpandToLabelledEntriesAndRoundTrip) {
  const json input = {
      {"env", "grid_tunnel"},
      {"trials", 2},
      {"master_seed", 1},
      {"planners",
       {{{"label", "A a={alpha} D={horizon}"}, {"planner", "aags"}, {"sweep", {{"alpha", {0, 0.5}}, {"horizon", {10, 100}}}}},
        {{"label", "U"}, {"planner", "uct"}, {"sweep", {{"c", {1, 2}}}}},
        {{"label", "M {confidence_model}"}, {"planner", "aags"}, {"sweep", {{"confidence_model", {"paper"}}}}}}}};
  const auto config = aags::experiment::StudyConfig::from_json(input);
  std::vector<std::string> labels;
  for (const auto& entry : config.entries) labels.push_back(entry.label);
  EXPECT_EQ(labels, (std::vector<std::string>{"A a=0 D=10", "A a=0 D=100", "A a=0.5 D=10", "A a=0.5 D=100", "U c=1",
                                              "U c=2", "M paper"}));
  EXPECT_EQ(config.entries[2].params["alpha"], 0.5);
  EXPECT_EQ(config.entries[2].params["horizon"], 10);
  EXPECT_EQ(config.steps, 100);  // the tunnel's time limit
  const auto again = aags::experiment::StudyConfig::from_json(config.to_json());
  EXPECT_EQ(again.to_json(), config.to_json());
}

TEST(StudyConfig, PlannerSeedsDependOnTrialAndLabelOnly) {
  const auto a = aags::experiment::trial_seeds(5, 3, "UCT");
  EXPECT_EQ(a.trial, aags::derive_seed(5, {3}));
  EXPECT_EQ(a.planner, aags::derive_seed(5, {3, aags::experiment::label_id("UCT")}));
  EXPECT_EQ(a.trial, aags::experiment::trial_seeds(5, 3, "GBOP").trial);  // same problem for every planner
  EXPECT_NE(a.planner, aags::experiment::trial_seeds(5, 3, "GBOP").planner);
  EXPECT_NE(a.trial, aags::experiment::trial_seeds(5, 4, "UCT").trial);
  // FNV-1a reference values (offset basis for "", and "a" from the published test vectors).
  EXPECT_EQ(aags::experiment::label_id(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(aags::experiment::label_id("a"), 0xaf63dc4c8601ec8cULL);
}

}  // namespace
