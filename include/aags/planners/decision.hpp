#pragma once
// What every planner returns from one decision: the chosen action and the statistics of
// the search that produced it (POMDPs.jl's action_info: the user gets both).

#include <cstdint>
#include <string>
#include <vector>

#include "aags/model.hpp"

namespace aags {

struct ActionStatistics {
  Action action = 0;
  double lower = 0.0;   // Q⁻(s0, a); for UCT, its mean estimate
  double upper = 0.0;   // Q⁺(s0, a); for UCT, its mean estimate
  double value = 0.0;   // the quantity the recommendation maximises (H for AAGS, Q⁻ for GBOP, mean for UCT)
  std::uint64_t count = 0;  // samples of (s0, a)
};

struct Decision {
  Action action = 0;
  std::uint64_t samples = 0;       // generative-model calls spent (never above the budget)
  std::uint64_t nodes = 0;         // nodes in the graph / tree at the end of the search
  std::uint64_t trajectories = 0;  // trajectories sampled from the root
  double seconds = 0.0;            // wall time of the decision
  bool node_limit_reached = false; // the search stopped at max_nodes
  std::vector<ActionStatistics> actions;  // one per root action, in the model's order
};

}  // namespace aags
