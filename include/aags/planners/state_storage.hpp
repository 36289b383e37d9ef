#pragma once
// How the search graph keeps its nodes' states (search_graph.hpp, the Storage parameter).
//
// StoredStates<State> (the default, every model): a copy of each node's state.
//
// ReplayedStates<M> (compact states, a model that declares kReplayableStep): a node created by
// a sample keeps, instead of its state, the sample itself: its creating parent node, the
// action and the state of the model's generator before the step (a 32-byte xoshiro256**
// state), 41 bytes with a chain counter. Its state is rebuilt by replaying that step,
//     state(n) = model.step(state(parent(n)), action(n), rng(n)).next,
// which is exact because the model's step is a pure function of (state, action, generator
// state): GenerativeModel's contract, which such a model promises by kReplayableStep. A
// replayed step draws from a copy of the stored generator, never from the planner's, so
// storing states this way changes no draw, node, count or decision (tests/state_storage_test.cpp
// checks that planning with either storage gives the same decisions and statistics).
//
// Why a replayed sample rather than a diff of the parent's state: on sailing every step
// changes ~10% of the 1 600 wind cells (p_wind = 0.1), so a diff costs ~115 bytes entropy-
// coded (which cells turned, and which way) and an encoder and a decoder beside; the
// generator state that drew those changes is 32 bytes and the model itself is the decoder.
// A state is needed, and rebuilt at the cost of one model step per replayed level, when:
//   * a trajectory calls the model from a node it reached by empirical draws: it holds the
//     full state of one node of its path (the root's, then each model call's successor),
//     so the node is rebuilt from that held state, one step per draw since
//     (rebuild(n, held_node, held): the walk up n's chain stops at the held node);
//   * a hash hit is confirmed by comparing the candidate's rebuilt state exactly (the hash
//     is only a filter, as with stored states); the candidate is then kept whole (a state
//     met again is likely met again), and so is a node that had to be rebuilt from a whole
//     ancestor rather than from the held state (its trajectory reached it through a merged
//     node, not through its creating parent). On sailing neither happens in practice (two
//     samples give the same 1 600-cell wind field with probability ~0), so sailing's nodes
//     stay 41 bytes; a model whose states merge often keeps its merged nodes whole.
//   * whole states: the nodes inserted without a sample (roots), those kept whole as above,
//     and checkpoints: a node kMaxChain = 64 replays from its nearest whole ancestor is
//     stored whole, which bounds any rebuild to 63 steps (chains grow across decisions when
//     the graph is reused; one decision's horizon, 50 in the paper's study, stays below it).

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

#include "aags/model.hpp"
#include "aags/planners/huge_page_allocator.hpp"
#include "aags/rng.hpp"

namespace aags {

using NodeId = std::uint32_t;
inline constexpr NodeId kNoNode = std::numeric_limits<NodeId>::max();

// The sample that created a node: (parent node, action) and the model's generator before the step.
struct StateOrigin {
  NodeId parent = kNoNode;
  Action action = 0;
  Rng rng;
};

// A model whose step() is a pure function of (state, action, generator state) and that says
// so by `static constexpr bool kReplayableStep = true;` (aags/model.hpp).
template <class M>
concept ReplayableModel = GenerativeModel<M> && requires {
  requires M::kReplayableStep;
};

template <HashableState State>
class StoredStates {
 public:
  static constexpr bool kReplays = false;

  std::size_t size() const noexcept { return states_.size(); }
  void clear() { states_.clear(); }
  void reserve(std::size_t nodes) { states_.reserve(nodes); }
  std::size_t bytes() const noexcept { return states_.capacity() * sizeof(State); }

  template <class S>
  void push(S&& state, const StateOrigin* /*origin*/) {
    states_.push_back(std::forward<S>(state));
  }
  const State& get(NodeId node) const { return states_[node]; }
  // The state of `node`, given that the caller holds `held`, the state of `held_node`.
  const State& rebuild(NodeId node, NodeId /*held_node*/, const State& /*held*/) { return states_[node]; }
  bool equal(NodeId node, const State& state) const { return states_[node] == state; }
  // equal(), for an insertion (ReplayedStates keeps a compared node whole).
  bool matches(NodeId node, const State& state) { return states_[node] == state; }

 private:
  HugePageVector<State> states_;
};

template <ReplayableModel M>
class ReplayedStates {
 public:
  using State = typename M::State;
  static constexpr bool kReplays = true;
  static constexpr int kMaxChain = 64;  // replays from the nearest whole ancestor, at most kMaxChain - 1

  // The model must outlive the storage.
  explicit ReplayedStates(const M& model) : model_(&model) {}

  std::size_t size() const noexcept { return nodes_.size(); }
  void clear() {
    nodes_.clear();
    chain_.clear();
    whole_.clear();
  }
  void reserve(std::size_t nodes) {
    nodes_.reserve(nodes);
    chain_.reserve(nodes);
  }
  std::size_t bytes() const noexcept {
    return nodes_.capacity() * sizeof(Node) + chain_.capacity() + whole_.capacity() * sizeof(State);
  }
  // Nodes whose state is kept whole (roots, checkpoints, compared or merged nodes).
  std::size_t whole_states() const noexcept { return whole_.size(); }

  template <class S>
  void push(S&& state, const StateOrigin* origin) {
    if (origin != nullptr && origin->parent < nodes_.size()) {
      const int chain = chain_[origin->parent] + 1;
      if (chain < kMaxChain) {
        nodes_.push_back({origin->parent, origin->action, origin->rng});
        chain_.push_back(static_cast<std::uint8_t>(chain));
        return;
      }
    }
    nodes_.push_back({static_cast<NodeId>(whole_.size()), 0, Rng{}});
    chain_.push_back(0);
    whole_.push_back(std::forward<S>(state));
  }

  State get(NodeId node) const { return replay(node, kNoNode, nullptr, nullptr); }
  // The state of `node`, given that the caller holds `held`, the state of `held_node`: the
  // walk up node's chain stops at held_node (one step for a successor of the held node). A
  // node rebuilt from a whole ancestor instead is kept whole from now on.
  State rebuild(NodeId node, NodeId held_node, const State& held) {
    bool from_held = false;
    State state = replay(node, held_node, &held, &from_held);
    if (!from_held) keep_whole(node, state);
    return state;
  }
  bool equal(NodeId node, const State& state) const {
    return chain_[node] == 0 ? whole_[nodes_[node].parent] == state : get(node) == state;
  }
  bool matches(NodeId node, const State& state) {
    if (chain_[node] == 0) return whole_[nodes_[node].parent] == state;
    const State candidate = get(node);
    keep_whole(node, candidate);
    return candidate == state;
  }

 private:
  struct Node {
    NodeId parent;  // chain > 0: the creating parent; chain = 0: index into whole_
    Action action;  // chain > 0: the action of the creating sample
    Rng rng;        // chain > 0: the model's generator before the creating step
  };

  void keep_whole(NodeId node, const State& state) {
    if (chain_[node] == 0) return;
    nodes_[node] = {static_cast<NodeId>(whole_.size()), 0, Rng{}};
    chain_[node] = 0;
    whole_.push_back(state);
  }

  // Walks up node's chain to held_node or a whole node, then replays the steps down.
  State replay(NodeId node, NodeId held_node, const State* held, bool* from_held) const {
    NodeId path[kMaxChain];
    int length = 0;
    NodeId n = node;
    while (n != held_node && chain_[n] != 0) {
      path[length++] = n;
      n = nodes_[n].parent;
    }
    if (from_held != nullptr) *from_held = n == held_node;
    State state = n == held_node ? *held : whole_[nodes_[n].parent];
    while (length > 0) {
      const Node& step = nodes_[path[--length]];
      Rng rng = step.rng;
      state = model_->step(state, step.action, rng).next;
    }
    return state;
  }

  const M* model_;
  // In huge pages once large (huge_page_allocator.hpp).
  HugePageVector<Node> nodes_;          // per node
  HugePageVector<std::uint8_t> chain_;  // per node: replays from the nearest whole ancestor (0: whole), an upper bound
  HugePageVector<State> whole_;
};

// The storage of model M's states: replayed samples if M declares kReplayableStep, copies otherwise.
template <GenerativeModel M>
struct StateStorageOf {
  using type = StoredStates<typename M::State>;
};
template <ReplayableModel M>
struct StateStorageOf<M> {
  using type = ReplayedStates<M>;
};
template <GenerativeModel M>
using StateStorageFor = typename StateStorageOf<M>::type;

template <GenerativeModel M>
StateStorageFor<M> make_state_storage(const M& model) {
  if constexpr (ReplayableModel<M>) {
    return ReplayedStates<M>(model);
  } else {
    return {};
  }
}

}  // namespace aags
