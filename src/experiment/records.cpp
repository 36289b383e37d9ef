// The record of one job of a study (the line of trials.jsonl) and its episode trace
// (include/aags/experiment/runner.hpp lists the fields; seeds: study.hpp).
#include <cctype>
#include <cmath>
#include <optional>
#include <type_traits>

#include "aags/env/factory.hpp"
#include "aags/experiment/episode_runner.hpp"
#include "aags/experiment/runner.hpp"
#include "aags/experiment/truth.hpp"
#include "aags/planners/planner_registry.hpp"

namespace aags::experiment {
using nlohmann::json;

std::string label_slug(const std::string& label) {
  std::string slug;
  for (unsigned char c : label) {
    if (std::isalnum(c) || c == '.' || c == '-') {
      slug += static_cast<char>(c);
    } else if (!slug.empty() && slug.back() != '_') {
      slug += '_';
    }
  }
  while (!slug.empty() && slug.back() == '_') slug.pop_back();
  return slug.empty() ? "entry" : slug;
}

json job_record(const StudyConfig& config, int trial, std::size_t entry_index, const json& resolved, const json& env_config,
                EpisodeResult& episode, const json& first_decision, const json& extra, json* trace_out) {
  const PlannerEntry& entry = config.entries.at(entry_index);
  const TrialSeeds seeds = trial_seeds(config.master_seed, trial, entry.label);
  json record = {{"label", entry.label},
                 {"planner", entry.planner},
                 {"params", resolved},
                 {"trial", trial},
                 {"seeds", {{"trial", seeds.trial}, {"env_steps", seeds.env_steps}, {"planner", seeds.planner}}},
                 {"start", episode.start},
                 {"goal", episode.goal}};
  // (each JSON object named: items() of a temporary would dangle in the range-for)
  const json metrics = to_json(episode.metrics);
  for (const auto& [key, value] : metrics.items()) record[key] = value;
  const json statistics = decision_statistics_json(episode);
  for (const auto& [key, value] : statistics.items()) record[key] = value;
  if (config.mode == StudyMode::decisions) record["decision"] = first_decision;
  for (const auto& [key, value] : extra.items()) record[key] = value;
  if (trace_out) {
    // Everything `aags plan --from-trace` needs to rebuild the problem and the planner.
    episode.trace["env"] = config.env;
    episode.trace["env_config"] = env_config;
    episode.trace["label"] = entry.label;
    episode.trace["planner"] = entry.planner;
    episode.trace["planner_config"] = resolved;
    episode.trace["trial"] = trial;
    episode.trace["seeds"] = record.at("seeds");
    episode.trace["start"] = episode.start;
    *trace_out = std::move(episode.trace);
  }
  return record;
}

json job_params(const StudyConfig& config, int trial, std::size_t entry_index) {
  const PlannerEntry& entry = config.entries.at(entry_index);
  json params = entry.params;
  params["seed"] = trial_seeds(config.master_seed, trial, entry.label).planner;
  return resolved_planner_config(entry.planner, params);
}

json run_job(const StudyConfig& config, int trial, std::size_t entry_index, bool record_trace, json* trace_out,
            bool record_decisions) {
  const PlannerEntry& entry = config.entries.at(entry_index);
  const TrialSeeds seeds = trial_seeds(config.master_seed, trial, entry.label);
  json env_config = config.env_config;
  env_config["seed"] = seeds.trial;
  const AnyEnvironment env = make_env(config.env, env_config);
  const json resolved = job_params(config, trial, entry_index);
  const EpisodeOptions options{.steps = config.steps, .record_trace = record_trace, .record_decisions = record_decisions};
  // Mode "decisions" (study.hpp): the first decision goes into the record whole.
  json first_decision;
  // Explicit models (truth.hpp): the regret of the first action and, in episodes, the score
  // of the discounted return Σ γ^t r_t at the study's truth discount.
  json truth;
  EpisodeResult episode = with_env_and_named_planner(env, entry.planner, resolved, [&](const auto& concrete, auto& planner) {
    using E = std::decay_t<decltype(concrete)>;
    Rng env_rng(seeds.env_steps);
    std::optional<Action> first_action;
    double discounted_return = 0.0, discount = 1.0;
    EpisodeResult result = run_episode(concrete, planner, env_rng, options, [&](const Decision& decision, const auto& transition) {
      if (config.mode == StudyMode::decisions && first_decision.is_null()) first_decision = json(to_json(decision));
      if (!first_action) first_action = decision.action;
      discounted_return += discount * transition.reward;
      discount *= config.gamma;
    });
    if constexpr (ExplicitModel<E>) {
      if (first_action) {
        const auto start = concrete.initial_state();
        const std::string key = truth_key(config.env, config.env_config, describe_pose(concrete, start), config.gamma);
        const std::shared_ptr<const Solution> solution = cached_solution(key, [&] {
          SolveOptions solve_options;
          solve_options.gamma = config.gamma;
          return solve(concrete, start, solve_options);
        });
        truth = truth_fields(*solution, concrete.reward_bounds(), config.gamma, *first_action,
                             config.mode == StudyMode::episodes ? std::optional(discounted_return) : std::nullopt);
      }
    }
    return result;
  });

  return job_record(config, trial, entry_index, resolved, env_config, episode, first_decision, truth,
                    record_trace ? trace_out : nullptr);
}

}  // namespace aags::experiment
