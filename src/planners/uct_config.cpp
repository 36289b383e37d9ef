// UctConfig: validation and JSON (DESIGN §7; issue 4 "Bad planner parameters").
#include <cmath>

#include <nlohmann/json.hpp>

#include "aags/error.hpp"
#include "aags/planners/uct_config.hpp"
#include "config_json.hpp"

namespace aags {

void UctConfig::validate() const {
  if (!(c >= 0.0 && std::isfinite(c))) throw_invalid("c", c, "must be finite and >= 0");
  if (!(gamma > 0.0 && gamma < 1.0)) throw_invalid("gamma", gamma, "must be in (0, 1)");
  if (budget < 1) throw_invalid("budget", budget, "must be >= 1");
  if (rollout < 0) throw_invalid("rollout", rollout, "must be >= 0");
  if (horizon < 1) throw_invalid("horizon", horizon, "must be >= 1");
  if (max_nodes < 1 || max_nodes > 0xfffffffeULL) throw_invalid("max_nodes", max_nodes, "must be in 1..4294967294");
}

UctConfig UctConfig::from_json(const nlohmann::json& json) {
  const detail::JsonConfigReader reader(json, "uct config",
                                        {"c", "gamma", "budget", "rollout", "horizon", "seed", "max_nodes"});
  UctConfig config;
  reader.read("c", config.c);
  reader.read("gamma", config.gamma);
  reader.read("budget", config.budget);
  reader.read("rollout", config.rollout);
  reader.read("horizon", config.horizon);
  reader.read("seed", config.seed);
  reader.read("max_nodes", config.max_nodes);
  config.validate();
  return config;
}

nlohmann::json UctConfig::to_json() const {
  return {{"c", c},         {"gamma", gamma}, {"budget", budget},      {"rollout", rollout},
          {"horizon", horizon}, {"seed", seed},   {"max_nodes", max_nodes}};
}

}  // namespace aags
