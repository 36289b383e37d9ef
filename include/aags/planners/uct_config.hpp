#pragma once
// UctConfig: the parameters of UCT (uct.hpp).
// The planner's parameters as a plain struct (the solver; the planner class binds it to a
// model): defaults, validation and JSON (src/planners/uct_config.cpp).

#include <cstdint>
#include <string>

#include <nlohmann/json_fwd.hpp>

namespace aags {

struct UctConfig {
  double c = 8.0;                 // exploration constant of UCB1, finite, >= 0 (paper: 8)
  double gamma = 0.95;            // discount γ ∈ (0, 1) (paper: 0.95)
  std::uint64_t budget = 500;     // generative-model calls per decision, >= 1 (paper: 500)
  int rollout = 25;               // random rollout length, >= 0 (paper: 25)
  int horizon = 50;               // tree depth limit, >= 1
  std::uint64_t seed = 0;
  std::uint64_t max_nodes = 1'000'000;  // 1..4294967294

  // Throws InvalidArgument naming the field, the value and what is allowed.
  void validate() const;
  // Defaults overridden by the keys of a JSON object; unknown keys and wrong types throw
  // InvalidArgument (the message lists the allowed keys). The result is validated.
  static UctConfig from_json(const nlohmann::json& json);
  nlohmann::json to_json() const;
};

}  // namespace aags
