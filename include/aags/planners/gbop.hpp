#pragma once
// GBOP, Graph-Based Optimistic Planning (Leurent & Maillard 2020, "Monte-Carlo Graph Search:
// the value of merging similar states", stochastic version; DESIGN §7), the paper's robust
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
// Search. Every trajectory starts at the root and follows a = argmax_b Q⁺(s,b) (exact ties
// broken by the seeded RNG); every step calls the generative model (one unit of budget),
// until a terminal transition, depth D, or the budget. After each trajectory, partial value
// iteration: the trajectory's nodes deepest first, then the parents of every node whose L or
// U moved by more than tol since it last queued them (at most 64·nodes + 1024
// recomputations per pass), tol = max(tolerance, 1e-14·max(|V_min|, |V_max|)) (value_bounds.hpp).
// Since n grows with every sample, the radii of pairs off the trajectory go stale; [R] when
// the search ends, value iteration over the whole graph with the final n (Gauss–Seidel
// sweeps, newest nodes first, until no bound moves by more than tol, at most 10 000 sweeps)
// makes the bounds the exact fixed point before the recommendation argmax_a Q⁻(s_0, a)
// (exact ties broken by the seeded RNG). A root without actions is not searched (no sample,
// no action statistics).
//
// Randomness as in AAGS: decision d reseeds from derive_seed(seed, {d, 0}) and {d, 1}.

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "aags/model.hpp"
#include "aags/mass_function.hpp"  // Interval
#include "aags/planners/gbop_config.hpp"
#include "aags/planners/decision.hpp"
#include "aags/planners/kl_ball.hpp"
#include "aags/planners/search_graph.hpp"
#include "aags/planners/value_bounds.hpp"
#include "aags/rng.hpp"

namespace aags {


struct GbopSearchStatistics {
  std::uint64_t recomputations = 0;       // node recomputations (partial and final value iteration)
  std::uint64_t propagation_cutoffs = 0;  // partial passes stopped by the recomputation cap
  std::uint64_t final_sweeps = 0;         // sweeps of the final value iteration
  bool final_converged = false;
};

template <GenerativeModel M>
class GbopPlanner {
 public:
  using State = typename M::State;

  // The model must outlive the planner.
  GbopPlanner(const M& model, GbopConfig config)
      : model_(&model), config_((config.validate(), config)), graph_(static_cast<std::size_t>(config_.max_nodes)) {
    const Interval values = value_bounds(model.reward_bounds(), config_.gamma);
    v_min_ = values.lower;
    v_max_ = values.upper;
    tolerance_ = propagation_tolerance(config_.tolerance, values);
  }

  const GbopConfig& config() const noexcept { return config_; }

  Decision plan(const State& s0) {
    const auto start = std::chrono::steady_clock::now();
    const std::uint64_t decision_index = decisions_++;
    rng_.reseed(derive_seed(config_.seed, {decision_index, 0}));
    model_rng_.reseed(derive_seed(config_.seed, {decision_index, 1}));
    stats_ = {};

    if (!config_.reuse_graph || graph_.full()) clear_graph();
    graph_.reserve(graph_.size() + static_cast<std::size_t>(std::min<std::uint64_t>(config_.budget, kReserveCap)) + 1);
    root_ = add_node(s0);
    assert(root_ != kNoNode);
    recompute(root_);

    Decision decision;
    std::vector<NodeId> path;
    // A root without actions (terminal) has nothing to sample: no trajectory would ever call
    // the model, so the loop would never end.
    while (decision.samples < config_.budget && !decision.node_limit_reached && graph_.num_actions(root_) > 0) {
      path.assign(1, root_);
      NodeId node = root_;
      for (int depth = 0; depth < config_.horizon && decision.samples < config_.budget; ++depth) {
        const std::size_t n_actions = graph_.num_actions(node);
        if (n_actions == 0) break;
        const std::size_t a = argmax_random_tie(
            std::span<const double>(bounds_.edge_upper.data() + graph_.first_edge(node), n_actions), rng_);
        Transition<State> t = model_->step(graph_.state(node), graph_.actions(node)[a], model_rng_);
        ++decision.samples;
        const NodeId next = add_node(t.next);
        if (next == kNoNode) {  // the graph is full: this transition cannot be stored
          decision.node_limit_reached = true;
          break;
        }
        graph_.record(node, a, next, t.reward, t.terminal);
        ++graph_samples_;
        if (t.terminal) break;
        path.push_back(next);
        node = next;
      }
      ++decision.trajectories;
      partial_value_iteration(path);
    }
    final_value_iteration();

    // Recommendation: argmax_a Q⁻(s_0, a).
    const std::size_t n_root = graph_.num_actions(root_);
    std::vector<double> lower(n_root);
    for (std::size_t a = 0; a < n_root; ++a) {
      const EdgeId e = graph_.edge_id(root_, a);
      lower[a] = bounds_.edge_lower[e];
      decision.actions.push_back({graph_.actions(root_)[a], bounds_.edge_lower[e], bounds_.edge_upper[e], bounds_.edge_lower[e],
                                  graph_.edge(e).count});
    }
    if (n_root > 0) decision.action = graph_.actions(root_)[argmax_random_tie(lower, rng_)];
    decision.nodes = graph_.size();
    decision.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return decision;
  }

  // ---- Read-only views of the last search (tests, diagnostics) --------------------------
  const SearchGraph<State>& graph() const noexcept { return graph_; }
  NodeId root() const noexcept { return root_; }
  Interval node_bounds(NodeId node) const { return bounds_.node(node); }
  Interval edge_bounds(EdgeId edge) const { return bounds_.edge(edge); }
  const GbopSearchStatistics& statistics() const noexcept { return stats_; }
  double v_min() const noexcept { return v_min_; }
  double v_max() const noexcept { return v_max_; }
  // tol = max(config().tolerance, 1e-14·max(|V_min|, |V_max|)) (value_bounds.hpp).
  double tolerance() const noexcept { return tolerance_; }
  // n, the generative samples stored in the graph (β_p = log n).
  std::uint64_t graph_samples() const noexcept { return graph_samples_; }
  // The KL radius β_p / N(s,a) of a pair with `count` samples, at the current n.
  double radius(std::uint64_t count) const {
    return std::log(static_cast<double>(std::max<std::uint64_t>(graph_samples_, 1))) / static_cast<double>(count);
  }

 private:
  void clear_graph() {
    graph_.clear();
    graph_samples_ = 0;
    bounds_.clear();
  }

  NodeId add_node(const State& state) {
    bool inserted = false;
    const NodeId node = graph_.insert(state, model_->actions(state), &inserted);
    if (inserted) bounds_.add_node(v_min_, v_max_, graph_.num_edges());
    return node;
  }

  // Recomputes Q⁻, Q⁺ of every action of `node` (KL-ball backups), then L and U.
  void recompute(NodeId node) {
    ++stats_.recomputations;
    const std::size_t n = graph_.num_actions(node);
    if (n == 0) {
      bounds_.node_lower[node] = bounds_.node_upper[node] = 0.0;
      return;
    }
    double lower = -INFINITY, upper = -INFINITY;
    for (std::size_t a = 0; a < n; ++a) {
      const EdgeId edge = graph_.edge_id(node, a);
      const Edge& e = graph_.edge(edge);
      if (e.count > 0) {
        const std::size_t k = e.successors.size();
        p_hat_.resize(k + 1);
        values_lower_.resize(k + 1);
        values_upper_.resize(k + 1);
        for (std::size_t i = 0; i < k; ++i) {
          const Successor& o = e.successors[i];
          p_hat_[i] = static_cast<double>(o.count) / static_cast<double>(e.count);
          values_lower_[i] = o.mean_reward + (o.terminal ? 0.0 : config_.gamma * bounds_.node_lower[o.node]);
          values_upper_[i] = o.mean_reward + (o.terminal ? 0.0 : config_.gamma * bounds_.node_upper[o.node]);
        }
        p_hat_[k] = 0.0;  // the placeholder for unseen successors
        values_lower_[k] = v_min_;
        values_upper_[k] = v_max_;
        const double r = radius(e.count);
        bounds_.edge_lower[edge] = kl_ball_min(p_hat_, values_lower_, r);
        bounds_.edge_upper[edge] = kl_ball_max(p_hat_, values_upper_, r);
      }
      lower = std::max(lower, bounds_.edge_lower[edge]);
      upper = std::max(upper, bounds_.edge_upper[edge]);
    }
    bounds_.node_lower[node] = lower;
    bounds_.node_upper[node] = upper;
  }

  void partial_value_iteration(const std::vector<NodeId>& path) {
    queue_.reset(graph_.size(), 64 * graph_.size() + 1024);
    for (auto it = path.rbegin(); it != path.rend(); ++it) queue_.push(*it);  // deepest first
    for (NodeId node = queue_.pop(); node != kNoNode; node = queue_.pop()) {
      recompute(node);
      if (bounds_.take_drift(node, tolerance_)) {
        for (NodeId parent : graph_.parents(node)) queue_.push(parent);
      }
    }
    if (queue_.cutoff()) ++stats_.propagation_cutoffs;
  }

  void final_value_iteration() {
    for (stats_.final_sweeps = 1; stats_.final_sweeps <= kMaxFinalSweeps; ++stats_.final_sweeps) {
      double change = 0.0;
      for (NodeId node = static_cast<NodeId>(graph_.size()); node-- > 0;) {
        const double lower = bounds_.node_lower[node], upper = bounds_.node_upper[node];
        recompute(node);
        change = std::max({change, std::abs(bounds_.node_lower[node] - lower), std::abs(bounds_.node_upper[node] - upper)});
      }
      if (change <= tolerance_) {
        stats_.final_converged = true;
        break;
      }
    }
    bounds_.mark_propagated();
  }

  static constexpr std::uint64_t kMaxFinalSweeps = 10000;
  static constexpr std::uint64_t kReserveCap = 1'000'000;  // nodes reserved per decision at most

  const M* model_;
  GbopConfig config_;
  SearchGraph<State> graph_;
  double v_min_ = 0.0;
  double v_max_ = 0.0;
  double tolerance_ = 0.0;  // tol = max(tolerance, 1e-14·max(|V_min|, |V_max|)), value_bounds.hpp
  Rng rng_;
  Rng model_rng_;
  std::uint64_t decisions_ = 0;
  std::uint64_t graph_samples_ = 0;
  NodeId root_ = kNoNode;
  GbopSearchStatistics stats_;
  PropagationQueue queue_;

  GraphBounds bounds_;  // L, U per node, Q⁻, Q⁺ per edge
  std::vector<double> p_hat_, values_lower_, values_upper_;  // scratch
};

}  // namespace aags
