#pragma once
// GBOP, Graph-Based Optimistic Planning (Leurent & Maillard 2020, "Monte-Carlo Graph Search:
// the value of merging similar states", stochastic version; docs/ALGORITHMS.md §7), the paper's robust
// baseline, on the same SearchGraph as AAGS.
//
// Bounds. For a (node s, action a) with N(s,a) samples, observed outcomes i (empirical
// probabilities p̂_i = n_i/N, mean rewards r̄_i) and one placeholder outcome for the
// successors not seen yet (p̂ = 0, value V_max in the upper and V_min in the lower problem):
//   Q⁺(s,a) = max { Σ_i p_i (r̄_i + γ·U(s'_i)) + p_∅·V_max : KL(p̂ ‖ p) ≤ β_p / N(s,a) }
//   Q⁻(s,a) = min { Σ_i p_i (r̄_i + γ·L(s'_i)) + p_∅·V_min : KL(p̂ ‖ p) ≤ β_p / N(s,a) }
// solved exactly (kl_ball.hpp, Filippi, Cappé & Garivier 2010, App. A), β_p = log(n) with n
// the generative samples stored in the graph so far; the reward enters through its empirical
// mean. Terminal outcomes have value 0 after their reward; unsampled actions have
// Q⁻ = V_min, Q⁺ = V_max (V = R/(1-γ)). Node bounds: U(s) = max_a Q⁺, L(s) = max_a Q⁻.
//
// Search (the loop is graph_search.hpp's, which AAGS and GBOP share). Every trajectory
// starts at the root and follows a = argmax_b Q⁺(s,b) (exact ties broken by the seeded
// RNG); no pair is ever known, so every step calls the generative model (one unit of
// budget), until a terminal transition, depth D, or the budget. After each trajectory,
// partial value iteration (the skeleton's thresholded backpropagation with τ = tol): the
// trajectory's nodes deepest first, then the parents of every node whose L or U moved by
// more than tol since it last queued them (at most 64·nodes + 1024 recomputations per pass),
// tol = max(tolerance, 1e-14·max(|V_min|, |V_max|)) (value_bounds.hpp).
// Final value iteration (the end-of-search rule). Since n grows with every sample, the
// radii of pairs off the trajectory go stale; [R] when the search ends, value iteration over
// the whole graph with the final n (Gauss–Seidel sweeps, newest nodes first, until no bound
// moves by more than tol, at most 10 000 sweeps) makes the bounds the exact fixed point
// before the recommendation argmax_a Q⁻(s_0, a) (exact ties broken by the seeded RNG). A
// root without actions is not searched (no sample, no action statistics).
//
// The rules GBOP gives the skeleton: backup (the KL-ball bounds above, τ = tol),
// end_search (the final value iteration), recommendation_value (Q⁻).
//
// Randomness: the planners' one contract (decision_rng.hpp): decision d reseeds from
// derive_seed(seed, {d, 0}) (tie breaks) and derive_seed(seed, {d, 1}) (the model's steps).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "aags/interrupt.hpp"
#include "aags/model.hpp"
#include "aags/mass_function.hpp"  // Interval
#include "aags/planners/decision.hpp"
#include "aags/planners/gbop_config.hpp"
#include "aags/planners/graph_search.hpp"
#include "aags/planners/kl_ball.hpp"
#include "aags/planners/search_graph.hpp"

namespace aags {

struct GbopSearchStatistics : GraphSearchStatistics {
  std::uint64_t final_sweeps = 0;  // sweeps of the final value iteration
  bool final_converged = false;
};

template <GenerativeModel M>
class GbopPlanner : public GraphSearch<GbopPlanner<M>, M, GbopConfig, GbopSearchStatistics> {
  using Base = GraphSearch<GbopPlanner<M>, M, GbopConfig, GbopSearchStatistics>;
  friend Base;

 public:
  using State = typename M::State;

  // The model must outlive the planner.
  GbopPlanner(const M& model, GbopConfig config) : Base(model, std::move(config)) {}

  // ---- Read-only views of the last search beyond GraphSearch's --------------------------
  // n, the generative samples stored in the graph (β_p = log n).
  std::uint64_t graph_samples() const noexcept { return this->graph_.samples(); }
  // The KL radius β_p / N(s,a) of a pair with `count` samples, at the current n.
  double radius(std::uint64_t count) const {
    return std::log(static_cast<double>(std::max<std::uint64_t>(graph_samples(), 1))) / static_cast<double>(count);
  }

 private:
  static constexpr std::uint64_t kMaxFinalSweeps = 10000;

  // ---- The rules given to GraphSearch -------------------------------------------------
  double recommendation_value(EdgeId e) const { return this->bounds_.edge_lower[e]; }  // Q⁻(s_0, a)
  void end_search() { final_value_iteration(); }

  // Recomputes Q⁻, Q⁺ of every action of `node` (KL-ball backups), then L and U; returns τ = tol.
  double backup(NodeId node) {
    const auto& graph = this->graph_;
    auto& bounds = this->bounds_;
    double lower = -INFINITY, upper = -INFINITY;
    for (std::size_t a = 0; a < graph.num_actions(node); ++a) {
      const EdgeId edge = graph.edge_id(node, a);
      const Edge& e = graph.edge(edge);
      if (e.count > 0) {
        const std::size_t k = e.successors.size();
        if (p_hat_.size() < k + 1) {  // scratch only grows
          p_hat_.resize(k + 1);
          values_lower_.resize(k + 1);
          values_upper_.resize(k + 1);
        }
        for (std::size_t i = 0; i < k; ++i) {
          const Successor& o = e.successors[i];
          p_hat_[i] = static_cast<double>(o.count) / static_cast<double>(e.count);
          const Interval v = this->outcome_values(o);
          values_lower_[i] = v.lower;
          values_upper_[i] = v.upper;
        }
        p_hat_[k] = 0.0;  // the placeholder for unseen successors
        values_lower_[k] = this->v_min_;
        values_upper_[k] = this->v_max_;
        const double r = radius(e.count);
        const std::span<const double> p(p_hat_.data(), k + 1);
        // Trusted: p̂ comes from the counts, the values from bounds inside [V_min, V_max].
        bounds.edge_lower[edge] = kl_ball_min(p, std::span<const double>(values_lower_.data(), k + 1), r, KlBallInput::kTrusted);
        bounds.edge_upper[edge] = kl_ball_max(p, std::span<const double>(values_upper_.data(), k + 1), r, KlBallInput::kTrusted);
      }
      lower = std::max(lower, bounds.edge_lower[edge]);
      upper = std::max(upper, bounds.edge_upper[edge]);
    }
    bounds.set_node(node, lower, upper);
    return this->tolerance_;
  }

  void final_value_iteration() {
    auto& stats = this->stats_;
    auto& bounds = this->bounds_;
    for (stats.final_sweeps = 1; stats.final_sweeps <= kMaxFinalSweeps; ++stats.final_sweeps) {
      // Ctrl-C: the bounds after the sweeps so far are still valid bounds (each sweep only
      // applies the backups); the decision returns now rather than after O(nodes) more work.
      if (stats.final_sweeps > 1 && interrupt_requested()) break;
      double change = 0.0;
      for (NodeId node = static_cast<NodeId>(this->graph_.size()); node-- > 0;) {
        const double lower = bounds.lower(node), upper = bounds.upper(node);
        this->recompute(node);
        change = std::max({change, std::abs(bounds.lower(node) - lower), std::abs(bounds.upper(node) - upper)});
      }
      if (change <= this->tolerance_) {
        stats.final_converged = true;
        break;
      }
    }
    bounds.mark_propagated();
  }

  std::vector<double> p_hat_, values_lower_, values_upper_;  // scratch
};

}  // namespace aags
