#pragma once
// What every planner returns from one decision: the chosen action and the statistics of
// the search that produced it (POMDPs.jl's action_info: the user gets both).

#include <cstdint>
#include <string>
#include <string_view>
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

// What ended a search (the first condition met; search_clock.hpp for the time and interrupt
// checks): the budget was spent; max_seconds passed; max_idle_trajectories trajectories in a
// row made no model call (AAGS); a new state would exceed max_nodes (AAGS, GBOP; UCT goes
// on without storing it); the interrupt request (Ctrl-C, aags/interrupt.hpp); the root has
// no actions, so nothing was searched.
enum class StopReason : std::uint8_t { budget, max_seconds, idle, node_limit, interrupted, terminal_root };

constexpr std::string_view to_string(StopReason reason) noexcept {
  switch (reason) {
    case StopReason::budget: return "budget";
    case StopReason::max_seconds: return "max_seconds";
    case StopReason::idle: return "idle";
    case StopReason::node_limit: return "node_limit";
    case StopReason::interrupted: return "interrupted";
    case StopReason::terminal_root: return "terminal_root";
  }
  return "budget";
}

struct Decision {
  Action action = 0;
  std::uint64_t samples = 0;       // generative-model calls spent (never above the budget)
  std::uint64_t nodes = 0;         // nodes in the graph / tree at the end of the search
  std::uint64_t trajectories = 0;  // trajectories sampled from the root
  double seconds = 0.0;            // wall time of the decision
  bool node_limit_reached = false; // the search stopped at max_nodes
  StopReason stop_reason = StopReason::budget;  // what ended the search
  std::vector<ActionStatistics> actions;  // one per root action, in the model's order
};

}  // namespace aags
