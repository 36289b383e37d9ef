#pragma once
// AAGS, the Ambiguity Attitude Graph Search (paper Alg. 2, §III-B; DESIGN §6).
//
// Bounds. For a (node s, action a) with observed outcomes i (successor s'_i, count n_i,
// mean reward r̄_i) and the belief function m = dist2belief(n) of DESIGN §3 (memoised per
// count vector, recomputed only when N(s, a) changes):
//   Q⁻(s,a) = E_lower[ r̄_i + γ·L(s'_i) ]   (phantom L worth V_min)
//   Q⁺(s,a) = E_upper[ r̄_i + γ·U(s'_i) ]   (phantom U worth V_max)
// with V_min = R_min/(1-γ), V_max = R_max/(1-γ); a terminal outcome contributes L = U = 0
// after its reward; an unsampled action has Q⁻ = V_min, Q⁺ = V_max; a node never expanded
// has L = V_min, U = V_max.
// Node bounds follow the attitude: a* = argmax_a H(s,a), H = (1-α)Q⁻ + αQ⁺ (Eq. 3),
// L(s) = Q⁻(s,a*), U(s) = Q⁺(s,a*). Ties: a* is the first action (model order) whose H is
// within the propagation tolerance tol (below) of the greatest H. Actions tied in exact
// arithmetic (e.g. H ≡ (V_min+V_max)/2 for every action when α = 1/2 and the rewards sit at
// the midpoint of [R_min, R_max]) differ by rounding only; "first on exact ties" would pick
// a* by that rounding, so L and U would jump between the tied actions' bounds at every
// recomputation and the backpropagation would never settle (it ran to its cap on every
// pass). Bounds are only kept to within tol of their fixed point anyway, so H values closer
// than tol are not told apart.
//
// Search. Each trajectory starts at the root and, at the CURRENT node ([R] Alg. 2 writes
// s_0), takes a = argmax_b Q⁺(s,b) (exact ties broken by the seeded RNG). If (s,a) is not
// known, N(s,a) < N(ε, c_req, k) (k = observed outcomes, at most K_max; DESIGN §4), the
// generative model is called (one unit of budget); otherwise the successor is drawn from the
// empirical distribution n_i/N (free, and not recorded: it carries no new information). It
// stops at a terminal transition or at depth D.
//
// Backpropagation (Alg. 2, "backpropagate"). The trajectory's nodes deepest first, then any
// queued parents: recompute the node's bounds; with Δ(s) = best minus second-best H at s and
// the threshold τ(s) = max(beta_scale·(1-γ)/γ·Δ(s), tol), queue the parents when L or U
// has moved by more than τ(s) since the node last queued them. Tracking the drift since the
// last propagation (rather than the change of this one recomputation) keeps every node's
// unpropagated drift below its τ, so the graph is an approximate fixed point of the Hurwicz
// Bellman operator (see value_iteration_oracle.hpp in the tests). A pass stops after
// 64·nodes + 1024 recomputations at the latest, so it terminates on any cyclic graph.
// tol = max(tolerance, 1e-14·max(|V_min|, |V_max|)) (value_bounds.hpp, propagation_tolerance: the
// relative floor keeps tol above the rounding noise of bounds of huge magnitude).
//
// [R] The search ends when the budget is spent, after max_idle_trajectories consecutive
// trajectories without a model call (everything on the optimistic paths is known), or when
// a new state would exceed max_nodes (node_limit_reached). A root without actions (terminal)
// is not searched: no sample, no action statistics, L = U = 0.
// Config keys beyond the paper's parameters: beta_scale (1 = the paper's β, 0 = propagate
// every change above `tolerance`, used by the exact-oracle tests), tolerance, max_nodes,
// reuse_graph, max_idle_trajectories.
// Recommendation: argmax_a H(s_0, a) (Eq. 3; [R] Alg. 2's last line swaps α and 1-α),
// exact ties broken by the seeded RNG.
//
// Randomness: decision number d (0, 1, ... per planner object) reseeds the planner from
// derive_seed(seed, {d, 0}) (tie breaks, empirical draws) and derive_seed(seed, {d, 1}) (the
// model's steps), so a seed fixes every decision and statistic.

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "aags/confidence.hpp"
#include "aags/dist2belief.hpp"
#include "aags/hurwicz.hpp"
#include "aags/model.hpp"
#include "aags/planners/aags_config.hpp"
#include "aags/planners/decision.hpp"
#include "aags/planners/search_graph.hpp"
#include "aags/planners/value_bounds.hpp"
#include "aags/rng.hpp"

namespace aags {


// Statistics of the last search beyond those of Decision.
struct AagsSearchStatistics {
  std::uint64_t recomputations = 0;       // node bound recomputations in all backpropagations
  std::uint64_t propagation_cutoffs = 0;  // passes stopped by the recomputation cap
  std::uint64_t empirical_steps = 0;      // free steps drawn from the empirical model
  bool stopped_idle = false;              // ended by max_idle_trajectories
};

template <GenerativeModel M>
class AagsPlanner {
 public:
  using State = typename M::State;

  // The model must outlive the planner.
  AagsPlanner(const M& model, AagsConfig config)
      : model_(&model),
        config_((config.validate(), std::move(config))),
        dist2belief_(config_.dist2belief_options(), ConfidenceModel::from_name(config_.confidence_model)),
        graph_(static_cast<std::size_t>(config_.max_nodes)) {
    const Interval values = value_bounds(model.reward_bounds(), config_.gamma);
    v_min_ = values.lower;
    v_max_ = values.upper;
    tolerance_ = propagation_tolerance(config_.tolerance, values);
    needed_.assign(static_cast<std::size_t>(config_.k_max) + 1, 0);
    const ConfidenceModel confidence_model = dist2belief_.model();
    for (int k = 1; k <= config_.k_max; ++k) {
      const auto n = confidence_model.samples_needed(config_.epsilon, config_.confidence, k);
      needed_[static_cast<std::size_t>(k)] = n ? *n : kNever;
    }
  }

  const AagsConfig& config() const noexcept { return config_; }

  Decision plan(const State& s0) {
    const auto start = std::chrono::steady_clock::now();
    const std::uint64_t decision_index = decisions_++;
    rng_.reseed(derive_seed(config_.seed, {decision_index, 0}));
    model_rng_.reseed(derive_seed(config_.seed, {decision_index, 1}));
    stats_ = {};

    if (!config_.reuse_graph || graph_.full()) clear_graph();
    graph_.reserve(graph_.size() + static_cast<std::size_t>(std::min<std::uint64_t>(config_.budget, kReserveCap)) + 1);
    if (dist2belief_.cache_size() > kMaxBeliefCache) {  // the memo would grow without bound
      dist2belief_.clear();
      std::fill(edge_belief_count_.begin(), edge_belief_count_.end(), 0);
    }
    root_ = add_node(s0);
    assert(root_ != kNoNode);
    recompute(root_);

    Decision decision;
    std::uint64_t idle = 0;
    std::vector<NodeId> path;
    const bool searchable = graph_.num_actions(root_) > 0;  // a root without actions is not searched
    while (searchable && decision.samples < config_.budget && idle < config_.max_idle_trajectories &&
           !decision.node_limit_reached) {
      path.assign(1, root_);
      std::uint64_t calls = 0;
      NodeId node = root_;
      for (int depth = 0; depth < config_.horizon; ++depth) {
        const std::size_t n_actions = graph_.num_actions(node);
        if (n_actions == 0) break;
        const std::size_t a = optimistic_action(node);
        const EdgeId e = graph_.edge_id(node, a);
        NodeId next = kNoNode;
        bool terminal = false;
        if (!known(e)) {
          if (decision.samples == config_.budget) break;
          Transition<State> t = model_->step(graph_.state(node), graph_.actions(node)[a], model_rng_);
          ++decision.samples;
          ++calls;
          next = add_node(t.next);
          if (next == kNoNode) {  // the graph is full: this transition cannot be stored
            decision.node_limit_reached = true;
            break;
          }
          graph_.record(node, a, next, t.reward, t.terminal);
          terminal = t.terminal;
        } else {
          const Successor& o = sample_empirical(graph_.edge(e));
          ++stats_.empirical_steps;
          next = o.node;
          terminal = o.terminal;
        }
        if (terminal) break;  // the terminal successor's value is 0: nothing to recompute there
        path.push_back(next);
        node = next;
      }
      ++decision.trajectories;
      idle = calls == 0 ? idle + 1 : 0;
      backpropagate(path);
    }
    stats_.stopped_idle = idle >= config_.max_idle_trajectories;

    // Recommendation: argmax_a H(s_0, a), Eq. 3.
    const std::size_t n_root = graph_.num_actions(root_);
    scratch_h_.resize(n_root);
    for (std::size_t a = 0; a < n_root; ++a) {
      const EdgeId e = graph_.edge_id(root_, a);
      scratch_h_[a] = hurwicz(bounds_.edge_lower[e], bounds_.edge_upper[e], config_.alpha);
      decision.actions.push_back({graph_.actions(root_)[a], bounds_.edge_lower[e], bounds_.edge_upper[e], scratch_h_[a],
                                  graph_.edge(e).count});
    }
    if (n_root > 0) decision.action = graph_.actions(root_)[argmax_random_tie(scratch_h_, rng_)];
    decision.nodes = graph_.size();
    decision.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return decision;
  }

  // ---- Read-only views of the last search (tests, diagnostics) --------------------------
  const SearchGraph<State>& graph() const noexcept { return graph_; }
  NodeId root() const noexcept { return root_; }
  Interval node_bounds(NodeId node) const { return bounds_.node(node); }
  Interval edge_bounds(EdgeId edge) const { return bounds_.edge(edge); }
  // τ(s) used at the node's last recomputation.
  double node_threshold(NodeId node) const { return node_threshold_[node]; }
  // Index (into graph().actions(node)) of the Hurwicz-chosen action a* at the last recomputation.
  std::size_t chosen_action(NodeId node) const { return chosen_[node]; }
  const AagsSearchStatistics& statistics() const noexcept { return stats_; }
  double v_min() const noexcept { return v_min_; }
  double v_max() const noexcept { return v_max_; }
  // tol = max(config().tolerance, 1e-14·max(|V_min|, |V_max|)): the floor of τ and the tie width of a*.
  double tolerance() const noexcept { return tolerance_; }
  // Whether (s, a) counts as known: N(s, a) >= N(ε, c_req, k).
  bool known(EdgeId edge) const {
    const Edge& e = graph_.edge(edge);
    const std::size_t k = std::clamp<std::size_t>(e.successors.size(), 1, static_cast<std::size_t>(config_.k_max));
    return e.count > 0 && e.count >= needed_[k];
  }

 private:
  static constexpr std::uint64_t kReserveCap = 1'000'000;  // nodes reserved per decision at most
  static constexpr std::uint64_t kNever = std::numeric_limits<std::uint64_t>::max();
  static constexpr std::size_t kMaxBeliefCache = std::size_t{1} << 16;

  void clear_graph() {
    graph_.clear();
    bounds_.clear();
    node_threshold_.clear();
    chosen_.clear();
    edge_belief_.clear();
    edge_belief_count_.clear();
  }

  // The node of `state`, created (with bounds V_min, V_max) if new; kNoNode if the graph is full.
  NodeId add_node(const State& state) {
    bool inserted = false;
    const NodeId node = graph_.insert(state, model_->actions(state), &inserted);
    if (inserted) {
      const std::size_t edges = graph_.num_edges();
      bounds_.add_node(v_min_, v_max_, edges);
      node_threshold_.push_back(tolerance_);
      chosen_.push_back(0);
      edge_belief_.resize(edges, nullptr);
      edge_belief_count_.resize(edges, 0);
    }
    return node;
  }

  std::size_t optimistic_action(NodeId node) {
    const std::size_t n = graph_.num_actions(node);
    const EdgeId first = graph_.first_edge(node);
    return argmax_random_tie(std::span<const double>(bounds_.edge_upper.data() + first, n), rng_);
  }

  const Successor& sample_empirical(const Edge& e) {
    std::uint64_t draw = rng_.integer(e.count);
    for (const Successor& o : e.successors) {
      if (draw < o.count) return o;
      draw -= o.count;
    }
    return e.successors.back();
  }

  const BeliefFunction& belief(EdgeId edge) {
    const Edge& e = graph_.edge(edge);
    if (edge_belief_count_[edge] != e.count) {
      scratch_counts_.resize(e.successors.size());
      for (std::size_t i = 0; i < e.successors.size(); ++i) scratch_counts_[i] = e.successors[i].count;
      edge_belief_[edge] = &dist2belief_(scratch_counts_);
      edge_belief_count_[edge] = e.count;
    }
    return *edge_belief_[edge];
  }

  // Recomputes Q⁻, Q⁺ of every action of `node`, then a*, L, U and τ.
  void recompute(NodeId node) {
    ++stats_.recomputations;
    const std::size_t n = graph_.num_actions(node);
    if (n == 0) {  // no action: nothing more can happen, value 0
      bounds_.node_lower[node] = bounds_.node_upper[node] = 0.0;
      node_threshold_[node] = tolerance_;
      return;
    }
    double best_h = -INFINITY;
    double second_h = -INFINITY;
    if (scratch_node_h_.size() < n) scratch_node_h_.resize(n);  // scratch only grows
    for (std::size_t a = 0; a < n; ++a) {
      const EdgeId edge = graph_.edge_id(node, a);
      const Edge& e = graph_.edge(edge);
      if (e.count > 0) {
        const BeliefFunction& m = belief(edge);
        const std::size_t k = e.successors.size();
        if (scratch_lower_.size() < k) {
          scratch_lower_.resize(k);
          scratch_upper_.resize(k);
        }
        for (std::size_t i = 0; i < k; ++i) {
          const Successor& o = e.successors[i];
          scratch_lower_[i] = o.mean_reward + (o.terminal ? 0.0 : config_.gamma * bounds_.node_lower[o.node]);
          scratch_upper_[i] = o.mean_reward + (o.terminal ? 0.0 : config_.gamma * bounds_.node_upper[o.node]);
        }
        const std::span<const double> lower(scratch_lower_.data(), k), upper(scratch_upper_.data(), k);
        if (!m.merged()) {  // cells are outcomes: both expectations in one pass over the focal sets
          const Interval q = m.mass().expectation(lower, upper, v_min_, v_max_);
          bounds_.edge_lower[edge] = q.lower;
          bounds_.edge_upper[edge] = q.upper;
        } else {
          bounds_.edge_lower[edge] = m.lower_expectation(lower, v_min_);
          bounds_.edge_upper[edge] = m.upper_expectation(upper, v_max_);
        }
      }
      const double h = hurwicz(bounds_.edge_lower[edge], bounds_.edge_upper[edge], config_.alpha);
      scratch_node_h_[a] = h;
      if (h > best_h) {
        second_h = best_h;
        best_h = h;
      } else if (h > second_h) {
        second_h = h;
      }
    }
    std::size_t best = 0;  // a*: the first action within tol of the greatest H
    while (scratch_node_h_[best] < best_h - tolerance_) ++best;
    const EdgeId chosen = graph_.edge_id(node, best);
    chosen_[node] = best;
    bounds_.node_lower[node] = bounds_.edge_lower[chosen];
    bounds_.node_upper[node] = bounds_.edge_upper[chosen];
    const double delta = n > 1 ? best_h - second_h : 0.0;
    node_threshold_[node] = std::max(config_.beta_scale * (1.0 - config_.gamma) / config_.gamma * delta, tolerance_);
  }

  void backpropagate(const std::vector<NodeId>& path) {
    queue_.reset(graph_.size(), 64 * graph_.size() + 1024);
    for (auto it = path.rbegin(); it != path.rend(); ++it) queue_.push(*it);  // deepest first
    for (NodeId node = queue_.pop(); node != kNoNode; node = queue_.pop()) {
      recompute(node);
      if (bounds_.take_drift(node, node_threshold_[node])) {
        for (NodeId parent : graph_.parents(node)) queue_.push(parent);
      }
    }
    if (queue_.cutoff()) ++stats_.propagation_cutoffs;
  }

  const M* model_;
  AagsConfig config_;
  Dist2Belief dist2belief_;
  SearchGraph<State> graph_;
  double v_min_ = 0.0;
  double v_max_ = 0.0;
  double tolerance_ = 0.0;  // tol, see the header
  std::vector<std::uint64_t> needed_;  // N(ε, c_req, k) for k = 0..K_max (kNever: never known)
  Rng rng_;
  Rng model_rng_;
  std::uint64_t decisions_ = 0;
  NodeId root_ = kNoNode;
  AagsSearchStatistics stats_;
  PropagationQueue queue_;

  GraphBounds bounds_;  // L, U per node, Q⁻, Q⁺ per edge
  // Per node.
  std::vector<double> node_threshold_;
  std::vector<std::size_t> chosen_;
  // Per edge.
  std::vector<const BeliefFunction*> edge_belief_;  // into dist2belief_'s memo
  std::vector<std::uint64_t> edge_belief_count_;    // N(s, a) when edge_belief_ was taken; 0: none
  // Scratch.
  std::vector<std::uint64_t> scratch_counts_;
  std::vector<double> scratch_lower_, scratch_upper_, scratch_h_, scratch_node_h_;
};

}  // namespace aags
