// `aags submit` without a cluster (aags/experiment/cluster.hpp, docs/CLUSTER.md): shell
// quoting checked against a real bash, the scripts of a --dry-run executed by bash as a
// scheduler would (array index in the environment) on a config path, output directory and
// --sbatch-arg full of shell syntax, their merged records compared with a single run, and
// resuming a partial failure. The real-cluster test is tests/slurm_cluster_test.sh.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "aags/error.hpp"
#include "aags/experiment/cluster.hpp"
#include "aags/experiment/runner.hpp"
#include "cli_runner.hpp"

namespace fs = std::filesystem;
using aags::experiment::shell_command_line;
using aags::experiment::shell_quote;
using aags::testing_cli::CliRun;
using aags::testing_cli::run_cli_argv;
using nlohmann::json;
using testing::HasSubstr;

namespace {

struct ProgramResult {
  int exit_code;
  std::string out;
};

// Runs `argv` (no shell of ours: bash only where argv says so) with extra environment
// variables, capturing stdout; stderr is inherited (shown by ctest on failure).
ProgramResult run_program(const std::vector<std::string>& argv, const std::vector<std::string>& environment = {}) {
  int ends[2];
  if (pipe(ends) != 0) return {-1, ""};
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(ends[1], 1);
    close(ends[0]);
    close(ends[1]);
    for (const std::string& assignment : environment) putenv(const_cast<char*>(assignment.c_str()));
    std::vector<char*> pointers;
    for (const std::string& word : argv) pointers.push_back(const_cast<char*>(word.c_str()));
    pointers.push_back(nullptr);
    execvp(pointers[0], pointers.data());
    _exit(127);
  }
  close(ends[1]);
  std::string out;
  char buffer[4096];
  for (ssize_t n; (n = read(ends[0], buffer, sizeof buffer)) > 0;) out.append(buffer, static_cast<std::size_t>(n));
  close(ends[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

using aags::testing_cli::read_file;

std::multiset<std::string> record_set(const fs::path& dir) {
  std::multiset<std::string> set;
  for (json record : aags::experiment::read_trials(dir)) {
    record.erase("decision_seconds");  // the only timing field (runner.hpp)
    set.insert(record.dump());
  }
  return set;
}

std::string smoke() { return std::string(AAGS_SOURCE_DIR) + "/configs/smoke.json"; }

// Shell syntax that would run something if it reached a shell unquoted; the markers live
// in `dir`, so the test can see that none was created.
std::string hostile_text(const fs::path& dir) {
  const std::string m = (dir / "pwned").string();
  return "it's \"a\" $(touch " + m + "1) `touch " + m + "2`; touch " + m + "3 & | > " + m + "4 \\ ${HOME} * ~ # %\nline 2";
}

class SubmitCli : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("aags_submit_" + std::to_string(::getpid()) + "_" + testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  void expect_nothing_ran() const {
    for (int i = 1; i <= 4; ++i) EXPECT_FALSE(fs::exists(dir_ / ("pwned" + std::to_string(i)))) << "pwned" << i;
  }

  fs::path dir_;
};

TEST(ShellQuote, PlainWordsStayAndAnythingElseIsSingleQuoted) {
  EXPECT_EQ(shell_quote("/home/u/configs/sailing-quick.json"), "/home/u/configs/sailing-quick.json");
  EXPECT_EQ(shell_quote("--qos=high"), "'--qos=high'");  // '=' could make a word an assignment
  EXPECT_EQ(shell_quote(""), "''");
  EXPECT_EQ(shell_quote("a b"), "'a b'");
  EXPECT_EQ(shell_quote("it's"), "'it'\\''s'");
  EXPECT_EQ(shell_quote("'"), "''\\'''");
  EXPECT_EQ(shell_quote("$(x)\n`y`"), "'$(x)\n`y`'");
  EXPECT_THROW(shell_quote(std::string("a\0b", 3)), aags::InvalidArgument);
  EXPECT_EQ(shell_command_line({"sbatch", "--array=0-3", "my script.sh"}), "sbatch '--array=0-3' 'my script.sh'");
}

// bash reads every quoted word back as exactly the value, and runs none of it.
TEST_F(SubmitCli, BashReadsEveryQuotedValueBackExactly) {
  std::vector<std::string> values = {hostile_text(dir_), "", "'", "''", "\\'", "a'b'c", "\n", "\t x", "-n", "*", "~"};
  std::string all_bytes;
  for (int c = 1; c < 256; ++c) all_bytes += static_cast<char>(c);
  values.push_back(all_bytes);
  for (const std::string& value : values) {
    const ProgramResult run = run_program({"bash", "-c", "printf '%s\\0' " + shell_quote(value)});
    EXPECT_EQ(run.exit_code, 0);
    EXPECT_EQ(run.out, value + std::string(1, '\0')) << shell_quote(value);
    const ProgramResult line = run_program({"bash", "-c", "printf '%s\\0' " + shell_command_line({value, "x", value})});
    EXPECT_EQ(line.out, value + '\0' + "x" + '\0' + value + '\0');
  }
  expect_nothing_ran();
}

// A dry run with hostile values: the scripts pass bash -n, running them as the scheduler
// would (index in the environment) runs the study and the merge, and nothing else.
TEST_F(SubmitCli, DryRunScriptsRunTheStudyAndNothingElse) {
  const std::string hostile = hostile_text(dir_);
  const fs::path config = dir_ / ("config " + hostile + ".json");  // the markers' paths make it nested
  fs::create_directories(config.parent_path());
  fs::copy_file(smoke(), config);
  std::string out_name = "out " + hostile;  // Slurm reads % and \ in log paths: refused in --out
  std::erase(out_name, '%');
  std::erase(out_name, '\\');
  const fs::path out = dir_ / out_name;
  const std::string extra = "--comment=" + hostile;
  const CliRun submitted = run_cli_argv({"submit", config.string(), "--out", out.string(), "--shards", "2",
                                         "--partition", "short", "--time", "00:05:00", "--mem", "2G",
                                         "--sbatch-arg=" + extra, "--dry-run"},
                                        [] {});
  ASSERT_EQ(submitted.exit_code, 0) << submitted.err;
  const json result = json::parse(submitted.out);
  EXPECT_EQ(result["dry_run"], true);
  EXPECT_EQ(result["array_job"], nullptr);
  EXPECT_EQ(result["out"], out.string());
  const fs::path array = out / "slurm" / "array.sh", merge = out / "slurm" / "merge.sh";
  EXPECT_EQ(result["scripts"], json({array.string(), merge.string()}));
  EXPECT_EQ(result["script_texts"][0], read_file(array));
  EXPECT_TRUE(fs::is_directory(out / "slurm" / "logs"));
  EXPECT_EQ(read_file(array).find("#SBATCH"), std::string::npos) << "no scheduler options inside the script";
  const json commands = result["commands"];
  const std::vector<std::string> array_command = commands[0], merge_command = commands[1];
  EXPECT_EQ(array_command.front(), "sbatch");
  EXPECT_EQ(array_command.back(), array.string());
  EXPECT_THAT(array_command, testing::IsSupersetOf({std::string("--array=0-1"), std::string("--partition=short"),
                                                    std::string("--time=00:05:00"), std::string("--mem=2G"), extra}));
  EXPECT_THAT(merge_command, testing::IsSupersetOf({std::string("--dependency=afterok:ARRAY_JOB"), extra}));
  for (const fs::path& script : {array, merge}) {
    EXPECT_EQ(run_program({"bash", "-n", script.string()}).exit_code, 0) << read_file(script);
  }
  // Without an array index the task refuses to guess one.
  EXPECT_NE(run_program({"bash", array.string()}).exit_code, 0);
  EXPECT_FALSE(fs::exists(out / "shards" / "0" / "config.json"));
  for (const char* index : {"0", "1"}) {
    EXPECT_EQ(run_program({"bash", array.string()}, {std::string("SLURM_ARRAY_TASK_ID=") + index}).exit_code, 0);
  }
  EXPECT_EQ(run_program({"bash", merge.string()}).exit_code, 0);
  const fs::path single = dir_ / "single";
  ASSERT_EQ(run_cli_argv({"experiment", smoke(), "--out", single.string(), "--quiet"}, [] {}).exit_code, 0);
  EXPECT_EQ(record_set(out), record_set(single));
  EXPECT_EQ(record_set(out).size(), 12u);
  EXPECT_TRUE(fs::exists(out / "summary.csv"));
  expect_nothing_ran();
}

// A task that failed half-way is resumed by a second submission: the finished trials stay.
TEST_F(SubmitCli, ASecondSubmissionResumesAndKeepsFinishedTrials) {
  const fs::path out = dir_ / "study";
  const std::vector<std::string> submit = {"submit", smoke(), "--out", out.string(), "--shards", "2", "--dry-run"};
  ASSERT_EQ(run_cli_argv(submit, [] {}).exit_code, 0);
  const fs::path array = out / "slurm" / "array.sh";
  ASSERT_EQ(run_program({"bash", array.string()}, {"SLURM_ARRAY_TASK_ID=0"}).exit_code, 0);
  // Shard 1 "fails" after one record: keep only its first line.
  ASSERT_EQ(run_program({"bash", array.string()}, {"SLURM_ARRAY_TASK_ID=1"}).exit_code, 0);
  const fs::path trials = out / "shards" / "1" / "trials.jsonl";
  const std::string first = read_file(trials).substr(0, read_file(trials).find('\n') + 1);
  std::ofstream(trials, std::ios::binary | std::ios::trunc) << first;
  const std::string kept = read_file(out / "shards" / "0" / "trials.jsonl");

  const CliRun again = run_cli_argv(submit, [] {});
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(read_file(out / "shards" / "0" / "trials.jsonl"), kept);
  ASSERT_EQ(run_program({"bash", array.string()}, {"SLURM_ARRAY_TASK_ID=1"}).exit_code, 0);
  EXPECT_EQ(read_file(trials).substr(0, first.size()), first) << "the finished record stays first";
  EXPECT_EQ(read_file(out / "shards" / "0" / "trials.jsonl"), kept);
  ASSERT_EQ(run_program({"bash", (out / "slurm" / "merge.sh").string()}).exit_code, 0);
  const fs::path single = dir_ / "single";
  ASSERT_EQ(run_cli_argv({"experiment", smoke(), "--out", single.string(), "--quiet"}, [] {}).exit_code, 0);
  EXPECT_EQ(record_set(out), record_set(single));

  // Once merged, a submission would only clash with the study: refused, nothing changed.
  const CliRun merged = run_cli_argv(submit, [] {});
  EXPECT_EQ(merged.exit_code, 2);
  EXPECT_THAT(merged.err, HasSubstr("already holds the merged study"));
  // Another split of the same shards would duplicate trials: refused.
  const fs::path other = dir_ / "other";
  ASSERT_EQ(run_cli_argv({"submit", smoke(), "--out", other.string(), "--shards", "2", "--dry-run"}, [] {}).exit_code, 0);
  ASSERT_EQ(run_program({"bash", (other / "slurm" / "array.sh").string()}, {"SLURM_ARRAY_TASK_ID=0"}).exit_code, 0);
  // (shard 0 of 2 holds trials 0 and 2; shard 0 of 4 would be trial 0 only, and shard 2 of
  // 4 would run trial 2 again. Into one shard it would resume: trials 0 and 2 are in it.)
  const CliRun resplit = run_cli_argv({"submit", smoke(), "--out", other.string(), "--shards", "4", "--dry-run"}, [] {});
  EXPECT_EQ(resplit.exit_code, 2);
  EXPECT_THAT(resplit.err, HasSubstr("--shards = 4 is invalid"));
  EXPECT_THAT(resplit.err, HasSubstr("holds trial 2, which is not in shard 0 of 4"));
  EXPECT_EQ(run_cli_argv({"submit", smoke(), "--out", other.string(), "--shards", "1", "--dry-run"}, [] {}).exit_code, 0);
  const CliRun restudy =
      run_cli_argv({"submit", smoke(), "--out", other.string(), "--shards", "2", "--trials", "3", "--dry-run"}, [] {});
  EXPECT_EQ(restudy.exit_code, 2);
  EXPECT_THAT(restudy.err, HasSubstr("differs from the study already in"));
}

// Without sbatch on PATH: exit 2 before anything is written; --dry-run needs none.
TEST_F(SubmitCli, AMissingSbatchIsAnErrorBeforeAnythingIsWritten) {
  const fs::path out = dir_ / "study";
  const CliRun r = run_cli_argv({"submit", smoke(), "--out", out.string(), "--shards", "2"},
                                [] { setenv("PATH", "/nonexistent", 1); });
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("--scheduler = slurm is invalid: sbatch was not found on PATH"));
  EXPECT_EQ(r.out, "");
  EXPECT_FALSE(fs::exists(out));
  const CliRun dry = run_cli_argv({"submit", smoke(), "--out", out.string(), "--shards", "2", "--dry-run"},
                                  [] { setenv("PATH", "/nonexistent", 1); });
  EXPECT_EQ(dry.exit_code, 0) << dry.err;
}

// The PBS Pro twin (no PBS on Debian: --dry-run only): qsub -J, $PBS_ARRAY_INDEX.
TEST_F(SubmitCli, PbsDryRunWritesQsubArrayScripts) {
  const fs::path out = dir_ / "study";
  const CliRun r = run_cli_argv({"submit", smoke(), "--out", out.string(), "--shards", "2", "--scheduler", "pbs",
                                 "--threads", "2", "--mem", "4gb", "--time", "01:00:00", "--partition", "workq",
                                 "--account", "proj1", "--qsub-arg=-V", "--dry-run"},
                                [] {});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json result = json::parse(r.out);
  const fs::path array = out / "pbs" / "array.sh", merge = out / "pbs" / "merge.sh";
  EXPECT_EQ(result["scheduler"], "pbs");
  EXPECT_EQ(result["scripts"], json({array.string(), merge.string()}));
  const std::vector<std::string> array_command = result["commands"][0], merge_command = result["commands"][1];
  const std::string logs = (out / "pbs" / "logs").string();
  EXPECT_EQ(array_command,
            std::vector<std::string>({"qsub", "-N", "aags-shards", "-J", "0-1", "-l", "select=1:ncpus=2:mem=4gb", "-j",
                                      "oe", "-o", logs + "/shard-^array_index^.log", "-q", "workq", "-l",
                                      "walltime=01:00:00", "-A", "proj1", "-V", array.string()}));
  EXPECT_THAT(merge_command, testing::IsSupersetOf({std::string("-W"), std::string("depend=afterok:ARRAY_JOB"),
                                                    std::string("select=1:ncpus=1:mem=4gb")}));
  EXPECT_EQ(merge_command.back(), merge.string());
  EXPECT_THAT(read_file(array), HasSubstr("shard=\"${PBS_ARRAY_INDEX:?"));
  for (const char* index : {"0", "1"}) {
    EXPECT_EQ(run_program({"bash", array.string()}, {std::string("PBS_ARRAY_INDEX=") + index}).exit_code, 0);
  }
  EXPECT_EQ(run_program({"bash", merge.string()}).exit_code, 0);
  EXPECT_EQ(record_set(out).size(), 12u);
}

// sbatch(1) accepts "minutes", "minutes:seconds", "hours:minutes:seconds", "days-hours",
// "days-hours:minutes" and "days-hours:minutes:seconds"; PBS Pro's walltime is HH:MM:SS.
TEST(ClusterSubmission, TimeLimitsInEveryFormatTheSchedulerAccepts) {
  const auto error_for = [](aags::experiment::Scheduler scheduler, const std::string& time) -> std::string {
    aags::experiment::ClusterSubmission s;
    s.scheduler = scheduler;
    s.time = time;
    try {
      aags::experiment::check_submission(s);
    } catch (const aags::InvalidArgument& e) {
      return e.what();
    }
    return "";
  };
  for (const char* ok : {"30", "90:00", "01:30:00", "100:00:00", "1-00", "2-12:30", "1-00:00:00", "7-0:5:9"}) {
    EXPECT_EQ(error_for(aags::experiment::Scheduler::slurm, ok), "") << ok;
  }
  for (const char* bad : {"1h", "1:2:3:4", "-1", "1-", "1-2:3:4:5", "00:60:00", "1-00:00:60", "", " 30"}) {
    if (std::string(bad).empty()) continue;  // empty: the scheduler's default
    const std::string message = error_for(aags::experiment::Scheduler::slurm, bad);
    EXPECT_NE(message.find("--time"), std::string::npos) << bad;
    EXPECT_NE(message.find("D-HH:MM:SS"), std::string::npos) << bad;
  }
  EXPECT_EQ(error_for(aags::experiment::Scheduler::pbs, "01:30:00"), "");
  for (const char* bad : {"30", "1-00:00:00", "90:00"}) {
    EXPECT_NE(error_for(aags::experiment::Scheduler::pbs, bad).find("PBS walltime HH:MM:SS"), std::string::npos) << bad;
  }
}

TEST(ClusterJobId, ParsedFromTheSubmissionOutput) {
  using aags::experiment::parse_job_id;
  using aags::experiment::Scheduler;
  EXPECT_EQ(parse_job_id(Scheduler::slurm, "1234\n"), "1234");
  EXPECT_EQ(parse_job_id(Scheduler::slurm, "1234;cluster2\n"), "1234");
  EXPECT_THROW(parse_job_id(Scheduler::slurm, "Submitted batch job 1234\n"), aags::InvalidArgument);
  EXPECT_THROW(parse_job_id(Scheduler::slurm, ""), aags::InvalidArgument);
  EXPECT_EQ(parse_job_id(Scheduler::pbs, "1234[].pbs01\n"), "1234[].pbs01");
  EXPECT_THROW(parse_job_id(Scheduler::pbs, "\n"), aags::InvalidArgument);
}

}  // namespace
