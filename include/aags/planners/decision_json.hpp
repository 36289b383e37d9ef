#pragma once
// A Decision as JSON: what `aags plan --json` prints and Python's Decision.to_dict holds.

#include <nlohmann/json.hpp>

#include "aags/planners/decision.hpp"

namespace aags {

// {"action", "samples", "nodes", "trajectories", "seconds", "node_limit_reached",
//  "actions": [{"action", "lower", "upper", "value", "count"}, ...]}, keys in that order.
nlohmann::ordered_json to_json(const Decision& decision);

}  // namespace aags
