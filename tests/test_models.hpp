#pragma once
// Small hand-written MDPs implementing aags::GenerativeModel, shared by the planner tests.
//
//   TabularModel        explicit table: per (state, action) a list of outcomes
//                       (probability, next state, reward, terminal); sampled by inversion.
//   make_chain          deterministic chain with a unique optimal first action
//   make_attitude       root with a known deterministic action and an ambiguous one
//   make_stochastic     three-state stochastic MDP with cycles and a self-loop
//   GridModel           deterministic cyclic grid with moves S, W, N, E and stay; the state
//                       is a struct with its own std::hash
//   HashCollider<M>     wraps M's states in a type whose hash is a constant: every state
//                       collides, so a graph that merged states by hash would be wrong
//   CountingModel<M>    wraps M and counts calls of step() (an independent budget check)
//   CountingRing        n-state stochastic ring whose actions() returns a std::vector and
//                       counts its calls (and those of step())
//   WindyCorridor       1-D corridor: right moves on, but the wind pushes back 20% of the
//                       time; −1 per step, +10 on reaching the terminal goal (docs/PLANNERS.md,
//                       "When AAGS or GBOP misbehave on your model")
//   FreshTree           every sample reaches a state never seen before (a tree; no parent is
//                       ever shared), reward 0.25 or 0.75 by action
//
// Exact optimal values of the true MDP (expected-value value iteration) are provided for
// reference; they are NOT the planners' bounds (those are in value_iteration_oracle.hpp).

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "aags/model.hpp"
#include "aags/rng.hpp"

namespace aags::testing {

struct TabularOutcome {
  double probability = 1.0;
  int next = 0;
  double reward = 0.0;
  bool terminal = false;
};

class TabularModel {
 public:
  using State = int;
  // table[s][a] = outcomes of action a in state s; their probabilities sum to 1.
  TabularModel(std::vector<std::vector<std::vector<TabularOutcome>>> table, RewardBounds bounds)
      : table_(std::move(table)), bounds_(bounds) {}

  std::vector<Action> actions(const State& s) const {
    std::vector<Action> result(table_.at(static_cast<std::size_t>(s)).size());
    for (std::size_t a = 0; a < result.size(); ++a) result[a] = static_cast<Action>(a);
    return result;
  }

  Transition<State> step(const State& s, Action a, Rng& rng) const {
    const auto& outcomes = table_.at(static_cast<std::size_t>(s)).at(static_cast<std::size_t>(a));
    const double u = rng.uniform();
    double cumulative = 0.0;
    for (const TabularOutcome& o : outcomes) {
      cumulative += o.probability;
      if (u < cumulative) return {o.next, o.reward, o.terminal};
    }
    const TabularOutcome& last = outcomes.back();
    return {last.next, last.reward, last.terminal};
  }

  RewardBounds reward_bounds() const { return bounds_; }

  std::size_t num_states() const { return table_.size(); }
  const std::vector<TabularOutcome>& outcomes(int s, Action a) const {
    return table_.at(static_cast<std::size_t>(s)).at(static_cast<std::size_t>(a));
  }

  // Q*(s, a) of the true MDP with discount γ (infinite horizon, value iteration to 1e-12).
  std::vector<std::vector<double>> optimal_q(double gamma) const {
    std::vector<double> v(table_.size(), 0.0);
    std::vector<std::vector<double>> q(table_.size());
    for (int iteration = 0; iteration < 100000; ++iteration) {
      double change = 0.0;
      for (std::size_t s = 0; s < table_.size(); ++s) {
        q[s].assign(table_[s].size(), 0.0);
        double best = table_[s].empty() ? 0.0 : -INFINITY;
        for (std::size_t a = 0; a < table_[s].size(); ++a) {
          for (const TabularOutcome& o : table_[s][a]) {
            q[s][a] += o.probability * (o.reward + (o.terminal ? 0.0 : gamma * v[static_cast<std::size_t>(o.next)]));
          }
          best = std::max(best, q[s][a]);
        }
        change = std::max(change, std::abs(best - v[s]));
        v[s] = best;
      }
      if (change < 1e-12) break;
    }
    return q;
  }

 private:
  std::vector<std::vector<std::vector<TabularOutcome>>> table_;
  RewardBounds bounds_;
};

// Deterministic chain 0 → 1 → … → length (length >= 2), rewards in [0, 1]:
//   action 0 "quit":    reward quit_reward, terminal;
//   action 1 "advance": to s + 1 with reward 0, except the last step (into `length`),
//                       which pays 1 and is terminal.
// Q*(0, advance) = γ^(length-1), Q*(0, quit) = quit_reward: with quit_reward < γ^(length-1)
// advancing is the unique optimal first action, although quitting pays more immediately.
inline TabularModel make_chain(int length, double quit_reward) {
  assert(length >= 2);
  std::vector<std::vector<std::vector<TabularOutcome>>> table(static_cast<std::size_t>(length) + 1);
  for (int s = 0; s < length; ++s) {
    auto& row = table[static_cast<std::size_t>(s)];
    row.push_back({{1.0, s, quit_reward, true}});
    const bool last = s + 1 == length;
    row.push_back({{1.0, s + 1, last ? 1.0 : 0.0, last}});
  }
  table[static_cast<std::size_t>(length)].push_back({{1.0, length, 0.0, true}});  // never reached
  return TabularModel(std::move(table), {0.0, 1.0});
}

// Two actions from the root 0, each ending the episode:
//   action 0 "known":     reward known_reward to state 1 (deterministic);
//   action 1 "ambiguous": reward high to state 2 with probability p_high, else reward low
//                         to state 3.
// Reward bounds [0, 1].
inline TabularModel make_attitude(double known_reward, double high, double low, double p_high) {
  std::vector<std::vector<std::vector<TabularOutcome>>> table(4);
  table[0].push_back({{1.0, 1, known_reward, true}});
  table[0].push_back({{p_high, 2, high, true}, {1.0 - p_high, 3, low, true}});
  for (int s = 1; s <= 3; ++s) table[static_cast<std::size_t>(s)].push_back({{1.0, s, 0.0, true}});
  return TabularModel(std::move(table), {0.0, 1.0});
}

// Three states, two actions, no terminal: a cyclic stochastic MDP, rewards in [0, 1].
//   state 0: a0 → 0 (r 0.2) w.p. 0.5, 1 (r 0.0) w.p. 0.5;   a1 → 1 (r 0.1) w.p. 0.8, 2 (r 0.6) w.p. 0.2
//   state 1: a0 → 0 (r 0.5) w.p. 0.3, 2 (r 0.9) w.p. 0.7;   a1 → 1 (r 0.3)
//   state 2: a0 → 0 (r 1.0) w.p. 0.6, 2 (r 0.0) w.p. 0.4;   a1 → 1 (r 0.4) w.p. 0.5, 2 (r 0.7) w.p. 0.5
inline TabularModel make_stochastic() {
  std::vector<std::vector<std::vector<TabularOutcome>>> table(3);
  table[0] = {{{0.5, 0, 0.2, false}, {0.5, 1, 0.0, false}}, {{0.8, 1, 0.1, false}, {0.2, 2, 0.6, false}}};
  table[1] = {{{0.3, 0, 0.5, false}, {0.7, 2, 0.9, false}}, {{1.0, 1, 0.3, false}}};
  table[2] = {{{0.6, 0, 1.0, false}, {0.4, 2, 0.0, false}}, {{0.5, 1, 0.4, false}, {0.5, 2, 0.7, false}}};
  return TabularModel(std::move(table), {0.0, 1.0});
}

// A TabularModel that declares how many states an episode can be in (aags/model.hpp,
// state_count): AAGS's frame_value = states engages once its search has met that many.
class CountedModel : public TabularModel {
 public:
  CountedModel(TabularModel model, std::size_t count) : TabularModel(std::move(model)), count_(count) {}
  std::size_t state_count() const { return count_; }

 private:
  std::size_t count_;
};

// A deterministic width × height grid. Actions 0 S(0,-1), 1 W(-1,0), 2 N(0,1), 3 E(1,0),
// 4 stay; a move off the grid stays. Reward 1 for a step that ends on the goal, else 0.
// Nothing is terminal: every trajectory runs to the horizon, through cycles and self-loops.
struct GridState {
  int x = 0;
  int y = 0;
  friend bool operator==(const GridState&, const GridState&) = default;
};

}  // namespace aags::testing

template <>
struct std::hash<aags::testing::GridState> {
  std::size_t operator()(const aags::testing::GridState& s) const noexcept {
    return std::hash<long long>{}((static_cast<long long>(s.x) << 32) ^ static_cast<unsigned>(s.y));
  }
};

namespace aags::testing {

class GridModel {
 public:
  using State = GridState;
  GridModel(int width, int height, GridState goal) : width_(width), height_(height), goal_(goal) {}

  std::vector<Action> actions(const State&) const { return {0, 1, 2, 3, 4}; }
  Transition<State> step(const State& s, Action a, Rng&) const {
    static constexpr int dx[5] = {0, -1, 0, 1, 0};
    static constexpr int dy[5] = {-1, 0, 1, 0, 0};
    State next{s.x + dx[a], s.y + dy[a]};
    if (next.x < 0 || next.x >= width_ || next.y < 0 || next.y >= height_) next = s;
    return {next, next == goal_ ? 1.0 : 0.0, false};
  }
  RewardBounds reward_bounds() const { return {0.0, 1.0}; }

  int width() const { return width_; }
  int height() const { return height_; }
  GridState goal() const { return goal_; }

 private:
  int width_;
  int height_;
  GridState goal_;
};

// States whose hash is a constant: only == tells them apart.
template <class Inner>
struct CollidingState {
  Inner inner;
  friend bool operator==(const CollidingState&, const CollidingState&) = default;
};

}  // namespace aags::testing

template <class Inner>
struct std::hash<aags::testing::CollidingState<Inner>> {
  std::size_t operator()(const aags::testing::CollidingState<Inner>&) const noexcept { return 42; }
};

namespace aags::testing {

template <GenerativeModel M>
class HashCollider {
 public:
  using State = CollidingState<typename M::State>;
  explicit HashCollider(M model) : model_(std::move(model)) {}

  auto actions(const State& s) const { return model_.actions(s.inner); }
  Transition<State> step(const State& s, Action a, Rng& rng) const {
    Transition<typename M::State> t = model_.step(s.inner, a, rng);
    return {State{std::move(t.next)}, t.reward, t.terminal};
  }
  RewardBounds reward_bounds() const { return model_.reward_bounds(); }

 private:
  M model_;
};

// Counts the calls of step(): an independent check of the planners' sample accounting.
template <GenerativeModel M>
class CountingModel {
 public:
  using State = typename M::State;
  explicit CountingModel(M model) : model_(std::move(model)), calls_(std::make_shared<std::uint64_t>(0)) {}

  auto actions(const State& s) const { return model_.actions(s); }
  Transition<State> step(const State& s, Action a, Rng& rng) const {
    ++*calls_;
    return model_.step(s, a, rng);
  }
  RewardBounds reward_bounds() const { return model_.reward_bounds(); }

  std::uint64_t calls() const { return *calls_; }
  void reset_calls() const { *calls_ = 0; }

 private:
  M model_;
  std::shared_ptr<std::uint64_t> calls_;  // shared so that copies of the model count together
};

// A ring of n states: action a ∈ {0, 1} moves 1 + a + coin cells (a fair coin), reward
// 0.5, never terminal (python/bench_overhead.py's model). actions() returns a std::vector,
// as model.hpp documents, and counts its calls, as step() does: a planner that asked the
// model for the actions of a state it already stores would show up in action_calls().
class CountingRing {
 public:
  using State = int;
  explicit CountingRing(int n) : n_(n), calls_(std::make_shared<Calls>()) {}

  std::vector<Action> actions(const State&) const {
    ++calls_->actions;
    return {0, 1};
  }
  Transition<State> step(const State& s, Action a, Rng& rng) const {
    ++calls_->steps;
    return {(s + 1 + a + (rng.uniform() < 0.5 ? 1 : 0)) % n_, 0.5, false};
  }
  RewardBounds reward_bounds() const { return {0.0, 1.0}; }

  std::uint64_t action_calls() const { return calls_->actions; }
  std::uint64_t step_calls() const { return calls_->steps; }
  void reset_calls() const { *calls_ = {}; }

 private:
  struct Calls {
    std::uint64_t actions = 0;
    std::uint64_t steps = 0;
  };
  int n_;
  std::shared_ptr<Calls> calls_;
};

// Cells 0..cells-1, start 0, goal cells-1 (terminal). Action 0 "left": one cell left (a
// wall at 0: stay). Action 1 "right": one cell right with probability 1 - push, else pushed
// back one cell (at 0: stay). Every step pays −1, the step onto the goal +10 instead; reward
// bounds [lowest, 10], lowest = −1 (tight) unless given. The optimal policy is "right"
// everywhere.
class WindyCorridor {
 public:
  using State = int;
  explicit WindyCorridor(int cells = 20, double push = 0.2, double lowest = -1.0)
      : cells_(cells), push_(push), lowest_(lowest) {}

  std::vector<Action> actions(const State& s) const {
    if (s == goal()) return {};
    return {0, 1};
  }
  Transition<State> step(const State& s, Action a, Rng& rng) const {
    const bool forward = a == 1 && !(rng.uniform() < push_);
    const int next = forward ? s + 1 : std::max(0, s - 1);
    return {next, next == goal() ? 10.0 : -1.0, next == goal()};
  }
  RewardBounds reward_bounds() const { return {lowest_, 10.0}; }
  int goal() const { return cells_ - 1; }

 private:
  int cells_;
  double push_;
  double lowest_;
};

// States are integers; every step goes to a fresh random state (1 .. 2^62), so the search
// graph is a tree whose only parent links are the creating ones. Two actions, reward
// 0.25 + 0.5·a, never terminal, reward bounds [0, 1].
class FreshTree {
 public:
  using State = std::uint64_t;
  std::vector<Action> actions(const State&) const { return {0, 1}; }
  Transition<State> step(const State&, Action a, Rng& rng) const {
    return {1 + rng.integer(std::uint64_t{1} << 62), 0.25 + 0.5 * static_cast<double>(a), false};
  }
  RewardBounds reward_bounds() const { return {0.0, 1.0}; }
};

static_assert(GenerativeModel<TabularModel>);
static_assert(GenerativeModel<WindyCorridor>);
static_assert(GenerativeModel<FreshTree>);
static_assert(GenerativeModel<GridModel>);
static_assert(GenerativeModel<HashCollider<TabularModel>>);
static_assert(GenerativeModel<CountingModel<GridModel>>);
static_assert(GenerativeModel<CountingRing>);

}  // namespace aags::testing
