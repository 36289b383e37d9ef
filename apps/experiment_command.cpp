// `aags experiment CONFIG.json --out DIR`: runs a study (docs/ALGORITHMS.md §9). See
// include/aags/experiment/runner.hpp for the files it writes and how seeds are derived.
// Ctrl-C: no further job starts, the jobs in flight finish and are written, the summary line
// says "interrupted": true and the exit code is 130; `--resume` runs the rest.
#include <atomic>
#include <iostream>
#include <optional>
#include <string>

#include "aags/error.hpp"
#include "aags/experiment/runner.hpp"
#include "aags/experiment/study.hpp"
#include "cli_util.hpp"
#include "commands.hpp"
#include "interrupt.hpp"

namespace aags::cli {
namespace {

struct ExperimentArguments {
  std::string config;
  std::string out;
  int threads = 0;
  bool resume = false;
  std::string shard = "0/1";
  std::optional<int> trials;
  bool record_episodes = false;
  bool trace_decisions = false;
  bool quiet = false;
};

void run_experiment(const ExperimentArguments& args) {
  nlohmann::json input = parse_json_argument("CONFIG", args.config);
  if (args.trials) {
    if (*args.trials < 1) throw_invalid("--trials", *args.trials, "expected a positive number of trials");
    if (input.is_object()) input["trials"] = *args.trials;
  }
  const experiment::StudyConfig config = experiment::StudyConfig::from_json(input);
  if (args.trace_decisions && !args.record_episodes) {
    throw_invalid("--trace-decisions", "set", "needs --record-episodes (the decisions go into the episode traces)");
  }
  experiment::RunOptions options;
  options.names = {.out_dir = "--out", .resume = "--resume", .shard = "--shard", .threads = "--threads"};
  options.out_dir = args.out;
  options.threads = args.threads;  // checked by run_study before anything is written
  options.resume = args.resume;
  std::tie(options.shard_index, options.shard_count) = experiment::parse_shard(args.shard, "--shard");
  options.record_episodes = args.record_episodes;
  options.record_decisions = args.trace_decisions;
  options.progress = !args.quiet;
  static std::atomic<bool> stop{false};
  options.stop = &stop;
  install_sigint_handler(&stop);
  const experiment::RunSummary summary = experiment::run_study(config, options);
  nlohmann::json line = {{"out", args.out},
                         {"jobs", summary.jobs_total},
                         {"skipped", summary.jobs_skipped},
                         {"run", summary.jobs_run},
                         {"seconds", summary.seconds}};
  if (summary.interrupted) line["interrupted"] = true;
  print_json_line(line);
  if (summary.interrupted) throw Interrupted{};
}

}  // namespace

void add_experiment_command(CLI::App& app) {
  auto args = std::make_shared<ExperimentArguments>();
  CLI::App* command = app.add_subcommand("experiment", "Run a study: every planner entry on every trial of a config");
  command->add_option("CONFIG", args->config, "Study config (JSON file or inline JSON), e.g. configs/sailing-quick.json")
      ->required();
  command->add_option("--out", args->out, "Output directory (config.json, trials.jsonl, episodes/)")->required();
  command->add_option("--threads", args->threads, "Worker threads (default 0: all cores); worker processes for a Python model");
  command->add_flag("--resume", args->resume, "Skip the jobs already in DIR/trials.jsonl and run the rest");
  command->add_option("--shard", args->shard, "Run only trials i with i mod N = I (I/N, default 0/1)");
  command->add_option("--trials", args->trials, "Override the config's number of trials");
  command->add_flag("--record-episodes", args->record_episodes, "Write a per-step trace of every episode to DIR/episodes/");
  command->add_flag("--trace-decisions", args->trace_decisions,
                    "With --record-episodes: every step's decision (root actions' bounds, values, counts) in the "
                    "trace");
  command->add_flag("--quiet", args->quiet, "No progress lines on stderr");
  command->callback([args] { run_experiment(*args); });
}

}  // namespace aags::cli
