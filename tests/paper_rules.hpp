#pragma once
// The paper's rules (profile "paper", docs/ALGORITHMS.md §6) for the tests that check Alg. 1-2
// as specified: the default profile is "consistent" (§10), so those tests start from here.
#include <nlohmann/json.hpp>

#include "aags/planners/aags_config.hpp"

namespace aags::testing {

// `base` with every rule of the paper profile (its other keys, e.g. alpha and budget, kept).
inline AagsConfig paper_rules(const AagsConfig& base = AagsConfig{}) {
  return AagsConfig::parameters().from_json(nlohmann::json{{"profile", "paper"}}, base);
}

}  // namespace aags::testing
