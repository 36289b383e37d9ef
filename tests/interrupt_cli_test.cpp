// Ctrl-C in the command-line tool (apps/interrupt.hpp), with a real SIGINT sent to the built
// binary (AAGS_CLI_PATH): `aags plan` and `aags run` stop their search and exit 130 after
// writing what is consistent; `aags experiment` writes the jobs in flight, exits 130, and
// `--resume` then ends with the records of an uninterrupted run. The signal is sent once the
// process has installed its handler (SigCgt in /proc/PID/status), so it never meets the
// default action. Limits are generous (a budget of 10⁹ takes hours, the test waits 60 s at
// most); the measured latency is scripts/interrupt_latency.py's, not a pass/fail condition.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

using aags::testing_cli::read_file;

class InterruptCli : public ::testing::Test {
 protected:
  void SetUp() override {
    scratch_ = fs::temp_directory_path() / ("aags_interrupt_cli_" + std::to_string(::getpid()) + "_" +
                                            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(scratch_);
    fs::create_directories(scratch_);
  }
  void TearDown() override { fs::remove_all(scratch_); }

  // Starts the binary with `args`, stdout and stderr to files of the scratch directory.
  pid_t start(const std::vector<std::string>& args) {
    const fs::path out = scratch_ / "stdout.txt", err = scratch_ / "stderr.txt";
    return aags::testing_cli::spawn_cli(args, out.string(), err.string());
  }

  // Whether `pid` catches SIGINT (its handler is installed).
  static bool catches_sigint(pid_t pid) {
    std::ifstream status("/proc/" + std::to_string(pid) + "/status");
    for (std::string line; std::getline(status, line);) {
      if (line.rfind("SigCgt:", 0) == 0) return (std::stoull(line.substr(7), nullptr, 16) >> (SIGINT - 1)) & 1U;
    }
    return false;
  }

  // Polls `ready` every 10 ms for up to 60 s.
  static bool wait_for(const std::function<bool()>& ready) {
    const auto deadline = Clock::now() + std::chrono::seconds(60);
    while (Clock::now() < deadline) {
      if (ready()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }

  // Waits up to 60 s for `pid` to end (killing it after that); its exit code, -1 if it was
  // killed by a signal, -2 if it had to be killed.
  static int wait_exit(pid_t pid) {
    int status = 0;
    const bool ended = wait_for([&] { return ::waitpid(pid, &status, WNOHANG) == pid; });
    if (!ended) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      return -2;
    }
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  // Starts `args`, sends SIGINT once the handler is in place and `ready` holds (plus
  // `delay`), and returns the exit code.
  int interrupt(const std::vector<std::string>& args, const std::function<bool()>& ready,
                std::chrono::milliseconds delay = std::chrono::milliseconds(200)) {
    const pid_t pid = start(args);
    const bool armed = wait_for([&] { return catches_sigint(pid) && ready(); });
    EXPECT_TRUE(armed) << "the command never got ready: " << read_file(scratch_ / "stderr.txt");
    std::this_thread::sleep_for(delay);
    ::kill(pid, SIGINT);
    return wait_exit(pid);
  }

  std::string out() const { return read_file(scratch_ / "stdout.txt"); }
  std::string err() const { return read_file(scratch_ / "stderr.txt"); }

  fs::path scratch_;
};

const std::vector<std::string> kSailing = {"--env", "sailing", "--env-config", R"({"size": 40})"};

std::vector<std::string> concat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

TEST_F(InterruptCli, PlanPrintsTheInterruptedDecisionAndExits130) {
  for (const char* planner : {"aags", "gbop", "uct"}) {
    const int code = interrupt(
        concat({"plan"}, concat(kSailing, {"--planner", planner, "--budget", "1000000000", "--json"})), [] { return true; });
    ASSERT_EQ(code, 130) << planner << ": " << err();
    const json decision = json::parse(out());
    EXPECT_EQ(decision.at("stop_reason"), "interrupted") << planner;
    EXPECT_GE(decision.at("samples").get<std::uint64_t>(), 1u);
    EXPECT_LT(decision.at("samples").get<std::uint64_t>(), 1'000'000'000u);
    EXPECT_EQ(decision.at("actions").size(), 3u) << planner;  // the broken rudder's three actions
    EXPECT_EQ(err(), "") << planner;
  }
}

TEST_F(InterruptCli, PlanWithoutInterruptSaysWhatStoppedIt) {
  const pid_t pid =
      start(concat({"plan"}, concat(kSailing, {"--planner", "uct", "--budget", "2000", "--max-seconds", "100", "--json"})));
  ASSERT_EQ(wait_exit(pid), 0) << err();
  EXPECT_EQ(json::parse(out()).at("stop_reason"), "budget");
  const pid_t timed = start(
      concat({"plan"}, concat(kSailing, {"--planner", "aags", "--budget", "1000000000", "--max-seconds", "0.2", "--json"})));
  ASSERT_EQ(wait_exit(timed), 0) << err();
  EXPECT_EQ(json::parse(out()).at("stop_reason"), "max_seconds");
  const pid_t bad = start(concat({"plan"}, concat(kSailing, {"--planner", "uct", "--max-seconds", "-1"})));
  EXPECT_EQ(wait_exit(bad), 2);
  EXPECT_NE(err().find("--max-seconds = -1"), std::string::npos) << err();
}

TEST_F(InterruptCli, RunDropsTheBrokenOffEpisodeAndExits130) {
  // Episodes of 3 steps at budget 200 are quick: wait for two complete lines, then
  // interrupt; every line written is a whole episode.
  const std::vector<std::string> args = concat(
      {"run"}, concat({"--env", "sailing", "--env-config", R"({"size": 40, "time_limit": 3})"},
                      {"--planner", "aags", "--budget", "20000", "--episodes", "100000", "--json"}));
  const int code = interrupt(
      args,
      [&] {
        const std::string text = out();
        return std::count(text.begin(), text.end(), '\n') >= 2;
      },
      std::chrono::milliseconds(0));
  ASSERT_EQ(code, 130) << err();
  const std::string text = out();
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
  std::istringstream lines(text);
  std::uint64_t episode = 0;
  for (std::string line; std::getline(lines, line); ++episode) {
    const json record = json::parse(line);
    EXPECT_EQ(record.at("episode"), episode);
    EXPECT_EQ(record.at("steps"), 3);
  }
  EXPECT_LT(episode, 100000u);
}

// Records with the wall-time statistics removed, as a set of JSON texts.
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

TEST_F(InterruptCli, ExperimentWritesTheJobsInFlightExits130AndResumeFinishes) {
  json config = json::parse(read_file(std::string(AAGS_SOURCE_DIR) + "/configs/smoke.json"));
  config["trials"] = 40;
  config["steps"] = 30;
  for (json& entry : config["planners"]) entry["params"]["budget"] = 150;
  const fs::path path = scratch_ / "study.json";
  std::ofstream(path) << config.dump(2);
  const fs::path whole = scratch_ / "whole", cut = scratch_ / "cut";
  const std::size_t jobs = 40 * 3;

  ASSERT_EQ(wait_exit(start({"experiment", path.string(), "--out", whole.string(), "--threads", "2", "--quiet"})), 0)
      << err();
  ASSERT_EQ(record_set(whole).size(), jobs);

  // Interrupted as soon as the first record is written.
  const int code =
      interrupt({"experiment", path.string(), "--out", cut.string(), "--threads", "2", "--quiet"},
                [&] { return !read_file(cut / "trials.jsonl").empty(); }, std::chrono::milliseconds(0));
  ASSERT_EQ(code, 130) << err();
  const json summary = json::parse(out());
  EXPECT_EQ(summary.at("interrupted"), true);
  const std::string text = read_file(cut / "trials.jsonl");
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');  // the jobs in flight were written whole
  const std::size_t written = record_set(cut).size();
  EXPECT_EQ(summary.at("run").get<std::size_t>(), written);
  EXPECT_LT(written, jobs);
  // Every record written is one of the uninterrupted run's.
  const std::multiset<std::string> all = record_set(whole);
  for (const std::string& record : record_set(cut)) EXPECT_EQ(all.count(record), 1u) << record;

  ASSERT_EQ(wait_exit(start({"experiment", path.string(), "--out", cut.string(), "--threads", "2", "--quiet", "--resume"})),
            0)
      << err();
  EXPECT_EQ(json::parse(out()).at("skipped").get<std::size_t>(), written);
  EXPECT_EQ(record_set(cut), all);
}

}  // namespace
