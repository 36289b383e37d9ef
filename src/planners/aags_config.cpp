// AagsConfig: validation and JSON (DESIGN §6; issue 4 "Bad planner parameters").
#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "aags/confidence.hpp"
#include "aags/error.hpp"
#include "aags/planners/aags_config.hpp"
#include "config_json.hpp"

namespace aags {

void AagsConfig::validate() const {
  if (!(alpha >= 0.0 && alpha <= 1.0)) throw_invalid("alpha", alpha, "must be in [0, 1]");
  if (!(gamma > 0.0 && gamma < 1.0)) throw_invalid("gamma", gamma, "must be in (0, 1)");
  if (!(epsilon > 0.0 && epsilon <= 1.0)) throw_invalid("epsilon", epsilon, "must be in (0, 1]");
  if (!(confidence > 0.0 && confidence < 1.0)) throw_invalid("confidence", confidence, "must be in (0, 1)");
  if (budget < 1) throw_invalid("budget", budget, "must be >= 1");
  if (horizon < 1) throw_invalid("horizon", horizon, "must be >= 1");
  ConfidenceModel::from_name(confidence_model, "confidence_model");  // throws InvalidArgument naming the key
  if (k_max < 2 || k_max > 16) throw_invalid("k_max", k_max, "must be in 2..16");
  if (dist2belief != "nonneg" && dist2belief != "pinv") {
    throw_invalid("dist2belief", dist2belief, "must be \"nonneg\" or \"pinv\"");
  }
  if (max_nodes < 1 || max_nodes > 0xfffffffeULL) throw_invalid("max_nodes", max_nodes, "must be in 1..4294967294");
  if (max_idle_trajectories < 1) throw_invalid("max_idle_trajectories", max_idle_trajectories, "must be >= 1");
  if (!(beta_scale >= 0.0 && std::isfinite(beta_scale))) throw_invalid("beta_scale", beta_scale, "must be finite and >= 0");
  if (!(tolerance > 0.0 && std::isfinite(tolerance))) throw_invalid("tolerance", tolerance, "must be finite and > 0");
}

AagsConfig AagsConfig::from_json(const nlohmann::json& json) {
  const detail::JsonConfigReader reader(json, "aags config",
                                        {"alpha", "gamma", "epsilon", "confidence", "budget", "horizon",
                                         "confidence_model", "k_max", "dist2belief", "seed", "max_nodes",
                                         "reuse_graph", "max_idle_trajectories", "beta_scale", "tolerance"});
  AagsConfig config;
  reader.read("alpha", config.alpha);
  reader.read("gamma", config.gamma);
  reader.read("epsilon", config.epsilon);
  reader.read("confidence", config.confidence);
  reader.read("budget", config.budget);
  reader.read("horizon", config.horizon);
  reader.read("confidence_model", config.confidence_model);
  reader.read("k_max", config.k_max);
  reader.read("dist2belief", config.dist2belief);
  reader.read("seed", config.seed);
  reader.read("max_nodes", config.max_nodes);
  reader.read("reuse_graph", config.reuse_graph);
  reader.read("max_idle_trajectories", config.max_idle_trajectories);
  reader.read("beta_scale", config.beta_scale);
  reader.read("tolerance", config.tolerance);
  config.validate();
  return config;
}

nlohmann::json AagsConfig::to_json() const {
  return {{"alpha", alpha},
          {"gamma", gamma},
          {"epsilon", epsilon},
          {"confidence", confidence},
          {"budget", budget},
          {"horizon", horizon},
          {"confidence_model", confidence_model},
          {"k_max", k_max},
          {"dist2belief", dist2belief},
          {"seed", seed},
          {"max_nodes", max_nodes},
          {"reuse_graph", reuse_graph},
          {"max_idle_trajectories", max_idle_trajectories},
          {"beta_scale", beta_scale},
          {"tolerance", tolerance}};
}

Dist2BeliefOptions AagsConfig::dist2belief_options() const {
  Dist2BeliefOptions options;
  options.epsilon = epsilon;
  options.k_max = k_max;
  options.method = dist2belief == "pinv" ? Dist2BeliefMethod::kPseudoInverse : Dist2BeliefMethod::kNonNegative;
  return options;
}

}  // namespace aags
