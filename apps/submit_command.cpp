// `aags submit CONFIG --out DIR --shards N`: runs a study as a job array on a Slurm (or PBS
// Pro) cluster and merges the shards when every task has succeeded (docs/CLUSTER.md). The
// scripts and submission commands are rendered by aags/experiment/cluster.hpp; this file
// checks the request against the study and DIR, writes the scripts and runs the scheduler's
// submission program directly (no shell).
#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "aags/error.hpp"
#include "aags/experiment/cluster.hpp"
#include "aags/experiment/files.hpp"
#include "aags/experiment/runner.hpp"
#include "aags/experiment/study.hpp"
#include "cli_util.hpp"
#include "commands.hpp"

extern char** environ;

namespace aags::cli {
namespace {

namespace fs = std::filesystem;
using experiment::ClusterSubmission;
using experiment::Scheduler;

struct SubmitArguments {
  std::string config;
  std::string out;
  int shards = 0;
  int threads = 1;
  std::optional<int> trials;
  std::string scheduler = "slurm";
  std::string partition, time, mem, account;
  std::vector<std::string> scheduler_args;
  bool dry_run = false;
};

bool is_inline_json(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r\n");
  return first != std::string::npos && (text[first] == '{' || text[first] == '[');
}

// The absolute path of an executable `name` on PATH, if there is one.
std::optional<fs::path> find_on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::string_view dirs = path ? path : "";
  while (true) {
    const std::size_t colon = dirs.find(':');
    const fs::path dir(std::string(dirs.substr(0, colon)));
    const fs::path candidate = fs::absolute(dir.empty() ? fs::path(".") : dir) / name;
    std::error_code error;
    if (fs::is_regular_file(candidate, error) && ::access(candidate.c_str(), X_OK) == 0) return candidate;
    if (colon == std::string_view::npos) return std::nullopt;
    dirs.remove_prefix(colon + 1);
  }
}

// The trials of an existing shard directory must all belong to this shard of this split,
// and its config.json must be this study: else resuming it would mix two studies.
void check_existing_shard(const ClusterSubmission& s, const nlohmann::json& resolved, int shard) {
  const fs::path dir = experiment::shard_dir(s.out_dir, shard);
  if (fs::exists(dir / "config.json") && experiment::read_config_file(dir) != resolved) {
    throw_invalid("CONFIG", s.config,
                  "differs from the study already in " + dir.string() +
                      " (its config.json, with --trials): resubmit the same study or choose another --out");
  }
  for (const nlohmann::json& record : experiment::read_trials(dir)) {
    const int trial = record.value("trial", -1);
    if (trial % s.shards != shard) {
      throw_invalid("--shards", s.shards,
                    dir.string() + " holds trial " + std::to_string(trial) + ", which is not in shard " +
                        std::to_string(shard) + " of " + std::to_string(s.shards) +
                        ": resubmit with the --shards of the first submission or choose another --out");
    }
  }
}

// Resuming DIR: refuse what a resubmission could not continue (see docs/CLUSTER.md).
void check_output_directory(const ClusterSubmission& s, const nlohmann::json& resolved) {
  const fs::path out = s.out_dir;
  std::error_code error;
  if (fs::exists(out) && !fs::is_directory(out)) {
    throw_invalid("--out", out.string(), "expected a directory (or a path where one can be created)");
  }
  if (fs::exists(fs::symlink_status(out / "config.json", error)) || fs::exists(fs::symlink_status(out / "trials.jsonl", error))) {
    throw_invalid("--out", out.string(),
                  "already holds the merged study (config.json / trials.jsonl): see `aags report`, or submit into another directory");
  }
  if (!fs::is_directory(out / "shards")) return;
  for (const auto& entry : fs::directory_iterator(out / "shards")) {
    const std::string name = entry.path().filename().string();
    int shard = -1;
    try {
      std::size_t used = 0;
      shard = std::stoi(name, &used);
      if (used != name.size() || std::to_string(shard) != name) shard = -1;
    } catch (const std::exception&) {
    }
    if (shard < 0 || shard >= s.shards) {
      throw_invalid("--shards", s.shards,
                    (out / "shards" / name).string() + " is not a shard of " + std::to_string(s.shards) +
                        ": resubmit with the --shards of the first submission or choose another --out");
    }
    check_existing_shard(s, resolved, shard);
  }
}

struct ProgramRun {
  int status = -1;  // exit status, -1 if killed by a signal
  std::string out, err;
};

// Runs `program` with `argv` (argv[0] its name) without a shell and collects both outputs.
ProgramRun run_program(const fs::path& program, const std::vector<std::string>& argv) {
  int out_pipe[2], err_pipe[2];
  if (::pipe2(out_pipe, O_CLOEXEC) != 0 || ::pipe2(err_pipe, O_CLOEXEC) != 0) {
    throw InvalidArgument(experiment::system_error_text("cannot create a pipe for", program, errno));
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out_pipe[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, err_pipe[1], STDERR_FILENO);
  std::vector<std::string> words = argv;
  std::vector<char*> pointers;
  for (std::string& word : words) pointers.push_back(word.data());
  pointers.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, program.c_str(), &actions, nullptr, pointers.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);
  ProgramRun run;
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  std::string* texts[2] = {&run.out, &run.err};
  for (int open = spawned == 0 ? 2 : 0; open > 0;) {
    if (::poll(fds, 2, -1) < 0 && errno != EINTR) break;
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || fds[i].revents == 0) continue;
      char buffer[4096];
      const ssize_t n = ::read(fds[i].fd, buffer, sizeof buffer);
      if (n > 0) {
        texts[i]->append(buffer, static_cast<std::size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        ::close(fds[i].fd);
        fds[i].fd = -1;
        --open;
      }
    }
  }
  for (const pollfd& fd : fds) {
    if (fd.fd >= 0) ::close(fd.fd);
  }
  if (spawned != 0) throw InvalidArgument(experiment::system_error_text("cannot run", program, spawned));
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  run.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

// Submits one job; a failure is one line naming the program with what it said.
std::string submit(Scheduler scheduler, const fs::path& program, const std::vector<std::string>& argv,
                   const std::string& context) {
  const ProgramRun run = run_program(program, argv);
  if (run.status != 0) {
    std::string said = run.err.empty() ? run.out : run.err;
    for (char& c : said) c = (c == '\n' || c == '\r') ? ' ' : c;
    while (!said.empty() && said.back() == ' ') said.pop_back();
    throw_invalid(experiment::submit_program(scheduler),
                  run.status < 0 ? std::string("killed by a signal") : "exit status " + std::to_string(run.status),
                  "it said: " + said + "; " + context);
  }
  return experiment::parse_job_id(scheduler, run.out);
}

ClusterSubmission make_submission(const SubmitArguments& args) {
  ClusterSubmission s;
  s.scheduler = experiment::parse_scheduler(args.scheduler);
  s.aags = self_executable();
  s.config = is_inline_json(args.config) ? args.config : fs::absolute(args.config).string();
  if (args.out.empty()) throw_invalid("--out", "\"\"", "expected a directory path");
  s.out_dir = fs::absolute(args.out).lexically_normal();
  if (!s.out_dir.has_filename()) s.out_dir = s.out_dir.parent_path();
  s.shards = args.shards;
  s.threads = args.threads;
  s.trials = args.trials;
  s.partition = args.partition;
  s.time = args.time;
  s.mem = args.mem;
  s.account = args.account;
  s.scheduler_args = args.scheduler_args;
  experiment::check_submission(s);
  return s;
}

void run_submit(const SubmitArguments& args) {
  const ClusterSubmission s = make_submission(args);
  // The study, read as `aags experiment` will read it in every task.
  nlohmann::json input = parse_json_argument("CONFIG", args.config);
  if (args.trials) {
    if (*args.trials < 1) throw_invalid("--trials", *args.trials, "expected a positive number of trials");
    if (input.is_object()) input["trials"] = *args.trials;
  }
  const experiment::StudyConfig config = experiment::StudyConfig::from_json(input);
  if (s.shards > config.trials) {
    throw_invalid("--shards", s.shards,
                  "expected at most the study's " + std::to_string(config.trials) + " trials (a shard would be empty)");
  }
  const std::string program_name = experiment::submit_program(s.scheduler);
  std::optional<fs::path> program;
  if (!args.dry_run) {
    program = find_on_path(program_name);
    if (!program) {
      throw_invalid("--scheduler", args.scheduler,
                    program_name + " was not found on PATH: run on a login node of the cluster, or give --dry-run to write the scripts only");
    }
  }
  check_output_directory(s, config.to_json());

  // Everything checks out: write the scripts, then submit.
  const std::string array_text = experiment::render_array_script(s);
  const std::string merge_text = experiment::render_merge_script(s);
  for (const fs::path& dir : {experiment::logs_dir(s), s.out_dir / "shards"}) {
    std::error_code error;
    fs::create_directories(dir, error);
    if (error) throw_invalid("--out", s.out_dir.string(), "cannot create " + dir.string() + ": " + error.message());
  }
  experiment::write_file_atomically("--out", experiment::array_script_path(s), array_text);
  experiment::write_file_atomically("--out", experiment::merge_script_path(s), merge_text);
  for (const fs::path& script : {experiment::array_script_path(s), experiment::merge_script_path(s)}) {
    fs::permissions(script, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec, fs::perm_options::add);
  }

  nlohmann::json result = {{"scheduler", experiment::scheduler_name(s.scheduler)},
                           {"out", s.out_dir.string()},
                           {"scripts", {experiment::array_script_path(s).string(), experiment::merge_script_path(s).string()}}};
  if (args.dry_run) {
    result["dry_run"] = true;
    result["array_job"] = nullptr;
    result["merge_job"] = nullptr;
    result["commands"] = {experiment::array_submit_command(s), experiment::merge_submit_command(s, "ARRAY_JOB")};
    result["script_texts"] = {array_text, merge_text};
    print_json_line(result);
    return;
  }
  const std::vector<std::string> array_command = experiment::array_submit_command(s);
  const std::string array_job = submit(s.scheduler, *program, array_command, "nothing was submitted");
  const std::vector<std::string> merge_command = experiment::merge_submit_command(s, array_job);
  const std::string merge_job =
      submit(s.scheduler, *program, merge_command,
             "the array job " + array_job + " was submitted but not its merge: submit again once fixed (finished trials are kept)");
  result["array_job"] = array_job;
  result["merge_job"] = merge_job;
  result["commands"] = {array_command, merge_command};
  print_json_line(result);
}

}  // namespace

void add_submit_command(CLI::App& app) {
  auto args = std::make_shared<SubmitArguments>();
  CLI::App* command = app.add_subcommand(
      "submit", "Run a study as a Slurm (or PBS) job array of shards, merged when all have finished (docs/CLUSTER.md)");
  command->add_option("CONFIG", args->config, "Study config (JSON file or inline JSON)")->required();
  command->add_option("--out", args->out, "Study directory: shards/, <scheduler>/ scripts and logs, then the merged study")
      ->required();
  command->add_option("--shards", args->shards, "Number of array tasks, each running trials i with i mod N = I")->required();
  command->add_option("--threads", args->threads, "Threads (and CPUs requested) per task (default 1)");
  command->add_option("--trials", args->trials, "Override the config's number of trials (passed to every task)");
  command->add_option("--scheduler", args->scheduler, "slurm (sbatch, default) or pbs (PBS Pro qsub)");
  command->add_option("--partition", args->partition, "Partition (PBS: queue) of every job");
  command->add_option("--time", args->time,
                      "Time limit of every job: Slurm MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM, D-HH:MM:SS; PBS HH:MM:SS");
  command->add_option("--mem", args->mem, "Memory of every job (Slurm --mem, e.g. 4G; PBS mem, e.g. 4gb)");
  command->add_option("--account", args->account, "Account charged for every job");
  command->add_option("--sbatch-arg,--qsub-arg", args->scheduler_args,
                      "One more option for every submission, passed on as it is (repeatable), e.g. --sbatch-arg=--qos=high")
      ->expected(1)
      ->take_all();
  command->add_flag("--dry-run", args->dry_run, "Write the scripts and print the commands; submit nothing");
  command->callback([args] { run_submit(*args); });
}

}  // namespace aags::cli
