// Planner selection by name (include/aags/planners/planner_factory.hpp).
#include "aags/planners/planner_factory.hpp"

#include <algorithm>
#include <string>

namespace aags {

std::vector<std::string_view> planner_names() { return {"aags", "gbop", "uct"}; }

void check_planner_name(std::string_view name, std::string_view field) {
  const auto names = planner_names();
  if (std::find(names.begin(), names.end(), name) != names.end()) return;
  std::string list;
  for (std::string_view n : names) list += (list.empty() ? "" : ", ") + std::string(n);
  throw_invalid(field, '"' + std::string(name) + '"', "expected one of " + list + did_you_mean(name, names));
}

nlohmann::json resolved_planner_config(std::string_view name, const nlohmann::json& config) {
  check_planner_name(name);
  if (name == "aags") return AagsConfig::from_json(config).to_json();
  if (name == "gbop") return GbopConfig::from_json(config).to_json();
  return UctConfig::from_json(config).to_json();
}

nlohmann::ordered_json to_json(const Decision& decision) {
  nlohmann::ordered_json actions = nlohmann::ordered_json::array();
  for (const ActionStatistics& a : decision.actions) {
    actions.push_back(nlohmann::ordered_json{
        {"action", a.action}, {"lower", a.lower}, {"upper", a.upper}, {"value", a.value}, {"count", a.count}});
  }
  return nlohmann::ordered_json{{"action", decision.action},
          {"samples", decision.samples},
          {"nodes", decision.nodes},
          {"trajectories", decision.trajectories},
          {"seconds", decision.seconds},
          {"node_limit_reached", decision.node_limit_reached},
          {"actions", std::move(actions)}};
}

Decision plan_from_start(const AnyEnvironment& env, std::string_view planner, const nlohmann::json& config) {
  return visit_planner(env, planner, config,
                       [](const auto& concrete, auto& instance) { return instance.plan(concrete.initial_state()); });
}

nlohmann::ordered_json planning_summary(const PlannedEpisode& episode) {
  const std::size_t n = episode.decision_seconds.size();
  double mean_seconds = 0.0;
  double median_seconds = 0.0;
  double max_seconds = 0.0;
  double mean_samples = 0.0;
  std::uint64_t max_samples = 0;
  if (n > 0) {
    std::vector<double> sorted = episode.decision_seconds;
    std::sort(sorted.begin(), sorted.end());
    for (double s : sorted) mean_seconds += s;
    mean_seconds /= static_cast<double>(n);
    median_seconds = n % 2 == 1 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
    max_seconds = sorted.back();
    for (std::uint64_t s : episode.decision_samples) {
      mean_samples += static_cast<double>(s);
      max_samples = std::max(max_samples, s);
    }
    mean_samples /= static_cast<double>(n);
  }
  using Ordered = nlohmann::ordered_json;
  return Ordered{{"decisions", n},
                 {"seconds_per_decision", Ordered{{"mean", mean_seconds}, {"median", median_seconds}, {"max", max_seconds}}},
                 {"samples_per_decision", Ordered{{"mean", mean_samples}, {"max", max_samples}}}};
}

PlannedEpisode run_planned_episode(const AnyEnvironment& env, std::string_view planner, const nlohmann::json& config,
                                   std::uint64_t env_step_seed) {
  return visit_planner(env, planner, config, [&](const auto& concrete, auto& instance) {
    Rng env_rng(env_step_seed);
    return run_planned_episode(concrete, instance, env_rng);
  });
}

}  // namespace aags
