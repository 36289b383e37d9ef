#pragma once
// AagsConfig: the parameters of AAGS (aags.hpp).
// The planner's parameters as a plain struct (the solver; the planner class binds it to a
// model): defaults, validation and JSON (src/planners/aags_config.cpp).

#include <cstdint>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "aags/dist2belief.hpp"

namespace aags {

struct AagsConfig {
  double alpha = 0.5;               // ambiguity attitude α ∈ [0, 1] (Eq. 3); the paper sweeps it
  double gamma = 0.95;              // discount γ ∈ (0, 1)
  double epsilon = 0.2;             // accuracy ε ∈ (0, 1] of dist2belief
  double confidence = 0.9;          // required confidence c_req ∈ (0, 1) of "known" (paper δ = 0.1)
  std::uint64_t budget = 500;       // generative-model calls per decision, >= 1
  int horizon = 50;                 // trajectory depth D, >= 1
  std::string confidence_model = "logistic";  // ConfidenceModel::names()
  int k_max = 12;                   // K_max, 2..16
  std::string dist2belief = "nonneg";         // "nonneg" (default, [R]) or "pinv"
  std::uint64_t seed = 0;
  std::uint64_t max_nodes = 1'000'000;        // >= 1
  bool reuse_graph = false;         // keep the graph between decisions (off, as in the paper)
  std::uint64_t max_idle_trajectories = 50;   // >= 1
  double beta_scale = 1.0;          // >= 0: τ = max(beta_scale·(1-γ)/γ·Δ, tolerance); 0 = exact
  double tolerance = 1e-9;          // absolute propagation tolerance, > 0

  // Throws InvalidArgument naming the field, the value and what is allowed.
  void validate() const;
  // Defaults overridden by the keys of a JSON object; unknown keys and wrong types throw
  // InvalidArgument (the message lists the allowed keys). The result is validated.
  static AagsConfig from_json(const nlohmann::json& json);
  nlohmann::json to_json() const;

  Dist2BeliefOptions dist2belief_options() const;
};

}  // namespace aags
