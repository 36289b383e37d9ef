#pragma once
// AagsConfig: the parameters of AAGS (aags.hpp), and their table (aags/params.hpp): the one
// place that says each key's name, type, default (the member's initialiser), allowed values
// and meaning; validation, JSON, the Python keywords and the docs all come from it.

#include <cstdint>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "aags/confidence.hpp"
#include "aags/dist2belief.hpp"
#include "aags/params.hpp"

namespace aags {

struct AagsConfig {
  double alpha = 0.5;
  double gamma = 0.95;
  double epsilon = 0.2;
  double confidence = 0.9;  // paper δ = 0.1
  std::uint64_t budget = 500;
  double max_seconds = 0.0;  // time limit per decision; 0 = none (search_clock.hpp)
  int horizon = 50;
  std::string confidence_model = "logistic";
  int k_max = 12;
  std::string dist2belief = "nonneg";
  std::uint64_t seed = 0;
  std::uint64_t max_nodes = 1'000'000;
  bool reuse_graph = false;  // off, as in the paper
  std::uint64_t max_idle_trajectories = 50;
  double beta_scale = 1.0;  // τ = max(beta_scale·(1-γ)/γ·Δ, tolerance)
  double tolerance = 1e-9;

  static const params::Table<AagsConfig>& parameters();
  // Throws InvalidArgument naming the field, the value and what is allowed.
  void validate() const { parameters().validate(*this); }
  // Defaults overridden by the keys of a JSON object; unknown keys, wrong types and bad
  // values throw InvalidArgument ("aags config: <key> = <value> is invalid: ...").
  static AagsConfig from_json(const nlohmann::json& json) { return parameters().from_json(json); }
  nlohmann::json to_json() const { return parameters().to_json(*this); }

  Dist2BeliefOptions dist2belief_options() const;
};

inline const params::Table<AagsConfig>& AagsConfig::parameters() {
  using namespace params;
  using C = AagsConfig;
  static const Table<C> table(
      "aags config",
      {number("alpha", &C::alpha, closed(0, 1), "ambiguity attitude α (Eq. 3): 0 robust, 1 optimistic"),
       number("gamma", &C::gamma, open(0, 1), "discount γ"),
       number("epsilon", &C::epsilon, open_closed(0, 1), "accuracy ε of dist2belief (released code: 0.2)"),
       number("confidence", &C::confidence, open(0, 1), "required confidence c_req of \"known\" (s, a)"),
       number("budget", &C::budget, at_least(1), "generative-model calls per decision (paper: 500)"),
       number("max_seconds", &C::max_seconds, at_least(0),
              "time limit per decision in seconds, 0 = none: budget or time, whichever comes first, ends the search"),
       number("horizon", &C::horizon, at_least(1), "trajectory depth D (paper: 50)"),
       choice("confidence_model", &C::confidence_model, ConfidenceModel::names(),
              "confidence model of dist2belief (docs/CONFIDENCE.md)"),
       number("k_max", &C::k_max, closed(2, 16), "K_max: outcomes per (s, a) before merging ([R])"),
       choice("dist2belief", &C::dist2belief, dist2belief_method_names(),
              "[R] non-negative minimum-norm solve; pinv = the paper's literal pseudo-inverse"),
       number("seed", &C::seed, any(), "seed of every random choice (decision d uses derive_seed(seed, [d, ...]))"),
       number("max_nodes", &C::max_nodes, closed(1, 4294967294.0), "node cap of the graph"),
       flag("reuse_graph", &C::reuse_graph, "keep the graph between decisions"),
       number("max_idle_trajectories", &C::max_idle_trajectories, at_least(1),
              "[R] stop after this many trajectories without a model call (everything known)"),
       number("beta_scale", &C::beta_scale, at_least(0), "multiplies the propagation threshold β; 0 = exact"),
       number("tolerance", &C::tolerance, above(0), "absolute propagation tolerance")});
  return table;
}

}  // namespace aags
