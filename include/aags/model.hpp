#pragma once
// The generative-model interface (docs/ALGORITHMS.md §1, §8). Planners see a problem only through it,
// and so do users' own simulators: any type with the members below plugs in, and a type
// without them fails to compile with the concept's name in the message.
//
//   struct MyModel {
//     using State = ...;                          // value type, ==, std::hash<State>
//     std::vector<int> actions(const State&) const;
//     aags::Transition<State> step(const State&, int action, aags::Rng&) const;
//     aags::RewardBounds reward_bounds() const;
//   };
//
// The RNG is the caller's, passed to every step: a model holds no generator, so one model
// object can serve many threads and a seed fixes a result.
//
// Optional: `aags::ValueBounds value_bounds() const;` declares the range [V_min, V_max] of
// the discounted values (returns) the planners will see, when the model knows it better
// than R/(1-γ) from its reward bounds: a one-off terminal penalty of -20 with step rewards
// in [-1, 0] makes R_min/(1-γ) = -400 at γ = 0.95, while no return falls below -20
// (-1 a step for T steps, then -20: -20(1-γ^T) - 20γ^T = -20).
// Every planner then uses the overlap of the two ranges (value_bounds.hpp); a planner
// config's "value_bounds" key overrides the model's declaration. It may also return
// std::optional<aags::ValueBounds> (nullopt: none declared).
//
// Optional: `std::size_t state_count() const;` declares how many states an episode can be in
// (the start states and every state a non-terminal transition enters; an upper bound is
// safe). AAGS's `frame_value: states` then values an outcome not seen yet by the states'
// bounds once its search has met that many of them (aags/planners/aags.hpp). It may also
// return std::optional<std::size_t> (nullopt: none declared).
//
// Optional: `static constexpr bool kReplayableStep = true;` promises that step() is a pure
// function of (state, action, the generator's state), e.g. it reads no global or mutable
// member. The planners then store a sampled node as the sample that created it (parent,
// action, generator state) and rebuild its state by replaying the step, instead of keeping
// a copy (aags/planners/state_storage.hpp): worth it for large states such as sailing's.
//
// Episodes (start state, time limit, goal, reef) and their metrics are one level up:
// aags::Environment and aags::EpisodeTracker in aags/env/episode.hpp. The paper's
// environments are in aags/env/; choosing one by name is aags::make_env in
// aags/env/factory.hpp; docs/ENVIRONMENTS.md shows how to write your own.

#include <concepts>
#include <cstddef>
#include <functional>
#include <optional>
#include <ranges>

#include "aags/rng.hpp"

namespace aags {

using Action = int;

struct RewardBounds {
  double min = 0.0;
  double max = 0.0;
};

// The range of discounted values a model declares (optional; see value_bounds() above).
struct ValueBounds {
  double min = 0.0;
  double max = 0.0;
  friend bool operator==(const ValueBounds&, const ValueBounds&) = default;
};

// The model's state_count() if it declares one (see above).
template <class M>
std::optional<std::size_t> declared_state_count(const M& model) {
  if constexpr (requires { { model.state_count() } -> std::convertible_to<std::optional<std::size_t>>; }) {
    return std::optional<std::size_t>(model.state_count());
  } else {
    return std::nullopt;
  }
}

template <class State>
struct Transition {
  State next;
  double reward = 0.0;
  bool terminal = false;
};

template <class S>
concept HashableState = std::copyable<S> && std::equality_comparable<S> && requires(const S& s) {
  { std::hash<S>{}(s) } -> std::convertible_to<std::size_t>;
};

template <class M>
concept GenerativeModel = requires(const M& model, const typename M::State& state, Action action, Rng& rng) {
  requires HashableState<typename M::State>;
  { model.actions(state) } -> std::ranges::forward_range;
  { model.step(state, action, rng) } -> std::same_as<Transition<typename M::State>>;
  { model.reward_bounds() } -> std::same_as<RewardBounds>;
};

}  // namespace aags

namespace aags {

// ---- Explicit models: the exact transition distribution (docs/ALGORITHMS.md §10) --------
// A model that can also list every outcome of a step, with its probability, can be solved
// exactly (aags::solve in aags/solve.hpp: value iteration over the states reachable from a
// start) and scored against its optimum (the truth suite, docs/EXPERIMENTS.md). The
// textbook environments (aags/env/finite_mdp.hpp) are such models; a user's model opts in by
// providing
//   std::vector<aags::Outcome<State>> transitions(const State&, int action) const;
// whose probabilities sum to 1 and whose entries match what step() samples.
template <class State>
struct Outcome {
  double probability = 0.0;
  State next;
  double reward = 0.0;
  bool terminal = false;
};

template <class M>
concept ExplicitModel = GenerativeModel<M> && requires(const M& model, const typename M::State& state, Action action) {
  { model.transitions(state, action) } -> std::convertible_to<std::vector<Outcome<typename M::State>>>;
};

}  // namespace aags
