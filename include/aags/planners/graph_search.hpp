#pragma once
// The optimistic graph search shared by AAGS (aags.hpp) and GBOP (gbop.hpp): one loop, the
// planners supply the rules in which they differ (docs/ALGORITHMS.md §6, §7; paper Alg. 2).
//
// State. A SearchGraph (one node per distinct state, search_graph.hpp) and its bounds
// (GraphBounds): per node L(s), U(s), per edge Q⁻(s,a), Q⁺(s,a). A new node and its edges
// start at [V_min, V_max], V = R/(1-γ) (value_bounds.hpp); a node without actions has
// L = U = 0 (nothing more can happen).
//
// One decision from s_0 (plan):
//   1. Reseed (decision_rng.hpp: derive_seed(seed, {d, 0}) for the search's own draws,
//      {d, 1} for the model's steps). Clear the graph unless reuse_graph (and not full).
//      Add s_0 and recompute it. A root without actions is not searched.
//   2. Trajectories, while samples < budget, fewer than max_idle_trajectories consecutive
//      trajectories made no model call, no new state was refused by max_nodes, and (checked
//      after each trajectory, search_clock.hpp) neither max_seconds has passed nor an
//      interrupt was requested; Decision::stop_reason says which ended the search:
//        from the root, at the CURRENT node s: a = select(s) (default: argmax_b Q⁺(s,b),
//        exact ties broken by the choice RNG); if (s,a) is known, the successor is drawn
//        from the empirical distribution n_i/N(s,a) (free: not recorded, it carries no new
//        information); otherwise the model is called (one unit of budget) and the sample
//        recorded. Stop at a terminal transition, at depth `horizon`, at a node without
//        actions, or when the budget is spent and the next step would need the model.
//   3. After each trajectory, thresholded backpropagation: the trajectory's nodes deepest
//      first, then queued parents: recompute the node (the rule's backup, which also gives
//      its threshold τ(s)); queue its parents when L or U has moved by more than τ(s) since
//      the node last queued them (tracking the drift since the last propagation keeps every
//      node's unpropagated drift below its τ). A pass stops after 64·nodes + 1024
//      recomputations at the latest, so it terminates on any cyclic graph.
//   4. The end-of-search hook (GBOP: value iteration over the whole graph), then the
//      recommendation: argmax_a value(s_0, a) of the rule (AAGS: H, GBOP: Q⁻), exact ties
//      broken by the choice RNG. The Decision reports per root action Q⁻, Q⁺, that value
//      and N(s_0, a).
//   5. The diagnostics (decision.hpp, DecisionDiagnostics), one pass over the nodes and
//      edges: root counts, the deepest trajectory, the share of expanded nodes still at
//      [V_min, V_max], the known edges, the root's margin; the rule's diagnose_root adds
//      its per-root-action extras (AAGS: the frame masses).
//
// The rules (CRTP: the planner derives from GraphSearch<Planner, M, Config, Statistics>
// and shadows the hooks it changes; the skeleton is a friend of nothing else):
//   required  double backup(NodeId s)       recompute Q⁻, Q⁺ of every action of s (s has
//                                            actions) and L(s), U(s); return τ(s)
//             double recommendation_value(EdgeId) const
//   defaults  select(s, depth)               argmax Q⁺, seeded random ties (depth: transitions
//                                            taken so far in the trajectory, 0 at the root)
//             known(e) / kHasKnownPairs      never known: every step calls the model
//             max_idle_trajectories()        no idle limit
//             new_node_bounds(via)           [V_min, V_max]
//             on_new_node(n), on_clear(), begin_decision(), end_search(),
//             diagnose_root(diagnostics)     nothing
//             recommended_index(values)      argmax of the root's recommendation values,
//                                            seeded random ties
//             on_record(s, e, i)             nothing (a model call from node s was recorded as
//                                            outcome i of its edge e: that outcome's count
//                                            or mean reward changed)
//             on_bounds_changed(n)           nothing; called only if the planner declares
//                                            kObservesBoundChanges (a recomputation changed
//                                            L(n) or U(n))
//             on_horizon_leaf(n, r)          nothing (a trajectory ran to depth `horizon` and
//                                            its last step, reward r, created node n)
//             order_propagation(nodes)       nothing: the trajectory's nodes deepest first
//             propagation_parents(n)         every parent of n
// Config must have the fields gamma, budget, max_seconds, horizon, seed, max_nodes,
// reuse_graph, tolerance (and validate()); Statistics must derive from GraphSearchStatistics.

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "aags/interrupt.hpp"
#include "aags/mass_function.hpp"  // Interval
#include "aags/model.hpp"
#include "aags/planners/decision.hpp"
#include "aags/planners/decision_rng.hpp"
#include "aags/planners/search_clock.hpp"
#include "aags/planners/search_graph.hpp"
#include "aags/planners/value_bounds.hpp"

namespace aags {

// Statistics of the last search beyond those of Decision, common to the graph planners.
struct GraphSearchStatistics {
  std::uint64_t recomputations = 0;       // node recomputations (backups), all passes
  std::uint64_t propagation_cutoffs = 0;  // backpropagation passes stopped by the recomputation cap
  std::uint64_t empirical_steps = 0;      // free steps drawn from the empirical model of known pairs
  bool stopped_idle = false;              // ended by max_idle_trajectories
};

template <class Derived, GenerativeModel M, class Config, class Statistics>
class GraphSearch {
 public:
  using State = typename M::State;
  // One node per distinct state, kept as the model's storage trait says (state_storage.hpp).
  using Graph = SearchGraph<State, NodePerState, StateStorageFor<M>>;

  const Config& config() const noexcept { return config_; }

  Decision plan(const State& s0) {
    const SearchClock clock(config_.max_seconds);
    rngs_.next_decision();
    stats_ = {};
    start_decision(s0);
    Decision decision;
    std::uint64_t idle = 0;
    const std::uint64_t max_idle = self().max_idle_trajectories();
    decision.stop_reason = StopReason::terminal_root;  // a root without actions is not searched
    if (graph_.num_actions(root_) > 0) {
      for (;;) {
        if (decision.samples >= config_.budget) {
          decision.stop_reason = StopReason::budget;
        } else if (idle >= max_idle) {
          decision.stop_reason = StopReason::idle;
        } else if (decision.node_limit_reached) {
          decision.stop_reason = StopReason::node_limit;
        } else {
          const std::uint64_t calls = run_trajectory(decision);
          ++decision.trajectories;
          idle = calls == 0 ? idle + 1 : 0;
          backpropagate();
          const std::optional<StopReason> stop = clock.check();
          if (!stop) continue;
          decision.stop_reason = *stop;
        }
        break;
      }
    }
    stats_.stopped_idle = idle >= max_idle;
    self().end_search();
    recommend(decision);
    diagnose(decision);
    decision.nodes = graph_.size();
    decision.seconds = clock.elapsed_seconds();
    return decision;
  }

  // The next plan() is decision number d of the seeding contract (decision_rng.hpp).
  void set_next_decision(std::uint64_t d) noexcept { rngs_.set_next_decision(d); }

  // ---- Read-only views of the last search (tests, diagnostics) --------------------------
  const Graph& graph() const noexcept { return graph_; }
  NodeId root() const noexcept { return root_; }
  Interval node_bounds(NodeId node) const { return bounds_.node(node); }
  Interval edge_bounds(EdgeId edge) const { return bounds_.edge(edge); }
  const Statistics& statistics() const noexcept { return stats_; }
  double v_min() const noexcept { return v_min_; }
  double v_max() const noexcept { return v_max_; }
  // tol = max(config().tolerance, 1e-14·max(|V_min|, |V_max|)) (value_bounds.hpp).
  double tolerance() const noexcept { return tolerance_; }

 protected:
  // The model must outlive the planner. Throws InvalidArgument for an invalid config.
  GraphSearch(const M& model, Config config)
      : model_(&model),
        config_((config.validate(), std::move(config))),
        rngs_(config_.seed),
        graph_(static_cast<std::size_t>(config_.max_nodes), make_state_storage(model)) {
    const Interval values = value_range(model, config_.gamma, config_.value_bounds);
    v_min_ = values.lower;
    v_max_ = values.upper;
    tolerance_ = propagation_tolerance(config_.tolerance, values);
  }

  // ---- Default rules (the planner shadows those it changes) -----------------------------
  static constexpr bool kHasKnownPairs = false;         // whether known() can ever be true
  static constexpr bool kObservesBoundChanges = false;  // whether on_bounds_changed is called
  bool known(EdgeId) const { return false; }
  std::uint64_t max_idle_trajectories() const { return std::numeric_limits<std::uint64_t>::max(); }
  // argmax_a Q⁺(s, a), exact ties broken by the choice RNG.
  std::size_t select(NodeId node, int /*depth*/) {
    const std::span<const double> upper(bounds_.edge_upper.data() + graph_.first_edge(node), graph_.num_actions(node));
    return argmax_random_tie(upper, rngs_.choice);
  }
  // The recommended root action's index given every root action's recommendation value:
  // argmax, exact ties broken by the choice RNG.
  std::size_t recommended_index(std::span<const double> values) { return argmax_random_tie(values, rngs_.choice); }
  // [L, U] of a node created by a sample of edge `via` (kNoEdge: the root).
  Interval new_node_bounds(EdgeId /*via*/) const { return {v_min_, v_max_}; }
  void on_new_node(NodeId) {}
  void on_record(NodeId, EdgeId, std::size_t /*outcome*/) {}
  void on_bounds_changed(NodeId) {}
  void on_horizon_leaf(NodeId, double /*reward*/) {}
  // Reorders the trajectory's nodes (given deepest first; a node may repeat, the queue keeps
  // its first place) that a propagation pass starts from.
  void order_propagation(std::vector<NodeId>& /*nodes*/) {}
  // The parents a node queues when its bounds moved by more than its threshold.
  std::span<const NodeId> propagation_parents(NodeId node) const { return graph_.parents(node); }
  void on_clear() {}
  void begin_decision() {}
  void end_search() {}
  void diagnose_root(DecisionDiagnostics&) {}

  // ---- Helpers for the rules ------------------------------------------------------------
  // Gauss–Seidel sweeps over the whole graph, newest nodes first, until no bound moves by more
  // than tol and `before_sweep()` (called first in every sweep) reports no change, at most
  // `max_sweeps`; an interrupt request ends them after the first sweep (the bounds so far are
  // valid: each sweep only applies the backups). GBOP's final value iteration, AAGS's
  // settling of frame_value = states. `count` numbers the sweep that ended them (1-based;
  // max_sweeps + 1 when the cap did).
  struct Sweeps {
    std::uint64_t count = 0;
    bool converged = false;
  };
  template <class BeforeSweep>
  Sweeps sweep_to_fixed_point(std::uint64_t max_sweeps, BeforeSweep before_sweep) {
    Sweeps sweeps;
    for (sweeps.count = 1; sweeps.count <= max_sweeps; ++sweeps.count) {
      if (sweeps.count > 1 && interrupt_requested()) break;
      const bool moved = before_sweep();
      double change = 0.0;
      for (NodeId node = static_cast<NodeId>(graph_.size()); node-- > 0;) {
        const double lower = bounds_.lower(node), upper = bounds_.upper(node);
        recompute(node);
        change = std::max({change, std::abs(bounds_.lower(node) - lower), std::abs(bounds_.upper(node) - upper)});
      }
      if (!moved && change <= tolerance_) {
        sweeps.converged = true;
        break;
      }
    }
    bounds_.mark_propagated();
    return sweeps;
  }

  // r̄_i + γ·[L(s'_i), U(s'_i)]; a terminal outcome is worth its reward only.
  Interval outcome_values(const Successor& o) const {
    const GraphBounds::NodeRecord& next = bounds_.nodes[o.node];  // L and U in one cache line
    return {o.mean_reward + (o.terminal ? 0.0 : config_.gamma * next.lower),
            o.mean_reward + (o.terminal ? 0.0 : config_.gamma * next.upper)};
  }
  // Recomputes a node by the rule's backup (L = U = 0 without actions); returns τ(s). Every
  // change of a node's bounds passes here (besides a new node's initial bounds).
  double recompute(NodeId node) {
    ++stats_.recomputations;
    if constexpr (Derived::kObservesBoundChanges) {
      const Interval before = bounds_.node(node);
      const double tau = recompute_bounds(node);
      const Interval after = bounds_.node(node);
      if (after.lower != before.lower || after.upper != before.upper) self().on_bounds_changed(node);
      return tau;
    } else {
      return recompute_bounds(node);
    }
  }

  const M* model_;
  Config config_;
  DecisionRngs rngs_;
  Graph graph_;
  GraphBounds bounds_;  // L, U per node, Q⁻, Q⁺ per edge
  double v_min_ = 0.0;
  double v_max_ = 0.0;
  double tolerance_ = 0.0;  // tol, see tolerance()
  NodeId root_ = kNoNode;
  Statistics stats_;

 private:
  static constexpr std::uint64_t kReserveCap = 1'000'000;  // nodes reserved per decision at most

  Derived& self() { return static_cast<Derived&>(*this); }
  const Derived& self() const { return static_cast<const Derived&>(*this); }

  double recompute_bounds(NodeId node) {
    if (graph_.num_actions(node) == 0) {
      bounds_.set_node(node, 0.0, 0.0);
      return tolerance_;
    }
    return self().backup(node);
  }

  void start_decision(const State& s0) {
    if (!config_.reuse_graph || graph_.full()) {
      graph_.clear();
      bounds_.clear();
      self().on_clear();
    }
    graph_.reserve(graph_.size() + static_cast<std::size_t>(std::min<std::uint64_t>(config_.budget, kReserveCap)) + 1);
    self().begin_decision();
    root_ = add_node(s0, kNoEdge, nullptr);
    assert(root_ != kNoNode);
    if constexpr (Graph::StateStorage::kReplays) root_state_ = s0;
    recompute(root_);
  }

  // The node of `state`, sampled by `origin` (nullptr: a root), created if new
  // (model.actions() is called for a new state only); kNoNode if the state is new and the
  // graph is full.
  template <class S>
  NodeId add_node(S&& state, EdgeId via, const StateOrigin* origin) {
    bool inserted = false;
    const State& s = state;  // read by the callable before insert() moves the state in
    auto actions = [&]() -> decltype(auto) { return model_->actions(s); };
    const NodeId node = origin != nullptr ? graph_.insert(std::forward<S>(state), *origin, Arrival{}, actions, &inserted)
                                          : graph_.insert(std::forward<S>(state), Arrival{}, actions, &inserted);
    if (inserted) {
      bounds_.reserve(graph_.node_capacity(), graph_.edge_capacity());  // grow with the graph, not by doubling each
      const Interval initial = self().new_node_bounds(via);
      bounds_.add_node(initial.lower, initial.upper, graph_.num_edges(), v_min_, v_max_);
      self().on_new_node(node);
    }
    return node;
  }

  // One trajectory from the root (step 2 of the header); returns its model calls. It holds
  // the state of one node of its path (held_, of held_node_: the root's, then each model
  // call's successor), so that with ReplayedStates the source of a model call reached by
  // empirical draws is rebuilt from it, one replayed step per draw.
  std::uint64_t run_trajectory(Decision& decision) {
    path_.assign(1, root_);
    if constexpr (Graph::StateStorage::kReplays) {
      held_ = *root_state_;
      held_node_ = root_;
    }
    std::uint64_t calls = 0;
    NodeId node = root_;
    bool created_last = false;  // whether the last step created its successor
    double last_reward = 0.0;
    int depth = 0;  // transitions taken, for DecisionDiagnostics::max_depth
    for (; depth < config_.horizon; ++depth) {
      if (graph_.num_actions(node) == 0) break;
      // Budget spent and no pair can be known: the next step would need the model.
      if (!Derived::kHasKnownPairs && decision.samples == config_.budget) break;
      const std::size_t a = self().select(node, depth);
      const EdgeId e = graph_.edge_id(node, a);
      NodeId next = kNoNode;
      bool terminal = false;
      if (!self().known(e)) {
        if (decision.samples == config_.budget) break;
        const Action action = graph_.actions(node)[a];
        const std::size_t nodes_before = graph_.size();
        if constexpr (Graph::StateStorage::kReplays) {
          if (held_node_ != node) {
            held_ = graph_.state(node, held_node_, *held_);
            held_node_ = node;
          }
          const StateOrigin origin{node, action, rngs_.model};  // the generator before the step
          Transition<State> t = model_->step(*held_, action, rngs_.model);
          terminal = t.terminal;
          last_reward = t.reward;
          next = add_node(t.next, e, &origin);
          held_ = std::move(t.next);
          held_node_ = next;
        } else {
          Transition<State> t = model_->step(graph_.state(node), action, rngs_.model);
          terminal = t.terminal;
          last_reward = t.reward;
          next = add_node(std::move(t.next), e, nullptr);
        }
        ++decision.samples;
        ++calls;
        created_last = graph_.size() > nodes_before;
        if (next == kNoNode) {  // the graph is full: this transition cannot be stored
          decision.node_limit_reached = true;
          break;
        }
        self().on_record(node, e, graph_.record(node, a, next, last_reward, terminal));
      } else {
        const Successor& o = sample_empirical(graph_.edge(e));
        ++stats_.empirical_steps;
        next = o.node;
        terminal = o.terminal;
        created_last = false;
      }
      if (terminal) {  // the terminal successor's value is 0: nothing to recompute there
        ++depth;
        created_last = false;  // a terminal leaf is not a horizon leaf, even at depth `horizon`
        break;
      }
      path_.push_back(next);
      node = next;
    }
    if (depth == config_.horizon && created_last) self().on_horizon_leaf(node, last_reward);
    decision.diagnostics.max_depth = std::max(decision.diagnostics.max_depth, depth);
    return calls;
  }

  // A successor drawn with probability n_i / N(s, a).
  const Successor& sample_empirical(const Edge& e) {
    std::uint64_t draw = rngs_.choice.integer(e.count);
    for (const Successor& o : e.successors) {
      if (draw < o.count) return o;
      draw -= o.count;
    }
    return e.successors.back();
  }

  // Step 3 of the header, over the last trajectory's nodes.
  void backpropagate() {
    queue_.reset(graph_.size(), 64 * graph_.size() + 1024);
    start_nodes_.assign(path_.rbegin(), path_.rend());  // deepest first
    self().order_propagation(start_nodes_);
    for (NodeId node : start_nodes_) queue_.push(node);  // a repeated node keeps its first place
    for (NodeId node = queue_.pop(); node != kNoNode; node = queue_.pop()) {
      const double tau = recompute(node);
      if (bounds_.take_drift(node, tau)) {
        for (NodeId parent : self().propagation_parents(node)) queue_.push(parent);
      }
    }
    if (queue_.cutoff()) ++stats_.propagation_cutoffs;
  }

  // Step 4 of the header: the root's action statistics and argmax of the rule's value.
  void recommend(Decision& decision) {
    const std::size_t n_root = graph_.num_actions(root_);
    recommendation_values_.resize(n_root);
    for (std::size_t a = 0; a < n_root; ++a) {
      const EdgeId e = graph_.edge_id(root_, a);
      recommendation_values_[a] = self().recommendation_value(e);
      decision.actions.push_back({graph_.actions(root_)[a], bounds_.edge_lower[e], bounds_.edge_upper[e],
                                  recommendation_values_[a], graph_.edge(e).count});
    }
    if (n_root > 0) decision.action = graph_.actions(root_)[self().recommended_index(recommendation_values_)];
  }

  // Step 5 of the header: O(nodes + edges).
  void diagnose(Decision& decision) {
    DecisionDiagnostics& diagnostics = decision.diagnostics;
    diagnostics.root_counts.reserve(decision.actions.size());
    for (const ActionStatistics& a : decision.actions) diagnostics.root_counts.push_back(a.count);
    diagnostics.h_margin = recommendation_margin(decision.actions, v_min_, v_max_);
    std::uint64_t expanded = 0, vacuous = 0;
    double width_sum = 0.0;
    for (NodeId node = 0; node < graph_.size(); ++node) {
      const EdgeId first = graph_.first_edge(node);
      const EdgeId end = first + static_cast<EdgeId>(graph_.num_actions(node));
      bool sampled = false;
      for (EdgeId e = first; e < end; ++e) {
        if (graph_.edge(e).count == 0) continue;
        sampled = true;
        if constexpr (Derived::kHasKnownPairs) diagnostics.known_edges += self().known(e) ? 1 : 0;
      }
      if (!sampled) continue;
      ++expanded;
      width_sum += bounds_.upper(node) - bounds_.lower(node);
      if (std::abs(bounds_.lower(node) - v_min_) <= tolerance_ && std::abs(bounds_.upper(node) - v_max_) <= tolerance_) {
        ++vacuous;
      }
    }
    if (expanded > 0) {
      diagnostics.vacuous_fraction = static_cast<double>(vacuous) / static_cast<double>(expanded);
      if (v_max_ > v_min_) diagnostics.interval_width = width_sum / static_cast<double>(expanded) / (v_max_ - v_min_);
    }
    self().diagnose_root(diagnostics);
  }

  PropagationQueue queue_;
  // ReplayedStates only: the decision's s_0, and the state of held_node_, a node of the
  // current trajectory.
  std::optional<State> root_state_, held_;
  NodeId held_node_ = kNoNode;
  std::vector<NodeId> path_;                   // the current trajectory's nodes, root first
  std::vector<NodeId> start_nodes_;            // scratch of backpropagate()
  std::vector<double> recommendation_values_;  // scratch of recommend()
};

}  // namespace aags
