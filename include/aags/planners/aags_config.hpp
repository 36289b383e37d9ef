#pragma once
// AagsConfig: the parameters of AAGS (aags.hpp), and their table (aags/params.hpp): the one
// place that says each key's name, type, default (the member's initialiser), allowed values
// and meaning; validation, JSON, the Python keywords and the docs all come from it.

#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "aags/confidence.hpp"
#include "aags/dist2belief.hpp"
#include "aags/params.hpp"
#include "aags/planners/value_bounds.hpp"

namespace aags {

struct AagsConfig {
  double alpha = 0.5;
  double gamma = 0.95;
  std::optional<ValueBounds> value_bounds;  // null: R/(1-γ) (value_bounds.hpp)
  double epsilon = 0.2;
  double confidence = 0.9;  // paper δ = 0.1
  std::uint64_t budget = 500;
  double max_seconds = 0.0;  // time limit per decision; 0 = none (search_clock.hpp)
  int horizon = 50;
  std::string confidence_model = "logistic";
  int k_max = 12;
  std::string dist2belief = "nonneg";
  // Variants of the belief functions (dist2belief.hpp, docs/PLANNERS.md).
  std::string confidence_outcomes = "two";  // k of a k-dependent confidence model; monotone
  std::string belief = "imprecise_dirichlet";  // the consistent profile (the paper: fixed_epsilon)
  double idm_strength = 2.0;                // s of belief = imprecise_dirichlet (Walley 1996)
  bool released_frame = false;
  bool released_intervals = false;
  bool released_merge = false;
  std::uint64_t seed = 0;
  std::uint64_t max_nodes = 1'000'000;
  bool reuse_graph = false;  // off, as in the paper
  std::uint64_t max_idle_trajectories = 50;
  double beta_scale = 1.0;  // τ = max(beta_scale·(1-γ)/γ·Δ, tolerance)
  double tolerance = 1e-9;
  // Variants (docs/PLANNERS.md, "AAGS variants"); these default to the paper's rules.
  std::string node_bound = "hurwicz";  // L(s), U(s): hurwicz (a*), sampled (a* among sampled), max
  std::string expand = "optimistic";   // trajectory action: optimistic (argmax Q⁺), all_first, leader_challenger
  std::string recommend = "hurwicz";   // root choice: hurwicz (argmax H), conditioned
  std::string frame_value = "states";  // the frame's phantoms: range (V_min, V_max; paper), states (learnt)
  // Consistency rules (docs/PLANNERS.md "Profiles"; docs/ALGORITHMS.md §10).
  std::string known = "never";         // count: known at N(ε, c_req, k) (paper); never: every step calls the model
  std::string tie_break = "dominance"; // first (paper: a* the first, else seeded random); dominance
  // The released code's search rules (wvu-irl/decision-making, decision_making/planners/aogs.py).
  bool released_node_init = false;
  bool released_horizon_leaf = false;
  bool released_delta = false;
  bool released_propagation = false;
  bool released_known = false;
  // A named set of the keys above (the table's profiles). The default is "consistent": its
  // rules are the initialisers above; "paper" and "released" pin every rule they rely on.
  std::string profile = "consistent";

  static const params::Table<AagsConfig>& parameters();
  // Throws InvalidArgument naming the field, the value and what is allowed.
  void validate() const { parameters().validate(*this); }
  // Defaults overridden by the keys of a JSON object; unknown keys, wrong types and bad
  // values throw InvalidArgument ("aags config: <key> = <value> is invalid: ...").
  static AagsConfig from_json(const nlohmann::json& json) { return parameters().from_json(json); }
  nlohmann::json to_json() const { return parameters().to_json(*this); }

  Dist2BeliefOptions dist2belief_options() const;
  BeliefRules belief_rules() const;

  // The released code's "known" threshold t(ε, δ) (released_known: known iff N > t):
  // aogs.py AOGS.num_samples, t = −ln(1/((2/3)(1 − δ + 1/2)) − 1) / (ε·ln(1/((2/3)(1 − ε)) + 1/2)²)
  // with δ = 1 − confidence; 17.64 at ε = 0.2, δ = 0.1. It inverts the logistic model
  // c = (3/2)/(1 + exp(−N·ε·ℓ)) − 1/2, ℓ = ln(1/((2/3)(1 − ε)) + 1/2) (the released
  // get_confidence, ambiguity_toolbox.py; our `logistic`), but with ℓ² for ℓ: at the
  // defaults our logistic model reaches c = 0.9 at N = 15.25 (16 samples), the released
  // threshold at 17.64 (18 samples). Infinite when the confidence cannot be reached.
  double released_known_threshold() const;
};

inline const params::Table<AagsConfig>& AagsConfig::parameters() {
  using namespace params;
  using C = AagsConfig;
  static const Table<C> table(
      "aags config",
      {number("alpha", &C::alpha, closed(0, 1), "ambiguity attitude α (Eq. 3): 0 robust, 1 optimistic"),
       number("gamma", &C::gamma, open(0, 1), "discount γ"),
       value_bounds_entry(&C::value_bounds),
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
       choice("confidence_outcomes", &C::confidence_outcomes, confidence_outcomes_names(),
              "k at which hoeffding/calibrated c(eps, N, k) is taken: two = 2 and k_max = K_max (both monotone: "
              "c never falls when an edge gets a sample), observed = the observed outcomes (not monotone)"),
       choice("belief", &C::belief, belief_mode_names(),
              "fixed_epsilon = the paper (eps fixed, discount c(eps, N)); fixed_confidence = c_req fixed, "
              "eps(c_req, N) from the model's inverse, no discount (tends to the empirical distribution); "
              "imprecise_dirichlet = Walley's IDM, frame s/(N + s) (idm_strength), eps and the confidence model unused"),
       number("idm_strength", &C::idm_strength, above(0),
              "s of belief = imprecise_dirichlet: singletons n_i/(N + s), frame s/(N + s) (Walley 1996)"),
       flag("released_frame", &C::released_frame,
            "released code's frame: k = 1 frame 1 - c; k >= 2 frame c_req, sets times 1 - c_req, renormalised"),
       flag("released_intervals", &C::released_intervals,
            "released code's intervals p_i +- eps_r, eps_r its fixed-point fit (0 for confidence >= 0.75)"),
       flag("released_merge", &C::released_merge,
            "released code's merging: from K_max - 1 outcomes on, K_max - 1 equal-width bins by value"),
       number("seed", &C::seed, any(), "seed of every random choice (decision d uses derive_seed(seed, [d, ...]))"),
       number("max_nodes", &C::max_nodes, closed(1, 4294967294.0), "node cap of the graph"),
       flag("reuse_graph", &C::reuse_graph, "keep the graph between decisions"),
       number("max_idle_trajectories", &C::max_idle_trajectories, at_least(1),
              "[R] stop after this many trajectories without a model call (everything known)"),
       number("beta_scale", &C::beta_scale, at_least(0), "multiplies the propagation threshold β; 0 = exact"),
       number("tolerance", &C::tolerance, above(0), "absolute propagation tolerance"),
       choice("node_bound", &C::node_bound, {"hurwicz", "sampled", "max"},
              "node bounds: hurwicz = of a* = argmax H (paper); sampled = a* among the sampled actions when any "
              "is; max = L = max Q⁻, U = max Q⁺ (as GBOP)"),
       choice("expand", &C::expand, {"optimistic", "all_first", "leader_challenger"},
              "trajectory action: optimistic = argmax Q⁺ (paper); all_first = an unsampled action first while "
              "the node has one; leader_challenger = at the root the wider interval of the leader (argmax H) "
              "and the challenger (argmax Q⁺ of the others), below it argmax Q⁺ (Kaufmann & Koolen 2017)"),
       choice("recommend", &C::recommend, {"hurwicz", "conditioned"},
              "root choice: hurwicz = argmax H (paper); conditioned = argmax H of each belief function "
              "conditioned on its observed outcomes (frame mass removed; a sampled action first)"),
       choice("frame_value", &C::frame_value, {"range", "states"},
              "what the frame's phantoms (an outcome not seen yet) are worth: range = V_min, V_max (paper); "
              "states = R_min + gamma min(0, L), R_max + gamma max(0, U) over the model's states once the search "
              "has met all of them (the model's state_count), else as range"),
       choice("known", &C::known, {"count", "never"},
              "when (s, a) stops calling the model: count = once N(s, a) >= N(eps, c_req, k), then free empirical "
              "steps (paper); never = every step calls the model (no belief is frozen while the budget lasts)"),
       choice("tie_break", &C::tie_break, {"first", "dominance"},
              "actions within the tolerance of the best H (a*, the recommendation) or of the best Q+ (the "
              "trajectory): first = the first (a*) or seeded random (paper); dominance = the greatest Q- + Q+ "
              "first, so a weakly dominated action is never chosen at alpha = 0 or 1"),
       flag("released_node_init", &C::released_node_init,
            "[released] a new node starts at its parent edge's [Q⁻, Q⁺] and keeps them until an action of it "
            "is sampled"),
       flag("released_horizon_leaf", &C::released_horizon_leaf,
            "[released] a node created by a trajectory's last step (cut at the horizon) is worth "
            "L = U = r/(1-γ), r that step's reward, until an action of it is sampled"),
       flag("released_delta", &C::released_delta, "[released] Δ(s) = 0.1 in τ(s) at every node"),
       flag("released_propagation", &C::released_propagation,
            "[released] backpropagation: the trajectory's nodes once each in a seeded random order; a node "
            "never queues the parent that created it"),
       flag("released_known", &C::released_known,
            "[released] (s, a) is known when N(s, a) > t(ε, 1 - confidence) = 17.64 at the defaults, whatever k"),
       choice("profile", &C::profile, {"paper", "released", "consistent"}, "a named set of keys")},
      [](const C& c) { c.belief_rules().validate(); },
      Profiles{"profile",
               // The paper's rules as specified, listed so that "paper" keeps meaning them
               // when a default changes (configs/sailing-paper.json pins this profile).
               {{"paper",
                 {{"node_bound", "hurwicz"},
                  {"expand", "optimistic"},
                  {"recommend", "hurwicz"},
                  {"belief", "fixed_epsilon"},
                  {"released_node_init", false},
                  {"released_horizon_leaf", false},
                  {"released_delta", false},
                  {"released_propagation", false},
                  {"released_known", false},
                  {"released_frame", false},
                  {"released_intervals", false},
                  {"released_merge", false},
                  {"known", "count"},
                  {"tie_break", "first"},
                  {"frame_value", "range"}}},
                // The released code's rules, search and dist2belief, each its own key.
                {"released",
                 {{"node_bound", "hurwicz"},
                  {"expand", "optimistic"},
                  {"recommend", "hurwicz"},
                  {"belief", "fixed_epsilon"},
                  {"known", "count"},
                  {"tie_break", "first"},
                  {"frame_value", "range"},
                  {"released_node_init", true},
                  {"released_horizon_leaf", true},
                  {"released_delta", true},
                  {"released_propagation", true},
                  {"released_known", true},
                  {"released_frame", true},
                  {"released_intervals", true},
                  {"released_merge", true}}},
                // A consistent AAGS (docs/ALGORITHMS.md §10, docs/PLANNERS.md "Profiles"):
                // beliefs that concentrate as N grows, every step a sample, no dominated choice,
                // unseen outcomes valued over the model's states once all are met.
                {"consistent",
                 {{"known", "never"},
                  {"belief", "imprecise_dirichlet"},
                  {"tie_break", "dominance"},
                  {"frame_value", "states"}}}}});
  return table;
}

}  // namespace aags
