// `aags run`: whole episodes of a planner on an environment, one summary line per episode
// with the environment's episode metrics (aags/env/episode.hpp) and the decision statistics
// in the schema of a study's records (decision_statistics_json, episode_runner.hpp):
//   --json: {"episode", "seeds": {"trial", "env_steps", "planner"} (those used: a "seed"
//            of --env-config or --planner-config replaces the scheme's), "env", "planner",
//            "planner_config" (resolved, seed included), "total_reward", "steps",
//            "reef_steps", "initial_distance", "final_distance", "min_distance",
//            "first_step_at_goal", "terminal", "decisions",
//            "decision_seconds": {"median", "mean", "max"},
//            "samples": {"total", "per_decision_mean", "per_decision_max"}}
//   otherwise one readable line per episode.
// --first-episode I: episodes I .. I+K-1 (of the same seeds), so episode I is reproduced
// without running the ones before it.
// --trace FILE (with --episodes 1): the episode's per-step trace (episode_runner.hpp: the
// states, actions and rewards; with --trace-decisions every step's decision) with
// {"env", "env_config" (make_env's input, seed included), "planner", "planner_config"
// (resolved), "episode", "seeds", "start"}, the input of `aags plan --from-trace`.
// A progress line goes to stderr only when stderr is a terminal. Seeds: the study's scheme
// (apps/planner_options.hpp). Ctrl-C stops the running search after its current trajectory;
// the episode it was in is dropped (every line written is a whole episode), exit code 130.
#include <unistd.h>

#include <cstdio>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>

#include "aags/experiment/episode_runner.hpp"
#include "aags/experiment/files.hpp"
#include "commands.hpp"
#include "interrupt.hpp"
#include "planner_options.hpp"

namespace aags::cli {
namespace {

constexpr std::uint64_t kMaxEpisodes = 100'000'000;

struct RunArguments {
  PlannerArguments planner;
  std::string episodes = "1";
  std::string first_episode = "0";
  std::string trace;
  bool trace_decisions = false;
};

void print_readable(std::uint64_t index, std::uint64_t count, std::uint64_t seed, const experiment::EpisodeResult& episode) {
  const EpisodeMetrics& m = episode.metrics;
  const nlohmann::json statistics = experiment::decision_statistics_json(episode);
  const auto& seconds = statistics.at("decision_seconds");
  std::cout << "episode " << index + 1 << "/" << count << " (seed " << seed << "): reward " << std::fixed
            << std::setprecision(2) << m.total_reward << ", steps " << m.steps << ", reef steps " << m.reef_steps
            << ", distance " << m.initial_distance << " -> " << m.final_distance << " (min " << m.min_distance
            << "), at goal " << (m.first_step_at_goal ? "from step " + std::to_string(*m.first_step_at_goal) : "never")
            << "; " << std::setprecision(3) << seconds.at("mean").get<double>() * 1e3 << " ms/decision (median "
            << seconds.at("median").get<double>() * 1e3 << ", max " << seconds.at("max").get<double>() * 1e3 << ")\n";
  std::cout.unsetf(std::ios::fixed);
  std::cout << std::setprecision(6) << std::flush;
}

// The seeds an episode used: the scheme's, or the "seed" that --env-config or
// --planner-config gave instead.
nlohmann::json used_seeds(const RunArguments& args, const experiment::TrialSeeds& seeds, const nlohmann::json& config) {
  return {{"trial", episode_env_config(args.planner, seeds.trial).at("seed")},
          {"env_steps", seeds.env_steps},
          {"planner", config.at("seed")}};
}

nlohmann::ordered_json json_line(const RunArguments& args, std::uint64_t index, const experiment::TrialSeeds& seeds,
                                 const nlohmann::json& config, const experiment::EpisodeResult& episode) {
  nlohmann::ordered_json line = {
      {"episode", index},
      {"seeds", used_seeds(args, seeds, config)},
      {"env", args.planner.env},
      {"planner", args.planner.planner},
      {"planner_config", resolved_planner_config(args.planner.planner, config)}};
  const nlohmann::json metrics = to_json(episode.metrics);
  for (const char* key : {"total_reward", "steps", "reef_steps", "initial_distance", "final_distance", "min_distance",
                          "first_step_at_goal", "terminal"}) {
    line[key] = metrics.at(key);
  }
  const nlohmann::json statistics = experiment::decision_statistics_json(episode);
  for (const char* key : {"decisions", "decision_seconds", "samples"}) line[key] = statistics.at(key);
  return line;
}

// The trace of episode `index` for --trace (the header comment).
nlohmann::json trace_file(const RunArguments& args, std::uint64_t index, const experiment::TrialSeeds& seeds,
                          const nlohmann::json& config, experiment::EpisodeResult& episode) {
  nlohmann::json trace = std::move(episode.trace);
  trace["env"] = args.planner.env;
  trace["env_config"] = episode_env_config(args.planner, seeds.trial);
  trace["planner"] = args.planner.planner;
  trace["planner_config"] = resolved_planner_config(args.planner.planner, config);
  trace["episode"] = index;
  trace["seeds"] = used_seeds(args, seeds, config);
  trace["start"] = episode.start;
  return trace;
}

void run_episodes(const RunArguments& args) {
  // Everything is validated before anything is printed: the first episode's environment and
  // planner config are built first, and every later one differs only by its seeds.
  const std::uint64_t master = parse_seed(args.planner.seed);
  const std::uint64_t count = parse_whole("--episodes", args.episodes, "expected a whole number >= 1");
  if (count < 1 || count > kMaxEpisodes) {
    throw_invalid("--episodes", args.episodes, "expected a whole number in 1.." + std::to_string(kMaxEpisodes));
  }
  const std::uint64_t first = parse_whole("--first-episode", args.first_episode, "expected a whole number >= 0");
  if (first > kMaxEpisodes) {
    throw_invalid("--first-episode", args.first_episode, "expected a whole number in 0.." + std::to_string(kMaxEpisodes));
  }
  if (!args.trace.empty() && count != 1) {
    throw_invalid("--trace", args.trace,
                  "writes the trace of one episode: use --episodes 1 (and --first-episode I for episode I), not --episodes " +
                      args.episodes);
  }
  if (args.trace_decisions && args.trace.empty()) {
    throw_invalid("--trace-decisions", "set", "needs --trace FILE (the decisions go into the trace)");
  }
  make_episode_env(args.planner, episode_seeds(args.planner, master, first).trial);
  make_planner_config(args.planner, episode_seeds(args.planner, master, first).planner);

  install_sigint_handler();
  const bool progress = isatty(STDERR_FILENO) == 1;
  const experiment::EpisodeOptions options{.record_trace = !args.trace.empty(),
                                           .record_decisions = args.trace_decisions};
  for (std::uint64_t i = first; i < first + count; ++i) {
    const experiment::TrialSeeds seeds = episode_seeds(args.planner, master, i);
    if (progress) std::cerr << "\rrunning episode " << i - first + 1 << "/" << count << "..." << std::flush;
    const AnyEnvironment env = make_episode_env(args.planner, seeds.trial);
    const nlohmann::json config = make_planner_config(args.planner, seeds.planner);
    experiment::EpisodeResult episode =
        experiment::run_episode_by_name(env, args.planner.planner, config, seeds.env_steps, options);
    if (progress) std::cerr << "\r\033[K" << std::flush;
    if (interrupt_requested()) throw Interrupted{};  // the episode was broken off: not written
    if (options.record_trace) {
      experiment::write_file_atomically("--trace", args.trace,
                                        trace_file(args, i, seeds, config, episode).dump() + "\n");
    }
    if (args.planner.json) {
      std::cout << json_line(args, i, seeds, config, episode).dump() << '\n' << std::flush;
    } else {
      print_readable(i - first, count, seeds.trial, episode);
    }
    // Stop at the first line that cannot be written (e.g. a full disk): main() reports it.
    if (!std::cout || std::ferror(stdout)) return;
  }
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto args = std::make_shared<RunArguments>();
  CLI::App* command = app.add_subcommand("run", "Whole episodes of a planner (aags, gbop, uct) on an environment");
  add_planner_options(*command, args->planner);
  command->add_option("--episodes", args->episodes, "number K of episodes, >= 1 (default 1)");
  command->add_option("--seed", args->planner.seed,
                      "master seed S (default 0): episode i is trial i of a study with master_seed S and the "
                      "planner's name as label");
  command->add_option("--label", args->planner.label,
                      "key the planner seed by this study entry label instead of the planner's name: episode i "
                      "is then trial i of that entry");
  command->add_option("--first-episode", args->first_episode,
                      "run episodes I..I+K-1 instead of 0..K-1 (default 0): episode I alone is --first-episode I");
  command->add_option("--trace", args->trace,
                      "with --episodes 1: write the episode's per-step trace to this JSON file (docs/INSPECT.md)");
  command->add_flag("--trace-decisions", args->trace_decisions,
                    "with --trace: every step's decision (root actions' bounds, values, counts) in the trace");
  command->callback([args] { run_episodes(*args); });
}

}  // namespace aags::cli
