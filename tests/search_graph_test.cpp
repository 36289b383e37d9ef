// Tests of the shared search graph (include/aags/planners/search_graph.hpp).
#include "aags/planners/search_graph.hpp"

#include <gtest/gtest.h>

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
  ASSERT_EQ(b.node_lower.size(), 2u);
  ASSERT_EQ(b.edge_lower.size(), 4u);
  for (EdgeId e = 0; e < 4; ++e) {
    EXPECT_EQ(b.edge(e).lower, -2.0);
    EXPECT_EQ(b.edge(e).upper, 5.0);
  }
  EXPECT_EQ(b.node(1).lower, -2.0);
  EXPECT_EQ(b.node(1).upper, 5.0);
  EXPECT_FALSE(b.take_drift(0, 0.1));  // nothing moved
  b.node_upper[0] = 4.95;
  EXPECT_FALSE(b.take_drift(0, 0.1));  // 0.05 <= τ: not propagated, and not forgotten:
  b.node_upper[0] = 4.85;
  EXPECT_TRUE(b.take_drift(0, 0.1));   // the drift since the last propagation is 0.15
  EXPECT_EQ(b.propagated_upper[0], 4.85);
  EXPECT_FALSE(b.take_drift(0, 0.1));
  b.node_lower[1] = -1.0;
  b.mark_propagated();
  EXPECT_FALSE(b.take_drift(1, 0.0));
  b.clear();
  EXPECT_TRUE(b.node_lower.empty() && b.edge_upper.empty() && b.propagated_lower.empty());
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
