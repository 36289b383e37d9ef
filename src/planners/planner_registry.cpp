// Planner selection by name (include/aags/planners/planner_registry.hpp).
#include "aags/planners/planner_registry.hpp"

#include <algorithm>
#include <string>

#include "aags/error.hpp"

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

Decision plan_from_start(const AnyEnvironment& env, std::string_view planner, const nlohmann::json& config) {
  return with_env_and_named_planner(env, planner, config,
                                    [](const auto& concrete, auto& instance) { return instance.plan(concrete.initial_state()); });
}

}  // namespace aags
