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
// * Layout (docs/BENCHMARKS.md "Cost per sample"): no heap block per node or edge. An edge is
//   16 bytes (N(s, a) and where its outcome list lies); every edge's outcomes share one
//   pool, and the parent lists of the nodes that have more than one share another
//   (ListPool: a list in a power-of-two block, moved to one twice the size when full); a
//   node's only parent (every tree node's, and on sailing nearly every graph node's) is kept
//   inline. reserve() sizes the per-node and per-edge arrays for a decision's budget, and the
//   large arrays live in huge pages (huge_page_allocator.hpp): a first decision at a budget
//   of 10⁶ writes ~0.3 GB of fresh memory, and its page faults cost as much as its search.
// * The storage keeps no values: the planners keep bounds (GraphBounds, below) or means
//   indexed by NodeId / EdgeId, next to their own per-node / per-edge extras.
// * max_nodes caps the number of nodes: insert() returns kNoNode when the storage is full.

#include <algorithm>
#include <array>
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
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "aags/mass_function.hpp"  // Interval
#include "aags/model.hpp"
#include "aags/planners/huge_page_allocator.hpp"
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

// The observed outcomes of an edge, in order of first observation: a contiguous read-only
// range into the graph's outcome pool (std::span, plus at()), valid until the graph changes.
class SuccessorList : public std::span<const Successor> {
 public:
  using std::span<const Successor>::span;
  SuccessorList(std::span<const Successor> list) noexcept : std::span<const Successor>(list) {}  // NOLINT
  const Successor& at(std::size_t i) const {
    if (i >= size()) throw std::out_of_range("SuccessorList::at: index " + std::to_string(i) + " of " + std::to_string(size()));
    return (*this)[i];
  }
};

// An edge as SearchGraph::edge() shows it (a view by value: the graph keeps 16 bytes per edge
// and the outcomes in one pool).
struct Edge {
  std::uint64_t count = 0;    // N(s, a) = Σ_i n_i
  SuccessorList successors;  // observed outcomes, in order of first observation
};

// Lists of varying length (an edge's outcomes, the parents of a node that has several) in
// one flat array instead of a heap block each: a list of s elements occupies a block of
// bit_ceil(s) consecutive slots at index `begin`; appending to a full block moves the list
// to a block twice the size, and the block it left is reused by the next list that needs
// one of that size. The caller keeps (begin, size) per list. Appending is amortised O(1),
// and one array holds every list (reserved up front, in huge pages once large).
template <class T>
class ListPool {
 public:
  void clear() {
    slots_.clear();
    for (auto& blocks : free_) blocks.clear();
  }
  void reserve(std::size_t slots) { slots_.reserve(slots); }
  std::size_t bytes() const noexcept {
    std::size_t bytes = slots_.capacity() * sizeof(T);
    for (const auto& blocks : free_) bytes += blocks.capacity() * sizeof(std::uint32_t);
    return bytes;
  }

  std::span<const T> list(std::uint32_t begin, std::uint32_t size) const { return {slots_.data() + begin, size}; }
  T& operator[](std::size_t slot) { return slots_[slot]; }

  // A new list of `items`; returns its begin.
  std::uint32_t create(std::span<const T> items) {
    assert(!items.empty());
    const std::uint32_t begin = allocate(std::bit_width(items.size() - 1));
    std::copy(items.begin(), items.end(), slots_.begin() + begin);
    return begin;
  }
  // Appends `value` to the list (begin, size), size > 0; returns the list's begin (moved if
  // its block was full).
  std::uint32_t push_back(std::uint32_t begin, std::uint32_t size, const T& value) {
    assert(size > 0);
    if (std::has_single_bit(size)) {  // the block of `size` slots is full
      const int size_class = std::countr_zero(size);
      const std::uint32_t moved = allocate(size_class + 1);  // before the copy: slots_ may grow
      std::copy_n(slots_.begin() + begin, size, slots_.begin() + moved);
      free_[static_cast<std::size_t>(size_class)].push_back(begin);
      begin = moved;
    }
    slots_[begin + size] = value;
    return begin;
  }

 private:
  // A block of 2^size_class slots.
  std::uint32_t allocate(int size_class) {
    auto& blocks = free_[static_cast<std::size_t>(size_class)];
    if (!blocks.empty()) {
      const std::uint32_t begin = blocks.back();
      blocks.pop_back();
      return begin;
    }
    const std::size_t begin = slots_.size();
    const std::size_t end = begin + (std::size_t{1} << size_class);
    if (end > std::numeric_limits<std::uint32_t>::max()) throw std::length_error("ListPool: more than 2^32 slots");
    slots_.resize(end);
    return static_cast<std::uint32_t>(begin);
  }

  HugePageVector<T> slots_;
  std::array<std::vector<std::uint32_t>, 33> free_;  // per size class: blocks left by moved lists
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

// A hash index: hashes to 32-bit values, several values per hash allowed (the caller's
// `match` decides among the candidates, e.g. by exact state equality). Linear probing in a
// power-of-two array of 8-byte slots (32 bits of the hash, the value) kept at most half
// full; the probe starts at a Fibonacci-mixed hash (identity hashes such as std::hash<int>
// of consecutive keys would otherwise form one long cluster), and the slot keeps the top 32
// bits of that mixed hash: they filter the candidates and give the home slot again when the
// array grows. Which candidates pass the filter never changes a result, `match` decides.
// O(1) expected per lookup and insertion; clear() is O(capacity) and keeps the capacity (a
// planner reuses it decision after decision).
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
    const std::uint32_t key = mixed(hash);
    for (std::size_t i = home(key);; i = (i + 1) & mask_) {
      const Slot& slot = slots_[i];
      if (slot.value == kEmpty) return kEmpty;
      if (slot.key == key && match(slot.value)) return slot.value;
    }
  }
  void insert(std::size_t hash, std::uint32_t value) {
    assert(value != kEmpty);
    if (2 * (size_ + 1) > slots_.size()) rehash(std::max<std::size_t>(16, 2 * slots_.size()));
    place(mixed(hash), value);
    ++size_;
  }

 private:
  struct Slot {
    std::uint32_t key = 0;  // mixed(hash)
    std::uint32_t value = kEmpty;
  };
  static constexpr std::size_t kMaxCapacity = std::size_t{1} << 32;  // home() takes the top bits of 32

  static std::uint32_t mixed(std::size_t hash) noexcept {
    return static_cast<std::uint32_t>((static_cast<std::uint64_t>(hash) * 0x9e3779b97f4a7c15ULL) >> 32);
  }
  std::size_t home(std::uint32_t key) const noexcept { return static_cast<std::size_t>(key >> shift_); }
  void place(std::uint32_t key, std::uint32_t value) {
    std::size_t i = home(key);
    while (slots_[i].value != kEmpty) i = (i + 1) & mask_;
    slots_[i] = {key, value};
  }
  void rehash(std::size_t capacity) {
    if (capacity > kMaxCapacity) throw std::length_error("HashIndex: more than 2^31 entries");
    HugePageVector<Slot> old(capacity);
    old.swap(slots_);
    mask_ = capacity - 1;
    shift_ = 32 - std::countr_zero(capacity);
    for (const Slot& slot : old) {
      if (slot.value != kEmpty) place(slot.key, slot.value);
    }
  }

  HugePageVector<Slot> slots_;
  std::size_t size_ = 0;
  std::size_t mask_ = 0;
  int shift_ = 32;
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
  // Nodes and edges the graph holds without reallocating (reserve()): what the planners'
  // own per-node and per-edge arrays reserve too (GraphBounds::reserve).
  std::size_t node_capacity() const noexcept { return parents_.capacity(); }
  std::size_t edge_capacity() const noexcept { return edges_.capacity(); }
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
    outcomes_.clear();
    parents_.clear();
    more_parents_.clear();
    samples_ = 0;
  }

  // Room for `nodes` nodes in all, their edges and outcomes, without
  // reallocation (growth would copy every array, and write fresh memory twice). The edges
  // are reserved for `nodes` times the actions of the graph's nodes on average (of the first
  // node inserted after this call if the graph is empty); the outcome pool for one outcome
  // per node (on sailing every sample is a new node) in blocks up to twice their lists'
  // sizes. Untouched capacity costs address space only.
  void reserve(std::size_t nodes) {
    nodes = std::min(nodes, max_nodes_);
    // Not index_: its slots are written when allocated (an array of 2^21 for a budget of 10⁶
    // would fault in 16 MB before the first trajectory, against max_seconds); it doubles as
    // it fills, and keeps its capacity across decisions.
    states_.reserve(nodes);
    parents_.reserve(nodes);
    first_edge_.reserve(nodes + 1);
    outcomes_.reserve(2 * nodes);  // lists take power-of-two blocks: up to twice their outcomes
    if constexpr (Identity::kTree) {
      arrivals_.reserve(nodes);
      outcome_slot_.reserve(nodes);
    }
    reserved_nodes_ = nodes;
    if (size() > 0) reserve_edges((num_edges() + size() - 1) / size());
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
  // The edge's count and outcomes (a view: valid until the graph changes).
  Edge edge(EdgeId edge) const {
    const EdgeRecord& e = edges_[edge];
    return {e.count, outcomes_.list(e.begin, e.size)};
  }
  Edge edge(NodeId node, std::size_t action_index) const { return edge(edge_id(node, action_index)); }

  // The distinct nodes with an edge into `node`, in order of first record() (valid until the
  // graph changes).
  std::span<const NodeId> parents(NodeId node) const {
    const ParentList& p = parents_[node];
    if (p.size <= 1) return {&p.head, p.size};
    return more_parents_.list(p.head, p.size);
  }

  // The index of the outcome (next, terminal) in the edge's successor list, or kNoOutcome:
  // O(1) expected (a hash lookup for an edge of many outcomes, record()'s own).
  static constexpr std::size_t kNoOutcome = std::numeric_limits<std::uint32_t>::max();
  std::size_t find_outcome(EdgeId edge, NodeId next, bool terminal) const {
    return find_outcome(edge, edges_[edge], next, terminal);
  }

  // Records one generative sample (s, a) -> (next, reward, terminal): updates N(s, a), the
  // outcome's count and running mean reward, and the parent list of `next`. Returns the
  // index of the outcome in the edge's successor list.
  std::size_t record(NodeId node, std::size_t action_index, NodeId next, double reward, bool terminal) {
    assert(next < size());
    const EdgeId id = edge_id(node, action_index);
    EdgeRecord& e = edges_[id];
    ++e.count;
    ++samples_;
    const std::size_t i = find_outcome(id, e, next, terminal);
    if (i != kNoOutcome) {
      Successor& o = outcomes_[e.begin + i];
      ++o.count;
      o.mean_reward += (reward - o.mean_reward) / static_cast<double>(o.count);
      return i;
    }
    const Successor outcome{next, 1, reward, terminal};
    e.begin = e.size == 0 ? outcomes_.create({&outcome, 1}) : outcomes_.push_back(e.begin, e.size, outcome);
    ++e.size;
    if constexpr (Identity::kTree) {
      outcome_slot_[next] = e.size - 1;
    } else {
      index_outcomes(id, e);
    }
    add_parent(next, node);
    return e.size - 1;
  }

  // Bytes of bookkeeping held by the storage (excluding heap memory owned by the states
  // themselves): an estimate for the memory-per-node report.
  std::size_t bookkeeping_bytes() const {
    return states_.bytes() + first_edge_.capacity() * sizeof(EdgeId) + actions_.capacity() * sizeof(Action) +
           edges_.capacity() * sizeof(EdgeRecord) + outcomes_.bytes() + parents_.capacity() * sizeof(ParentList) +
           more_parents_.bytes() + arrivals_.capacity() * sizeof(Arrival) +
           outcome_slot_.capacity() * sizeof(std::uint32_t) + index_.bytes() + outcome_index_.bytes();
  }

 private:
  // An edge as stored: N(s, a) and its outcomes' list in outcomes_.
  struct EdgeRecord {
    std::uint64_t count = 0;
    std::uint32_t begin = 0;  // of the list in outcomes_ (size > 0)
    std::uint32_t size = 0;   // outcomes
  };
  // A node's parents: one inline (a tree node's, and most graph nodes' only parent), more in
  // more_parents_.
  struct ParentList {
    NodeId head = kNoNode;   // size 1: the parent; size > 1: the list's begin in more_parents_
    std::uint32_t size = 0;  // parents
  };

  void add_parent(NodeId node, NodeId parent) {
    ParentList& p = parents_[node];
    if (p.size == 0) {
      p = {parent, 1};
      return;
    }
    const std::span<const NodeId> known = parents(node);
    if (std::find(known.begin(), known.end(), parent) != known.end()) return;
    if (p.size == 1) {
      const NodeId both[2] = {p.head, parent};
      p = {more_parents_.create(both), 2};
    } else {
      p.head = more_parents_.push_back(p.head, p.size, parent);
      ++p.size;
    }
  }

  // The edge arrays for reserved_nodes_ nodes of `per_node` actions each.
  void reserve_edges(std::size_t per_node) {
    const std::size_t edges = reserved_nodes_ * std::max<std::size_t>(per_node, 1);
    edges_.reserve(edges);
    actions_.reserve(edges);
    reserved_nodes_ = 0;
  }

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
      outcome_slot_.push_back(kNoOutcome);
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
    const std::size_t before = actions_.size();
    if constexpr (std::ranges::forward_range<const Range&> && std::ranges::common_range<const Range&>) {
      if (reserved_nodes_ > 0) reserve_edges(static_cast<std::size_t>(std::ranges::distance(actions)));
      actions_.insert(actions_.end(), std::ranges::begin(actions), std::ranges::end(actions));  // one growth
    } else {
      for (const auto& action : actions) actions_.push_back(static_cast<Action>(action));
      if (reserved_nodes_ > 0) reserve_edges(actions_.size() - before);
    }
    edges_.resize(actions_.size());
    first_edge_.push_back(static_cast<EdgeId>(actions_.size()));
  }

  // Index of the outcome (next, terminal) in e's successor list, or kNoOutcome: O(1) expected.
  // In a tree the successor node determines its outcome (its arrival holds the edge and the
  // flag), so its slot is stored with it. In a graph a short list is scanned; an edge with
  // more than kScannedOutcomes outcomes (on sailing every sample of a root edge is a new
  // successor: thousands) has its outcomes in outcome_index_, hashed by (edge, node, flag).
  std::size_t find_outcome(EdgeId edge, const EdgeRecord& e, NodeId next, bool terminal) const {
    const std::span<const Successor> outcomes = outcomes_.list(e.begin, e.size);
    if constexpr (Identity::kTree) {
      const std::size_t slot = outcome_slot_[next];
      return slot < outcomes.size() && outcomes[slot].node == next ? slot : kNoOutcome;
    } else {
      if (outcomes.size() > kScannedOutcomes) {
        // A candidate slot names this edge's outcome (next, terminal) exactly when it matches:
        // each outcome appears once in an edge's list, so a hash collision cannot mislead.
        const std::uint32_t slot = outcome_index_.find(outcome_hash(edge, next, terminal), [&](std::uint32_t i) {
          return i < outcomes.size() && outcomes[i].node == next && outcomes[i].terminal == terminal;
        });
        return slot == HashIndex::kEmpty ? kNoOutcome : slot;
      }
      for (std::size_t i = 0; i < outcomes.size(); ++i) {
        if (outcomes[i].node == next && outcomes[i].terminal == terminal) return i;
      }
      return kNoOutcome;
    }
  }
  static std::size_t outcome_hash(EdgeId edge, NodeId next, bool terminal) noexcept {
    return NodePerHistory::hash(static_cast<std::size_t>(next) << 1 | (terminal ? 1U : 0U), Arrival{edge, false});
  }
  // After an outcome was appended to `e`: indexes the edge's outcomes once it has more than
  // kScannedOutcomes (all of them when it first does, then each new one).
  void index_outcomes(EdgeId edge, const EdgeRecord& e) {
    const std::size_t k = e.size;
    if (k <= kScannedOutcomes) return;
    const std::span<const Successor> outcomes = outcomes_.list(e.begin, e.size);
    for (std::size_t i = k == kScannedOutcomes + 1 ? 0 : k - 1; i < k; ++i) {
      outcome_index_.insert(outcome_hash(edge, outcomes[i].node, outcomes[i].terminal), static_cast<std::uint32_t>(i));
    }
  }

  static constexpr std::size_t kScannedOutcomes = 16;  // outcomes of an edge found by a scan

  // Every array below is per node or per edge and grows to the size of the graph: in huge
  // pages once large (huge_page_allocator.hpp).
  std::size_t max_nodes_;
  HashIndex index_;          // hash of the key -> candidate nodes
  HashIndex outcome_index_;  // NodePerState: (edge, node, flag) -> slot, edges above kScannedOutcomes
  Storage states_;
  HugePageVector<Arrival> arrivals_;            // per node, NodePerHistory only
  HugePageVector<std::uint32_t> outcome_slot_;  // per node, NodePerHistory only: index in its edge's successors
  HugePageVector<EdgeId> first_edge_ = {0};     // node n owns edges [first_edge_[n], first_edge_[n+1])
  HugePageVector<Action> actions_;              // per edge: the action
  HugePageVector<EdgeRecord> edges_;            // per edge
  ListPool<Successor> outcomes_;                // the edges' outcome lists
  HugePageVector<ParentList> parents_;          // per node
  ListPool<NodeId> more_parents_;               // the parent lists of nodes with several parents
  std::size_t reserved_nodes_ = 0;              // reserve() is waiting for a node's actions to size the edges
  std::uint64_t samples_ = 0;
};

// The closed-loop tree of UCT.
template <HashableState State, class Storage = StoredStates<State>>
using SearchTree = SearchGraph<State, NodePerHistory, Storage>;

// The bounds AAGS and GBOP keep for a SearchGraph, in flat arrays indexed like it: per node
// L(s), U(s) and the values at which the node last queued its parents (the drift of the
// thresholded backpropagation is measured from them); per edge Q⁻(s,a), Q⁺(s,a). A new node
// and its edges start at [V_min, V_max] (docs/ALGORITHMS.md §6: never expanded / never sampled).
// A node's four values are one 32-byte record: a recomputation reads and writes them
// together, and in a graph far larger than the cache four arrays cost four misses where one
// record costs one (and a successor's L and U, read by its parents' backups, come in one line).
struct GraphBounds {
  struct NodeRecord {
    double lower, upper;                          // L(s), U(s)
    double propagated_lower, propagated_upper;  // L, U when the node last queued its parents
  };
  HugePageVector<NodeRecord> nodes;  // in huge pages once large, as the graph's arrays
  HugePageVector<double> edge_lower, edge_upper;

  void clear() {
    nodes.clear();
    edge_lower.clear();
    edge_upper.clear();
  }

  // Room for `nodes` nodes and `edges` edges (O(1) when there is).
  void reserve(std::size_t num_nodes, std::size_t num_edges) {
    nodes.reserve(num_nodes);
    edge_lower.reserve(num_edges);
    edge_upper.reserve(num_edges);
  }

  std::size_t num_nodes() const noexcept { return nodes.size(); }
  double lower(NodeId n) const { return nodes[n].lower; }
  double upper(NodeId n) const { return nodes[n].upper; }
  void set_node(NodeId n, double lower, double upper) {
    nodes[n].lower = lower;
    nodes[n].upper = upper;
  }

  // Bounds [lower, upper] for a node just added to the graph, and [edge_lower, edge_upper]
  // for the graph's new edges up to num_edges.
  void add_node(double lower, double upper, std::size_t num_edges, double new_edge_lower, double new_edge_upper) {
    nodes.push_back({lower, upper, lower, upper});
    edge_lower.resize(num_edges, new_edge_lower);
    edge_upper.resize(num_edges, new_edge_upper);
  }
  // A new node and its edges at [v_min, v_max].
  void add_node(double v_min, double v_max, std::size_t num_edges) { add_node(v_min, v_max, num_edges, v_min, v_max); }

  // Whether L or U of `node` moved by more than tau since it last queued its parents; if so,
  // its current values become the propagated ones (the caller queues the parents).
  bool take_drift(NodeId node, double tau) {
    NodeRecord& r = nodes[node];
    if (std::abs(r.lower - r.propagated_lower) <= tau && std::abs(r.upper - r.propagated_upper) <= tau) return false;
    r.propagated_lower = r.lower;
    r.propagated_upper = r.upper;
    return true;
  }

  // Every node's current values become its propagated ones (after a full value iteration).
  void mark_propagated() {
    for (NodeRecord& r : nodes) {
      r.propagated_lower = r.lower;
      r.propagated_upper = r.upper;
    }
  }

  Interval node(NodeId n) const { return {nodes[n].lower, nodes[n].upper}; }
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
