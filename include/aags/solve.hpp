#pragma once
// Exact solution of an explicit model (aags/model.hpp, ExplicitModel) from one start state:
// the truth the truth suite scores planners against (docs/ALGORITHMS.md §10,
// docs/EXPERIMENTS.md "Planning quality"). `aags solve` and Python's aags.solve call it.
//
//   1. Enumerate the states reachable from `start` (breadth first over transitions();
//      a terminal transition's successor is not expanded: its value is 0). More than
//      max_states throws InvalidArgument naming max_states.
//   2. Value iteration, V(s) = max_a Σ p (r + γ·[¬terminal]·V(s')), until the Bellman
//      residual max_s |ΔV| is below `tolerance` (the error of V is then below
//      tolerance·γ/(1-γ)).
//   3. The uniform-random policy's value by the same iteration with the mean over actions.
//
// Checks (InvalidArgument naming the state and action): probabilities in [0, 1] summing to 1
// within 1e-9, rewards inside model.reward_bounds().

#include <cstddef>
#include <vector>

#include "aags/model.hpp"

namespace aags {

struct SolveOptions {
  double gamma = 0.95;
  double tolerance = 1e-10;       // Bellman residual at which the iteration stops
  std::size_t max_states = 1'000'000;
};

struct Solution {
  double value = 0.0;              // V*(start)
  std::vector<Action> actions;     // the start's actions, in the model's order
  std::vector<double> q;           // Q*(start, a), one per entry of `actions`
  std::vector<Action> optimal;     // every action within 1e-9·(1 + |V*|) of V*(start)
  double random_value = 0.0;       // value of the uniform-random policy at the start
  std::size_t states = 0;          // states reachable from the start
  int iterations = 0;              // sweeps of the optimal-value iteration
  double residual = 0.0;           // its final Bellman residual
};

template <ExplicitModel M>
Solution solve(const M& model, const typename M::State& start, const SolveOptions& options = {});

}  // namespace aags
