// One episode of a planner chosen by name, with a per-step trace (issue 5). The name ->
// planner mapping is the planner factory's (aags/planners/planner_factory.hpp); this file
// only binds it to the experiment's episode loop (which adds `steps` and the trace).
#include "aags/experiment/episode_runner.hpp"
#include "aags/experiment/study.hpp"
#include "aags/planners/planner_factory.hpp"

namespace aags::experiment {

nlohmann::json resolve_planner_params(const std::string& planner, const nlohmann::json& params) {
  return resolved_planner_config(planner, params);
}

EpisodeOutcome run_planner_episode(const AnyEnvironment& env, const std::string& planner, const nlohmann::json& params,
                                   int steps, std::uint64_t env_seed, bool record_trace) {
  return visit_planner(env, planner, params, [&](const auto& concrete, auto& instance) {
    Rng env_rng(env_seed);
    return run_episode(concrete, instance, steps, env_rng, record_trace);
  });
}

}  // namespace aags::experiment
