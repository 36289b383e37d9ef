#pragma once
// AAGS, the Ambiguity Attitude Graph Search (paper Alg. 2, §III-B; docs/ALGORITHMS.md §6).
//
// Bounds. For a (node s, action a) with observed outcomes i (successor s'_i, count n_i,
// mean reward r̄_i) and the belief function m = dist2belief(n) of docs/ALGORITHMS.md §3 (memoised per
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
// Search (the loop is graph_search.hpp's, which AAGS and GBOP share). Each trajectory
// starts at the root and, at the CURRENT node ([R] Alg. 2 writes s_0), takes
// a = argmax_b Q⁺(s,b) (exact ties broken by the seeded RNG). If (s,a) is not known,
// N(s,a) < N(ε, c_req, k) (k from confidence_outcomes, as for the belief functions; docs/ALGORITHMS.md §4), the generative
// model is called (one unit of budget); otherwise the successor is drawn from the empirical
// distribution n_i/N (free, and not recorded: it carries no new information). It stops at a
// terminal transition or at depth D.
//
// Backpropagation (Alg. 2, "backpropagate"; the skeleton's thresholded queue). The
// trajectory's nodes deepest first, then any queued parents: recompute the node's bounds;
// with Δ(s) = best minus second-best H at s and the threshold
// τ(s) = max(beta_scale·(1-γ)/γ·Δ(s), tol), queue the parents when L or U has moved by more
// than τ(s) since the node last queued them. Tracking the drift since the last propagation
// (rather than the change of this one recomputation) keeps every node's unpropagated drift
// below its τ, so the graph is an approximate fixed point of the Hurwicz Bellman operator
// (see value_iteration_oracle.hpp in the tests). A pass stops after 64·nodes + 1024
// recomputations at the latest, so it terminates on any cyclic graph.
// tol = max(tolerance, 1e-14·max(|V_min|, |V_max|)) (value_bounds.hpp, propagation_tolerance: the
// relative floor keeps tol above the rounding noise of bounds of huge magnitude).
// A recomputation keeps the Q⁻, Q⁺ of a sampled edge whose inputs have not changed since its
// last computation (its count, and every successor's L and U: edge_is_clean), which leaves
// every bound bit for bit what recomputing it would give; the variants recompute every edge.
//
// [R] The search ends when the budget is spent, after max_idle_trajectories consecutive
// trajectories without a model call (everything on the optimistic paths is known), or when
// a new state would exceed max_nodes (node_limit_reached). A root without actions (terminal)
// is not searched: no sample, no action statistics, L = U = 0.
//
// The rules AAGS gives the skeleton: backup (the bounds above, a*, τ), known (the test
// above), max_idle_trajectories, recommendation_value (H), diagnose_root (the frame mass
// of each root action's belief function), and its per-node / per-edge extras (τ, a*, the
// memoised belief function of each edge).
// Config keys beyond the paper's parameters: beta_scale (1 = the paper's β, 0 = propagate
// every change above `tolerance`, used by the exact-oracle tests), tolerance, max_nodes,
// reuse_graph, max_idle_trajectories; the belief-function variants confidence_outcomes,
// belief, released_frame, released_intervals (dist2belief.hpp) and released_merge (below).
// Recommendation: argmax_a H(s_0, a) (Eq. 3; [R] Alg. 2's last line swaps α and 1-α),
// exact ties broken by the seeded RNG.
//
// Variants (config keys; docs/PLANNERS.md "AAGS variants"; their defaults are the rules above):
//   node_bound  hurwicz: L, U of a* (above); sampled: a* among the actions with N(s,a) > 0
//               when there is one; max: L(s) = max_a Q⁻(s,a), U(s) = max_a Q⁺(s,a) (GBOP's).
//   expand      optimistic: argmax Q⁺ (above); all_first: while the node has an unsampled
//               action, one of those (seeded random among them), then argmax Q⁺;
//               leader_challenger: at the root, the wider interval of the leader (argmax H)
//               and the challenger (argmax Q⁺ of the others; LUCB), below it argmax Q⁺.
//   recommend   hurwicz: argmax H (above); conditioned: argmax_a of H over the belief
//               function conditioned (Dempster's rule) on the outcomes observed, i.e. each
//               focal set restricted to its observed outcomes, phantom-only sets dropped and
//               the rest renormalised: the frame mass that shrinks with N no longer enters
//               the comparison. An unsampled action is worth V_min − (V_max − V_min), below
//               every sampled one.
// The released code's rules (wvu-irl/decision-making f14f5893, decision_making/planners/
// aogs.py and select_action/action_selection.py), each its own flag:
//   released_node_init     AOGS.evaluate creates a node with the L, U that
//                          action_selection.ambiguity_aware returned for the parent with
//                          α = 1 (the argmax-Q⁺ action's bounds, i.e. the sampled edge's
//                          bounds before this sample); a node enters backpropagate only as
//                          the source of a step, so it keeps them until one of its actions
//                          is sampled. Here: the edge's bounds at its last backup.
//   released_horizon_leaf  the env is a gym TimeLimit with max_episode_steps = horizon; the
//                          truncated last step counts as terminal and AOGS.evaluate gives the
//                          node it creates L = U = r/(1-γ), r the reward of that step (an
//                          existing node is left alone); the parents then see
//                          r + γ·r/(1-γ) = r/(1-γ) (count_2_dist). It keeps that value until
//                          one of its actions is sampled.
//   released_delta         ambiguity_aware returns diffs = max(0.1, lexps[0] − lexps[1]) after
//                          sorting lexps ascending, so a non-positive difference: Δ = 0.1.
//   released_propagation   AOGS.backpropagate(list(set(parents))): each distinct node of the
//                          trajectory once, in Python set order of string hashes (randomised
//                          per process: not reproducible), FIFO; here a uniformly random order
//                          from the choice RNG, the closest deterministic rule. State.__init__
//                          drops its _parent argument (a hash, not a list), so a node's parent
//                          list holds only parents recorded on later visits: a node never
//                          queues the parent that created it. (The released queue compares
//                          each recomputation with the previous value, here the drift since
//                          the last queueing is kept.) The released code keeps no Q per edge:
//                          the trajectory's choice, a new node's bounds and the recommendation
//                          recompute every action's expectations from the children's current
//                          L, U; so here a node's sampled edges are backed up again before
//                          select() and before the recommendation (refresh_edges): a node
//                          recomputed before its child in the pass would otherwise act on stale
//                          edge values.
//   released_known         AOGS.simulate calls the model while N(s,a) <= t_, t_ =
//                          AOGS.num_samples(ε, δ) = 17.64 at the defaults
//                          (AagsConfig::released_known_threshold), whatever k.
//
// The consistency rules (docs/ALGORITHMS.md §10; profile "consistent", the default; the
// paper's rules are profile "paper"), each its own key:
//   known = never        every step calls the model (known() is never true): a belief is
//                        updated only by samples, so none is frozen while the budget lasts.
//   belief =             Walley's imprecise Dirichlet model with strength s = idm_strength:
//     imprecise_dirichlet  Q⁻ = (Σ n_i (r̄_i + γ·L(s'_i)) + s·V_min)/(N + s), Q⁺ likewise with U
//                        and V_max (backup_edge_idm: closed form, any k, no merging); the
//                        frame mass s/(N + s) -> 0.
//   tie_break =          actions within tol of the best H (a*, the recommendation) or of the
//     dominance          best Q⁺ (select): the greatest Q⁻ + Q⁺ (dominance_argmax).
//   frame_value =        the phantoms worth R_min + γ·min(0, min L), R_max + γ·max(0, max U)
//     states             over the states once the search has met as many as the model's
//                        state_count, else V_min, V_max (refresh_frame).
//
// Randomness: the planners' one contract (decision_rng.hpp): decision d reseeds from
// derive_seed(seed, {d, 0}) (tie breaks, empirical draws) and derive_seed(seed, {d, 1}) (the
// model's steps), so a seed fixes every decision and statistic.

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "aags/confidence.hpp"
#include "aags/dist2belief.hpp"
#include "aags/hurwicz.hpp"
#include "aags/model.hpp"
#include "aags/planners/aags_config.hpp"
#include "aags/planners/decision.hpp"
#include "aags/planners/graph_search.hpp"
#include "aags/planners/search_graph.hpp"

namespace aags {

// Statistics of the last search beyond those of Decision.
struct AagsSearchStatistics : GraphSearchStatistics {
  std::uint64_t edges_kept = 0;  // sampled edges a backup kept without recomputing (edge_is_clean)
};

template <GenerativeModel M>
class AagsPlanner : public GraphSearch<AagsPlanner<M>, M, AagsConfig, AagsSearchStatistics> {
  using Base = GraphSearch<AagsPlanner<M>, M, AagsConfig, AagsSearchStatistics>;
  friend Base;

 public:
  using State = typename M::State;

  // The model must outlive the planner.
  AagsPlanner(const M& model, AagsConfig config)
      : Base(model, std::move(config)),
        dist2belief_(this->config_.dist2belief_options(), ConfidenceModel::from_name(this->config_.confidence_model),
                     std::nullopt, this->config_.belief_rules()) {
    const AagsConfig& c = this->config_;
    needed_.assign(static_cast<std::size_t>(c.k_max) + 1, 0);
    const ConfidenceModel confidence_model = dist2belief_.model();
    const ConfidenceOutcomes rule = dist2belief_.rules().outcomes;
    for (int k = 1; k <= c.k_max; ++k) {
      // The same k as the belief functions' confidence (confidence_outcomes). Under
      // belief = fixed_confidence, c(ε, N, k) >= c_req is the same as ε(c_req, N, k) <= ε.
      const auto n = confidence_model.samples_needed(c.epsilon, c.confidence, confidence_outcomes_for(rule, k, c.k_max));
      needed_[static_cast<std::size_t>(k)] = n ? *n : kNever;
    }
    released_known_threshold_ = c.released_known_threshold();
    node_bound_ = c.node_bound == "sampled" ? NodeBound::kSampled
                  : c.node_bound == "max"   ? NodeBound::kMax
                                            : NodeBound::kHurwicz;
    expand_all_first_ = c.expand == "all_first";
    expand_leader_challenger_ = c.expand == "leader_challenger";
    never_known_ = c.known == "never";
    idm_strength_ = c.belief == "imprecise_dirichlet" ? c.idm_strength : 0.0;
    dominance_ = c.tie_break == "dominance";
    recommend_conditioned_ = c.recommend == "conditioned";
    // Without a declared count the rule is `range` exactly: no bookkeeping at all then.
    state_count_ = declared_state_count(model);
    frame_from_states_ = c.frame_value == "states" && state_count_.has_value();
    frame_lower_ = this->v_min_;
    frame_upper_ = this->v_max_;
    backup_variants_ = node_bound_ != NodeBound::kHurwicz || c.released_node_init || c.released_horizon_leaf ||
                       c.released_delta || c.released_merge;
    set_keep_clean_edges(true);
  }

  // ---- Read-only views of the last search beyond GraphSearch's --------------------------
  // τ(s) used at the node's last recomputation.
  double node_threshold(NodeId node) const { return node_choices_[node].threshold; }
  // What the belief functions' phantoms L and U were worth at the end of the last search:
  // V_min and V_max, or under frame_value = states the values learnt from the states' bounds.
  Interval phantom_values() const noexcept { return {frame_lower_, frame_upper_}; }
  // Index (into graph().actions(node)) of the Hurwicz-chosen action a* at the last recomputation.
  std::size_t chosen_action(NodeId node) const { return node_choices_[node].chosen; }
  // Whether a backup keeps the Q⁻, Q⁺ of an edge whose inputs have not changed since they
  // were computed (edge_is_clean; on by default for the paper's rules, which it leaves bit for
  // bit the same; off recomputes every sampled edge at every backup, as the variants do).
  // For tests and measurements.
  void set_keep_clean_edges(bool keep) noexcept { keep_clean_edges_ = keep && !backup_variants_ && !this->config_.released_propagation; }
  // Whether (s, a) counts as known: N(s, a) >= N(ε, c_req, k), k = the confidence_outcomes rule's k.
  bool known(EdgeId edge) const {
    if (never_known_) return false;
    const Edge& e = this->graph_.edge(edge);
    if (this->config_.released_known) return e.count > 0 && static_cast<double>(e.count) > released_known_threshold_;
    const std::size_t k = std::clamp<std::size_t>(e.successors.size(), 1, static_cast<std::size_t>(this->config_.k_max));
    return e.count > 0 && e.count >= needed_[k];
  }

 private:
  static constexpr std::uint64_t kNever = std::numeric_limits<std::uint64_t>::max();
  static constexpr std::size_t kMaxBeliefCache = std::size_t{1} << 16;
  enum class NodeBound { kHurwicz, kSampled, kMax };

  // ---- The rules given to GraphSearch -------------------------------------------------
  static constexpr bool kHasKnownPairs = true;
  std::uint64_t max_idle_trajectories() const { return this->config_.max_idle_trajectories; }
  double recommendation_value(EdgeId e) {
    if (recommend_conditioned_) return conditioned_value(e);
    return hurwicz(this->bounds_.edge_lower[e], this->bounds_.edge_upper[e], this->config_.alpha);  // H, Eq. 3
  }

  // recommend = conditioned (header): H of the belief function conditioned on the observed
  // outcomes, Σ_C m(C)·[(1-α)·min + α·max over the observed outcomes of C] / Σ_C m(C), the
  // sums over the focal sets C holding an observed outcome.
  double conditioned_value(EdgeId edge) {
    const Edge& e = this->graph_.edge(edge);
    if (e.count == 0) return this->v_min_ - (this->v_max_ - this->v_min_);
    if (idm_strength_ > 0.0) {  // conditioned on the observed outcomes: the empirical distribution
      const Interval sums = outcome_sums(e);
      const auto n = static_cast<double>(e.count);
      return hurwicz(sums.lower / n, sums.upper / n, this->config_.alpha);
    }
    const BeliefFunction& m = current_belief(edge);
    const auto cells = static_cast<std::size_t>(m.num_cells());
    scratch_lower_.assign(cells, INFINITY);  // per cell: the least L-value, the greatest U-value
    scratch_upper_.assign(cells, -INFINITY);
    for (std::size_t i = 0; i < e.successors.size(); ++i) {
      const Interval v = this->outcome_values(e.successors[i]);
      const auto c = static_cast<std::size_t>(m.merged() ? m.cell_of(i) : static_cast<int>(i));
      scratch_lower_[c] = std::min(scratch_lower_[c], v.lower);
      scratch_upper_[c] = std::max(scratch_upper_[c], v.upper);
    }
    const auto sets = m.mass().focal_sets();
    const auto masses = m.mass().masses();
    double weight = 0.0, lower = 0.0, upper = 0.0;
    for (std::size_t j = 0; j < sets.size(); ++j) {
      double lo = INFINITY, hi = -INFINITY;
      for (std::size_t c = 0; c < cells; ++c) {
        if ((sets[j].outcomes >> c) & 1U) {
          lo = std::min(lo, scratch_lower_[c]);
          hi = std::max(hi, scratch_upper_[c]);
        }
      }
      if (lo == INFINITY) continue;  // phantoms only: conditioned away
      weight += masses[j];
      lower += masses[j] * lo;
      upper += masses[j] * hi;
    }
    return hurwicz(lower / weight, upper / weight, this->config_.alpha);
  }

  // released_propagation: the released code keeps no Q per edge; the trajectory's choice (and
  // with it a new node's bounds, released_node_init) and the recommendation recompute each
  // action's expectations from the children's current L, U (action_selection.ambiguity_aware
  // at every use). After a single unordered pass a node recomputed before its child holds
  // stale edge values, so under this rule its edges are refreshed before they are used.
  void refresh_edges(NodeId node) {
    if (!this->config_.released_propagation) return;
    for (std::size_t a = 0; a < this->graph_.num_actions(node); ++a) {
      const EdgeId edge = this->graph_.edge_id(node, a);
      if (this->graph_.edge(edge).count > 0) backup_edge<true>(edge);  // <true>: checks every flag at run time
    }
  }
  void end_search() {
    refresh_edges(this->root_);
    settle_frame();
  }

  // expand = all_first: an unsampled action (seeded random among them) while there is one.
  // expand = leader_challenger: at the root (depth 0), leader_or_challenger.
  std::size_t select(NodeId node, int depth) {
    refresh_edges(node);
    if (expand_leader_challenger_ && depth == 0) return leader_or_challenger(node);
    if (expand_all_first_) {
      const auto& graph = this->graph_;
      std::size_t pick = 0;
      std::uint64_t unsampled = 0;
      for (std::size_t a = 0; a < graph.num_actions(node); ++a) {
        // Reservoir sampling drawing from the second candidate on, as argmax_random_tie does
        // over actions tied at Q⁺ = V_max: without a sampled action at V_max the draws and
        // the choice are the optimistic rule's.
        if (graph.edge(node, a).count == 0 && (++unsampled == 1 || this->rngs_.choice.integer(unsampled) == 0)) {
          pick = a;
        }
      }
      if (unsampled > 0) return pick;
    }
    if (dominance_) {
      const EdgeId first = this->graph_.first_edge(node);
      const std::size_t n = this->graph_.num_actions(node);
      const std::span<const double> upper(this->bounds_.edge_upper.data() + first, n);
      const std::span<const double> lower(this->bounds_.edge_lower.data() + first, n);
      return dominance_argmax(upper, lower, upper, &this->rngs_.choice);
    }
    return Base::select(node, depth);
  }

  // expand = leader_challenger, the root's rule of LUCB (Kalyanakrishnan, Tewari, Auer & Stone
  // 2012) as Kaufmann & Koolen (2017, "Monte-Carlo tree search by best arm identification")
  // use it at the root of a search: the leader is the action the search would recommend now
  // (argmax H, ties as a*), the challenger the other action of greatest Q⁺ (ties as the
  // trajectory's choice), and the trajectory samples whichever of the two has the wider
  // interval Q⁺ − Q⁻ (the challenger on equal widths). Exploring by argmax Q⁺ at the root
  // drives the root's upper bounds together, so that at α = 1 the recommendation argmax Q⁺
  // is decided by how the samples split rather than by what they showed; sampling the less
  // certain of the two candidates instead shrinks the intervals the recommendation compares.
  // Below the root the trajectory is optimistic as before (the node bounds it feeds are
  // values, not decisions). An unsampled action has the widest interval and Q⁺ = V_max, so
  // every root action is sampled before any twice, unless it leads.
  std::size_t leader_or_challenger(NodeId node) {
    const std::size_t n = this->graph_.num_actions(node);
    if (n == 1) return 0;
    const EdgeId first = this->graph_.first_edge(node);
    const std::span<const double> lower(this->bounds_.edge_lower.data() + first, n);
    const std::span<const double> upper(this->bounds_.edge_upper.data() + first, n);
    scratch_node_h_.resize(std::max(scratch_node_h_.size(), n));
    double best_h = -INFINITY;
    for (std::size_t a = 0; a < n; ++a) {
      scratch_node_h_[a] = hurwicz(lower[a], upper[a], this->config_.alpha);
      best_h = std::max(best_h, scratch_node_h_[a]);
    }
    const std::size_t leader = hurwicz_choice(node, n, best_h);  // ties as a*'s
    // The challenger: Q⁺ of the others, the leader's excluded by setting it below every value.
    scratch_challenger_.assign(upper.begin(), upper.end());
    scratch_challenger_[leader] = -INFINITY;
    const std::span<const double> others(scratch_challenger_.data(), n);
    const std::size_t challenger = dominance_ ? dominance_argmax(others, lower, upper, &this->rngs_.choice)
                                              : argmax_random_tie(others, this->rngs_.choice);
    return upper[challenger] - lower[challenger] >= upper[leader] - lower[leader] ? challenger : leader;
  }

  // tie_break = dominance: among the indices whose `primary` is within tol of the greatest,
  // the one of greatest lower + upper (the interval's midpoint: at α = 0 the H-ties are ties
  // of Q⁻ and the midpoint orders them by Q⁺, at α = 1 the reverse, so a weakly dominated
  // action is never chosen); exact ties then by `rng` (reservoir sampling), or the first
  // when rng is null (a*, which must not depend on a draw: see the header on ties).
  std::size_t dominance_argmax(std::span<const double> primary, std::span<const double> lower,
                               std::span<const double> upper, Rng* rng) const {
    const double best = *std::max_element(primary.begin(), primary.end());
    const double tol = this->tolerance_;
    std::size_t pick = primary.size();
    double pick_mid = -INFINITY;
    std::uint64_t ties = 0;
    for (std::size_t a = 0; a < primary.size(); ++a) {
      if (primary[a] < best - tol) continue;
      const double mid = lower[a] + upper[a];
      if (pick == primary.size() || mid > pick_mid + tol) {
        pick = a;
        pick_mid = mid;
        ties = 1;
      } else if (mid >= pick_mid - tol && rng != nullptr && rng->integer(++ties) == 0) {
        pick = a;
      }
    }
    return pick;
  }
  // a* from the H values in scratch_node_h_ (greatest best_h): the first within tol of it, or
  // under tie_break = dominance the dominance rule's choice among those.
  std::size_t hurwicz_choice(NodeId node, std::size_t n, double best_h) const {
    if (dominance_) return dominance_a_star(node, n);
    std::size_t best = 0;
    while (scratch_node_h_[best] < best_h - this->tolerance_) ++best;
    return best;
  }
  // a* under tie_break = dominance, from the H values of the backup in progress.
  std::size_t dominance_a_star(NodeId node, std::size_t n) const {
    const EdgeId first = this->graph_.first_edge(node);
    return dominance_argmax(std::span<const double>(scratch_node_h_.data(), n),
                            std::span<const double>(this->bounds_.edge_lower.data() + first, n),
                            std::span<const double>(this->bounds_.edge_upper.data() + first, n), nullptr);
  }
  // The recommendation under tie_break = dominance (the skeleton's hook; else seeded random ties).
  std::size_t recommended_index(std::span<const double> values) {
    if (!dominance_) return argmax_random_tie(values, this->rngs_.choice);
    const EdgeId first = this->graph_.first_edge(this->root_);
    const std::span<const double> lower(this->bounds_.edge_lower.data() + first, values.size());
    const std::span<const double> upper(this->bounds_.edge_upper.data() + first, values.size());
    return dominance_argmax(values, lower, upper, &this->rngs_.choice);
  }

  // released_node_init: the creating edge's [Q⁻, Q⁺] (before this sample is recorded).
  Interval new_node_bounds(EdgeId via) {
    creating_edge_ = via;
    if (this->config_.released_node_init && via != kNoEdge) return this->bounds_.edge(via);
    return {this->v_min_, this->v_max_};
  }
  // released_horizon_leaf: L = U = r/(1-γ), kept until an action of the node is sampled.
  void on_horizon_leaf(NodeId node, double reward) {
    if (!this->config_.released_horizon_leaf) return;
    const double v = reward / (1.0 - this->config_.gamma);
    this->bounds_.set_node(node, v, v);
    node_choices_[node].keep_initial = 1;
  }
  // released_propagation: each distinct node once, in a seeded uniformly random order.
  // frame_value = states: the phantoms' values are refreshed first; if they moved, every node
  // is recomputed (they enter every edge).
  void order_propagation(std::vector<NodeId>& nodes) {
    if (refresh_frame()) {
      for (NodeId node = static_cast<NodeId>(this->graph_.size()); node-- > 0;) nodes.push_back(node);
    }
    if (!this->config_.released_propagation) return;
    std::sort(nodes.begin(), nodes.end());
    nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
    for (std::size_t i = nodes.size(); i > 1; --i) std::swap(nodes[i - 1], nodes[this->rngs_.choice.integer(i)]);
  }
  // released_propagation: the creating parent (recorded first) is not queued.
  std::span<const NodeId> propagation_parents(NodeId node) const {
    const std::span<const NodeId> parents = this->graph_.parents(node);
    if (this->config_.released_propagation && node_choices_[node].created_by_step != 0 && !parents.empty()) return parents.subspan(1);
    return parents;
  }

  void on_clear() {
    node_choices_.clear();
    edge_beliefs_.clear();
    continued_.clear();
    states_met_ = 0;
    frame_lower_ = this->v_min_;
    frame_upper_ = this->v_max_;
  }

  // frame_value = states. The frame of a belief function stands for an outcome not observed
  // yet; Walley's IDM takes its lower and upper previsions as the minimum and the maximum
  // over the possibility space. Under `range` that space is every return a model with these
  // reward bounds could give, [V_min, V_max], at every step, so the frame's share of a value
  // compounds along a path: a frame mass f per step is worth about f·(V_max − V)/(1 − γ(1 − f))
  // at the root, which stays most of the range until f ≪ 1 − γ on every edge below. Under
  // `states` the space is the model's states: an unseen outcome pays a reward in
  // [R_min, R_max] and then either ends (worth 0 after it) or enters one of the states, so it
  // is worth
  //   R_min + γ·min(0, min_s L(s))   and   R_max + γ·max(0, max_s U(s))   (within [V_min, V_max]).
  // That is sound only once the search has met every state an episode can be in, which the
  // model declares (state_count, aags/model.hpp): a state not met could be worth anything.
  // So until the search has continued from that many states (the root and the non-terminal
  // successors it recorded), and on a model that declares no count, the phantoms stay at
  // V_min, V_max: the rule is `range` there (sailing, a rare transition not seen yet).
  // They are refreshed at the start of each propagation pass (order_propagation), which then
  // recomputes every node if they moved, and to a fixed point at the end of the search.
  // Returns whether they moved by more than tol.
  bool refresh_frame() {
    if (!frame_from_states_) return false;
    mark_met(this->root_);
    double lower = this->v_min_, upper = this->v_max_;
    if (states_met_ >= *state_count_) {
      const auto& graph = this->graph_;
      const auto& bounds = this->bounds_;
      double lowest = 0.0, highest = 0.0;  // an unseen outcome may end the episode
      for (NodeId node = 0; node < static_cast<NodeId>(graph.size()); ++node) {
        if (graph.num_actions(node) == 0 || continued_[node] == 0) continue;
        lowest = std::min(lowest, bounds.lower(node));
        highest = std::max(highest, bounds.upper(node));
      }
      const double gamma = this->config_.gamma;
      const RewardBounds rewards = this->model_->reward_bounds();
      lower = std::clamp(rewards.min + gamma * lowest, this->v_min_, this->v_max_);
      upper = std::clamp(rewards.max + gamma * highest, this->v_min_, this->v_max_);
    }
    const bool moved = std::abs(lower - frame_lower_) > this->tolerance_ || std::abs(upper - frame_upper_) > this->tolerance_;
    if (moved) {
      frame_lower_ = lower;
      frame_upper_ = upper;
      frame_changed_at_ = backup_clock_ + 1;  // every edge's last computation predates it (edge_is_clean)
      frame_moved_ = true;
    }
    return moved;
  }
  // The end of a search under frame_value = states: the skeleton's sweeps, with the phantoms
  // refreshed before each, until neither they nor a bound move by more than tol.
  void settle_frame() {
    if (!frame_moved_) return;  // the phantoms stayed at V_min, V_max: the range rule's search exactly
    this->sweep_to_fixed_point(kMaxFrameSweeps, [this] { return refresh_frame(); });
  }
  void on_record(NodeId, EdgeId edge, std::size_t outcome) {
    if (!frame_from_states_) return;
    const Successor& o = this->graph_.edge(edge).successors[outcome];
    if (!o.terminal) mark_met(o.node);
  }
  void mark_met(NodeId node) {
    if (continued_[node] != 0) return;
    continued_[node] = 1;
    ++states_met_;
  }
  void on_new_node(NodeId node) {
    const std::size_t edges = this->graph_.num_edges();
    reserve(this->graph_.node_capacity(), this->graph_.edge_capacity());
    const std::uint8_t by_step = creating_edge_ != kNoEdge ? 1 : 0;
    node_choices_.push_back({this->tolerance_, 0, this->config_.released_node_init ? by_step : std::uint8_t{0}, by_step});
    creating_edge_ = kNoEdge;
    edge_beliefs_.resize(edges);
    if (frame_from_states_) continued_.resize(std::max<std::size_t>(continued_.size(), node + 1), 0);
  }
  // The per-node and per-edge arrays grow with the graph's capacity (O(1) when they have it).
  void reserve(std::size_t nodes, std::size_t edges) {
    node_choices_.reserve(nodes);
    edge_beliefs_.reserve(edges);
  }
  // DecisionDiagnostics::frame_mass_root: m(Θ ∪ {L, U}) of each root action's belief
  // function; 1 for an unsampled action (the vacuous belief function).
  void diagnose_root(DecisionDiagnostics& diagnostics) {
    const auto& graph = this->graph_;
    const NodeId root = this->root_;
    diagnostics.frame_mass_root.resize(graph.num_actions(root), 1.0);
    for (std::size_t a = 0; a < graph.num_actions(root); ++a) {
      const EdgeId edge = graph.edge_id(root, a);
      if (graph.edge(edge).count == 0) continue;
      if (idm_strength_ > 0.0) {
        diagnostics.frame_mass_root[a] = idm_strength_ / (static_cast<double>(graph.edge(edge).count) + idm_strength_);
        continue;
      }
      const MassFunction& mass = current_belief(edge).mass();
      diagnostics.frame_mass_root[a] = mass.mass_of(mass.frame());
    }
  }
  void begin_decision() {
    frame_moved_ = false;  // (a reused graph keeps its phantoms with its bounds)
    if (dist2belief_.cache_size() > kMaxBeliefCache) {  // the memo would grow without bound
      dist2belief_.clear();
      for (EdgeBelief& b : edge_beliefs_) b.count = 0;
    }
  }

  // The edge's belief function for its current counts, without storing it: for readers
  // outside backup_edge (the stored count is the one of the edge's last computation, which
  // the clean-edge test relies on).
  const BeliefFunction& current_belief(EdgeId edge) {
    const Edge& e = this->graph_.edge(edge);
    return edge_beliefs_[edge].count == e.count ? *edge_beliefs_[edge].belief : look_up_belief(e);
  }

  // The edge's memoised belief function (backup_edge only); looked up again only when N(s, a)
  // has changed (the lookup is kept out of line: the check is on the hottest path, the lookup rare).
  const BeliefFunction& belief(EdgeId edge) {
    const EdgeBelief& b = edge_beliefs_[edge];
    if (b.count != this->graph_.edge(edge).count) [[unlikely]] refresh_belief(edge);
    return *edge_beliefs_[edge].belief;
  }
  [[gnu::noinline]] void refresh_belief(EdgeId edge) {
    const Edge& e = this->graph_.edge(edge);
    edge_beliefs_[edge] = {&look_up_belief(e), e.count};
  }
  const BeliefFunction& look_up_belief(const Edge& e) {
    scratch_counts_.resize(e.successors.size());
    for (std::size_t i = 0; i < e.successors.size(); ++i) scratch_counts_[i] = e.successors[i].count;
    return dist2belief_(scratch_counts_);
  }

  // Whether recomputing a sampled edge would give the Q⁻, Q⁺ it holds, so that its node's
  // backup can keep them (the same bits: the computation is a function of these inputs): its
  // count is that of its last computation (its belief function and every outcome's count and
  // mean reward are then the same) and no non-terminal successor's L or U has changed since
  // the node's last backup (`last_backup`, the clock of the backup_clock_ comment). On a path
  // node only the edge the trajectory took has usually changed; near the root of a large
  // graph the others are edges of 12-16 outcomes whose expectations are most of a backup.
  bool edge_is_clean(EdgeId edge, std::uint64_t last_backup) const {
    const Edge& e = this->graph_.edge(edge);
    if (edge_beliefs_[edge].count != e.count || last_backup < frame_changed_at_) return false;
    for (const Successor& o : e.successors) {
      if (!o.terminal && node_choices_[o.node].changed_at >= last_backup) return false;
    }
    return true;
  }

  // L(s), U(s) at the end of a backup, with the clocks edge_is_clean reads: the backup's tick,
  // and, when either bound changed (bit for bit), the tick of that change.
  void set_node_bounds(NodeId node, double lower, double upper) {
    auto& bounds = this->bounds_;
    auto& choice = node_choices_[node];
    if (std::bit_cast<std::uint64_t>(lower) != std::bit_cast<std::uint64_t>(bounds.lower(node)) ||
        std::bit_cast<std::uint64_t>(upper) != std::bit_cast<std::uint64_t>(bounds.upper(node))) {
      choice.changed_at = backup_clock_;
    }
    choice.backed_up_at = backup_clock_;
    bounds.set_node(node, lower, upper);
  }

  // Q⁻(s,a), Q⁺(s,a) of a sampled edge: the belief function's lower and upper expectations.
  template <bool kVariants>
  void backup_edge(EdgeId edge) {
    if (idm_strength_ > 0.0) {
      backup_edge_idm(edge);
      return;
    }
    const Edge& e = this->graph_.edge(edge);
    const BeliefFunction& m = belief(edge);
    const std::size_t k = e.successors.size();
    if (scratch_lower_.size() < k) {
      scratch_lower_.resize(k);
      scratch_upper_.resize(k);
    }
    for (std::size_t i = 0; i < k; ++i) {
      const Interval v = this->outcome_values(e.successors[i]);
      scratch_lower_[i] = v.lower;
      scratch_upper_[i] = v.upper;
    }
    const std::span<const double> lower(scratch_lower_.data(), k), upper(scratch_upper_.data(), k);
    auto& bounds = this->bounds_;
    if (kVariants && this->config_.released_merge && k + 1 >= static_cast<std::size_t>(this->config_.k_max)) {
      bounds.edge_lower[edge] = released_merge_expectation(e, lower, /*upper=*/false);
      bounds.edge_upper[edge] = released_merge_expectation(e, upper, /*upper=*/true);
      return;
    }
    // Both expectations in one pass over the focal sets; where cells are outcomes, inline.
    const Interval q = !m.merged() ? m.mass().expectation(lower, upper, frame_lower_, frame_upper_)
                                   : m.expectation(lower, upper, frame_lower_, frame_upper_);
    bounds.edge_lower[edge] = q.lower;
    bounds.edge_upper[edge] = q.upper;
  }

  // belief = imprecise_dirichlet (dist2belief.hpp, BeliefMode): the belief function is the
  // empirical distribution n_i/(N + s) on the outcomes plus s/(N + s) on the frame, so its
  // expectations have a closed form and need no focal sets and no merging (any k):
  //   Q⁻ = (Σ n_i (r̄_i + γ·L(s'_i)) + s·V_min)/(N + s),  Q⁺ = (Σ n_i (r̄_i + γ·U(s'_i)) + s·V_max)/(N + s).
  void backup_edge_idm(EdgeId edge) {
    const Edge& e = this->graph_.edge(edge);
    const Interval sums = outcome_sums(e);
    const double s = idm_strength_;
    const double weight = 1.0 / (static_cast<double>(e.count) + s);
    this->bounds_.edge_lower[edge] = (sums.lower + s * frame_lower_) * weight;
    this->bounds_.edge_upper[edge] = (sums.upper + s * frame_upper_) * weight;
    edge_beliefs_[edge].count = e.count;  // what edge_is_clean compares
  }
  // Σ n_i (r̄_i + γ·L(s'_i)) and Σ n_i (r̄_i + γ·U(s'_i)) over the edge's outcomes.
  Interval outcome_sums(const Edge& e) const {
    double lower = 0.0, upper = 0.0;
    for (const Successor& o : e.successors) {
      const Interval v = this->outcome_values(o);
      const auto n = static_cast<double>(o.count);
      lower += n * v.lower;
      upper += n * v.upper;
    }
    return {lower, upper};
  }

  // released_merge (ambiguity_toolbox.py, bin_dist with _n = MAX_NUMEL - 1, MAX_NUMEL read
  // as K_max): an edge with k >= K_max - 1 outcomes has its outcomes binned by value into
  // B = K_max - 1 bins of width w = (max v - min v)/(B - 1), outcome i in bin floor((v_i - min v)/w);
  // a bin's count is its members' total, its value their count-weighted mean, and an empty
  // bin keeps count 0 and value 0 (as in the released code). Equal values (w = 0) make one
  // cell. The lower and the upper expectation bin their own values, so the cells depend on
  // the values, not on the counts alone: the belief function is looked up (memoised by the
  // bins' count vector) at every backup.
  double released_merge_expectation(const Edge& e, std::span<const double> values, bool upper) {
    const std::size_t k = values.size();
    const auto bins = static_cast<std::size_t>(std::max(1, this->config_.k_max - 1));
    const auto [low_it, high_it] = std::minmax_element(values.begin(), values.end());
    const double low = *low_it;
    const double width = bins > 1 ? (*high_it - low) / static_cast<double>(bins - 1) : 0.0;
    const std::size_t cells = width != 0.0 ? bins : 1;
    scratch_counts_.assign(cells, 0);
    scratch_cell_values_.assign(cells, 0.0);
    for (std::size_t i = 0; i < k; ++i) {
      const std::size_t cell =
          cells == 1 ? 0 : std::min(cells - 1, static_cast<std::size_t>(std::floor((values[i] - low) / width)));
      const std::uint64_t n = e.successors[i].count;
      scratch_counts_[cell] += n;
      scratch_cell_values_[cell] += static_cast<double>(n) * values[i];
    }
    for (std::size_t c = 0; c < cells; ++c) {
      if (scratch_counts_[c] > 0) scratch_cell_values_[c] /= static_cast<double>(scratch_counts_[c]);
    }
    const BeliefFunction& m = dist2belief_(scratch_counts_);
    const std::span<const double> cell_values(scratch_cell_values_.data(), cells);
    return upper ? m.mass().upper_expectation(cell_values, frame_upper_)
                 : m.mass().lower_expectation(cell_values, frame_lower_);
  }

  // Recomputes Q⁻, Q⁺ of every action of `node` (which has actions), then a*, L, U; returns τ.
  // The paper's rules take the lean instantiation: the variants' bookkeeping (sampled-only
  // a*, kept initial bounds, max node bounds, the released Δ and merge) costs a few
  // instructions per action on the hottest path, so it is compiled in only when a variant
  // that needs it is on (backup_variants_, set once at construction).
  double backup(NodeId node) { return backup_variants_ ? backup_impl<true>(node) : backup_impl<false>(node); }

  template <bool kVariants>
  double backup_impl(NodeId node) {
    const auto& graph = this->graph_;
    auto& bounds = this->bounds_;
    const double alpha = this->config_.alpha, gamma = this->config_.gamma, tol = this->tolerance_;
    const std::size_t n = graph.num_actions(node);
    double best_h = -INFINITY;
    double second_h = -INFINITY;
    [[maybe_unused]] double best_sampled_h = -INFINITY;  // node_bound = sampled
    if (scratch_node_h_.size() < n) scratch_node_h_.resize(n);  // scratch only grows
    const std::uint64_t last_backup = node_choices_[node].backed_up_at;
    ++backup_clock_;
    for (std::size_t a = 0; a < n; ++a) {
      const EdgeId edge = graph.edge_id(node, a);
      const bool sampled = graph.edge(edge).count > 0;
      if (sampled) {
        if (keep_clean_edges_ && edge_is_clean(edge, last_backup)) {  // never under the variants
          ++this->stats_.edges_kept;
        } else {
          backup_edge<kVariants>(edge);
        }
      }
      const double h = hurwicz(bounds.edge_lower[edge], bounds.edge_upper[edge], alpha);
      scratch_node_h_[a] = h;
      if constexpr (kVariants) {
        if (sampled) best_sampled_h = std::max(best_sampled_h, h);
      }
      if (h > best_h) {
        second_h = best_h;
        best_h = h;
      } else if (h > second_h) {
        second_h = h;
      }
    }
    std::size_t best = 0;  // a*: the first action within tol of the greatest H
    if constexpr (kVariants) {
      const bool any_sampled = best_sampled_h > -INFINITY;
      if (!any_sampled && node_choices_[node].keep_initial != 0) {  // released_node_init / _horizon_leaf
        node_choices_[node].threshold = tol;
        return tol;
      }
      node_choices_[node].keep_initial = 0;
      if (node_bound_ == NodeBound::kSampled && any_sampled) {  // ... among the sampled actions
        while (graph.edge(node, best).count == 0 || scratch_node_h_[best] < best_sampled_h - tol) ++best;
      } else {
        best = hurwicz_choice(node, n, best_h);
      }
    } else {
      best = hurwicz_choice(node, n, best_h);
    }
    const EdgeId chosen = graph.edge_id(node, best);
    NodeChoice& choice = node_choices_[node];
    choice.chosen = static_cast<std::uint32_t>(best);  // an action index: < 2^32, as EdgeId
    if (kVariants && node_bound_ == NodeBound::kMax) {
      double lower = -INFINITY, upper = -INFINITY;
      for (std::size_t a = 0; a < n; ++a) {
        const EdgeId edge = graph.edge_id(node, a);
        lower = std::max(lower, bounds.edge_lower[edge]);
        upper = std::max(upper, bounds.edge_upper[edge]);
      }
      set_node_bounds(node, lower, upper);
    } else {
      set_node_bounds(node, bounds.edge_lower[chosen], bounds.edge_upper[chosen]);
    }
    const double delta = kVariants && this->config_.released_delta ? 0.1 : n > 1 ? best_h - second_h : 0.0;
    choice.threshold = std::max(this->config_.beta_scale * (1.0 - gamma) / gamma * delta, tol);
    return choice.threshold;
  }

  Dist2Belief dist2belief_;
  std::vector<std::uint64_t> needed_;  // N(ε, c_req, k) for k = 0..K_max (kNever: never known)
  double released_known_threshold_ = 0.0;
  NodeBound node_bound_ = NodeBound::kHurwicz;
  bool expand_all_first_ = false;
  bool expand_leader_challenger_ = false;
  bool never_known_ = false;  // known = never
  double idm_strength_ = 0.0;  // belief = imprecise_dirichlet: its s (0: another belief)
  bool dominance_ = false;    // tie_break = dominance
  bool recommend_conditioned_ = false;
  bool frame_from_states_ = false;  // frame_value = states and the model declares state_count
  std::optional<std::size_t> state_count_;  // the model's declaration (aags/model.hpp)
  // The phantoms' values (frame_value; V_min, V_max under `range`) and the backup clock of
  // their last change; per node whether the search continued from it (a non-terminal
  // successor it recorded, or a root), and how many such nodes there are.
  double frame_lower_ = 0.0, frame_upper_ = 0.0;
  std::uint64_t frame_changed_at_ = 0;
  bool frame_moved_ = false;  // whether they left V_min, V_max in this decision
  std::vector<std::uint8_t> continued_;
  std::size_t states_met_ = 0;
  static constexpr std::uint64_t kMaxFrameSweeps = 10'000;
  bool backup_variants_ = false;  // a variant that backup_impl<true> handles is on
  EdgeId creating_edge_ = kNoEdge;  // set by new_node_bounds for the following on_new_node
  // One record per node and one per edge (in huge pages once large, as the graph's arrays):
  // a backup writes τ and a* of its node and reads each sampled edge's belief and count, so
  // each comes in one cache line rather than one per array.
  struct NodeChoice {
    double threshold = 0.0;            // τ(s) at the last recomputation
    std::uint32_t chosen = 0;          // a* as an index into the node's actions
    std::uint8_t keep_initial = 0;     // keeps its initial bounds until an action is sampled
    std::uint8_t created_by_step = 0;  // created by a sample (not as a root)
    std::uint64_t backed_up_at = 0;    // backup_clock_ at its last backup (0: none yet)
    std::uint64_t changed_at = 0;      // backup_clock_ when a backup last changed its L or U
  };
  struct EdgeBelief {
    const BeliefFunction* belief = nullptr;  // into dist2belief_'s memo
    std::uint64_t count = 0;                 // N(s, a) when `belief` was taken; 0: none
  };
  static_assert(sizeof(NodeChoice) == 32 && sizeof(EdgeBelief) == 16);
  // The clean-edge test (edge_is_clean) of the paper's rules: a clock ticking once per backup.
  // A successor changed before its parent's last backup (changed_at < backed_up_at) was read
  // by it; one changed at or after it was not (a self-loop changes in its own backup: equal
  // clocks). Bounds set outside a backup need no tick: a new node's initial ones come with
  // the count change of the edge that sampled it, and a node without actions is set to 0 by
  // the skeleton once, in the propagation pass of its first non-terminal arrival, before its
  // parent there (deepest first; its terminal arrivals ignore its bounds). The variants
  // (backup_variants_, and released_propagation, whose order and refresh_edges recompute
  // edges elsewhere) always recompute: keep_clean_edges_ is false under them.
  std::uint64_t backup_clock_ = 0;  // 64 bits: it does not wrap (one tick per backup)
  bool keep_clean_edges_ = false;
  HugePageVector<NodeChoice> node_choices_;
  HugePageVector<EdgeBelief> edge_beliefs_;
  // Scratch.
  std::vector<std::uint64_t> scratch_counts_;
  std::vector<double> scratch_lower_, scratch_upper_, scratch_node_h_, scratch_challenger_;
  std::vector<double> scratch_cell_values_;  // released_merge
};

}  // namespace aags
