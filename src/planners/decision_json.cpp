// A Decision as JSON (include/aags/planners/decision_json.hpp).
#include "aags/planners/decision_json.hpp"

#include <utility>

namespace aags {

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
                                {"stop_reason", to_string(decision.stop_reason)},
                                {"actions", std::move(actions)}};
}

}  // namespace aags
