#pragma once
// GbopConfig: the parameters of GBOP (gbop.hpp), and their table (aags/params.hpp): the one
// place that says each key's name, type, default (the member's initialiser), allowed values
// and meaning.

#include <cstdint>
#include <optional>

#include <nlohmann/json_fwd.hpp>

#include "aags/params.hpp"
#include "aags/planners/value_bounds.hpp"

namespace aags {

struct GbopConfig {
  double gamma = 0.95;
  std::optional<ValueBounds> value_bounds;  // null: R/(1-γ) (value_bounds.hpp)
  std::uint64_t budget = 500;
  double max_seconds = 0.0;  // time limit per decision; 0 = none (search_clock.hpp)
  int horizon = 50;
  std::uint64_t seed = 0;
  std::uint64_t max_nodes = 1'000'000;
  bool reuse_graph = false;  // off, as in the paper
  double tolerance = 1e-9;

  static const params::Table<GbopConfig>& parameters();
  void validate() const { parameters().validate(*this); }  // throws InvalidArgument naming the field
  // Defaults overridden by the keys of a JSON object; unknown keys, wrong types and bad
  // values throw InvalidArgument ("gbop config: <key> = <value> is invalid: ...").
  static GbopConfig from_json(const nlohmann::json& json) { return parameters().from_json(json); }
  nlohmann::json to_json() const { return parameters().to_json(*this); }
};

inline const params::Table<GbopConfig>& GbopConfig::parameters() {
  using namespace params;
  using C = GbopConfig;
  static const Table<C> table(
      "gbop config",
      {number("gamma", &C::gamma, open(0, 1), "discount γ"),
       value_bounds_entry(&C::value_bounds),
       number("budget", &C::budget, at_least(1), "generative-model calls per decision"),
       number("max_seconds", &C::max_seconds, at_least(0),
              "time limit per decision in seconds, 0 = none: budget or time, whichever comes first, ends the search"),
       number("horizon", &C::horizon, at_least(1), "trajectory depth D"),
       number("seed", &C::seed, any(), "seed of the planner's random choices"),
       number("max_nodes", &C::max_nodes, closed(1, 4294967294.0), "node cap of the graph"),
       flag("reuse_graph", &C::reuse_graph, "keep the graph between decisions"),
       number("tolerance", &C::tolerance, above(0), "value-iteration tolerance")});
  return table;
}

}  // namespace aags
