#pragma once
// `aags plan --graph FILE.json`: the decision and its search graph (docs/INSPECT.md).

#include <cstdint>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "aags/env/factory.hpp"
#include "aags/planners/decision.hpp"

namespace aags::cli {

// One decision of the named planner from the environment's start state, as
// plan_from_start but numbered `decision_index` in the planner's seeding contract
// (aags/planners/decision_rng.hpp: decision d of an episode draws from derive_seed(seed,
// {d, ...})). Unless `graph_path` is empty, the decision graph of its search is written
// there (atomically; a write failure is InvalidArgument naming --graph). `env_name` is the
// --env name the graph records.
Decision plan_decision(const AnyEnvironment& env, std::string_view env_name, std::string_view planner,
                       const nlohmann::json& config, std::uint64_t decision_index, const std::string& graph_path);

}  // namespace aags::cli
