#pragma once
// Exact oracles for the graph planners: value iteration, run to convergence, on a finite MDP
// whose (s, a) transition models are given as sets of models.
//
//   hurwicz_value_iteration  (AAGS, docs/ALGORITHMS.md §6): each sampled (s, a) has a belief function
//     over its observed outcomes; with the current node bounds L, U
//       Q⁻(s,a) = Σ_C m(C)·min_{ω∈C} (r̄_ω + γ L(s'_ω))   (phantom L: V_min)
//       Q⁺(s,a) = Σ_C m(C)·max_{ω∈C} (r̄_ω + γ U(s'_ω))   (phantom U: V_max)
//     (terminal outcomes: L = U = 0 after the reward; unsampled actions V_min / V_max);
//     a* = argmax_a (1-α)Q⁻ + αQ⁺ (the first action whose H is within tie_tolerance of the
//     greatest; 0 = first on exact ties), L(s) = Q⁻(s,a*), U(s) = Q⁺(s,a*).
//     Node-bound variants (AagsConfig::node_bound): kSampled takes a* among the sampled
//     actions when there is one; kMax sets L(s) = max_a Q⁻, U(s) = max_a Q⁺ (another fixed
//     point). `fixed` (optional, per node) pins the bounds of a node none of whose actions is
//     sampled (the released_node_init / released_horizon_leaf leaves).
//     The expectations are computed here from the focal sets, independently of
//     BeliefFunction's own lower/upper_expectation; with idm_strength s > 0 (belief =
//     imprecise_dirichlet) from Walley's definition instead, for any number of outcomes:
//       Q⁻ = (Σ n_i (r̄_i + γ L(s'_i)) + s·V_min)/(N + s),  Q⁺ likewise with U and V_max.
//   kl_value_iteration (GBOP, docs/ALGORITHMS.md §7): Q± = max/min over the KL ball
//     KL(p̂‖p) ≤ radius(s,a) of Σ p_i (r̄_i + γ U_i / L_i), plus one unseen outcome worth
//     V_max / V_min; U(s) = max_a Q⁺, L(s) = max_a Q⁻.
//
// Jacobi sweeps from L = V_min, U = V_max until no bound moves by more than `tolerance`.
// graph_to_oracle_mdp() reads a planner's final SearchGraph (its nodes, counts, mean rewards).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "aags/dist2belief.hpp"
#include "aags/planners/kl_ball.hpp"
#include "aags/planners/search_graph.hpp"

namespace aags::testing {

struct OracleOutcome {
  std::size_t next = 0;
  std::uint64_t count = 0;
  double reward = 0.0;
  bool terminal = false;
};

struct OracleMdp {
  // actions[s][a] = observed outcomes of (s, a); empty = unsampled.
  std::vector<std::vector<std::vector<OracleOutcome>>> actions;
};

template <class State>
OracleMdp graph_to_oracle_mdp(const SearchGraph<State>& graph) {
  OracleMdp mdp;
  mdp.actions.resize(graph.size());
  for (NodeId n = 0; n < graph.size(); ++n) {
    for (std::size_t a = 0; a < graph.num_actions(n); ++a) {
      std::vector<OracleOutcome> outcomes;
      for (const Successor& o : graph.edge(n, a).successors) outcomes.push_back({o.node, o.count, o.mean_reward, o.terminal});
      mdp.actions[n].push_back(std::move(outcomes));
    }
  }
  return mdp;
}

enum class OracleNodeBound { kHurwicz, kSampled, kMax };

struct OracleResult {
  std::vector<double> lower, upper;
  std::vector<std::vector<double>> q_lower, q_upper;
  int sweeps = 0;
  bool converged = false;
};

// Σ_C m(C)·min (lower) and Σ_C m(C)·max (upper) over the focal sets of `belief`, with the
// values of its cells taken as the min / max of the outcomes they hold.
inline Interval focal_expectation(const BeliefFunction& belief, const std::vector<double>& lower_values,
                                  const std::vector<double>& upper_values, double v_min, double v_max) {
  const int cells = belief.num_cells();
  std::vector<double> cell_min(static_cast<std::size_t>(cells), INFINITY), cell_max(static_cast<std::size_t>(cells), -INFINITY);
  for (std::size_t i = 0; i < lower_values.size(); ++i) {
    const auto c = static_cast<std::size_t>(belief.cell_of(i));
    cell_min[c] = std::min(cell_min[c], lower_values[i]);
    cell_max[c] = std::max(cell_max[c], upper_values[i]);
  }
  Interval e{0.0, 0.0};
  const auto sets = belief.mass().focal_sets();
  const auto masses = belief.mass().masses();
  for (std::size_t j = 0; j < sets.size(); ++j) {
    double lo = (sets[j].phantoms & kPhantomLower) ? v_min : INFINITY;
    double hi = (sets[j].phantoms & kPhantomUpper) ? v_max : -INFINITY;
    for (int c = 0; c < cells; ++c) {
      if ((sets[j].outcomes >> c) & 1U) {
        lo = std::min(lo, cell_min[static_cast<std::size_t>(c)]);
        hi = std::max(hi, cell_max[static_cast<std::size_t>(c)]);
      }
    }
    // A focal set holding only U (resp. L) still has a value for the other expectation.
    if (lo == INFINITY) lo = v_max;
    if (hi == -INFINITY) hi = v_min;
    e.lower += masses[j] * lo;
    e.upper += masses[j] * hi;
  }
  return e;
}

inline OracleResult hurwicz_value_iteration(const OracleMdp& mdp, Dist2Belief& dist2belief, double alpha,
                                            double gamma, double v_min, double v_max, double tolerance = 1e-13,
                                            int max_sweeps = 200000, double tie_tolerance = 0.0,
                                            OracleNodeBound node_bound = OracleNodeBound::kHurwicz,
                                            const std::vector<std::optional<Interval>>& fixed = {},
                                            double idm_strength = 0.0) {
  const std::size_t n = mdp.actions.size();
  OracleResult r;
  r.lower.assign(n, v_min);
  r.upper.assign(n, v_max);
  r.q_lower.resize(n);
  r.q_upper.resize(n);
  // The belief functions depend on the counts only: one per (s, a), computed once.
  std::vector<std::vector<const BeliefFunction*>> beliefs(n);
  for (std::size_t s = 0; s < n; ++s) {
    for (const auto& outcomes : mdp.actions[s]) {
      std::vector<std::uint64_t> counts;
      for (const OracleOutcome& o : outcomes) counts.push_back(o.count);
      beliefs[s].push_back(outcomes.empty() || idm_strength > 0.0 ? nullptr : &dist2belief(counts));
    }
  }
  for (r.sweeps = 1; r.sweeps <= max_sweeps; ++r.sweeps) {
    std::vector<double> lower(n), upper(n);
    for (std::size_t s = 0; s < n; ++s) {
      const auto& acts = mdp.actions[s];
      r.q_lower[s].assign(acts.size(), v_min);
      r.q_upper[s].assign(acts.size(), v_max);
      if (acts.empty()) {
        lower[s] = upper[s] = 0.0;
        continue;
      }
      for (std::size_t a = 0; a < acts.size(); ++a) {
        if (acts[a].empty()) continue;
        std::vector<double> lv, uv;
        for (const OracleOutcome& o : acts[a]) {
          lv.push_back(o.reward + (o.terminal ? 0.0 : gamma * r.lower[o.next]));
          uv.push_back(o.reward + (o.terminal ? 0.0 : gamma * r.upper[o.next]));
        }
        if (idm_strength > 0.0) {
          double count = 0.0, lower_sum = 0.0, upper_sum = 0.0;
          for (std::size_t i = 0; i < acts[a].size(); ++i) {
            const auto n_i = static_cast<double>(acts[a][i].count);
            count += n_i;
            lower_sum += n_i * lv[i];
            upper_sum += n_i * uv[i];
          }
          r.q_lower[s][a] = (lower_sum + idm_strength * v_min) / (count + idm_strength);
          r.q_upper[s][a] = (upper_sum + idm_strength * v_max) / (count + idm_strength);
        } else {
          const Interval q = focal_expectation(*beliefs[s][a], lv, uv, v_min, v_max);
          r.q_lower[s][a] = q.lower;
          r.q_upper[s][a] = q.upper;
        }
      }
      bool any_sampled = false;
      for (const auto& outcomes : acts) any_sampled = any_sampled || !outcomes.empty();
      if (!any_sampled && s < fixed.size() && fixed[s]) {
        lower[s] = fixed[s]->lower;
        upper[s] = fixed[s]->upper;
        continue;
      }
      if (node_bound == OracleNodeBound::kMax) {
        lower[s] = *std::max_element(r.q_lower[s].begin(), r.q_lower[s].end());
        upper[s] = *std::max_element(r.q_upper[s].begin(), r.q_upper[s].end());
        continue;
      }
      // kSampled with a sampled action: a* among the sampled ones.
      const bool only_sampled = node_bound == OracleNodeBound::kSampled && any_sampled;
      const auto eligible = [&](std::size_t b) { return !only_sampled || !acts[b].empty(); };
      const auto h = [&](std::size_t b) { return (1 - alpha) * r.q_lower[s][b] + alpha * r.q_upper[s][b]; };
      double best_h = -INFINITY;
      for (std::size_t a = 0; a < acts.size(); ++a) {
        if (eligible(a)) best_h = std::max(best_h, h(a));
      }
      std::size_t best = 0;
      while (!eligible(best) || h(best) < best_h - tie_tolerance) ++best;
      lower[s] = r.q_lower[s][best];
      upper[s] = r.q_upper[s][best];
    }
    double change = 0.0;
    for (std::size_t s = 0; s < n; ++s) {
      change = std::max({change, std::abs(lower[s] - r.lower[s]), std::abs(upper[s] - r.upper[s])});
    }
    r.lower = std::move(lower);
    r.upper = std::move(upper);
    if (change <= tolerance) {
      r.converged = true;
      break;
    }
  }
  return r;
}

// radius(s, a, N(s,a)) gives the KL radius of each sampled pair.
inline OracleResult kl_value_iteration(const OracleMdp& mdp, const std::function<double(std::uint64_t)>& radius,
                                       double gamma, double v_min, double v_max, double tolerance = 1e-13,
                                       int max_sweeps = 200000) {
  const std::size_t n = mdp.actions.size();
  OracleResult r;
  r.lower.assign(n, v_min);
  r.upper.assign(n, v_max);
  r.q_lower.resize(n);
  r.q_upper.resize(n);
  for (r.sweeps = 1; r.sweeps <= max_sweeps; ++r.sweeps) {
    std::vector<double> lower(n), upper(n);
    for (std::size_t s = 0; s < n; ++s) {
      const auto& acts = mdp.actions[s];
      r.q_lower[s].assign(acts.size(), v_min);
      r.q_upper[s].assign(acts.size(), v_max);
      if (acts.empty()) {
        lower[s] = upper[s] = 0.0;
        continue;
      }
      for (std::size_t a = 0; a < acts.size(); ++a) {
        if (acts[a].empty()) continue;
        std::uint64_t total = 0;
        for (const OracleOutcome& o : acts[a]) total += o.count;
        std::vector<double> p, lv, uv;
        for (const OracleOutcome& o : acts[a]) {
          p.push_back(static_cast<double>(o.count) / static_cast<double>(total));
          lv.push_back(o.reward + (o.terminal ? 0.0 : gamma * r.lower[o.next]));
          uv.push_back(o.reward + (o.terminal ? 0.0 : gamma * r.upper[o.next]));
        }
        p.push_back(0.0);  // the unseen outcome
        lv.push_back(v_min);
        uv.push_back(v_max);
        r.q_lower[s][a] = kl_ball_min(p, lv, radius(total));
        r.q_upper[s][a] = kl_ball_max(p, uv, radius(total));
      }
      lower[s] = *std::max_element(r.q_lower[s].begin(), r.q_lower[s].end());
      upper[s] = *std::max_element(r.q_upper[s].begin(), r.q_upper[s].end());
    }
    double change = 0.0;
    for (std::size_t s = 0; s < n; ++s) {
      change = std::max({change, std::abs(lower[s] - r.lower[s]), std::abs(upper[s] - r.upper[s])});
    }
    r.lower = std::move(lower);
    r.upper = std::move(upper);
    if (change <= tolerance) {
      r.converged = true;
      break;
    }
  }
  return r;
}

}  // namespace aags::testing
