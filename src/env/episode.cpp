#include "aags/env/episode.hpp"

namespace aags {

nlohmann::json to_json(const EpisodeMetrics& metrics) {
  if (!metrics.positional) {
    return {{"total_reward", metrics.total_reward}, {"steps", metrics.steps}, {"terminal", metrics.terminal}};
  }
  nlohmann::json out = {
      {"total_reward", metrics.total_reward},
      {"steps", metrics.steps},
      {"reef_steps", metrics.reef_steps},
      {"initial_distance", metrics.initial_distance},
      {"final_distance", metrics.final_distance},
      {"min_distance", metrics.min_distance},
      {"first_step_at_goal", nullptr},
      {"terminal", metrics.terminal},
  };
  if (metrics.first_step_at_goal) out["first_step_at_goal"] = *metrics.first_step_at_goal;
  return out;
}

}  // namespace aags
