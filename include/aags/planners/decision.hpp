#pragma once
// What every planner returns from one decision: the chosen action and the statistics of
// the search that produced it (POMDPs.jl's action_info: the user gets both).

#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "aags/model.hpp"

namespace aags {

struct ActionStatistics {
  Action action = 0;
  double lower = 0.0;   // Q⁻(s0, a); for UCT, its mean estimate
  double upper = 0.0;   // Q⁺(s0, a); for UCT, its mean estimate
  double value = 0.0;   // the quantity the recommendation maximises (H for AAGS, Q⁻ for GBOP, mean for UCT)
  std::uint64_t count = 0;  // samples of (s0, a)
};

// How informed the decision was: cheap summaries of the search, filled by every planner once
// per decision in O(nodes + edges) (docs/PLANNERS.md, "Decision diagnostics", says what
// each tells). A quantity a planner does not have is NaN (a number) or empty (a list).
struct DecisionDiagnostics {
  static constexpr double kAbsent = std::numeric_limits<double>::quiet_NaN();

  // N(s0, a) per root action, in the model's order (the counts of Decision::actions).
  std::vector<std::uint64_t> root_counts;
  // Steps of the deepest trajectory of this search. AAGS, GBOP: transitions from the root
  // (model calls and free empirical steps; the terminal one included); UCT: steps in the
  // tree (selection and the expansion step), rollout steps not counted. 0: not searched.
  int max_depth = 0;
  // AAGS, GBOP: among the expanded nodes of the graph (at least one action sampled), the
  // share whose bounds still equal [V_min, V_max] within the propagation tolerance tol
  // (|L - V_min| <= tol and |U - V_max| <= tol). NaN: no expanded node; UCT (no bounds).
  double vacuous_fraction = kAbsent;
  // AAGS, GBOP: the mean over the same expanded nodes of (U - L) / (V_max - V_min), the
  // width of their bounds as a share of the value range: 1 for a vacuous node, 0 for a node
  // whose value is pinned. Read with vacuous_fraction: a node that has learnt anything at
  // all is not vacuous, however wide its bounds still are, so vacuous_fraction 0 with
  // interval_width 0.7 means bounds still 70% of the range wide. NaN: no expanded node;
  // UCT (no bounds); V_max = V_min.
  double interval_width = kAbsent;
  // Edges of the graph that count as known (AAGS: N(s,a) >= N(ε, c_req, k), stepped from
  // the empirical distribution without a model call). GBOP and UCT never know a pair: 0.
  std::uint64_t known_edges = 0;
  // (best - second-best recommendation value at the root) / (V_max - V_min), the values of
  // Decision::actions (AAGS: H, GBOP: Q⁻, UCT: the mean, V_min if untried). One root
  // action: 1 (the choice is forced). NaN: no root action. V_max = V_min: 0.
  double h_margin = kAbsent;
  // AAGS only, per root action: the mass m(Θ ∪ {L, U}) of its belief function on the
  // frame, after discounting (docs/ALGORITHMS.md §3). An unsampled action's belief
  // function is vacuous: 1, which is what makes its bounds [V_min, V_max]. GBOP, UCT: empty.
  std::vector<double> frame_mass_root;
};

// h_margin of DecisionDiagnostics from the root actions' recommendation values.
inline double recommendation_margin(std::span<const ActionStatistics> actions, double v_min, double v_max) {
  if (actions.empty()) return DecisionDiagnostics::kAbsent;
  if (actions.size() == 1) return 1.0;
  double best = -INFINITY, second = -INFINITY;
  for (const ActionStatistics& a : actions) {
    if (a.value > best) {
      second = best;
      best = a.value;
    } else if (a.value > second) {
      second = a.value;
    }
  }
  return v_max > v_min ? (best - second) / (v_max - v_min) : 0.0;
}

// What ended a search (the first condition met; search_clock.hpp for the time and interrupt
// checks): the budget was spent; max_seconds passed; max_idle_trajectories trajectories in a
// row made no model call (AAGS); a new state would exceed max_nodes (AAGS, GBOP; UCT goes
// on without storing it); the interrupt request (Ctrl-C, aags/interrupt.hpp); the root has
// no actions, so nothing was searched.
enum class StopReason : std::uint8_t { budget, max_seconds, idle, node_limit, interrupted, terminal_root };

constexpr std::string_view to_string(StopReason reason) noexcept {
  switch (reason) {
    case StopReason::budget: return "budget";
    case StopReason::max_seconds: return "max_seconds";
    case StopReason::idle: return "idle";
    case StopReason::node_limit: return "node_limit";
    case StopReason::interrupted: return "interrupted";
    case StopReason::terminal_root: return "terminal_root";
  }
  return "budget";
}

struct Decision {
  Action action = 0;
  std::uint64_t samples = 0;       // generative-model calls spent (never above the budget)
  std::uint64_t nodes = 0;         // nodes in the graph / tree at the end of the search
  std::uint64_t trajectories = 0;  // trajectories sampled from the root
  double seconds = 0.0;            // wall time of the decision
  bool node_limit_reached = false; // the search stopped at max_nodes
  StopReason stop_reason = StopReason::budget;  // what ended the search
  std::vector<ActionStatistics> actions;  // one per root action, in the model's order
  DecisionDiagnostics diagnostics;
};

}  // namespace aags
