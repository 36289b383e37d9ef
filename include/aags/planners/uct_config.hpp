#pragma once
// UctConfig: the parameters of UCT (uct.hpp), and their table (aags/params.hpp): the one
// place that says each key's name, type, default (the member's initialiser), allowed values
// and meaning.

#include <cstdint>
#include <optional>

#include <nlohmann/json_fwd.hpp>

#include "aags/params.hpp"
#include "aags/planners/value_bounds.hpp"

namespace aags {

struct UctConfig {
  double c = 8.0;
  double gamma = 0.95;
  std::optional<ValueBounds> value_bounds;  // null: R/(1-γ) (value_bounds.hpp)
  std::uint64_t budget = 500;
  double max_seconds = 0.0;  // time limit per decision; 0 = none (search_clock.hpp)
  int rollout = 25;
  int horizon = 50;
  std::uint64_t seed = 0;
  std::uint64_t max_nodes = 1'000'000;

  static const params::Table<UctConfig>& parameters();
  // Throws InvalidArgument naming the field, the value and what is allowed.
  void validate() const { parameters().validate(*this); }
  // Defaults overridden by the keys of a JSON object; unknown keys, wrong types and bad
  // values throw InvalidArgument ("uct config: <key> = <value> is invalid: ...").
  static UctConfig from_json(const nlohmann::json& json) { return parameters().from_json(json); }
  nlohmann::json to_json() const { return parameters().to_json(*this); }
};

inline const params::Table<UctConfig>& UctConfig::parameters() {
  using namespace params;
  using C = UctConfig;
  static const Table<C> table(
      "uct config",
      {number("c", &C::c, at_least(0), "exploration constant of UCB1 (paper: 8)"),
       number("gamma", &C::gamma, open(0, 1), "discount γ (paper: 0.95)"),
       value_bounds_entry(&C::value_bounds),
       number("budget", &C::budget, at_least(1), "generative-model calls per decision, tree and rollouts (paper: 500)"),
       number("max_seconds", &C::max_seconds, at_least(0),
              "time limit per decision in seconds, 0 = none: budget or time, whichever comes first, ends the search"),
       number("rollout", &C::rollout, at_least(0), "random rollout length (paper: 25)"),
       number("horizon", &C::horizon, at_least(1), "tree depth limit"),
       number("seed", &C::seed, any(), "seed of the planner's generator"),
       number("max_nodes", &C::max_nodes, closed(1, 4294967294.0), "node cap of the tree")});
  return table;
}

}  // namespace aags
