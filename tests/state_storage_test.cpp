// Compact states (include/aags/planners/state_storage.hpp): a node kept as the sample that
// created it is rebuilt exactly; hash collisions still never merge different states; and
// planning with replayed states gives the very decisions and statistics of planning with
// stored copies (the truth here is the plain storage, run side by side on the same problems).
#include "aags/planners/state_storage.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <vector>

#include "aags/env/sailing.hpp"
#include "aags/planners/aags.hpp"
#include "aags/planners/gbop.hpp"
#include "aags/planners/search_graph.hpp"
#include "aags/planners/uct.hpp"
#include "same_decision.hpp"

namespace aags {
namespace {

// Sailing without kReplayableStep: the planners keep a copy of every state.
class PlainSailing {
 public:
  using State = SailingState;
  explicit PlainSailing(const Sailing& env) : env_(&env) {}
  std::span<const Action> actions(const State& s) const { return env_->actions(s); }
  Transition<State> step(const State& s, Action a, Rng& rng) const { return env_->step(s, a, rng); }
  RewardBounds reward_bounds() const { return env_->reward_bounds(); }

 private:
  const Sailing* env_;
};

// A sailing state hashed by its pose only: states with different winds collide, so only
// operator== (which compares the winds) tells them apart.
struct PoseHashed {
  SailingState inner;
  friend bool operator==(const PoseHashed&, const PoseHashed&) = default;
};

}  // namespace
}  // namespace aags

template <>
struct std::hash<aags::PoseHashed> {
  std::size_t operator()(const aags::PoseHashed& s) const noexcept {
    return static_cast<std::size_t>(s.inner.x() * 64 + s.inner.y()) * 8 + static_cast<std::size_t>(s.inner.heading());
  }
};

namespace aags {
namespace {

// Sailing on PoseHashed states, replayable or not.
template <bool kReplay>
class PoseHashedSailing {
 public:
  using State = PoseHashed;
  static constexpr bool kReplayableStep = kReplay;
  explicit PoseHashedSailing(const Sailing& env) : env_(&env) {}
  std::span<const Action> actions(const State& s) const { return env_->actions(s.inner); }
  Transition<State> step(const State& s, Action a, Rng& rng) const {
    Transition<SailingState> t = env_->step(s.inner, a, rng);
    return {State{t.next}, t.reward, t.terminal};
  }
  RewardBounds reward_bounds() const { return env_->reward_bounds(); }

 private:
  const Sailing* env_;
};

static_assert(ReplayableModel<Sailing>);
static_assert(!ReplayableModel<PlainSailing>);
static_assert(ReplayableModel<PoseHashedSailing<true>> && !ReplayableModel<PoseHashedSailing<false>>);
static_assert(std::is_same_v<StateStorageFor<Sailing>, ReplayedStates<Sailing>>);
static_assert(std::is_same_v<StateStorageFor<PlainSailing>, StoredStates<SailingState>>);

Sailing make_sailing(int size, double wind_change_prob, std::uint64_t seed) {
  SailingConfig c;
  c.width = c.height = size;
  c.wind_change_prob = wind_change_prob;
  c.seed = seed;
  return Sailing(c);
}

// Random walks that branch: each new node is a sample from the last node or, one time in
// 40, from a random earlier one (so that chains grow past kMaxChain), stored by replay, with
// its true state kept beside. Every node must be rebuilt exactly, from scratch and from its
// parent.
TEST(ReplayedStates, RebuildsEveryNodeOfRandomWalksExactly) {
  for (const double p : {0.1, 0.5, 0.0}) {
    const Sailing env = make_sailing(40, p, 7);
    constexpr int kNodes = 600;
    ReplayedStates<Sailing> storage(env);
    storage.reserve(kNodes);
    std::vector<SailingState> truth = {env.initial_state()};
    std::vector<NodeId> parent = {kNoNode};
    std::vector<int> replays = {0};  // replays from the nearest whole ancestor (the rule of the header)
    std::size_t expected_whole = 1;
    storage.push(truth[0], nullptr);
    Rng model_rng(11);
    Rng choice(12);
    for (int i = 1; i < kNodes; ++i) {
      const auto from = static_cast<NodeId>(choice.integer(40) == 0 ? choice.integer(truth.size()) : truth.size() - 1);
      const Action action = static_cast<Action>(choice.integer(3));
      const StateOrigin origin{from, action, model_rng};
      SailingState next = env.step(truth[from], action, model_rng).next;
      storage.push(next, &origin);
      truth.push_back(next);
      parent.push_back(from);
      replays.push_back(replays[from] + 1 == ReplayedStates<Sailing>::kMaxChain ? 0 : replays[from] + 1);
      expected_whole += replays.back() == 0 ? 1 : 0;
    }
    ASSERT_EQ(storage.size(), truth.size());
    // The root plus a checkpoint wherever a chain reaches kMaxChain replays.
    const std::size_t whole = storage.whole_states();
    EXPECT_EQ(whole, expected_whole);
    EXPECT_GE(whole, 4u);  // the walk does reach checkpoints
    for (NodeId n = 0; n < truth.size(); ++n) {
      ASSERT_EQ(storage.get(n), truth[n]) << "p_wind " << p << ", node " << n;
      EXPECT_TRUE(storage.equal(n, truth[n]));
      if (n > 0) {
        EXPECT_FALSE(storage.equal(n, truth[parent[n]]) && truth[n] != truth[parent[n]]);
        ASSERT_EQ(storage.rebuild(n, parent[n], truth[parent[n]]), truth[n]) << "node " << n;
      }
    }
    EXPECT_EQ(storage.whole_states(), whole) << "rebuilt from the held parent: nothing kept whole";
    // Rebuilt without its chain's held node (held: an unrelated node): kept whole after.
    NodeId deep = static_cast<NodeId>(truth.size() - 1);
    while (replays[deep] < 2) --deep;
    const NodeId grandparent = parent[parent[deep]];  // on deep's chain: two replays
    EXPECT_EQ(storage.rebuild(deep, grandparent, truth[grandparent]), truth[deep]);
    EXPECT_EQ(storage.whole_states(), whole);
    EXPECT_EQ(storage.rebuild(deep, kNoNode, truth[0]), truth[deep]);
    EXPECT_EQ(storage.whole_states(), whole + 1);
    EXPECT_EQ(storage.get(deep), truth[deep]);
    // A replayed sailing node costs its record only (41 bytes), not its 1.6 kB state.
    EXPECT_LE(storage.bytes(), truth.size() * 41 + 2 * storage.whole_states() * sizeof(SailingState));
  }
}

// Through the search graph: colliding hashes (pose only) with different winds stay distinct
// nodes, equal states are found again, and each node's state comes back exact.
TEST(ReplayedStates, CollidingHashesStayDistinctNodes) {
  const Sailing env = make_sailing(6, 0.05, 3);  // 36 cells: revisited poses with different winds
  using Model = PoseHashedSailing<true>;
  const Model model(env);
  SearchGraph<PoseHashed, NodePerState, ReplayedStates<Model>> graph(1'000'000, ReplayedStates<Model>(model));
  std::vector<PoseHashed> distinct;
  auto index_of = [&](const PoseHashed& s) -> std::size_t {
    for (std::size_t i = 0; i < distinct.size(); ++i) {
      if (distinct[i] == s) return i;
    }
    return distinct.size();
  };
  const PoseHashed root{env.initial_state()};
  graph.insert(root, Arrival{}, model.actions(root));
  distinct.push_back(root);
  Rng model_rng(5), choice(6);
  std::vector<PoseHashed> truth = {root};
  std::size_t collisions = 0;
  for (int i = 0; i < 400; ++i) {
    const auto from = static_cast<NodeId>(choice.integer(graph.size()));
    const Action action = static_cast<Action>(choice.integer(3));
    const StateOrigin origin{from, action, model_rng};
    const PoseHashed next = model.step(truth[from], action, model_rng).next;
    const std::size_t known = index_of(next);
    for (const PoseHashed& s : distinct) collisions += std::hash<PoseHashed>{}(s) == std::hash<PoseHashed>{}(next) && !(s == next);
    bool inserted = false;
    const NodeId id = graph.insert(next, origin, Arrival{}, model.actions(next), &inserted);
    EXPECT_EQ(inserted, known == distinct.size()) << "sample " << i;
    ASSERT_EQ(id, known) << "sample " << i;  // node ids in order of first appearance
    if (inserted) {
      distinct.push_back(next);
      truth.push_back(next);
    }
  }
  EXPECT_GT(collisions, 100u);  // the test exercises what it means to
  EXPECT_GT(graph.size(), 100u);
  ASSERT_EQ(graph.size(), distinct.size());
  for (NodeId n = 0; n < graph.size(); ++n) {
    EXPECT_EQ(graph.state(n), distinct[n]);
    EXPECT_EQ(graph.find(distinct[n]), n);
  }
}

// ---- The same decisions with either storage ----------------------------------------------

struct EpisodeRun {
  std::vector<Decision> decisions;
  std::vector<GraphSearchStatistics> statistics;
  std::vector<std::size_t> nodes;
};

// An episode of `steps` decisions from the environment's start (the environment's own steps
// drawn from a fixed seed, the same for both storages).
template <class Planner, class Model, class Config>
EpisodeRun episode(const Model& model, const typename Planner::State& start, const Config& config, int steps) {
  Planner planner(model, config);
  EpisodeRun run;
  typename Planner::State s = start;
  Rng env_rng(99);
  for (int i = 0; i < steps; ++i) {
    const Decision d = planner.plan(s);
    run.decisions.push_back(d);
    run.nodes.push_back(planner.graph().size());
    if constexpr (requires { planner.statistics(); }) run.statistics.push_back(planner.statistics());
    s = model.step(s, d.action, env_rng).next;
  }
  return run;
}

void expect_same_runs(const EpisodeRun& a, const EpisodeRun& b) {
  ASSERT_EQ(a.decisions.size(), b.decisions.size());
  for (std::size_t i = 0; i < a.decisions.size(); ++i) {
    SCOPED_TRACE("decision " + std::to_string(i));
    testing::expect_same_decision(a.decisions[i], b.decisions[i]);
    EXPECT_EQ(a.decisions[i].diagnostics.max_depth, b.decisions[i].diagnostics.max_depth);
    EXPECT_EQ(a.nodes[i], b.nodes[i]);
  }
  ASSERT_EQ(a.statistics.size(), b.statistics.size());
  for (std::size_t i = 0; i < a.statistics.size(); ++i) {
    EXPECT_EQ(a.statistics[i].recomputations, b.statistics[i].recomputations);
    EXPECT_EQ(a.statistics[i].empirical_steps, b.statistics[i].empirical_steps);
    EXPECT_EQ(a.statistics[i].propagation_cutoffs, b.statistics[i].propagation_cutoffs);
  }
}

struct Case {
  int size;
  double wind_change_prob;  // 0: winds never change, states merge often
  std::uint64_t budget;
};

const Case kCases[] = {{40, 0.1, 60}, {40, 0.1, 500}, {40, 0.1, 3000}, {12, 0.0, 800}, {8, 0.002, 1500}};

TEST(ReplayedStates, AagsDecidesAsWithStoredStates) {
  for (const Case& c : kCases) {
    for (const std::uint64_t seed : {1u, 2u, 3u}) {
      for (const bool reuse : {false, true}) {
        for (const std::string profile : {"paper", "released"}) {
          SCOPED_TRACE("size " + std::to_string(c.size) + ", p_wind " + std::to_string(c.wind_change_prob) + ", budget " +
                       std::to_string(c.budget) + ", seed " + std::to_string(seed) + ", reuse " + std::to_string(reuse) +
                       ", profile " + profile);
          const Sailing env = make_sailing(c.size, c.wind_change_prob, seed);
          AagsConfig config = AagsConfig::from_json({{"profile", profile}});
          config.budget = c.budget;
          config.seed = seed;
          config.reuse_graph = reuse;
          config.alpha = 0.25 * static_cast<double>(seed);
          const PlainSailing plain(env);
          const EpisodeRun compact = episode<AagsPlanner<Sailing>>(env, env.initial_state(), config, 4);
          const EpisodeRun stored = episode<AagsPlanner<PlainSailing>>(plain, env.initial_state(), config, 4);
          expect_same_runs(compact, stored);
        }
      }
    }
  }
}

TEST(ReplayedStates, GbopAndUctDecideAsWithStoredStates) {
  for (const Case& c : kCases) {
    if (c.budget > 1500) continue;  // GBOP re-solves every root edge per trajectory
    for (const std::uint64_t seed : {1u, 2u, 3u}) {
      SCOPED_TRACE("size " + std::to_string(c.size) + ", p_wind " + std::to_string(c.wind_change_prob) + ", budget " +
                   std::to_string(c.budget) + ", seed " + std::to_string(seed));
      const Sailing env = make_sailing(c.size, c.wind_change_prob, seed);
      const PlainSailing plain(env);
      GbopConfig gbop;
      gbop.budget = c.budget;
      gbop.seed = seed;
      gbop.reuse_graph = seed == 2;
      expect_same_runs(episode<GbopPlanner<Sailing>>(env, env.initial_state(), gbop, 3),
                       episode<GbopPlanner<PlainSailing>>(plain, env.initial_state(), gbop, 3));
      UctConfig uct;
      uct.budget = c.budget;
      uct.seed = seed;
      uct.horizon = seed == 3 ? 2 : 50;  // a shallow tree: rollouts from nodes at the depth limit
      uct.max_nodes = seed == 1 ? 20 : 1'000'000;  // a full tree: rollouts from unstored successors
      expect_same_runs(episode<UctPlanner<Sailing>>(env, env.initial_state(), uct, 3),
                       episode<UctPlanner<PlainSailing>>(plain, env.initial_state(), uct, 3));
    }
  }
}

// Colliding hashes under both storages: the replayed one compares rebuilt states, and the
// planners still see the same graph.
TEST(ReplayedStates, CollidingHashesDecideAsWithStoredStates) {
  for (const std::uint64_t seed : {4u, 5u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Sailing env = make_sailing(6, 0.05, seed);
    const PoseHashedSailing<true> replayed(env);
    const PoseHashedSailing<false> stored(env);
    const PoseHashed start{env.initial_state()};
    AagsConfig aags;
    aags.budget = 800;
    aags.seed = seed;
    aags.reuse_graph = true;
    expect_same_runs(episode<AagsPlanner<PoseHashedSailing<true>>>(replayed, start, aags, 3),
                     episode<AagsPlanner<PoseHashedSailing<false>>>(stored, start, aags, 3));
    UctConfig uct;
    uct.budget = 800;
    uct.seed = seed;
    expect_same_runs(episode<UctPlanner<PoseHashedSailing<true>>>(replayed, start, uct, 3),
                     episode<UctPlanner<PoseHashedSailing<false>>>(stored, start, uct, 3));
  }
}

}  // namespace
}  // namespace aags
