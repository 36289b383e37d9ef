#pragma once
// The randomness contract of every planner (AAGS, GBOP, UCT): decision number d (0, 1, ...
// counted per planner object) reseeds two generators,
//   choice  from derive_seed(seed, {d, 0}): the planner's own draws (tie breaks, empirical
//           draws from known pairs, untried-action choices, rollout actions);
//   model   from derive_seed(seed, {d, 1}): passed to the model's step(), nothing else.
// So a seed fixes every decision and statistic, a decision does not depend on how many
// draws the decisions before it made, and the model's stream is the same whatever the
// planner's own draws.
//
// Replaying decision d of an episode in a fresh planner (`aags plan --from-trace`):
// set_next_decision(d) before plan(), from the state the episode was in; without
// reuse_graph the search depends on nothing else, so the decision is the recorded one.

#include <cstdint>

#include "aags/rng.hpp"

namespace aags {

class DecisionRngs {
 public:
  explicit DecisionRngs(std::uint64_t seed) noexcept : seed_(seed) {}

  // Reseeds both generators for the next decision and returns its number d.
  std::uint64_t next_decision() noexcept {
    const std::uint64_t d = decisions_++;
    choice.reseed(derive_seed(seed_, {d, 0}));
    model.reseed(derive_seed(seed_, {d, 1}));
    return d;
  }
  std::uint64_t decisions() const noexcept { return decisions_; }
  // The next decision is number d.
  void set_next_decision(std::uint64_t d) noexcept { decisions_ = d; }

  Rng choice;
  Rng model;

 private:
  std::uint64_t seed_;
  std::uint64_t decisions_ = 0;
};

}  // namespace aags
