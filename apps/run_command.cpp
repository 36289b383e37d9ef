// `aags run`: whole episodes of a planner on an environment (issue 4), one summary line per
// episode with the environment's episode metrics (aags/env/episode.hpp) and the planning
// time per decision:
//   --json: {"episode", "seed", "env", "planner", "planner_config" (resolved, seed included),
//            "total_reward", "steps", "reef_steps", "initial_distance", "final_distance",
//            "min_distance", "first_step_at_goal", "terminal", "decisions",
//            "seconds_per_decision": {"mean", "median", "max"},
//            "samples_per_decision": {"mean", "max"}}
//   otherwise one readable line per episode.
// A progress line goes to stderr only when stderr is a terminal. Seeds: episode i uses
// E_i = derive_seed(S, {i}) (apps/planner_options.hpp).
#include <unistd.h>

#include <cstdio>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "planner_options.hpp"

namespace aags::cli {
namespace {

constexpr std::uint64_t kMaxEpisodes = 100'000'000;

struct RunArguments {
  PlannerArguments planner;
  std::string episodes = "1";
};

void print_readable(std::uint64_t index, std::uint64_t count, std::uint64_t seed, const PlannedEpisode& episode) {
  const EpisodeMetrics& m = episode.metrics;
  const nlohmann::ordered_json summary = planning_summary(episode);
  const auto& seconds = summary.at("seconds_per_decision");
  std::cout << "episode " << index + 1 << "/" << count << " (seed " << seed << "): reward " << std::fixed
            << std::setprecision(2) << m.total_reward << ", steps " << m.steps << ", reef steps " << m.reef_steps
            << ", distance " << m.initial_distance << " -> " << m.final_distance << " (min " << m.min_distance
            << "), at goal " << (m.first_step_at_goal ? "from step " + std::to_string(*m.first_step_at_goal) : "never")
            << "; " << std::setprecision(3) << seconds.at("mean").get<double>() * 1e3 << " ms/decision (median "
            << seconds.at("median").get<double>() * 1e3 << ", max " << seconds.at("max").get<double>() * 1e3 << ")\n";
  std::cout.unsetf(std::ios::fixed);
  std::cout << std::setprecision(6) << std::flush;
}

void run_episodes(const RunArguments& args) {
  // Everything is validated before anything is printed: the first episode's environment and
  // planner config are built first, and every later one differs only by its seed.
  const std::uint64_t master = parse_seed(args.planner.seed);
  const std::uint64_t count = parse_whole("--episodes", args.episodes, "expected a whole number >= 1");
  if (count < 1 || count > kMaxEpisodes) {
    throw_invalid("--episodes", args.episodes, "expected a whole number in 1.." + std::to_string(kMaxEpisodes));
  }
  make_episode_env(args.planner, derive_seed(master, {0}));
  make_planner_config(args.planner, derive_seed(master, {0}));

  const bool progress = isatty(STDERR_FILENO) == 1;
  for (std::uint64_t i = 0; i < count; ++i) {
    const std::uint64_t seed = derive_seed(master, {i});
    if (progress) std::cerr << "\rrunning episode " << i + 1 << "/" << count << "..." << std::flush;
    const AnyEnvironment env = make_episode_env(args.planner, seed);
    const nlohmann::json config = make_planner_config(args.planner, seed);
    const PlannedEpisode episode = run_planned_episode(env, args.planner.planner, config, derive_seed(seed, {1}));
    if (progress) std::cerr << "\r\033[K" << std::flush;
    if (!args.planner.json) {
      print_readable(i, count, seed, episode);
      if (!std::cout || std::ferror(stdout)) return;
      continue;
    }
    nlohmann::ordered_json line = {{"episode", i},
                                   {"seed", seed},
                                   {"env", args.planner.env},
                                   {"planner", args.planner.planner},
                                   {"planner_config", resolved_planner_config(args.planner.planner, config)}};
    const nlohmann::json metrics = to_json(episode.metrics);
    for (const char* key : {"total_reward", "steps", "reef_steps", "initial_distance", "final_distance", "min_distance",
                            "first_step_at_goal", "terminal"}) {
      line[key] = metrics.at(key);
    }
    const nlohmann::ordered_json planning = planning_summary(episode);
    for (const auto& [key, value] : planning.items()) line[key] = value;
    std::cout << line.dump() << '\n' << std::flush;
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
                      "master seed S (default 0): episode i uses seed derive_seed(S, {i}) for env, dynamics, planner");
  command->callback([args] { run_episodes(*args); });
}

}  // namespace aags::cli
