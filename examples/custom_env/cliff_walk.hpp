#pragma once
// A user's own environment, written against aags's interface only (docs/ENVIRONMENTS.md,
// "Writing your own environment"): a corridor of `length` cells, start at cell 1, goal at
// the far end, a cliff at cell 0. Actions -1 (left) and +1 (right); with probability `slip`
// the walker moves the other way. Reward -1 per step, -10 on the cliff (not
// terminal), +10 on reaching the goal (terminal).
//
// Everything aags needs is here: a value-type State with == and std::hash, actions(),
// step() with the caller's Rng, reward_bounds() (aags::GenerativeModel, which is all a
// planner needs), plus initial_state(), time_limit(), goal(), position() and on_reef() for
// episodes and their metrics (aags::Environment).

#include <algorithm>
#include <array>
#include <cstddef>
#include <functional>

#include "aags/env/episode.hpp"
#include "aags/model.hpp"
#include "aags/rng.hpp"

namespace example {

struct CliffWalk {
  struct State {
    int x = 1;
    friend bool operator==(const State&, const State&) = default;
  };

  int length = 12;
  double slip = 0.2;

  std::array<aags::Action, 2> actions(const State&) const { return {-1, +1}; }

  aags::Transition<State> step(const State& s, aags::Action a, aags::Rng& rng) const {
    const int move = rng.bernoulli(slip) ? -a : a;  // every random draw comes from the caller's rng
    const int x = std::clamp(s.x + move, 0, length - 1);
    if (x == length - 1) return {{x}, 10.0, true};
    return {{x}, x == 0 ? -10.0 : -1.0, false};
  }

  aags::RewardBounds reward_bounds() const { return {-10.0, 10.0}; }

  // For episodes and their metrics.
  State initial_state() const { return {1}; }
  int time_limit() const { return 50; }
  aags::Cell goal() const { return {length - 1, 0}; }
  aags::Cell position(const State& s) const { return {s.x, 0}; }
  bool on_reef(const State& s) const { return s.x == 0; }
};

}  // namespace example

template <>
struct std::hash<example::CliffWalk::State> {
  std::size_t operator()(const example::CliffWalk::State& s) const noexcept { return std::hash<int>{}(s.x); }
};

// Checked at compile time: a missing member fails here, naming the concept.
static_assert(aags::GenerativeModel<example::CliffWalk>);
static_assert(aags::Environment<example::CliffWalk>);
