#pragma once
// The node storage shared by AAGS, GBOP (a graph) and UCT (a tree) (docs/ALGORITHMS.md §6, §7; paper
// §III-B: "when a state is reached multiple times, rather than creating a new node, the
// existing node is added as a child of the current node").
//
// * Nodes live in flat arrays indexed by integer ids NodeId (struct of arrays); ids are
//   stable. Per (node, action), an "edge" EdgeId: the total number of generative samples
//   N(s, a) and the list of observed outcomes ω = (s', terminal) with their counts n_i and
//   mean rewards r̄_i, in order of first observation.
// * Identity: what makes two arrivals the same node is the Identity parameter:
//     NodePerState    (AAGS, GBOP: a graph) one node per distinct state, wherever and
//                     however it was reached;
//     NodePerHistory  (UCT: a closed-loop tree) one node per (parent edge, state, terminal
//                     flag): equal states reached through different histories stay distinct.
//   Either way the index maps a hash of the key to candidate node ids (HashIndex below: open
//   addressing in one flat array, so a lookup costs one or two cache misses however large the
//   graph, and an insertion no allocation) and exact equality (operator== on the stored
//   state, == on the edge and flag) decides among them: never a hash alone, never a string
//   of a state, so colliding states stay distinct nodes. Each state is stored once (large
//   states, e.g. sailing's wind field, are not duplicated as map keys), in the Storage
//   parameter's way (state_storage.hpp): a copy per node by default; a model that declares
//   kReplayableStep (sailing) keeps a node as the sample that created it (parent, action,
//   generator state: 41 bytes instead of sailing's 1.6 kB) and rebuilds its state by
//   replaying that step, for the exact comparison of a hash hit (equal()) or when a
//   trajectory needs it (state(node, held_node, held)). A lookup is O(1)
//   expected: a sampled successor is found without scanning the node's other children, and
//   its outcome in the edge's list without scanning the edge's other outcomes (record()).
// * Actions of a node are asked of the model only when the node is created (insert() takes
//   a callable and calls it for a new node only): model.actions(s) once per state.
// * Parents of each node (distinct nodes with an edge into it) for backpropagation. Cycles
//   and self-loops are allowed (NodePerState); a tree node has at most one parent.
// * The storage keeps no values: the planners keep bounds (GraphBounds, below) or means
//   indexed by NodeId / EdgeId, next to their own per-node / per-edge extras.
// * max_nodes caps the number of nodes: insert() returns kNoNode when the storage is full.

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <ranges>
#include <span>
#include <type_traits>
#include <utility>
#include <vector>

#include "aags/mass_function.hpp"  // Interval
#include "aags/model.hpp"
#include "aags/planners/state_storage.hpp"
#include "aags/rng.hpp"

namespace aags {

using EdgeId = std::uint32_t;  // index of a (node, action) pair
inline constexpr EdgeId kNoEdge = std::numeric_limits<EdgeId>::max();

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

// How a node was reached: the edge it was sampled from (kNoEdge for a root) and whether that
// transition was terminal. Part of a node's identity under NodePerHistory only.
struct Arrival {
  EdgeId edge = kNoEdge;
  bool terminal = false;
  friend bool operator==(const Arrival&, const Arrival&) = default;
};

// Identity rule of a graph: the state alone.
struct NodePerState {
  static constexpr bool kTree = false;
  static std::size_t hash(std::size_t state_hash, Arrival) noexcept { return state_hash; }
  static bool same_arrival(Arrival, Arrival) noexcept { return true; }
};

// Identity rule of a closed-loop tree: (parent edge, state, terminal flag).
struct NodePerHistory {
  static constexpr bool kTree = true;
  static std::size_t hash(std::size_t state_hash, Arrival arrival) noexcept {
    // splitmix64's finaliser on the arrival, combined with the state's hash.
    std::uint64_t z = (static_cast<std::uint64_t>(arrival.edge) << 1 | (arrival.terminal ? 1U : 0U)) + 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return state_hash ^ static_cast<std::size_t>(z ^ (z >> 31));
  }
  static bool same_arrival(Arrival stored, Arrival arrival) noexcept { return stored == arrival; }
};

// A hash index: full hashes to 32-bit values, several values per hash allowed (the caller's
// `match` decides among the candidates, e.g. by exact state equality). Linear probing in a
// power-of-two array of (hash, value) slots kept at most half full; the probe starts at a
// Fibonacci-mixed hash (identity hashes such as std::hash<int> of consecutive keys would
// otherwise form one long cluster). O(1) expected per lookup and insertion; clear() is
// O(capacity) and keeps the capacity (a planner reuses it decision after decision).
class HashIndex {
 public:
  static constexpr std::uint32_t kEmpty = std::numeric_limits<std::uint32_t>::max();

  std::size_t size() const noexcept { return size_; }
  std::size_t capacity() const noexcept { return slots_.size(); }
  std::size_t bytes() const noexcept { return slots_.capacity() * sizeof(Slot); }

  void clear() {
    std::fill(slots_.begin(), slots_.end(), Slot{});
    size_ = 0;
  }
  // Room for `entries` without rehashing.
  void reserve(std::size_t entries) {
    if (2 * entries > slots_.size()) rehash(std::bit_ceil(std::max<std::size_t>(2 * entries, 16)));
  }

  // The first value stored under `hash` for which match(value) holds, or kEmpty.
  template <class Match>
  std::uint32_t find(std::size_t hash, Match&& match) const {
    if (size_ == 0) return kEmpty;
    for (std::size_t i = home(hash);; i = (i + 1) & mask_) {
      const Slot& slot = slots_[i];
      if (slot.value == kEmpty) return kEmpty;
      if (slot.hash == hash && match(slot.value)) return slot.value;
    }
  }
  void insert(std::size_t hash, std::uint32_t value) {
    assert(value != kEmpty);
    if (2 * (size_ + 1) > slots_.size()) rehash(std::max<std::size_t>(16, 2 * slots_.size()));
    place(hash, value);
    ++size_;
  }

 private:
  struct Slot {
    std::size_t hash = 0;
    std::uint32_t value = kEmpty;
  };

  std::size_t home(std::size_t hash) const noexcept {
    return static_cast<std::size_t>((static_cast<std::uint64_t>(hash) * 0x9e3779b97f4a7c15ULL) >> shift_);
  }
  void place(std::size_t hash, std::uint32_t value) {
    std::size_t i = home(hash);
    while (slots_[i].value != kEmpty) i = (i + 1) & mask_;
    slots_[i] = {hash, value};
  }
  void rehash(std::size_t capacity) {
    std::vector<Slot> old(capacity);
    old.swap(slots_);
    mask_ = capacity - 1;
    shift_ = 64 - std::countr_zero(capacity);
    for (const Slot& slot : old) {
      if (slot.value != kEmpty) place(slot.hash, slot.value);
    }
  }

  std::vector<Slot> slots_;
  std::size_t size_ = 0;
  std::size_t mask_ = 0;
  int shift_ = 64;
};

template <HashableState State, class Identity = NodePerState, class Storage = StoredStates<State>>
class SearchGraph {
 public:
  using IdentityRule = Identity;
  using StateStorage = Storage;

  explicit SearchGraph(std::size_t max_nodes = std::numeric_limits<NodeId>::max() - 1, Storage storage = Storage())
      : max_nodes_(max_nodes), states_(std::move(storage)) {}

  std::size_t size() const noexcept { return states_.size(); }
  std::size_t max_nodes() const noexcept { return max_nodes_; }
  bool full() const noexcept { return states_.size() >= max_nodes_; }
  std::size_t num_edges() const noexcept { return edges_.size(); }
  // Σ N(s, a) over all edges: the generative samples recorded since the last clear().
  std::uint64_t samples() const noexcept { return samples_; }

  void clear() {
    index_.clear();
    outcome_index_.clear();
    states_.clear();
    arrivals_.clear();
    outcome_slot_.clear();
    first_edge_.assign(1, 0);
    actions_.clear();
    edges_.clear();
    parents_.clear();
    samples_ = 0;
  }

  // Room for `nodes` nodes without reallocation (growth would copy every stored state).
  // Untouched capacity costs address space only.
  void reserve(std::size_t nodes) {
    nodes = std::min(nodes, max_nodes_);
    // Not index_: its slots are written when allocated (an array of 2^21 for a budget of 10⁶
    // would fault in 32 MB before the first trajectory, against max_seconds); it doubles as
    // it fills, and keeps its capacity across decisions.
    states_.reserve(nodes);
    parents_.reserve(nodes);
    first_edge_.reserve(nodes + 1);
    if constexpr (Identity::kTree) {
      arrivals_.reserve(nodes);
      outcome_slot_.reserve(nodes);
    }
  }

  // The node of `state` reached by `arrival` (ignored by NodePerState), or kNoNode.
  NodeId find(const State& state, Arrival arrival = {}) const {
    return find(state, arrival, Identity::hash(std::hash<State>{}(state), arrival));
  }

  // The node of `state` (reached by `arrival`), created if new with the actions `actions`:
  // a range of actions, or a callable returning one, called only when the node is created.
  // kNoNode if the node is new and the storage is full. `inserted` tells whether a node was
  // created.
  template <class S, class Actions>
    requires std::same_as<std::remove_cvref_t<S>, State>
  NodeId insert(S&& state, Arrival arrival, Actions&& actions, bool* inserted = nullptr) {
    return insert_from(std::forward<S>(state), nullptr, arrival, std::forward<Actions>(actions), inserted);
  }
  // The same, for a state sampled by `origin` (its parent node, the action and the model's
  // generator before the step): what ReplayedStates keeps instead of the state.
  template <class S, class Actions>
    requires std::same_as<std::remove_cvref_t<S>, State>
  NodeId insert(S&& state, const StateOrigin& origin, Arrival arrival, Actions&& actions, bool* inserted = nullptr) {
    return insert_from(std::forward<S>(state), &origin, arrival, std::forward<Actions>(actions), inserted);
  }
  template <class S, class Actions>
    requires std::same_as<std::remove_cvref_t<S>, State>
  NodeId insert(S&& state, Actions&& actions, bool* inserted = nullptr) {
    return insert(std::forward<S>(state), Arrival{}, std::forward<Actions>(actions), inserted);
  }

  // The state of a node: a reference to the stored copy, or (ReplayedStates) a rebuilt value.
  decltype(auto) state(NodeId node) const { return states_.get(node); }
  // The same, given that the caller holds `held`, the state of node `held_node` (kNoNode:
  // none): ReplayedStates rebuilds from it when it lies on the node's chain (one replayed
  // step for a successor of held_node).
  decltype(auto) state(NodeId node, NodeId held_node, const State& held) {
    return states_.rebuild(node, held_node, held);
  }
  const Storage& state_storage() const noexcept { return states_; }
  // How a tree node was reached (NodePerHistory only).
  Arrival arrival(NodeId node) const
    requires(Identity::kTree)
  {
    return arrivals_[node];
  }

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
    ++samples_;
    const std::size_t i = find_outcome(edge_id(node, action_index), e, next, terminal);
    if (i != kNoSlot) {
      Successor& o = e.successors[i];
      ++o.count;
      o.mean_reward += (reward - o.mean_reward) / static_cast<double>(o.count);
      return i;
    }
    e.successors.push_back({next, 1, reward, terminal});
    if constexpr (Identity::kTree) {
      outcome_slot_[next] = static_cast<std::uint32_t>(e.successors.size() - 1);
    } else {
      index_outcomes(edge_id(node, action_index), e);
    }
    auto& parents = parents_[next];
    if (std::find(parents.begin(), parents.end(), node) == parents.end()) parents.push_back(node);
    return e.successors.size() - 1;
  }

  // Bytes of bookkeeping held by the storage (excluding heap memory owned by the states
  // themselves): an estimate for the memory-per-node report.
  std::size_t bookkeeping_bytes() const {
    std::size_t bytes = states_.bytes() + first_edge_.capacity() * sizeof(EdgeId) +
                        actions_.capacity() * sizeof(Action) + edges_.capacity() * sizeof(Edge) +
                        parents_.capacity() * sizeof(std::vector<NodeId>) + arrivals_.capacity() * sizeof(Arrival) +
                        outcome_slot_.capacity() * sizeof(std::uint32_t);
    for (const Edge& e : edges_) bytes += e.successors.capacity() * sizeof(Successor);
    for (const auto& p : parents_) bytes += p.capacity() * sizeof(NodeId);
    // unordered_multimap: one heap node (hash, id, next pointer) per entry plus the buckets.
    bytes += index_.bytes() + outcome_index_.bytes();
    return bytes;
  }

 private:
  static constexpr std::size_t kNoSlot = std::numeric_limits<std::uint32_t>::max();

  template <class S, class Actions>
    requires std::same_as<std::remove_cvref_t<S>, State>
  NodeId insert_from(S&& state, const StateOrigin* origin, Arrival arrival, Actions&& actions, bool* inserted) {
    if (inserted != nullptr) *inserted = false;
    const std::size_t hash = Identity::hash(std::hash<State>{}(state), arrival);
    const NodeId existing = index_.find(hash, [&](NodeId id) {
      if constexpr (Identity::kTree) {
        if (!Identity::same_arrival(arrivals_[id], arrival)) return false;
      }
      return states_.matches(id, state);
    });
    if (existing != kNoNode) return existing;
    if (full()) return kNoNode;
    const auto id = static_cast<NodeId>(states_.size());
    if constexpr (std::invocable<Actions&>) {
      append_actions(std::invoke(actions));
    } else {
      append_actions(actions);
    }
    index_.insert(hash, id);
    states_.push(std::forward<S>(state), origin);
    if constexpr (Identity::kTree) {
      arrivals_.push_back(arrival);
      outcome_slot_.push_back(kNoSlot);
    }
    parents_.emplace_back();
    if (inserted != nullptr) *inserted = true;
    return id;
  }

  NodeId find(const State& state, Arrival arrival, std::size_t hash) const {
    return index_.find(hash, [&](NodeId id) {
      if constexpr (Identity::kTree) {
        if (!Identity::same_arrival(arrivals_[id], arrival)) return false;
      }
      return states_.equal(id, state);
    });
  }

  template <std::ranges::input_range Range>
  void append_actions(const Range& actions) {
    if constexpr (std::ranges::forward_range<const Range&> && std::ranges::common_range<const Range&>) {
      actions_.insert(actions_.end(), std::ranges::begin(actions), std::ranges::end(actions));  // one growth
    } else {
      for (const auto& action : actions) actions_.push_back(static_cast<Action>(action));
    }
    edges_.resize(actions_.size());
    first_edge_.push_back(static_cast<EdgeId>(actions_.size()));
  }

  // Index of the outcome (next, terminal) in e's successor list, or kNoSlot: O(1) expected.
  // In a tree the successor node determines its outcome (its arrival holds the edge and the
  // flag), so its slot is stored with it. In a graph a short list is scanned; an edge with
  // more than kScannedOutcomes outcomes (on sailing every sample of a root edge is a new
  // successor: thousands) has its outcomes in outcome_index_, hashed by (edge, node, flag).
  std::size_t find_outcome(EdgeId edge, const Edge& e, NodeId next, bool terminal) const {
    if constexpr (Identity::kTree) {
      const std::size_t slot = outcome_slot_[next];
      return slot < e.successors.size() && e.successors[slot].node == next ? slot : kNoSlot;
    } else {
      if (e.successors.size() > kScannedOutcomes) {
        // A candidate slot names this edge's outcome (next, terminal) exactly when it matches:
        // each outcome appears once in an edge's list, so a hash collision cannot mislead.
        const std::uint32_t slot = outcome_index_.find(outcome_hash(edge, next, terminal), [&](std::uint32_t i) {
          return i < e.successors.size() && e.successors[i].node == next && e.successors[i].terminal == terminal;
        });
        return slot == HashIndex::kEmpty ? kNoSlot : slot;
      }
      for (std::size_t i = 0; i < e.successors.size(); ++i) {
        if (e.successors[i].node == next && e.successors[i].terminal == terminal) return i;
      }
      return kNoSlot;
    }
  }
  static std::size_t outcome_hash(EdgeId edge, NodeId next, bool terminal) noexcept {
    return NodePerHistory::hash(static_cast<std::size_t>(next) << 1 | (terminal ? 1U : 0U), Arrival{edge, false});
  }
  // After an outcome was appended to `e`: indexes the edge's outcomes once it has more than
  // kScannedOutcomes (all of them when it first does, then each new one).
  void index_outcomes(EdgeId edge, const Edge& e) {
    const std::size_t k = e.successors.size();
    if (k <= kScannedOutcomes) return;
    for (std::size_t i = k == kScannedOutcomes + 1 ? 0 : k - 1; i < k; ++i) {
      outcome_index_.insert(outcome_hash(edge, e.successors[i].node, e.successors[i].terminal),
                            static_cast<std::uint32_t>(i));
    }
  }

  static constexpr std::size_t kScannedOutcomes = 16;  // outcomes of an edge found by a scan

  std::size_t max_nodes_;
  HashIndex index_;          // hash of the key -> candidate nodes
  HashIndex outcome_index_;  // NodePerState: (edge, node, flag) -> slot, edges above kScannedOutcomes
  Storage states_;
  std::vector<Arrival> arrivals_;            // per node, NodePerHistory only
  std::vector<std::uint32_t> outcome_slot_;  // per node, NodePerHistory only: index in its edge's successors
  std::vector<EdgeId> first_edge_ = {0};     // node n owns edges [first_edge_[n], first_edge_[n+1])
  std::vector<Action> actions_;              // per edge: the action
  std::vector<Edge> edges_;
  std::vector<std::vector<NodeId>> parents_;
  std::uint64_t samples_ = 0;
};

// The closed-loop tree of UCT.
template <HashableState State, class Storage = StoredStates<State>>
using SearchTree = SearchGraph<State, NodePerHistory, Storage>;

// The bounds AAGS and GBOP keep for a SearchGraph, in flat arrays indexed like it: per node
// L(s), U(s) and the values at which the node last queued its parents (the drift of the
// thresholded backpropagation is measured from them); per edge Q⁻(s,a), Q⁺(s,a). A new node
// and its edges start at [V_min, V_max] (docs/ALGORITHMS.md §6: never expanded / never sampled).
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

  // Bounds [lower, upper] for a node just added to the graph, and [edge_lower, edge_upper]
  // for the graph's new edges up to num_edges.
  void add_node(double lower, double upper, std::size_t num_edges, double new_edge_lower, double new_edge_upper) {
    node_lower.push_back(lower);
    node_upper.push_back(upper);
    propagated_lower.push_back(lower);
    propagated_upper.push_back(upper);
    edge_lower.resize(num_edges, new_edge_lower);
    edge_upper.resize(num_edges, new_edge_upper);
  }
  // A new node and its edges at [v_min, v_max].
  void add_node(double v_min, double v_max, std::size_t num_edges) { add_node(v_min, v_max, num_edges, v_min, v_max); }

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

// The work list of a thresholded backpropagation (docs/ALGORITHMS.md §6: "visited nodes deepest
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
