// `aags run`: whole episodes of a planner on an environment, one summary line per episode
// with the environment's episode metrics (aags/env/episode.hpp) and the decision statistics
// in the schema of a study's records (decision_statistics_json, episode_runner.hpp):
//   --json: {"episode", "seeds": {"trial", "env_steps", "planner"}, "env", "planner",
//            "planner_config" (resolved, seed included), "total_reward", "steps",
//            "reef_steps", "initial_distance", "final_distance", "min_distance",
//            "first_step_at_goal", "terminal", "decisions",
//            "decision_seconds": {"median", "mean", "max"},
//            "samples": {"total", "per_decision_mean", "per_decision_max"}}
//   otherwise one readable line per episode.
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
#include "commands.hpp"
#include "interrupt.hpp"
#include "planner_options.hpp"

namespace aags::cli {
namespace {

constexpr std::uint64_t kMaxEpisodes = 100'000'000;

struct RunArguments {
  PlannerArguments planner;
  std::string episodes = "1";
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

nlohmann::ordered_json json_line(const RunArguments& args, std::uint64_t index, const experiment::TrialSeeds& seeds,
                                 const nlohmann::json& config, const experiment::EpisodeResult& episode) {
  nlohmann::ordered_json line = {
      {"episode", index},
      {"seeds", {{"trial", seeds.trial}, {"env_steps", seeds.env_steps}, {"planner", seeds.planner}}},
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

void run_episodes(const RunArguments& args) {
  // Everything is validated before anything is printed: the first episode's environment and
  // planner config are built first, and every later one differs only by its seeds.
  const std::uint64_t master = parse_seed(args.planner.seed);
  const std::uint64_t count = parse_whole("--episodes", args.episodes, "expected a whole number >= 1");
  if (count < 1 || count > kMaxEpisodes) {
    throw_invalid("--episodes", args.episodes, "expected a whole number in 1.." + std::to_string(kMaxEpisodes));
  }
  make_episode_env(args.planner, episode_seeds(args.planner, master, 0).trial);
  make_planner_config(args.planner, episode_seeds(args.planner, master, 0).planner);

  install_sigint_handler();
  const bool progress = isatty(STDERR_FILENO) == 1;
  for (std::uint64_t i = 0; i < count; ++i) {
    const experiment::TrialSeeds seeds = episode_seeds(args.planner, master, i);
    if (progress) std::cerr << "\rrunning episode " << i + 1 << "/" << count << "..." << std::flush;
    const AnyEnvironment env = make_episode_env(args.planner, seeds.trial);
    const nlohmann::json config = make_planner_config(args.planner, seeds.planner);
    const experiment::EpisodeResult episode =
        experiment::run_episode_by_name(env, args.planner.planner, config, seeds.env_steps);
    if (progress) std::cerr << "\r\033[K" << std::flush;
    if (interrupt_requested()) throw Interrupted{};  // the episode was broken off: not written
    if (args.planner.json) {
      std::cout << json_line(args, i, seeds, config, episode).dump() << '\n' << std::flush;
    } else {
      print_readable(i, count, seeds.trial, episode);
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
  command->callback([args] { run_episodes(*args); });
}

}  // namespace aags::cli
