#pragma once
// UCT, Upper Confidence bounds applied to Trees (Kocsis & Szepesvári 2006, "Bandit based
// Monte-Carlo planning"), the ambiguity-neutral baseline of the paper (§IV; DESIGN §7).
//
// Tree. Closed loop: a node is a sampled history s_0 a_0 s_1 … a_{d-1} s_d. The children of
// (node, action) are the distinct successor states sampled from it (matched by hash, then
// by ==, among these siblings only); equal states reached through different histories stay
// different nodes (no state merging, unlike the search graph of AAGS and GBOP). Nodes live
// in flat arrays with integer ids; siblings form a linked list through next_sibling.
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
// search stops when `budget` calls are spent and never exceeds it. A simulation that runs
// out of budget mid-way is truncated there (its remaining return counts 0) and still backed
// up. When the tree holds max_nodes nodes, new successors are not stored (the rollout runs
// from them all the same) and Decision::node_limit_reached is set.
//
// Recommendation: the root action with the greatest mean Q(s_0, a) among the tried ones;
// exact ties go to the more visited action, then to the first in the model's order. In the
// Decision, lower = upper = value = Q(s_0, a); an action never tried reports count 0 and
// V_min = R_min/(1-γ) (and is recommended only if no root action was tried at all).
//
// Randomness: the planner owns an Rng seeded from config.seed at construction, used for the
// model's steps, rollout actions and untried-action choices, so a planner constructed with
// the same seed and asked the same questions gives identical decisions and statistics.

#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "aags/model.hpp"
#include "aags/planners/uct_config.hpp"
#include "aags/planners/decision.hpp"
#include "aags/planners/value_bounds.hpp"
#include "aags/rng.hpp"

namespace aags {


template <GenerativeModel M>
class UctPlanner {
 public:
  using State = typename M::State;
  using NodeIndex = std::uint32_t;
  static constexpr NodeIndex kNone = std::numeric_limits<NodeIndex>::max();

  // The model must outlive the planner.
  UctPlanner(const M& model, UctConfig config)
      : model_(&model), config_((config.validate(), config)), rng_(config_.seed) {
    v_min_ = value_bounds(model.reward_bounds(), config_.gamma).lower;
  }

  const UctConfig& config() const noexcept { return config_; }

  Decision plan(const State& s0) {
    const auto start = std::chrono::steady_clock::now();
    clear_tree();
    Decision decision;
    samples_ = 0;
    node_limit_reached_ = false;
    const NodeIndex root = add_node(s0, false);

    while (samples_ < config_.budget && num_actions(root) > 0) {  // every simulation calls the model
      simulate(root);
      ++decision.trajectories;
    }

    const std::size_t n = num_actions(root);
    std::size_t best = n;
    for (std::size_t a = 0; a < n; ++a) {
      const std::size_t e = first_edge_[root] + a;
      const bool tried = edge_count_[e] > 0;
      decision.actions.push_back({actions_[e], tried ? edge_mean_[e] : v_min_, tried ? edge_mean_[e] : v_min_,
                                  tried ? edge_mean_[e] : v_min_, edge_count_[e]});
      if (!tried) continue;
      if (best == n) {
        best = a;
        continue;
      }
      const std::size_t b = first_edge_[root] + best;
      if (edge_mean_[e] > edge_mean_[b] || (edge_mean_[e] == edge_mean_[b] && edge_count_[e] > edge_count_[b])) {
        best = a;
      }
    }
    if (n > 0) decision.action = actions_[first_edge_[root] + (best == n ? 0 : best)];
    decision.samples = samples_;
    decision.nodes = states_.size();
    decision.node_limit_reached = node_limit_reached_;
    decision.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return decision;
  }

  // ---- Read-only views of the last search (tests, diagnostics) --------------------------
  std::size_t num_nodes() const noexcept { return states_.size(); }
  std::size_t num_actions(NodeIndex node) const { return first_edge_[node + 1] - first_edge_[node]; }
  Action action(NodeIndex node, std::size_t a) const { return actions_[first_edge_[node] + a]; }
  // N(s, a) and Q(s, a) of the a-th action (model order) of a node; the root is node 0.
  std::uint64_t count(NodeIndex node, std::size_t a) const { return edge_count_[first_edge_[node] + a]; }
  double mean(NodeIndex node, std::size_t a) const { return edge_mean_[first_edge_[node] + a]; }
  // The children of (node, a), the most recently added first.
  std::vector<NodeIndex> children(NodeIndex node, std::size_t a) const {
    std::vector<NodeIndex> result;
    for (NodeIndex c = first_child_[first_edge_[node] + a]; c != kNone; c = next_sibling_[c]) result.push_back(c);
    return result;
  }
  const State& state(NodeIndex node) const { return states_[node]; }

 private:
  struct Step {
    std::size_t edge;
    double reward;
  };

  void clear_tree() {
    states_.clear();
    hashes_.clear();
    terminal_.clear();
    next_sibling_.clear();
    first_edge_.assign(1, 0);
    actions_.clear();
    edge_count_.clear();
    edge_mean_.clear();
    first_child_.clear();
  }

  // Adds a node (no capacity check: the caller checks).
  NodeIndex add_node(const State& state, bool terminal) {
    const auto node = static_cast<NodeIndex>(states_.size());
    hashes_.push_back(std::hash<State>{}(state));
    states_.push_back(state);
    terminal_.push_back(terminal);
    next_sibling_.push_back(kNone);
    if (!terminal) {
      for (Action a : model_->actions(state)) actions_.push_back(a);
    }
    const std::size_t edges = actions_.size();
    edge_count_.resize(edges, 0);
    edge_mean_.resize(edges, 0.0);
    first_child_.resize(edges, kNone);
    first_edge_.push_back(edges);
    return node;
  }

  // The child of edge e holding (state, terminal); kNone if there is none.
  NodeIndex find_child(std::size_t e, const State& state, bool terminal) const {
    const std::size_t hash = std::hash<State>{}(state);
    for (NodeIndex c = first_child_[e]; c != kNone; c = next_sibling_[c]) {
      if (hashes_[c] == hash && terminal_[c] == terminal && states_[c] == state) return c;
    }
    return kNone;
  }

  std::size_t select(NodeIndex node) {
    const std::size_t first = first_edge_[node];
    const std::size_t n = num_actions(node);
    std::uint64_t visits = 0;
    std::uint64_t untried = 0;
    std::size_t chosen = n;
    for (std::size_t a = 0; a < n; ++a) {
      visits += edge_count_[first + a];
      if (edge_count_[first + a] == 0 && rng_.integer(++untried) == 0) chosen = a;  // reservoir sampling
    }
    if (untried > 0) return chosen;
    const double log_visits = std::log(static_cast<double>(visits));
    double best_score = -std::numeric_limits<double>::infinity();
    for (std::size_t a = 0; a < n; ++a) {
      const std::size_t e = first + a;
      const double score =
          edge_mean_[e] + config_.c * std::sqrt(log_visits / static_cast<double>(edge_count_[e]));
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
      for (Action a : model_->actions(state)) scratch_actions_.push_back(a);
      if (scratch_actions_.empty()) break;
      const Action a = scratch_actions_[rng_.integer(scratch_actions_.size())];
      Transition<State> t = model_->step(state, a, rng_);
      ++samples_;
      total += discount * t.reward;
      discount *= config_.gamma;
      if (t.terminal) break;
      state = std::move(t.next);
    }
    return total;
  }

  void simulate(NodeIndex root) {
    path_.clear();
    NodeIndex node = root;
    double tail = 0.0;  // discounted return after the last tree step
    for (int depth = 0; samples_ < config_.budget; ++depth) {
      if (terminal_[node] || num_actions(node) == 0) break;
      if (depth == config_.horizon) {  // the depth limit: a leaf evaluated by a rollout
        tail = rollout(states_[node]);
        break;
      }
      const std::size_t a = select(node);
      const std::size_t e = first_edge_[node] + a;
      Transition<State> t = model_->step(states_[node], actions_[e], rng_);
      ++samples_;
      path_.push_back({e, t.reward});
      NodeIndex child = find_child(e, t.next, t.terminal);
      if (child != kNone) {
        node = child;
        continue;
      }
      if (states_.size() < config_.max_nodes) {
        child = add_node(t.next, t.terminal);
        next_sibling_[child] = first_child_[e];  // push front
        first_child_[e] = child;
      } else {
        node_limit_reached_ = true;
      }
      if (!t.terminal) tail = rollout(std::move(t.next));
      break;
    }
    double g = tail;
    for (auto it = path_.rbegin(); it != path_.rend(); ++it) {
      g = it->reward + config_.gamma * g;
      const std::size_t e = it->edge;
      ++edge_count_[e];
      edge_mean_[e] += (g - edge_mean_[e]) / static_cast<double>(edge_count_[e]);
    }
  }

  const M* model_;
  UctConfig config_;
  Rng rng_;
  double v_min_ = 0.0;
  std::uint64_t samples_ = 0;
  bool node_limit_reached_ = false;

  // Per node.
  std::vector<State> states_;
  std::vector<std::size_t> hashes_;
  std::vector<bool> terminal_;  // reached by a terminal transition: a leaf of value 0
  std::vector<NodeIndex> next_sibling_;
  std::vector<std::size_t> first_edge_;  // edges of node n: [first_edge_[n], first_edge_[n + 1])
  // Per edge (node, action).
  std::vector<Action> actions_;
  std::vector<std::uint64_t> edge_count_;  // N(s, a)
  std::vector<double> edge_mean_;          // Q(s, a)
  std::vector<NodeIndex> first_child_;
  // Scratch.
  std::vector<Step> path_;
  std::vector<Action> scratch_actions_;
};

}  // namespace aags
