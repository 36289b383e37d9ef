#pragma once
// The options `aags plan` and `aags run` share (apps/plan_command.cpp, apps/run_command.cpp):
// the environment, the planner and its config, and the seeds.
//
// Seeds: the study's scheme (include/aags/experiment/study.hpp, trial_seeds), with the
// planner's name as the entry label: episode i of `aags run --seed S` is trial i of a study
// with master_seed S and an entry labelled by the planner's name ("aags", "gbop", "uct"):
//   environment "seed" t_i = derive_seed(S, {i})   (unless --env-config gives one)
//   dynamics   Rng(derive_seed(t_i, {"STEPS"}))
//   planner "seed" derive_seed(S, {i, FNV-1a(name)}) (unless --planner-config gives one).
// So every planner meets the same problems for one S (the paired design of a study), and an
// episode is reproduced by `aags experiment` with master_seed S and that label.
// `aags run --label L` keys the planner seed by L instead: episode i is then trial i of
// the study entry labelled L (its record, timings aside, given the entry's params).
// `aags plan --seed S` is the first decision of episode 0.
//
// Flags override planner-config keys: --alpha A -> "alpha", --budget N -> "budget",
// --horizon D -> "horizon", --max-seconds T -> "max_seconds". A planner without such a key rejects it (its from_json lists the
// keys it accepts).

#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <system_error>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "aags/env/factory.hpp"
#include "aags/error.hpp"
#include "aags/experiment/study.hpp"
#include "aags/planners/planner_registry.hpp"
#include "aags/rng.hpp"
#include "cli_util.hpp"

namespace aags::cli {

struct PlannerArguments {
  std::string env;
  std::string env_config;
  std::string seed = "0";
  std::string planner;
  std::string planner_config;
  std::string alpha;
  std::string budget;
  std::string horizon;
  std::string label;  // the entry label of the seed scheme; empty: the planner's name
  std::string max_seconds;
  bool json = false;
};

// `required`: CLI11 requires --env and --planner (`aags plan` checks them itself, since
// --from-trace can name both).
inline void add_planner_options(CLI::App& command, PlannerArguments& args, bool required = true) {
  command.add_option("--env", args.env, "sailing, grid_world, grid_tunnel, frozenlake, gambler, riverswim, sixarms, cliff or corridor")->required(required);
  command.add_option("--env-config", args.env_config,
                     "environment config: inline JSON object or a file holding one (keys: docs/ENVIRONMENTS.md)");
  command.add_option("--planner", args.planner, "aags, gbop or uct")->required(required);
  command.add_option("--planner-config", args.planner_config,
                     "planner config: inline JSON object or a file holding one (keys: docs/PLANNERS.md)");
  command.add_option("--alpha", args.alpha, "ambiguity attitude α in [0, 1] (aags; overrides the config's \"alpha\")");
  command.add_option("--budget", args.budget, "generative-model calls per decision, >= 1 (overrides \"budget\")");
  command.add_option("--horizon", args.horizon, "search depth, >= 1 (overrides \"horizon\")");
  command.add_option("--max-seconds", args.max_seconds,
                     "time limit per decision in seconds, >= 0, 0 = none; the budget or the limit, whichever comes "
                     "first, ends a search (overrides \"max_seconds\")");
  command.add_flag("--json", args.json, "JSON output, one object per line");
}

inline std::uint64_t parse_whole(std::string_view field, const std::string& text, std::string_view allowed) {
  std::uint64_t value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, error] = std::from_chars(text.data(), end, value);
  if (text.empty() || error != std::errc() || ptr != end) throw_invalid(field, text, allowed);
  return value;
}

inline std::uint64_t parse_seed(const std::string& text) {
  return parse_whole("--seed", text, "expected a whole number in [0, 2^64 - 1]");
}

// The seeds of episode i of `aags run --seed S` (the header comment), with --label L in
// place of the planner's name when given.
inline experiment::TrialSeeds episode_seeds(const PlannerArguments& args, std::uint64_t master, std::uint64_t episode) {
  return experiment::trial_seeds(master, static_cast<int>(episode), args.label.empty() ? args.planner : args.label);
}

// The environment config of an episode whose trial seed is `trial_seed`: the --env-config
// object with that seed unless it gives one (make_env checks it).
inline nlohmann::json episode_env_config(const PlannerArguments& args, std::uint64_t trial_seed) {
  nlohmann::json config = args.env_config.empty() ? nlohmann::json::object()
                                                  : parse_json_argument("--env-config", args.env_config);
  if (config.is_object() && !config.contains("seed")) config["seed"] = trial_seed;
  return config;
}

// The environment of an episode whose trial seed is `trial_seed`.
inline AnyEnvironment make_episode_env(const PlannerArguments& args, std::uint64_t trial_seed) {
  return make_env(args.env, episode_env_config(args, trial_seed));
}

// The planner config of an episode: the --planner-config object, the flags over it, and
// `planner_seed` unless it gives a seed. Checked by the planner's from_json.
inline nlohmann::json make_planner_config(const PlannerArguments& args, std::uint64_t planner_seed) {
  check_planner_name(args.planner, "--planner");
  nlohmann::json config = args.planner_config.empty()
                              ? nlohmann::json::object()
                              : parse_json_argument("--planner-config", args.planner_config);
  if (!config.is_object()) throw_invalid("--planner-config", config.dump(), "expected a JSON object");
  if (!args.alpha.empty()) {
    double alpha = 0.0;
    const char* end = args.alpha.data() + args.alpha.size();
    const auto [ptr, error] = std::from_chars(args.alpha.data(), end, alpha);
    if (error != std::errc() || ptr != end || !(alpha >= 0.0 && alpha <= 1.0)) {
      throw_invalid("--alpha", args.alpha, "expected a number in [0, 1]");
    }
    config["alpha"] = alpha;
  }
  if (!args.max_seconds.empty()) {
    double seconds = 0.0;
    const char* end = args.max_seconds.data() + args.max_seconds.size();
    const auto [ptr, error] = std::from_chars(args.max_seconds.data(), end, seconds);
    if (error != std::errc() || ptr != end || !(seconds >= 0.0) || !std::isfinite(seconds)) {
      throw_invalid("--max-seconds", args.max_seconds, "expected a number of seconds >= 0 (0 = no time limit)");
    }
    config["max_seconds"] = seconds;
  }
  for (const auto& [flag, key, text] : {std::tuple{"--budget", "budget", &args.budget},
                                        std::tuple{"--horizon", "horizon", &args.horizon}}) {
    if (text->empty()) continue;
    long long value = 0;
    const char* end = text->data() + text->size();
    const auto [ptr, error] = std::from_chars(text->data(), end, value);
    if (error != std::errc() || ptr != end) throw_invalid(flag, *text, "expected a whole number >= 1");
    config[key] = value;  // the range is the planner's to check
  }
  if (!config.contains("seed")) config["seed"] = planner_seed;
  resolved_planner_config(args.planner, config);  // validates: throws InvalidArgument naming the key
  return config;
}

}  // namespace aags::cli
