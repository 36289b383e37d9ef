// GbopConfig: validation and JSON (DESIGN §7; issue 4 "Bad planner parameters").
#include <cmath>

#include <nlohmann/json.hpp>

#include "aags/error.hpp"
#include "aags/planners/gbop_config.hpp"
#include "config_json.hpp"

namespace aags {

void GbopConfig::validate() const {
  if (!(gamma > 0.0 && gamma < 1.0)) throw_invalid("gamma", gamma, "must be in (0, 1)");
  if (budget < 1) throw_invalid("budget", budget, "must be >= 1");
  if (horizon < 1) throw_invalid("horizon", horizon, "must be >= 1");
  if (max_nodes < 1 || max_nodes > 0xfffffffeULL) throw_invalid("max_nodes", max_nodes, "must be in 1..4294967294");
  if (!(tolerance > 0.0 && std::isfinite(tolerance))) throw_invalid("tolerance", tolerance, "must be finite and > 0");
}

GbopConfig GbopConfig::from_json(const nlohmann::json& json) {
  const detail::JsonConfigReader reader(json, "gbop config",
                                        {"gamma", "budget", "horizon", "seed", "max_nodes", "reuse_graph", "tolerance"});
  GbopConfig config;
  reader.read("gamma", config.gamma);
  reader.read("budget", config.budget);
  reader.read("horizon", config.horizon);
  reader.read("seed", config.seed);
  reader.read("max_nodes", config.max_nodes);
  reader.read("reuse_graph", config.reuse_graph);
  reader.read("tolerance", config.tolerance);
  config.validate();
  return config;
}

nlohmann::json GbopConfig::to_json() const {
  return {{"gamma", gamma},         {"budget", budget},           {"horizon", horizon},    {"seed", seed},
          {"max_nodes", max_nodes}, {"reuse_graph", reuse_graph}, {"tolerance", tolerance}};
}

}  // namespace aags
