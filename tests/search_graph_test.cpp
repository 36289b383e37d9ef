// Tests of the shared search graph (include/aags/planners/search_graph.hpp).
#include "aags/planners/search_graph.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <vector>

#include "test_models.hpp"

namespace aags {
namespace {

using testing::CollidingState;
using testing::GridState;

TEST(SearchGraph, InsertFindAndActions) {
  SearchGraph<GridState> g;
  bool inserted = false;
  const NodeId a = g.insert(GridState{1, 2}, std::vector<int>{0, 1, 2}, &inserted);
  EXPECT_TRUE(inserted);
  const NodeId b = g.insert(GridState{2, 1}, std::vector<int>{4}, &inserted);
  EXPECT_TRUE(inserted);
  EXPECT_NE(a, b);
  EXPECT_EQ(g.insert(GridState{1, 2}, std::vector<int>{7, 7, 7, 7}, &inserted), a);  // existing: actions unchanged
  EXPECT_FALSE(inserted);
  EXPECT_EQ(g.size(), 2u);
  EXPECT_EQ(g.find(GridState{2, 1}), b);
  EXPECT_EQ(g.find(GridState{0, 0}), kNoNode);
  ASSERT_EQ(g.num_actions(a), 3u);
  EXPECT_EQ(g.actions(a)[2], 2);
  ASSERT_EQ(g.num_actions(b), 1u);
  EXPECT_EQ(g.actions(b)[0], 4);
  EXPECT_EQ(g.num_edges(), 4u);
  EXPECT_EQ(g.edge_id(b, 0), 3u);
  EXPECT_EQ(g.state(b), (GridState{2, 1}));
}

TEST(SearchGraph, CollidingHashesAreDistinctNodes) {
  using S = CollidingState<int>;
  EXPECT_EQ(std::hash<S>{}(S{1}), std::hash<S>{}(S{2}));
  SearchGraph<S> g;
  std::vector<NodeId> ids;
  for (int i = 0; i < 50; ++i) ids.push_back(g.insert(S{i}, std::vector<int>{0}));
  EXPECT_EQ(g.size(), 50u);
  for (int i = 0; i < 50; ++i) {
    EXPECT_EQ(g.find(S{i}), ids[static_cast<std::size_t>(i)]);
    EXPECT_EQ(g.state(ids[static_cast<std::size_t>(i)]).inner, i);
  }
  EXPECT_EQ(g.find(S{50}), kNoNode);
}

TEST(SearchGraph, RecordCountsMeansTerminalFlagsAndParents) {
  SearchGraph<int> g;
  const NodeId s = g.insert(0, std::vector<int>{0, 1});
  const NodeId t = g.insert(1, std::vector<int>{0});
  const NodeId u = g.insert(2, std::vector<int>{0});
  EXPECT_EQ(g.record(s, 0, t, 1.0, false), 0u);
  EXPECT_EQ(g.record(s, 0, t, 3.0, false), 0u);
  EXPECT_EQ(g.record(s, 0, u, -1.0, false), 1u);
  EXPECT_EQ(g.record(s, 0, t, 2.0, true), 2u);  // same node, terminal: a different outcome
  EXPECT_EQ(g.record(s, 1, s, 0.5, false), 0u);  // self-loop
  EXPECT_EQ(g.record(t, 0, s, 0.0, false), 0u);  // cycle s -> t -> s
  const Edge& e = g.edge(s, 0);
  EXPECT_EQ(e.count, 4u);
  ASSERT_EQ(e.successors.size(), 3u);
  EXPECT_EQ(e.successors[0].count, 2u);
  EXPECT_DOUBLE_EQ(e.successors[0].mean_reward, 2.0);
  EXPECT_FALSE(e.successors[0].terminal);
  EXPECT_EQ(e.successors[1].node, u);
  EXPECT_TRUE(e.successors[2].terminal);
  EXPECT_EQ(g.edge(s, 1).count, 1u);
  // Distinct parents, each once.
  ASSERT_EQ(g.parents(t).size(), 1u);
  EXPECT_EQ(g.parents(t)[0], s);
  ASSERT_EQ(g.parents(s).size(), 2u);  // itself (self-loop) and t
  EXPECT_EQ(g.parents(s)[0], s);
  EXPECT_EQ(g.parents(s)[1], t);
  EXPECT_EQ(g.parents(u).size(), 1u);
  EXPECT_GT(g.bookkeeping_bytes(), 3 * sizeof(int));
}

TEST(SearchGraph, AnEdgeWithManyOutcomesFindsEachOutcomeAgain) {
  // Beyond 16 outcomes an edge's outcomes are hashed (record()): 300 successors, each with
  // a terminal twin, recorded in two rounds of a fixed shuffled order; every sample must land
  // on its own outcome (slot of first observation, count, mean) whichever path finds it.
  SearchGraph<int> g;
  const NodeId root = g.insert(-1, std::vector<int>{0, 1});
  std::vector<NodeId> children;
  for (int i = 0; i < 300; ++i) children.push_back(g.insert(i, std::vector<int>{0}));
  std::vector<std::pair<std::size_t, bool>> order;
  for (std::size_t i = 0; i < children.size(); ++i) order.push_back({(i * 7919) % children.size(), i % 3 == 0});
  std::vector<std::size_t> slot_of(2 * children.size(), 0);
  for (std::size_t k = 0; k < order.size(); ++k) {
    const auto [i, terminal] = order[k];
    slot_of[2 * i + terminal] = g.record(root, 0, children[i], 1.0, terminal);
    EXPECT_EQ(slot_of[2 * i + terminal], k);  // a new outcome, appended
  }
  for (const auto& [i, terminal] : order) {
    EXPECT_EQ(g.record(root, 0, children[i], 3.0, terminal), slot_of[2 * i + terminal]);
  }
  // The twins never sampled are new outcomes still, and so is the other action's edge.
  EXPECT_EQ(g.record(root, 0, children[order[0].first], 5.0, !order[0].second), order.size());
  EXPECT_EQ(g.record(root, 1, children[0], 5.0, false), 0u);
  const Edge& e = g.edge(root, 0);
  ASSERT_EQ(e.successors.size(), order.size() + 1);
  for (std::size_t k = 0; k < order.size(); ++k) {
    EXPECT_EQ(e.successors[k].node, children[order[k].first]);
    EXPECT_EQ(e.successors[k].terminal, order[k].second);
    EXPECT_EQ(e.successors[k].count, 2u);
    EXPECT_DOUBLE_EQ(e.successors[k].mean_reward, 2.0);
  }
  EXPECT_EQ(e.count, 2 * order.size() + 1);
}

TEST(SearchGraph, InterleavedRecordsMatchANaiveModel) {
  // Outcome lists and parent lists live in shared pools whose blocks move as the lists grow;
  // a fixed pseudo-random stream of samples over 60 nodes (3 actions each, successors drawn
  // from 12 "hub" nodes and the node itself, terminal flags mixed in) must leave every edge,
  // outcome and parent list as a naive per-edge / per-node vector model has them, with and
  // without reserve().
  for (const bool reserve : {false, true}) {
    SearchGraph<int> g;
    if (reserve) g.reserve(10);  // fewer than will be inserted: the arrays grow past it
    constexpr int kNodes = 60;
    for (int i = 0; i < kNodes; ++i) ASSERT_EQ(g.insert(i, std::vector<int>{0, 1, 2}), static_cast<NodeId>(i));
    struct Outcome {
      NodeId node;
      bool terminal;
      std::uint64_t count;
      double reward_sum;
    };
    std::vector<std::vector<Outcome>> edges(3 * kNodes);
    std::vector<std::vector<NodeId>> parents(kNodes);
    std::uint64_t x = 12345;
    for (int k = 0; k < 20'000; ++k) {
      x = x * 6364136223846793005ULL + 1442695040888963407ULL;  // a fixed LCG stream
      const auto from = static_cast<NodeId>((x >> 33) % kNodes);
      const auto action = static_cast<std::size_t>((x >> 20) % 3);
      const auto pick = static_cast<NodeId>((x >> 40) % 13);
      const NodeId to = pick == 12 ? from : pick;
      const bool terminal = ((x >> 50) % 5) == 0;
      const double reward = static_cast<double>((x >> 55) % 4);
      auto& outcomes = edges[3 * from + action];
      std::size_t slot = 0;
      while (slot < outcomes.size() && !(outcomes[slot].node == to && outcomes[slot].terminal == terminal)) ++slot;
      if (slot == outcomes.size()) {
        outcomes.push_back({to, terminal, 0, 0.0});
        if (std::find(parents[to].begin(), parents[to].end(), from) == parents[to].end()) parents[to].push_back(from);
      }
      ++outcomes[slot].count;
      outcomes[slot].reward_sum += reward;
      ASSERT_EQ(g.record(from, action, to, reward, terminal), slot) << "sample " << k;
    }
    for (NodeId n = 0; n < kNodes; ++n) {
      const std::span<const NodeId> p = g.parents(n);
      EXPECT_EQ(std::vector<NodeId>(p.begin(), p.end()), parents[n]) << "node " << n;
      for (std::size_t a = 0; a < 3; ++a) {
        const auto& expected = edges[3 * n + a];
        const Edge e = g.edge(n, a);
        std::uint64_t total = 0;
        ASSERT_EQ(e.successors.size(), expected.size());
        for (std::size_t i = 0; i < expected.size(); ++i) {
          EXPECT_EQ(e.successors[i].node, expected[i].node);
          EXPECT_EQ(e.successors[i].terminal, expected[i].terminal);
          EXPECT_EQ(e.successors.at(i).count, expected[i].count);
          EXPECT_NEAR(e.successors[i].mean_reward, expected[i].reward_sum / static_cast<double>(expected[i].count), 1e-12);
          total += expected[i].count;
        }
        EXPECT_EQ(e.count, total);
        EXPECT_THROW((void)e.successors.at(expected.size()), std::out_of_range);
      }
    }
    EXPECT_EQ(g.samples(), 20'000u);
  }
}

TEST(ListPool, AppendsMoveFullListsAndReuseTheBlocksTheyLeft) {
  ListPool<int> pool;
  const int one[] = {7};
  const std::uint32_t a = pool.create(one);  // a block of 1 at slot 0
  EXPECT_EQ(a, 0u);
  const std::uint32_t b = pool.create(one);  // slot 1
  EXPECT_EQ(b, 1u);
  const std::uint32_t a2 = pool.push_back(a, 1, 8);  // full: moved to a block of 2 (slots 2, 3)
  EXPECT_EQ(a2, 2u);
  const std::span<const int> list = pool.list(a2, 2);
  EXPECT_EQ(std::vector<int>(list.begin(), list.end()), (std::vector<int>{7, 8}));
  EXPECT_EQ(pool.create(one), 0u);  // the block a left
  const std::uint32_t a3 = pool.push_back(a2, 2, 9);  // full again: a block of 4 (slots 4-7)
  EXPECT_EQ(a3, 4u);
  EXPECT_EQ(pool.push_back(a3, 3, 10), a3);  // room in the block: stays
  const std::span<const int> four = pool.list(a3, 4);
  EXPECT_EQ(std::vector<int>(four.begin(), four.end()), (std::vector<int>{7, 8, 9, 10}));
  const int two[] = {1, 2};
  EXPECT_EQ(pool.create(two), 2u);  // the block of 2 a left
  pool.clear();
  EXPECT_EQ(pool.create(two), 0u);
}

TEST(SearchGraph, MaxNodesCapsInsertion) {
  SearchGraph<int> g(2);
  EXPECT_NE(g.insert(10, std::vector<int>{0}), kNoNode);
  EXPECT_FALSE(g.full());
  EXPECT_NE(g.insert(11, std::vector<int>{0}), kNoNode);
  EXPECT_TRUE(g.full());
  EXPECT_EQ(g.insert(12, std::vector<int>{0}), kNoNode);
  EXPECT_EQ(g.insert(10, std::vector<int>{0}), 0u);  // existing states are still found
  g.clear();
  EXPECT_EQ(g.size(), 0u);
  EXPECT_EQ(g.num_edges(), 0u);
  EXPECT_EQ(g.find(10), kNoNode);
  EXPECT_EQ(g.insert(12, std::vector<int>{0, 1}), 0u);
  EXPECT_EQ(g.num_actions(0), 2u);
}

TEST(SearchGraph, AsksForTheActionsOfNewNodesOnly) {
  // insert() takes a callable for the actions and calls it only when it creates the node.
  SearchGraph<int> g(2);
  int calls = 0;
  auto actions = [&calls] {
    ++calls;
    return std::vector<int>{0, 1};
  };
  bool inserted = false;
  EXPECT_EQ(g.insert(10, actions, &inserted), 0u);
  EXPECT_TRUE(inserted);
  EXPECT_EQ(g.insert(10, actions, &inserted), 0u);
  EXPECT_FALSE(inserted);
  EXPECT_EQ(g.insert(11, actions), 1u);
  EXPECT_EQ(g.insert(12, actions), kNoNode);  // full: refused without asking
  EXPECT_EQ(calls, 2);
  EXPECT_EQ(g.num_actions(1), 2u);
}

TEST(SearchGraph, GraphIdentityIgnoresHowAStateWasReached) {
  SearchGraph<int> g;
  const NodeId s = g.insert(5, Arrival{3, false}, std::vector<int>{0});
  EXPECT_EQ(g.insert(5, Arrival{4, true}, std::vector<int>{0, 1}), s);
  EXPECT_EQ(g.insert(5, std::vector<int>{0}), s);
  EXPECT_EQ(g.find(5, Arrival{7, false}), s);
  EXPECT_EQ(g.size(), 1u);
}

TEST(SearchTree, EqualStatesThroughDifferentHistoriesStayDistinct) {
  SearchTree<int> t;
  const NodeId root = t.insert(0, Arrival{}, std::vector<int>{0, 1});
  const EdgeId e0 = t.edge_id(root, 0), e1 = t.edge_id(root, 1);
  const NodeId a = t.insert(5, Arrival{e0, false}, std::vector<int>{0});
  const NodeId b = t.insert(5, Arrival{e1, false}, std::vector<int>{0});
  const NodeId c = t.insert(5, Arrival{e0, true}, std::span<const Action>{});  // same edge and state, terminal
  EXPECT_NE(a, b);
  EXPECT_NE(a, c);
  EXPECT_NE(b, c);
  EXPECT_EQ(t.size(), 4u);
  EXPECT_EQ(t.find(5, Arrival{e0, false}), a);
  EXPECT_EQ(t.find(5, Arrival{e1, false}), b);
  EXPECT_EQ(t.find(5, Arrival{e0, true}), c);
  EXPECT_EQ(t.find(5, Arrival{e1, true}), kNoNode);
  EXPECT_EQ(t.find(5), kNoNode);  // not a root
  EXPECT_EQ(t.find(0), root);
  EXPECT_EQ(t.arrival(b), (Arrival{e1, false}));
  EXPECT_EQ(t.num_actions(c), 0u);
}

TEST(SearchTree, TheSameEdgeAndStateIsFoundAgain) {
  SearchTree<GridState> t;
  const NodeId root = t.insert(GridState{0, 0}, Arrival{}, std::vector<int>{0, 1});
  const EdgeId e = t.edge_id(root, 1);
  int calls = 0;
  auto actions = [&calls] {
    ++calls;
    return std::vector<int>{4, 2};
  };
  bool inserted = false;
  const NodeId child = t.insert(GridState{1, 0}, Arrival{e, false}, actions, &inserted);
  EXPECT_TRUE(inserted);
  EXPECT_EQ(t.insert(GridState{1, 0}, Arrival{e, false}, actions, &inserted), child);
  EXPECT_FALSE(inserted);
  EXPECT_EQ(calls, 1);
  ASSERT_EQ(t.num_actions(child), 2u);
  EXPECT_EQ(t.actions(child)[0], 4);
  // Samples of the edge land on the child's outcome, found by its stored slot.
  EXPECT_EQ(t.record(root, 1, child, 1.0, false), 0u);
  EXPECT_EQ(t.record(root, 1, child, 3.0, false), 0u);
  const NodeId other = t.insert(GridState{2, 0}, Arrival{e, false}, actions);
  EXPECT_EQ(t.record(root, 1, other, 0.0, false), 1u);
  EXPECT_EQ(t.record(root, 1, child, 2.0, false), 0u);
  const Edge& edge = t.edge(root, 1);
  EXPECT_EQ(edge.count, 4u);
  ASSERT_EQ(edge.successors.size(), 2u);
  EXPECT_EQ(edge.successors[0].count, 3u);
  EXPECT_DOUBLE_EQ(edge.successors[0].mean_reward, 2.0);
  EXPECT_EQ(edge.successors[1].node, other);
  EXPECT_EQ(t.samples(), 4u);
  ASSERT_EQ(t.parents(child).size(), 1u);
  EXPECT_EQ(t.parents(child)[0], root);
}

TEST(SearchTree, CollidingHashesUnderOneEdgeStayDistinct) {
  using S = CollidingState<int>;
  SearchTree<S> t;
  const NodeId root = t.insert(S{0}, Arrival{}, std::vector<int>{0});
  const EdgeId e = t.edge_id(root, 0);
  std::vector<NodeId> ids;
  for (int i = 0; i < 30; ++i) ids.push_back(t.insert(S{i}, Arrival{e, false}, std::vector<int>{0}));
  EXPECT_EQ(t.size(), 31u);  // S{0} under the edge is not the root: another history
  for (int i = 0; i < 30; ++i) {
    EXPECT_EQ(t.find(S{i}, Arrival{e, false}), ids[static_cast<std::size_t>(i)]);
    EXPECT_EQ(t.state(ids[static_cast<std::size_t>(i)]).inner, i);
  }
  EXPECT_NE(ids[0], root);
  EXPECT_EQ(t.find(S{30}, Arrival{e, false}), kNoNode);
}

TEST(PropagationQueue, FifoWithoutDuplicatesAndAPopCap) {
  PropagationQueue q;
  q.reset(5, 100);
  q.push(3);
  q.push(1);
  q.push(3);  // already queued
  EXPECT_EQ(q.pop(), 3u);
  q.push(3);  // may be queued again once popped
  EXPECT_EQ(q.pop(), 1u);
  EXPECT_EQ(q.pop(), 3u);
  EXPECT_EQ(q.pop(), kNoNode);
  EXPECT_FALSE(q.cutoff());
  q.reset(2, 3);
  for (int i = 0; i < 10; ++i) {
    q.push(0);
    q.push(1);
    q.pop();
  }
  EXPECT_EQ(q.pops(), 3u);
  EXPECT_TRUE(q.cutoff());
}

TEST(GraphBounds, NewNodesStartAtTheValueRangeAndDriftIsMeasuredFromTheLastPropagation) {
  GraphBounds b;
  b.add_node(-2.0, 5.0, 3);  // a node with 3 edges
  b.add_node(-2.0, 5.0, 4);  // one more edge
  ASSERT_EQ(b.num_nodes(), 2u);
  ASSERT_EQ(b.edge_lower.size(), 4u);
  for (EdgeId e = 0; e < 4; ++e) {
    EXPECT_EQ(b.edge(e).lower, -2.0);
    EXPECT_EQ(b.edge(e).upper, 5.0);
  }
  EXPECT_EQ(b.node(1).lower, -2.0);
  EXPECT_EQ(b.node(1).upper, 5.0);
  EXPECT_FALSE(b.take_drift(0, 0.1));  // nothing moved
  b.set_node(0, -2.0, 4.95);
  EXPECT_FALSE(b.take_drift(0, 0.1));  // 0.05 <= τ: not propagated, and not forgotten:
  b.set_node(0, -2.0, 4.85);
  EXPECT_TRUE(b.take_drift(0, 0.1));   // the drift since the last propagation is 0.15
  EXPECT_EQ(b.nodes[0].propagated_upper, 4.85);
  EXPECT_FALSE(b.take_drift(0, 0.1));
  b.set_node(1, -1.0, 5.0);
  b.mark_propagated();
  EXPECT_FALSE(b.take_drift(1, 0.0));
  b.clear();
  EXPECT_TRUE(b.nodes.empty() && b.edge_lower.empty() && b.edge_upper.empty());
}

TEST(ArgmaxRandomTie, PicksTheMaximumAndSplitsTiesUniformly) {
  Rng rng(123);
  const std::vector<double> distinct = {0.1, 0.7, 0.3};
  for (int i = 0; i < 20; ++i) EXPECT_EQ(argmax_random_tie(distinct, rng), 1u);
  // Three tied maxima at 0, 2, 3: each should get 1/3 of 30000 draws. The count of one index
  // is Binomial(30000, 1/3), sd ≈ 81.6; 5 sd = 408.
  const std::vector<double> tied = {1.0, 0.0, 1.0, 1.0};
  std::vector<int> counts(4, 0);
  for (int i = 0; i < 30000; ++i) ++counts[argmax_random_tie(tied, rng)];
  EXPECT_EQ(counts[1], 0);
  for (int i : {0, 2, 3}) EXPECT_NEAR(counts[static_cast<std::size_t>(i)], 10000, 408);
}

}  // namespace
}  // namespace aags
