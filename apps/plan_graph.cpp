// `aags plan`'s decision and its --graph FILE.json (plan_graph.hpp).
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
nlohmann::ordered_json view_of(const FiniteMdp& env, std::string_view) { return inspect::environment_view(env); }

}  // namespace

Decision plan_decision(const AnyEnvironment& env, std::string_view env_name, std::string_view planner,
                       const nlohmann::json& config, std::uint64_t decision_index, const std::string& graph_path) {
  nlohmann::ordered_json graph;
  const Decision decision = with_env_and_named_planner(env, planner, config, [&](const auto& concrete, auto& instance) {
    instance.set_next_decision(decision_index);
    const Decision d = instance.plan(concrete.initial_state());
    if (!graph_path.empty()) {
      graph = decision_graph_json(concrete, instance, d, position_summary(concrete), view_of(concrete, env_name));
    }
    return d;
  });
  if (!graph_path.empty()) experiment::write_file_atomically("--graph", graph_path, graph.dump() + "\n");
  return decision;
}

}  // namespace aags::cli
