#pragma once
// GbopConfig: the parameters of GBOP (gbop.hpp).
// The planner's parameters as a plain struct (the solver; the planner class binds it to a
// model): defaults, validation and JSON (src/planners/gbop_config.cpp).

#include <cstdint>
#include <string>

#include <nlohmann/json_fwd.hpp>

namespace aags {

struct GbopConfig {
  double gamma = 0.95;               // discount γ ∈ (0, 1)
  std::uint64_t budget = 500;        // generative-model calls per decision, >= 1
  int horizon = 50;                  // trajectory depth D, >= 1
  std::uint64_t seed = 0;
  std::uint64_t max_nodes = 1'000'000;  // >= 1
  bool reuse_graph = false;          // keep the graph between decisions (off, as in the paper)
  double tolerance = 1e-9;           // value-iteration tolerance, > 0

  void validate() const;  // throws InvalidArgument naming the field
  // Defaults overridden by the keys of a JSON object; unknown keys and wrong types throw
  // InvalidArgument (the message lists the allowed keys). The result is validated.
  static GbopConfig from_json(const nlohmann::json& json);
  nlohmann::json to_json() const;
};

}  // namespace aags
