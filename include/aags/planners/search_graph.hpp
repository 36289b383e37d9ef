#pragma once
// The search graph shared by AAGS and GBOP (DESIGN §6, §7; paper §III-B: "when a state is
// reached multiple times, rather than creating a new node, the existing node is added as a
// child of the current node").
//
// * One node per distinct state. Identity is exact: the index maps std::hash<State> values
//   to node ids (a multimap), and operator== against the stored state decides among the
//   candidates (never a hash alone, never a string of a state), so colliding states stay
//   distinct nodes. Each state is stored once (large states, e.g. sailing's wind field,
//   are not duplicated as map keys).
// * Nodes live in flat arrays indexed by integer ids (struct of arrays); ids are stable.
// * Per (node, action) — an "edge" — the total number of generative samples N(s, a) and the
//   list of observed outcomes ω = (s', terminal) with their counts n_i and mean rewards r̄_i.
//   An outcome is keyed by the successor node and the terminal flag.
// * Parents of each node (distinct nodes with an edge into it) for backpropagation.
//   Cycles and self-loops are allowed.
// * The graph stores no bounds: the planners keep them in a GraphBounds (below), indexed by
//   NodeId / EdgeId, next to their own per-node / per-edge extras.
// * max_nodes caps the number of nodes: insert() returns kNoNode when the graph is full.

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <ranges>
#include <span>
#include <unordered_map>
#include <vector>

#include "aags/mass_function.hpp"  // Interval
#include "aags/model.hpp"
#include "aags/rng.hpp"

namespace aags {

using NodeId = std::uint32_t;
using EdgeId = std::uint32_t;  // index of a (node, action) pair
inline constexpr NodeId kNoNode = std::numeric_limits<NodeId>::max();

struct Successor {
  NodeId node = kNoNode;
  std::uint64_t count = 0;   // n_i
  double mean_reward = 0.0;  // r̄_i, the mean of the rewards observed with this outcome
  bool terminal = false;     // the transition ended the episode: the successor's value is 0
};

struct Edge {
  std::uint64_t count = 0;            // N(s, a) = Σ_i n_i
  std::vector<Successor> successors;  // observed outcomes, in order of first observation
};

template <HashableState State>
class SearchGraph {
 public:
  explicit SearchGraph(std::size_t max_nodes = std::numeric_limits<NodeId>::max() - 1) : max_nodes_(max_nodes) {}

  std::size_t size() const noexcept { return states_.size(); }
  std::size_t max_nodes() const noexcept { return max_nodes_; }
  bool full() const noexcept { return states_.size() >= max_nodes_; }
  std::size_t num_edges() const noexcept { return edges_.size(); }

  void clear() {
    index_.clear();
    states_.clear();
    first_edge_.assign(1, 0);
    actions_.clear();
    edges_.clear();
    parents_.clear();
  }

  // Room for `nodes` nodes without reallocation (growth would copy every stored state; for
  // sailing that is 1.6 kB each). Untouched capacity costs address space only.
  void reserve(std::size_t nodes) {
    nodes = std::min(nodes, max_nodes_);
    states_.reserve(nodes);
    parents_.reserve(nodes);
    first_edge_.reserve(nodes + 1);
  }

  NodeId find(const State& state) const { return find(state, std::hash<State>{}(state)); }

  // The node of `state`, created with the given actions if new; kNoNode if the state is new
  // and the graph is full. `inserted` tells whether a node was created.
  template <std::ranges::input_range Actions>
  NodeId insert(const State& state, const Actions& actions, bool* inserted = nullptr) {
    if (inserted != nullptr) *inserted = false;
    const std::size_t hash = std::hash<State>{}(state);
    if (const NodeId existing = find(state, hash); existing != kNoNode) return existing;
    if (full()) return kNoNode;
    const auto id = static_cast<NodeId>(states_.size());
    index_.emplace(hash, id);
    states_.push_back(state);
    for (const auto& action : actions) actions_.push_back(static_cast<Action>(action));
    edges_.resize(actions_.size());
    first_edge_.push_back(static_cast<EdgeId>(actions_.size()));
    parents_.emplace_back();
    if (inserted != nullptr) *inserted = true;
    return id;
  }

  const State& state(NodeId node) const { return states_[node]; }

  // Actions of a node, in the model's order; action index i has edge first_edge(node) + i.
  std::span<const Action> actions(NodeId node) const {
    return {actions_.data() + first_edge_[node], first_edge_[node + 1] - first_edge_[node]};
  }
  std::size_t num_actions(NodeId node) const { return first_edge_[node + 1] - first_edge_[node]; }
  EdgeId edge_id(NodeId node, std::size_t action_index) const {
    assert(action_index < num_actions(node));
    return first_edge_[node] + static_cast<EdgeId>(action_index);
  }
  EdgeId first_edge(NodeId node) const { return first_edge_[node]; }
  const Edge& edge(EdgeId edge) const { return edges_[edge]; }
  const Edge& edge(NodeId node, std::size_t action_index) const { return edges_[edge_id(node, action_index)]; }

  std::span<const NodeId> parents(NodeId node) const { return parents_[node]; }

  // Records one generative sample (s, a) -> (next, reward, terminal): updates N(s, a), the
  // outcome's count and running mean reward, and the parent list of `next`. Returns the
  // index of the outcome in the edge's successor list.
  std::size_t record(NodeId node, std::size_t action_index, NodeId next, double reward, bool terminal) {
    assert(next < size());
    Edge& e = edges_[edge_id(node, action_index)];
    ++e.count;
    for (std::size_t i = 0; i < e.successors.size(); ++i) {
      Successor& o = e.successors[i];
      if (o.node == next && o.terminal == terminal) {
        ++o.count;
        o.mean_reward += (reward - o.mean_reward) / static_cast<double>(o.count);
        return i;
      }
    }
    e.successors.push_back({next, 1, reward, terminal});
    auto& parents = parents_[next];
    if (std::find(parents.begin(), parents.end(), node) == parents.end()) parents.push_back(node);
    return e.successors.size() - 1;
  }

  // Bytes of bookkeeping held by the graph (excluding heap memory owned by the states
  // themselves): an estimate for the memory-per-node report.
  std::size_t bookkeeping_bytes() const {
    std::size_t bytes = states_.capacity() * sizeof(State) + first_edge_.capacity() * sizeof(EdgeId) +
                        actions_.capacity() * sizeof(Action) + edges_.capacity() * sizeof(Edge) +
                        parents_.capacity() * sizeof(std::vector<NodeId>);
    for (const Edge& e : edges_) bytes += e.successors.capacity() * sizeof(Successor);
    for (const auto& p : parents_) bytes += p.capacity() * sizeof(NodeId);
    // unordered_multimap: one heap node (hash, id, next pointer) per entry plus the buckets.
    bytes += index_.size() * (sizeof(std::size_t) + sizeof(NodeId) + 2 * sizeof(void*)) +
             index_.bucket_count() * sizeof(void*);
    return bytes;
  }

 private:
  NodeId find(const State& state, std::size_t hash) const {
    const auto [begin, end] = index_.equal_range(hash);
    for (auto it = begin; it != end; ++it) {
      if (states_[it->second] == state) return it->second;
    }
    return kNoNode;
  }

  std::size_t max_nodes_;
  std::unordered_multimap<std::size_t, NodeId> index_;  // hash of the state -> candidates
  std::vector<State> states_;
  std::vector<EdgeId> first_edge_ = {0};  // node n owns edges [first_edge_[n], first_edge_[n+1])
  std::vector<Action> actions_;           // per edge: the action
  std::vector<Edge> edges_;
  std::vector<std::vector<NodeId>> parents_;
};

// The bounds AAGS and GBOP keep for a SearchGraph, in flat arrays indexed like it: per node
// L(s), U(s) and the values at which the node last queued its parents (the drift of the
// thresholded backpropagation is measured from them); per edge Q⁻(s,a), Q⁺(s,a). A new node
// and its edges start at [V_min, V_max] (DESIGN §6: never expanded / never sampled).
struct GraphBounds {
  std::vector<double> node_lower, node_upper;
  std::vector<double> propagated_lower, propagated_upper;
  std::vector<double> edge_lower, edge_upper;

  void clear() {
    node_lower.clear();
    node_upper.clear();
    propagated_lower.clear();
    propagated_upper.clear();
    edge_lower.clear();
    edge_upper.clear();
  }

  // Bounds for a node just added to the graph, and for the graph's edges up to num_edges.
  void add_node(double v_min, double v_max, std::size_t num_edges) {
    node_lower.push_back(v_min);
    node_upper.push_back(v_max);
    propagated_lower.push_back(v_min);
    propagated_upper.push_back(v_max);
    edge_lower.resize(num_edges, v_min);
    edge_upper.resize(num_edges, v_max);
  }

  // Whether L or U of `node` moved by more than tau since it last queued its parents; if so,
  // its current values become the propagated ones (the caller queues the parents).
  bool take_drift(NodeId node, double tau) {
    if (std::abs(node_lower[node] - propagated_lower[node]) <= tau &&
        std::abs(node_upper[node] - propagated_upper[node]) <= tau) {
      return false;
    }
    propagated_lower[node] = node_lower[node];
    propagated_upper[node] = node_upper[node];
    return true;
  }

  // Every node's current values become its propagated ones (after a full value iteration).
  void mark_propagated() {
    propagated_lower = node_lower;
    propagated_upper = node_upper;
  }

  Interval node(NodeId n) const { return {node_lower[n], node_upper[n]}; }
  Interval edge(EdgeId e) const { return {edge_lower[e], edge_upper[e]}; }
};

// The work list of a thresholded backpropagation (DESIGN §6: "visited nodes deepest
// first ... queue the node's parents"), shared by AAGS and GBOP. A node is in the queue at
// most once; after `max_pops` recomputations the pass stops (cutoff() tells), which
// guarantees termination on cyclic graphs whatever the numerics.
class PropagationQueue {
 public:
  // O(entries left over), not O(nodes): a flag is set exactly for the nodes still queued.
  void reset(std::size_t num_nodes, std::size_t max_pops) {
    for (std::size_t i = head_; i < queue_.size(); ++i) queued_[queue_[i]] = 0;
    queued_.resize(num_nodes, 0);
    queue_.clear();
    head_ = 0;
    pops_ = 0;
    max_pops_ = max_pops;
    cutoff_ = false;
  }
  void push(NodeId node) {
    if (queued_[node] != 0) return;
    queued_[node] = 1;
    queue_.push_back(node);
  }
  // The next node to recompute, or kNoNode when done (empty, or the pop cap reached).
  NodeId pop() {
    if (head_ == queue_.size()) return kNoNode;
    if (pops_ == max_pops_) {
      cutoff_ = true;
      return kNoNode;
    }
    ++pops_;
    const NodeId node = queue_[head_++];
    queued_[node] = 0;
    if (head_ > 4096 && head_ * 2 > queue_.size()) {  // compact the consumed prefix
      queue_.erase(queue_.begin(), queue_.begin() + static_cast<std::ptrdiff_t>(head_));
      head_ = 0;
    }
    return node;
  }
  std::size_t pops() const noexcept { return pops_; }
  bool cutoff() const noexcept { return cutoff_; }

 private:
  std::vector<std::uint8_t> queued_;
  std::vector<NodeId> queue_;
  std::size_t head_ = 0;
  std::size_t pops_ = 0;
  std::size_t max_pops_ = 0;
  bool cutoff_ = false;
};

// Index of the greatest value; exact ties broken uniformly by `rng` (reservoir sampling
// over the tied indices). values must not be empty.
inline std::size_t argmax_random_tie(std::span<const double> values, Rng& rng) {
  assert(!values.empty());
  std::size_t best = 0;
  std::uint64_t ties = 1;
  for (std::size_t i = 1; i < values.size(); ++i) {
    if (values[i] > values[best]) {
      best = i;
      ties = 1;
    } else if (values[i] == values[best] && rng.integer(++ties) == 0) {
      best = i;
    }
  }
  return best;
}

}  // namespace aags
