#pragma once
// UCT, Upper Confidence bounds applied to Trees (Kocsis & Szepesvári 2006, "Bandit based
// Monte-Carlo planning"), the ambiguity-neutral baseline of the paper (§IV; docs/ALGORITHMS.md §7).
//
// Tree. Closed loop: a node is a sampled history s_0 a_0 s_1 … a_{d-1} s_d. It lives in
// the planners' shared node storage (search_graph.hpp) under the identity rule
// NodePerHistory: a node is keyed by (parent edge, state, terminal flag), found by hash and
// then exact equality in O(1) expected time, so the children of (node, action) are the
// distinct successor states sampled from it and equal states reached through different
// histories stay different nodes (no state merging, unlike the graph of AAGS and GBOP). The
// storage also counts each child's samples and mean reward (Edge::successors, in order of
// first observation); UCT's own statistics N(s,a), Q(s,a) are kept beside it per EdgeId.
//
// One simulation ("trajectory") from the root:
//   * Selection (UCB1, Kocsis & Szepesvári Eq. 1 / Auer et al. 2002): at node s with
//     N(s) = Σ_a N(s, a) visits, an untried action first (uniformly among the untried ones,
//     by the planner's RNG), otherwise
//         a = argmax_a  Q(s, a) + c · sqrt( ln N(s) / N(s, a) )
//     (first action in the model's order on exact ties). Paper: c = 8. (The authors'
//     released code used 2c in the bonus; this one is the textbook UCB1 form with c.)
//   * The generative model is called for (s, a); the sampled successor is the matching child
//     or, if new, is added to the tree (expansion) and a random rollout follows.
//   * Rollout: `rollout` steps with uniformly random actions (paper: 25), discounted by γ,
//     stopped early by a terminal transition. The tree is not grown below depth `horizon`:
//     a simulation that reaches a node at that depth evaluates it by a rollout too (every
//     time). A terminal transition ends the simulation (value 0 after its reward).
//   * Backpropagation: with the discounted return G_k = r_k + γ G_{k+1} of every tree step
//     k (G after the last tree step = the rollout's discounted return), each (s_k, a_k) of
//     the path gets N(s_k, a_k) += 1 and Q(s_k, a_k) += (G_k − Q(s_k, a_k)) / N(s_k, a_k).
//
// Budget: every call of the generative model, in the tree and in rollouts, costs 1; the
// search stops when `budget` calls are spent and never exceeds it, or earlier when
// max_seconds has passed or an interrupt was requested (checked after each simulation,
// search_clock.hpp; Decision::stop_reason says which). A simulation that runs
// out of budget mid-way is truncated there (its remaining return counts 0) and still backed
// up. When the tree holds max_nodes nodes, new successors are not stored (the rollout runs
// from them all the same) and Decision::node_limit_reached is set.
//
// Recommendation: the root action with the greatest mean Q(s_0, a) among the tried ones;
// exact ties go to the more visited action, then to the first in the model's order. In the
// Decision, lower = upper = value = Q(s_0, a); an action never tried reports count 0 and
// V_min = R_min/(1-γ) (and is recommended only if no root action was tried at all).
//
// Diagnostics (decision.hpp, DecisionDiagnostics): root counts = N(s_0, a); max_depth = the
// most tree steps of one simulation (rollouts not counted); h_margin over the means above;
// vacuous_fraction NaN (no bounds), known_edges 0, frame_mass_root empty.
//
// Randomness: the planners' one contract (decision_rng.hpp): decision d reseeds from
// derive_seed(seed, {d, 0}) (untried-action choices, rollout actions) and
// derive_seed(seed, {d, 1}) (the model's steps, in the tree and in rollouts), so a seed
// fixes every decision and statistic, and a decision does not depend on the ones before it.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "aags/model.hpp"
#include "aags/planners/decision.hpp"
#include "aags/planners/decision_rng.hpp"
#include "aags/planners/search_clock.hpp"
#include "aags/planners/search_graph.hpp"
#include "aags/planners/uct_config.hpp"
#include "aags/planners/value_bounds.hpp"

namespace aags {

template <GenerativeModel M>
class UctPlanner {
 public:
  using State = typename M::State;
  // The closed-loop tree, its states kept as the model's storage trait says (state_storage.hpp).
  using Tree = SearchTree<State, StateStorageFor<M>>;

  // The model must outlive the planner.
  UctPlanner(const M& model, UctConfig config)
      : model_(&model),
        config_((config.validate(), std::move(config))),
        rngs_(config_.seed),
        tree_(static_cast<std::size_t>(config_.max_nodes), make_state_storage(model)) {
    const Interval values = value_range(model, config_.gamma, config_.value_bounds);
    v_min_ = values.lower;
    v_max_ = values.upper;
  }

  const UctConfig& config() const noexcept { return config_; }
  // The next plan() is decision number d of the seeding contract (decision_rng.hpp).
  void set_next_decision(std::uint64_t d) noexcept { rngs_.set_next_decision(d); }

  Decision plan(const State& s0) {
    const SearchClock clock(config_.max_seconds);
    rngs_.next_decision();
    tree_.clear();
    visits_.clear();
    means_.clear();
    samples_ = 0;
    node_limit_reached_ = false;
    root_ = add_node(s0, Arrival{}, nullptr);
    if constexpr (Tree::StateStorage::kReplays) root_state_ = s0;

    Decision decision;
    decision.stop_reason = tree_.num_actions(root_) > 0 ? StopReason::budget : StopReason::terminal_root;
    while (samples_ < config_.budget && tree_.num_actions(root_) > 0) {  // every simulation calls the model
      simulate();
      ++decision.trajectories;
      decision.diagnostics.max_depth = std::max(decision.diagnostics.max_depth, static_cast<int>(path_.size()));
      if (const std::optional<StopReason> stop = clock.check()) {
        decision.stop_reason = *stop;
        break;
      }
    }
    recommend(decision);
    diagnose(decision);
    decision.samples = samples_;
    decision.nodes = tree_.size();
    decision.node_limit_reached = node_limit_reached_;
    decision.seconds = clock.elapsed_seconds();
    return decision;
  }

  // ---- Read-only views of the last search (tests, diagnostics) --------------------------
  // The tree (node ids, states, actions, edges, children as Edge::successors).
  const Tree& graph() const noexcept { return tree_; }
  NodeId root() const noexcept { return root_; }
  // N(s, a): the simulations backed up through the edge; Q(s, a): the mean of their returns.
  std::uint64_t edge_visits(EdgeId edge) const { return visits_[edge]; }
  double edge_mean(EdgeId edge) const { return means_[edge]; }

 private:
  struct Step {
    EdgeId edge;
    double reward;
  };

  // The node of `state` reached by `arrival` and sampled by `origin` (nullptr: the root),
  // created if new (model.actions() is called for a new non-terminal node only; a terminal
  // arrival is a leaf without actions); kNoNode if it is new and the tree is full.
  template <class S>
  NodeId add_node(S&& state, Arrival arrival, const StateOrigin* origin, bool* inserted = nullptr) {
    NodeId node = kNoNode;
    auto insert = [&](auto&& actions) {
      return origin != nullptr ? tree_.insert(std::forward<S>(state), *origin, arrival, actions, inserted)
                               : tree_.insert(std::forward<S>(state), arrival, actions, inserted);
    };
    if (arrival.terminal) {
      node = insert(std::span<const Action>{});
    } else {
      const State& s = state;  // read by the callable before insert() moves the state in
      node = insert([&]() -> decltype(auto) { return model_->actions(s); });
    }
    visits_.resize(tree_.num_edges(), 0);
    means_.resize(tree_.num_edges(), 0.0);
    return node;
  }

  // The root action with the greatest Q among the tried ones (ties: more visits, then first).
  void recommend(Decision& decision) const {
    const std::size_t n = tree_.num_actions(root_);
    std::size_t best = n;
    for (std::size_t a = 0; a < n; ++a) {
      const EdgeId e = tree_.edge_id(root_, a);
      const bool tried = visits_[e] > 0;
      const double value = tried ? means_[e] : v_min_;
      decision.actions.push_back({tree_.actions(root_)[a], value, value, value, visits_[e]});
      if (!tried) continue;
      if (best == n) {
        best = a;
        continue;
      }
      const EdgeId b = tree_.edge_id(root_, best);
      if (means_[e] > means_[b] || (means_[e] == means_[b] && visits_[e] > visits_[b])) best = a;
    }
    if (n > 0) decision.action = tree_.actions(root_)[best == n ? 0 : best];
  }

  // DecisionDiagnostics: what applies to a tree of means (root counts, margin; max_depth is
  // kept by plan()); no bounds (vacuous_fraction NaN), no known pairs, no belief functions.
  void diagnose(Decision& decision) const {
    decision.diagnostics.root_counts.reserve(decision.actions.size());
    for (const ActionStatistics& a : decision.actions) decision.diagnostics.root_counts.push_back(a.count);
    decision.diagnostics.h_margin = recommendation_margin(decision.actions, v_min_, v_max_);
  }

  // UCB1: an untried action first (uniformly, by the choice RNG), otherwise
  // argmax_a Q(s,a) + c·sqrt(ln N(s) / N(s,a)), the first in model order on exact ties.
  std::size_t select(NodeId node) {
    const EdgeId first = tree_.first_edge(node);
    const std::size_t n = tree_.num_actions(node);
    std::uint64_t visits = 0;
    std::uint64_t untried = 0;
    std::size_t chosen = n;
    for (std::size_t a = 0; a < n; ++a) {
      visits += visits_[first + a];
      if (visits_[first + a] == 0 && rngs_.choice.integer(++untried) == 0) chosen = a;  // reservoir sampling
    }
    if (untried > 0) return chosen;
    const double log_visits = std::log(static_cast<double>(visits));
    double best_score = -std::numeric_limits<double>::infinity();
    for (std::size_t a = 0; a < n; ++a) {
      const EdgeId e = first + static_cast<EdgeId>(a);
      const double score = means_[e] + config_.c * std::sqrt(log_visits / static_cast<double>(visits_[e]));
      if (score > best_score) {
        best_score = score;
        chosen = a;
      }
    }
    return chosen;
  }

  // Discounted return of a random rollout of at most config_.rollout steps from `state`.
  double rollout(State state) {
    double total = 0.0;
    double discount = 1.0;
    for (int step = 0; step < config_.rollout && samples_ < config_.budget; ++step) {
      scratch_actions_.clear();
      for (const auto& a : model_->actions(state)) scratch_actions_.push_back(static_cast<Action>(a));
      if (scratch_actions_.empty()) break;
      const Action a = scratch_actions_[rngs_.choice.integer(scratch_actions_.size())];
      Transition<State> t = model_->step(state, a, rngs_.model);
      ++samples_;
      total += discount * t.reward;
      discount *= config_.gamma;
      if (t.terminal) break;
      state = std::move(t.next);
    }
    return total;
  }

  // One simulation from the root: selection and expansion in the tree, a rollout from the
  // new leaf (or from a node at the depth limit), backup along the path. Every tree step
  // calls the model, so with ReplayedStates the simulation holds its current node's state
  // (held_: the root's, then each step's successor) and never rebuilds one.
  void simulate() {
    constexpr bool kReplays = Tree::StateStorage::kReplays;
    path_.clear();
    NodeId node = root_;
    if constexpr (kReplays) held_ = *root_state_;
    double tail = 0.0;  // discounted return after the last tree step
    for (int depth = 0; samples_ < config_.budget; ++depth) {
      if (tree_.num_actions(node) == 0) break;  // a terminal leaf (value 0) or no actions
      if (depth == config_.horizon) {           // the depth limit: a leaf evaluated by a rollout
        if constexpr (kReplays) {
          tail = rollout(*held_);
        } else {
          tail = rollout(tree_.state(node));
        }
        break;
      }
      const std::size_t a = select(node);
      const EdgeId e = tree_.edge_id(node, a);
      const Action action = tree_.actions(node)[a];
      bool inserted = false;
      NodeId child = kNoNode;
      std::optional<Transition<State>> step;
      if constexpr (kReplays) {
        const StateOrigin origin{node, action, rngs_.model};  // the generator before the step
        step = model_->step(*held_, action, rngs_.model);
        child = add_node(step->next, Arrival{e, step->terminal}, &origin, &inserted);
      } else {
        step = model_->step(tree_.state(node), action, rngs_.model);
        child = add_node(std::move(step->next), Arrival{e, step->terminal}, nullptr, &inserted);
      }
      Transition<State>& t = *step;
      ++samples_;
      path_.push_back({e, t.reward});
      if (child == kNoNode) {  // the tree is full: the rollout runs from the unstored successor
        node_limit_reached_ = true;
        if (!t.terminal) tail = rollout(std::move(t.next));
        break;
      }
      tree_.record(node, a, child, t.reward, t.terminal);
      if constexpr (kReplays) held_ = std::move(t.next);
      if (!inserted) {
        node = child;
        continue;
      }
      if (!t.terminal) {  // expansion, then a rollout
        if constexpr (kReplays) {
          tail = rollout(*held_);
        } else {
          tail = rollout(tree_.state(child));
        }
      }
      break;
    }
    double g = tail;
    for (auto it = path_.rbegin(); it != path_.rend(); ++it) {
      g = it->reward + config_.gamma * g;
      ++visits_[it->edge];
      means_[it->edge] += (g - means_[it->edge]) / static_cast<double>(visits_[it->edge]);
    }
  }

  const M* model_;
  UctConfig config_;
  DecisionRngs rngs_;
  Tree tree_;
  double v_min_ = 0.0;
  double v_max_ = 0.0;
  std::uint64_t samples_ = 0;
  bool node_limit_reached_ = false;
  NodeId root_ = kNoNode;
  // Per edge (node, action), indexed by EdgeId.
  std::vector<std::uint64_t> visits_;  // N(s, a)
  std::vector<double> means_;          // Q(s, a)
  // ReplayedStates only: the decision's s_0, and the state of the simulation's current node.
  std::optional<State> root_state_, held_;
  // Scratch.
  std::vector<Step> path_;
  std::vector<Action> scratch_actions_;
};

}  // namespace aags
