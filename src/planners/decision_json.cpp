// A Decision as JSON (include/aags/planners/decision_json.hpp).
#include "aags/planners/decision_json.hpp"

#include <cmath>
#include <utility>

namespace aags {
namespace {

nlohmann::ordered_json number_or_null(double x) { return std::isnan(x) ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(x); }

}  // namespace

nlohmann::ordered_json decision_summary_json(const Decision& decision) {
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

nlohmann::ordered_json to_json(const DecisionDiagnostics& diagnostics) {
  return nlohmann::ordered_json{{"root_counts", diagnostics.root_counts},
                                {"max_depth", diagnostics.max_depth},
                                {"vacuous_fraction", number_or_null(diagnostics.vacuous_fraction)},
                                {"interval_width", number_or_null(diagnostics.interval_width)},
                                {"known_edges", diagnostics.known_edges},
                                {"h_margin", number_or_null(diagnostics.h_margin)},
                                {"frame_mass_root", diagnostics.frame_mass_root}};
}

nlohmann::ordered_json to_json(const Decision& decision) {
  nlohmann::ordered_json json = decision_summary_json(decision);
  json["diagnostics"] = to_json(decision.diagnostics);
  return json;
}

}  // namespace aags
