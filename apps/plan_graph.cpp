// `aags plan --graph FILE.json` (plan_graph.hpp).
#include "plan_graph.hpp"

#include "aags/experiment/files.hpp"
#include "aags/inspect.hpp"
#include "aags/planners/decision_graph.hpp"
#include "aags/planners/planner_registry.hpp"

namespace aags::cli {
namespace {

nlohmann::ordered_json view_of(const Sailing& env, std::string_view) { return inspect::environment_view(env); }
nlohmann::ordered_json view_of(const GridWorld& env, std::string_view name) {
  return inspect::environment_view(env, name);
}

}  // namespace

Decision plan_and_write_graph(const AnyEnvironment& env, std::string_view env_name, std::string_view planner,
                              const nlohmann::json& config, const std::string& graph_path) {
  nlohmann::ordered_json graph;
  const Decision decision = with_env_and_named_planner(env, planner, config, [&](const auto& concrete, auto& instance) {
    const Decision d = instance.plan(concrete.initial_state());
    graph = decision_graph_json(concrete, instance, d, position_summary(concrete), view_of(concrete, env_name));
    return d;
  });
  experiment::write_file_atomically("--graph", graph_path, graph.dump() + "\n");
  return decision;
}

}  // namespace aags::cli
