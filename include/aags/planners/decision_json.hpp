#pragma once
// A Decision as JSON: what `aags plan --json` prints and Python's Decision.to_dict holds.

#include <nlohmann/json.hpp>

#include "aags/planners/decision.hpp"

namespace aags {

// {"action", "samples", "nodes", "trajectories", "seconds", "node_limit_reached",
//  "actions": [{"action", "lower", "upper", "value", "count"}, ...],
//  "diagnostics": to_json(decision.diagnostics)}, keys in that order.
nlohmann::ordered_json to_json(const Decision& decision);

// {"root_counts": [...], "max_depth", "vacuous_fraction", "interval_width", "known_edges", "h_margin",
//  "frame_mass_root": [...]}; a NaN (absent) number is null.
nlohmann::ordered_json to_json(const DecisionDiagnostics& diagnostics);

// to_json(decision) without "diagnostics": the "decision" object of a decision-graph file
// (decision_graph.hpp), whose schema aags inspect reads.
nlohmann::ordered_json decision_summary_json(const Decision& decision);

}  // namespace aags
