#pragma once
// Choosing a planner by name at run time (the CLI, the experiment runner, Python's
// run_experiment) without making the planners virtual. A planner is named "aags" | "gbop" |
// "uct" and configured by a JSON object whose keys are its config's (AagsConfig, GbopConfig,
// UctConfig ::from_json: unknown keys, wrong types and out-of-range values throw
// InvalidArgument naming the key). The caller's function is instantiated once per
// (environment, planner) pair with the concrete types, so the planner's hot loop calls the
// environment's step() directly:
//
//   aags::with_env_and_named_planner(env, "uct", {{"budget", 100}}, [&](const auto& e, auto& planner) {
//     aags::Decision d = planner.plan(e.initial_state());
//   });
//
// Whole episodes with a planner chosen by name: run_episode_by_name
// (aags/experiment/episode_runner.hpp).

#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "aags/env/factory.hpp"
#include "aags/model.hpp"
#include "aags/planners/aags.hpp"
#include "aags/planners/decision.hpp"
#include "aags/planners/gbop.hpp"
#include "aags/planners/uct.hpp"

namespace aags {

// The names the registry accepts, in the order of the paper's comparison: "aags", "gbop", "uct".
std::vector<std::string_view> planner_names();

// Throws InvalidArgument("<field> = \"name\" is invalid: expected one of aags, gbop, uct
// (did you mean \"uct\"?)") unless `name` is one of planner_names(); `field` names the
// input it came from (a CLI flag, a config key).
void check_planner_name(std::string_view name, std::string_view field = "planner");

// The planner's config parsed and validated, back as JSON with every key (defaults filled in).
nlohmann::json resolved_planner_config(std::string_view name, const nlohmann::json& config);

// Builds the planner `name` for `model` from the JSON config and returns fn(planner). The
// model must outlive the call. Throws InvalidArgument for an unknown name or a bad config.
template <GenerativeModel M, class Fn>
decltype(auto) with_named_planner(const M& model, std::string_view name, const nlohmann::json& config, Fn&& fn) {
  check_planner_name(name);
  if (name == "aags") {
    AagsPlanner<M> planner(model, AagsConfig::from_json(config));
    return std::forward<Fn>(fn)(planner);
  }
  if (name == "gbop") {
    GbopPlanner<M> planner(model, GbopConfig::from_json(config));
    return std::forward<Fn>(fn)(planner);
  }
  UctPlanner<M> planner(model, UctConfig::from_json(config));
  return std::forward<Fn>(fn)(planner);
}

// Returns fn(environment, planner) with the concrete environment held by `env` and the
// planner `name` built for it (as with_named_planner).
template <class Fn>
decltype(auto) with_env_and_named_planner(const AnyEnvironment& env, std::string_view name,
                                          const nlohmann::json& config, Fn&& fn) {
  return std::visit(
      [&](const auto& concrete) -> decltype(auto) {
        return with_named_planner(concrete, name, config,
                                  [&](auto& planner) -> decltype(auto) { return fn(concrete, planner); });
      },
      env);
}

// One decision of the named planner from the environment's start state.
Decision plan_from_start(const AnyEnvironment& env, std::string_view planner, const nlohmann::json& config);

}  // namespace aags
