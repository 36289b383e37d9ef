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
// Edges of many outcomes (docs/BENCHMARKS.md "Cost per sample"). On sailing every sample of a
// root edge is a new successor: at a budget of 10⁶ a root edge has thousands of outcomes, and
// since β_p changes with every sample its two KL problems are solved again after every
// trajectory, O(outcomes) each. An edge with at least kIncrementalOutcomes outcomes therefore
// keeps each problem as running moments (KlBallMoments, kl_ball.hpp) and its outcomes'
// counts and values in a cache, and at a backup updates both by the outcomes that changed
// since its last one: those the skeleton recorded (on_record) and those whose successor's
// bounds changed (on_bounds_changed, found through the successor's parents), O(1) each. The
// moments give Q⁻ or Q⁺ to the direct solver's rounding (~1e-14 of the values) where their
// series applies; where it does not, that problem is solved directly from the cache (no
// pass over the successors' bounds) and its moments rest until the edge's next rebuild
// (after k/2 changes, or when a value leaves their scale). Builds with assertions check the
// cache against the graph at every such backup. Below the threshold (every edge at the
// paper's budget of 500) the bounds are the direct solver's bit for bit.
// set_incremental_large_edges(false) solves every edge directly (tests, measurements).
//
// Problems that are provably unchanged (docs/BENCHMARKS.md "Cost per sample", "Small models").
// A KL problem of an edge (s, a) is a function of its inputs only: the counts n_i and N(s,a),
// the mean rewards r̄_i and terminal flags, the successors' L (the lower problem) or U (the
// upper one), V_min or V_max, γ, and the radius β_p/N(s,a) = log(n)/N(s,a). Within one
// propagation pass, and within the final value iteration, n is fixed (n counts the samples,
// and samples are only drawn between passes), and so is every count; so a backup of s whose
// previous backup saw the same n re-solves the lower problem of an edge only if the L of one
// of its non-terminal successors changed (bit for bit) since that previous backup, and the
// upper problem only if a U did; otherwise it keeps the bound, which is what the solver
// would return (clean(), below). The first backup of s after n changed solves
// every problem (every radius changed). On a small model with cycles a pass recomputes each
// node many times (the bounds contract by γ per round), and a node's L or U changes through
// one of its edges while its other edges' inputs stay as they were. set_keep_clean_edges(false)
// solves every problem at every backup (tests, measurements).
//
// The rules GBOP gives the skeleton: backup (the KL-ball bounds above, τ = tol),
// end_search (the final value iteration), recommendation_value (Q⁻).
//
// Randomness: the planners' one contract (decision_rng.hpp): decision d reseeds from
// derive_seed(seed, {d, 0}) (tie breaks) and derive_seed(seed, {d, 1}) (the model's steps).

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <unordered_map>
#include <vector>

#include "aags/model.hpp"
#include "aags/mass_function.hpp"  // Interval
#include "aags/planners/decision.hpp"
#include "aags/planners/gbop_config.hpp"
#include "aags/planners/graph_search.hpp"
#include "aags/planners/huge_page_allocator.hpp"
#include "aags/planners/kl_ball.hpp"
#include "aags/planners/search_graph.hpp"

namespace aags {

struct GbopSearchStatistics : GraphSearchStatistics {
  std::uint64_t final_sweeps = 0;  // sweeps of the final value iteration
  bool final_converged = false;
  // KL problems of edges of many outcomes (header): solved from their moments, and solved
  // directly because the series did not apply.
  std::uint64_t moment_solves = 0;
  std::uint64_t moment_fallbacks = 0;
  // KL problems (two per sampled edge and backup) kept by the clean rule of the header
  // instead of solved again, and solved (directly or from moments).
  std::uint64_t problems_kept = 0;
  std::uint64_t problems_solved = 0;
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
  // Whether edges of at least kIncrementalOutcomes outcomes keep their problems as moments
  // (header; default on). Off: every edge is solved directly from the next backup on.
  void set_incremental_large_edges(bool on) {
    incremental_large_edges_ = on;
    forget_large_edges();
  }
  static constexpr std::size_t kIncrementalOutcomes = 256;
  // Whether a backup keeps the KL problems whose inputs have not changed since the node's
  // previous backup (header; default on; bounds bit for bit the same either way). Off: every
  // problem is solved at every backup. For tests and measurements.
  void set_keep_clean_edges(bool keep) {
    keep_clean_edges_ = keep;
    forget_backups();
  }
  // The KL radius β_p / N(s,a) of a pair with `count` samples, at the current n.
  double radius(std::uint64_t count) const {
    return std::log(static_cast<double>(std::max<std::uint64_t>(graph_samples(), 1))) / static_cast<double>(count);
  }

 private:
  static constexpr std::uint64_t kMaxFinalSweeps = 10000;

  // ---- The rules given to GraphSearch -------------------------------------------------
  double recommendation_value(EdgeId e) const { return this->bounds_.edge_lower[e]; }  // Q⁻(s_0, a)
  void end_search() { final_value_iteration(); }

  static constexpr bool kObservesBoundChanges = true;  // for the edges of many outcomes

  // Recomputes Q⁻, Q⁺ of every action of `node` (KL-ball backups), then L and U; returns τ = tol.
  double backup(NodeId node) {
    const auto& graph = this->graph_;
    auto& bounds = this->bounds_;
    const bool may_have_large = has_large_edge_[node] != 0;
    const std::uint32_t previous = begin_backup(node);  // the node's previous backup (0: re-solve all)
    double lower = -INFINITY, upper = -INFINITY;
    for (std::size_t a = 0; a < graph.num_actions(node); ++a) {
      const EdgeId edge = graph.edge_id(node, a);
      const Edge& e = graph.edge(edge);
      if (e.count > 0) {
        const auto large = may_have_large ? large_index_.find(edge) : large_index_.end();
        if (large != large_index_.end()) {
          backup_large_edge(large_edges_[large->second], e);
          this->stats_.problems_solved += 2;
        } else {
          const bool solve_lower = previous == 0 || !clean(e, previous, &NodeClocks::lower_changed_at);
          const bool solve_upper = previous == 0 || !clean(e, previous, &NodeClocks::upper_changed_at);
          if (solve_lower || solve_upper) backup_edge(node, edge, e, solve_lower, solve_upper);
          const std::uint64_t solved = (solve_lower ? 1 : 0) + (solve_upper ? 1 : 0);
          this->stats_.problems_solved += solved;
          this->stats_.problems_kept += 2 - solved;
        }
      }
      lower = std::max(lower, bounds.edge_lower[edge]);
      upper = std::max(upper, bounds.edge_upper[edge]);
    }
    set_node_bounds(node, lower, upper);
    return this->tolerance_;
  }

  // ---- The clean rule (header) ------------------------------------------------------------
  // Per node, on a clock that ticks once per backup: the tick of its last backup, and the
  // ticks of the last backups that changed its L and its U (bit for bit).
  struct NodeClocks {
    std::uint32_t backed_up_at = 0;  // 0: none in the current epoch (or the rule is off)
    std::uint32_t lower_changed_at = 0;
    std::uint32_t upper_changed_at = 0;
  };
  // A node whose bounds change outside a backup (a node without actions goes from
  // [V_min, V_max] to [0, 0] in the skeleton's recompute, which GBOP's clocks do not see)
  // counts as changed at every tick. (In the skeleton's order that node is recomputed, as the
  // deepest of its trajectory, before any backup reads it; this keeps the rule exact without
  // relying on that order.)
  static constexpr std::uint32_t kAlwaysChanged = std::numeric_limits<std::uint32_t>::max();

  // Ticks the clock for a backup of `node` and returns the tick of the node's previous backup
  // if the problems it solved had the same radii (the same n: an epoch), else 0.
  std::uint32_t begin_backup(NodeId node) {
    if (clock_ == kAlwaysChanged - 1) [[unlikely]] restart_clock();
    ++clock_;
    const std::uint64_t n = this->graph_.samples();
    if (n != epoch_samples_) {  // every radius β_p/N(s,a) changed: a new epoch from this tick on
      epoch_samples_ = n;
      epoch_start_ = clock_;
    }
    NodeClocks& clocks = node_clocks_[node];
    const std::uint32_t previous = clocks.backed_up_at;
    clocks.backed_up_at = keep_clean_edges_ ? clock_ : 0;
    return previous >= epoch_start_ ? previous : 0;
  }

  // Whether one problem of a sampled edge has the inputs it had at the node's previous backup
  // (`previous`, in the current epoch): in an epoch no count changes (every record adds a
  // sample), so the problem changed only if the L (`changed` = lower_changed_at) or the U of
  // a non-terminal successor changed at or after that backup (a self-loop's change at that
  // very tick came after its solve).
  bool clean(const Edge& e, std::uint32_t previous, std::uint32_t NodeClocks::*changed) const {
    for (const Successor& o : e.successors) {
      if (!o.terminal && node_clocks_[o.node].*changed >= previous) return false;
    }
    return true;
  }

  // L(s), U(s) at the end of a backup, with the ticks of their changes.
  void set_node_bounds(NodeId node, double lower, double upper) {
    auto& bounds = this->bounds_;
    NodeClocks& clocks = node_clocks_[node];
    if (std::bit_cast<std::uint64_t>(lower) != std::bit_cast<std::uint64_t>(bounds.lower(node))) clocks.lower_changed_at = clock_;
    if (std::bit_cast<std::uint64_t>(upper) != std::bit_cast<std::uint64_t>(bounds.upper(node))) clocks.upper_changed_at = clock_;
    bounds.set_node(node, lower, upper);
  }

  // The next backup of every node solves all its problems (the rule switched, the large
  // edges forgotten: their bounds came from the moments, not the direct solver).
  void forget_backups() {
    for (NodeClocks& clocks : node_clocks_) clocks.backed_up_at = 0;
  }

  // Before the 32-bit clock would reach kAlwaysChanged (once per 4·10⁹ backups): every node's
  // next backup solves all its problems, and the clock starts again.
  void restart_clock() {
    for (NodeClocks& clocks : node_clocks_) {
      clocks.backed_up_at = 0;
      if (clocks.lower_changed_at != kAlwaysChanged) clocks.lower_changed_at = 0;
      if (clocks.upper_changed_at != kAlwaysChanged) clocks.upper_changed_at = 0;
    }
    clock_ = 0;
    epoch_start_ = 1;
  }

  // The bounds of one edge by the direct solver over its outcomes; an edge that has reached
  // kIncrementalOutcomes outcomes then starts keeping its moments.
  // `lower`, `upper`: which problems to solve (the others are clean); an edge that starts
  // keeping its moments solves both.
  void backup_edge(NodeId node, EdgeId edge, const Edge& e, bool lower, bool upper) {
    const std::size_t k = e.successors.size();
    if (incremental_large_edges_ && k >= kIncrementalOutcomes) lower = upper = true;
    grow_scratch(k);
    for (std::size_t i = 0; i < k; ++i) {
      const Successor& o = e.successors[i];
      p_hat_[i] = static_cast<double>(o.count) / static_cast<double>(e.count);
      const Interval v = this->outcome_values(o);
      values_lower_[i] = v.lower;
      values_upper_[i] = v.upper;
    }
    solve_directly(edge, e.count, k, lower, upper);
    if (incremental_large_edges_ && k >= kIncrementalOutcomes) start_large_edge(node, edge, e);
  }

  // Room for k outcomes and the placeholder in p_hat_, values_lower_, values_upper_ (they only grow).
  void grow_scratch(std::size_t k) {
    if (p_hat_.size() >= k + 1) return;
    p_hat_.resize(k + 1);
    values_lower_.resize(k + 1);
    values_upper_.resize(k + 1);
  }

  // Q⁻ and/or Q⁺ of `edge` from p_hat_ and values_lower_ / values_upper_ (k outcomes) and
  // the placeholder.
  void solve_directly(EdgeId edge, std::uint64_t count, std::size_t k, bool lower = true, bool upper = true) {
    p_hat_[k] = 0.0;  // the placeholder for unseen successors
    values_lower_[k] = this->v_min_;
    values_upper_[k] = this->v_max_;
    const double r = radius(count);
    const std::span<const double> p(p_hat_.data(), k + 1);
    // Trusted: p̂ comes from the counts, the values from bounds inside [V_min, V_max].
    if (lower) {
      this->bounds_.edge_lower[edge] = kl_ball_min(p, std::span<const double>(values_lower_.data(), k + 1), r, KlBallInput::kTrusted);
    }
    if (upper) {
      this->bounds_.edge_upper[edge] = kl_ball_max(p, std::span<const double>(values_upper_.data(), k + 1), r, KlBallInput::kTrusted);
    }
  }

  // ---- Edges of many outcomes (header) -------------------------------------------------
  // Per outcome, the count and values last folded into the moments.
  struct LargeEdge {
    EdgeId edge = kNoEdge;
    std::vector<double> counts, lower_values, upper_values;
    std::vector<std::uint32_t> dirty;     // outcomes changed since the last backup
    std::vector<std::uint8_t> is_dirty;   // per outcome
    std::size_t changes_since_rebuild = 0;
    KlBallMoments lower, upper;
    // Whether each problem's moments are kept: a problem whose series did not apply is solved
    // directly, and its moments not updated, until the edge's next rebuild.
    bool lower_kept = true, upper_kept = true;
  };

  void start_large_edge(NodeId node, EdgeId edge, const Edge& e) {
    const std::size_t k = e.successors.size();
    LargeEdge large;
    large.edge = edge;
    large.counts.resize(k);
    for (std::size_t i = 0; i < k; ++i) large.counts[i] = static_cast<double>(e.successors[i].count);
    large.lower_values.assign(values_lower_.begin(), values_lower_.begin() + static_cast<std::ptrdiff_t>(k));
    large.upper_values.assign(values_upper_.begin(), values_upper_.begin() + static_cast<std::ptrdiff_t>(k));
    large.is_dirty.assign(k, 0);
    large.lower.rebuild(large.counts, large.lower_values);
    large.upper.rebuild(large.counts, large.upper_values);
    large_index_.emplace(edge, static_cast<std::uint32_t>(large_edges_.size()));
    large_edges_.push_back(std::move(large));
    has_large_edge_[node] = 1;
  }

  void mark_dirty(LargeEdge& large, std::size_t outcome) {
    if (outcome >= large.is_dirty.size()) large.is_dirty.resize(outcome + 1, 0);  // a new outcome
    if (large.is_dirty[outcome] != 0) return;
    large.is_dirty[outcome] = 1;
    large.dirty.push_back(static_cast<std::uint32_t>(outcome));
  }

  void on_record(NodeId node, EdgeId edge, std::size_t outcome) {
    if (has_large_edge_[node] == 0) return;
    const auto large = large_index_.find(edge);
    if (large != large_index_.end()) mark_dirty(large_edges_[large->second], outcome);
  }

  // L or U of `node` changed: so did its value in every edge of many outcomes that has it.
  void on_bounds_changed(NodeId node) {
    if (large_edges_.empty()) return;
    const auto& graph = this->graph_;
    for (const NodeId parent : graph.parents(node)) {
      if (has_large_edge_[parent] == 0) continue;
      for (std::size_t a = 0; a < graph.num_actions(parent); ++a) {
        const EdgeId edge = graph.edge_id(parent, a);
        const auto large = large_index_.find(edge);
        if (large == large_index_.end()) continue;
        const std::size_t outcome = graph.find_outcome(edge, node, false);
        if (outcome != Base::Graph::kNoOutcome) mark_dirty(large_edges_[large->second], outcome);
      }
    }
  }

  void backup_large_edge(LargeEdge& large, const Edge& e) {
    const std::size_t k = e.successors.size();
    if (large.counts.size() < k) {
      large.counts.resize(k, 0.0);
      large.lower_values.resize(k, 0.0);
      large.upper_values.resize(k, 0.0);
    }
    for (const std::uint32_t i : large.dirty) {
      large.is_dirty[i] = 0;
      const Successor& o = e.successors[i];
      const double count = static_cast<double>(o.count);
      const Interval v = this->outcome_values(o);
      if (count == large.counts[i] && v.lower == large.lower_values[i] && v.upper == large.upper_values[i]) continue;
      if (large.lower_kept) {
        if (large.counts[i] > 0.0) large.lower.remove(large.counts[i], large.lower_values[i]);
        large.lower.add(count, v.lower);
      }
      if (large.upper_kept) {
        if (large.counts[i] > 0.0) large.upper.remove(large.counts[i], large.upper_values[i]);
        large.upper.add(count, v.upper);
      }
      large.counts[i] = count;
      large.lower_values[i] = v.lower;
      large.upper_values[i] = v.upper;
      ++large.changes_since_rebuild;
    }
    large.dirty.clear();
    // Rebuilt from the cache after k/2 changes (O(1) amortised): the centre follows the mean
    // and the spread bound stays tight.
    if (2 * large.changes_since_rebuild >= k || large.lower.stale() || large.upper.stale()) {
      large.lower.rebuild(large.counts, large.lower_values);
      large.upper.rebuild(large.counts, large.upper_values);
      large.changes_since_rebuild = 0;
      large.lower_kept = large.upper_kept = true;
    }
    assert(cache_is_current(large, e));
    const double r = radius(e.count);
    const std::optional<double> lower = large.lower_kept ? large.lower.min(this->v_min_, r) : std::nullopt;
    const std::optional<double> upper = large.upper_kept ? large.upper.max(this->v_max_, r) : std::nullopt;
    large.lower_kept = lower.has_value();
    large.upper_kept = upper.has_value();
    auto& stats = this->stats_;
    stats.moment_solves += (lower ? 1 : 0) + (upper ? 1 : 0);
    if (lower && upper) {
      this->bounds_.edge_lower[large.edge] = *lower;
      this->bounds_.edge_upper[large.edge] = *upper;
      return;
    }
    stats.moment_fallbacks += (lower ? 0 : 1) + (upper ? 0 : 1);
    grow_scratch(k);
    for (std::size_t i = 0; i < k; ++i) p_hat_[i] = large.counts[i] / static_cast<double>(e.count);
    const auto copy = [k](const std::vector<double>& from, std::vector<double>& to) {
      std::copy(from.begin(), from.begin() + static_cast<std::ptrdiff_t>(k), to.begin());
    };
    if (!lower) copy(large.lower_values, values_lower_);
    if (!upper) copy(large.upper_values, values_upper_);
    solve_directly(large.edge, e.count, k, !lower, !upper);
    if (lower) this->bounds_.edge_lower[large.edge] = *lower;
    if (upper) this->bounds_.edge_upper[large.edge] = *upper;
  }

  // Builds with assertions: the cache holds every outcome's current count and values (the
  // dirty marks missed none).
  bool cache_is_current(const LargeEdge& large, const Edge& e) const {
    for (std::size_t i = 0; i < e.successors.size(); ++i) {
      const Interval v = this->outcome_values(e.successors[i]);
      if (large.counts[i] != static_cast<double>(e.successors[i].count) || large.lower_values[i] != v.lower ||
          large.upper_values[i] != v.upper) {
        return false;
      }
    }
    return true;
  }

  void on_new_node(NodeId node) {
    has_large_edge_.push_back(0);
    node_clocks_.reserve(this->graph_.node_capacity());  // grow with the graph, not by doubling each
    const std::uint32_t changed = this->graph_.num_actions(node) == 0 ? kAlwaysChanged : clock_;
    node_clocks_.push_back({0, changed, changed});
  }
  void on_clear() {
    forget_large_edges();
    has_large_edge_.clear();
    node_clocks_.clear();
    epoch_samples_ = std::numeric_limits<std::uint64_t>::max();
  }
  // Edges keep their bounds; each starts its moments again at its next direct backup.
  void forget_large_edges() {
    large_edges_.clear();
    large_index_.clear();
    std::fill(has_large_edge_.begin(), has_large_edge_.end(), std::uint8_t{0});
    forget_backups();
  }

  void final_value_iteration() {
    const auto sweeps = this->sweep_to_fixed_point(kMaxFinalSweeps, [] { return false; });
    this->stats_.final_sweeps = sweeps.count;
    this->stats_.final_converged = sweeps.converged;
  }

  std::vector<double> p_hat_, values_lower_, values_upper_;  // scratch
  bool incremental_large_edges_ = true;
  std::vector<LargeEdge> large_edges_;
  std::unordered_map<EdgeId, std::uint32_t> large_index_;  // edge -> large_edges_
  std::vector<std::uint8_t> has_large_edge_;                // per node: one of its edges is in large_edges_
  bool keep_clean_edges_ = true;
  HugePageVector<NodeClocks> node_clocks_;  // per node (the clean rule)
  std::uint32_t clock_ = 0;                 // one tick per backup
  std::uint32_t epoch_start_ = 1;           // the first tick at the current n
  std::uint64_t epoch_samples_ = std::numeric_limits<std::uint64_t>::max();  // that n
};

}  // namespace aags
