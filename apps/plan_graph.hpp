#pragma once
// `aags plan --graph FILE.json`: the decision and its search graph (docs/INSPECT.md).

#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "aags/env/factory.hpp"
#include "aags/planners/decision.hpp"

namespace aags::cli {

// One decision of the named planner from the environment's start state, as
// plan_from_start, with the decision graph of its search written to `graph_path`
// (atomically; a write failure is InvalidArgument naming --graph). `env_name` is the
// --env name the graph records.
Decision plan_and_write_graph(const AnyEnvironment& env, std::string_view env_name, std::string_view planner,
                              const nlohmann::json& config, const std::string& graph_path);

}  // namespace aags::cli
