#pragma once
// Environments and their episode metrics (docs/ALGORITHMS.md §8).
//
// An Environment is a GenerativeModel (aags/model.hpp) that also knows where an episode
// starts, how long it lasts, where the goal is and what counts as a reef. The episode
// metrics of the study are computed here, from those members, and nowhere else:
//   total_reward        undiscounted sum of the rewards of the steps taken;
//   reef_steps          number of steps whose successor state s' is on a reef;
//   initial_distance    Euclidean distance start -> goal ([R] docs/ALGORITHMS.md R8: both coordinates,
//                       not only y as in the released analysis);
//   final_distance      distance of the last state;
//   min_distance        minimum distance over every state of the episode, start included;
//   first_step_at_goal  smallest t with s_t at the goal (0 if the start is the goal), or none.
// A model with a start and a time limit but no positions (an EpisodicModel that is not an
// Environment, e.g. a user's Python model in a study) has the first two and `terminal`
// only: reef steps and distances have no meaning for it (EpisodeMetrics::positional).

#include <cmath>
#include <concepts>
#include <cstdint>
#include <functional>
#include <optional>

#include <nlohmann/json.hpp>

#include "aags/model.hpp"

namespace aags {

// A cell of a grid environment; x grows east, y grows north (docs/ALGORITHMS.md §8 direction vectors).
struct Cell {
  int x = 0;
  int y = 0;
  friend bool operator==(const Cell&, const Cell&) = default;
};

inline double euclidean_distance(Cell a, Cell b) noexcept { return std::hypot(a.x - b.x, a.y - b.y); }

// What an episode needs: where it starts and how long it lasts at most.
template <class E>
concept EpisodicModel = GenerativeModel<E> && requires(const E& env) {
  { env.initial_state() } -> std::convertible_to<typename E::State>;
  { env.time_limit() } -> std::convertible_to<int>;
};

template <class E>
concept Environment = EpisodicModel<E> && requires(const E& env, const typename E::State& state) {
  { env.goal() } -> std::convertible_to<Cell>;
  { env.position(state) } -> std::convertible_to<Cell>;
  { env.on_reef(state) } -> std::convertible_to<bool>;
};

struct EpisodeMetrics {
  double total_reward = 0.0;
  int steps = 0;
  int reef_steps = 0;
  double initial_distance = 0.0;
  double final_distance = 0.0;
  double min_distance = 0.0;
  std::optional<int> first_step_at_goal;
  bool terminal = false;  // the episode ended in a terminal state (not by the time limit)
  bool positional = true;  // the model has positions: the reef and distance fields apply
};

// {"total_reward", "steps", "reef_steps", "initial_distance", "final_distance",
//  "min_distance", "first_step_at_goal" (null when never), "terminal"}; without positions
// {"total_reward", "steps", "terminal"}.
nlohmann::json to_json(const EpisodeMetrics& metrics);

// Accumulates the metrics of one episode: construct with the start state, record every
// transition in order.
template <EpisodicModel E>
class EpisodeTracker {
 public:
  using State = typename E::State;

  EpisodeTracker(const E& env, const State& start) : env_(&env) {
    metrics_.positional = Environment<E>;
    if constexpr (Environment<E>) {
      const double d = distance(start);
      metrics_.initial_distance = metrics_.final_distance = metrics_.min_distance = d;
      if (env.position(start) == env.goal()) metrics_.first_step_at_goal = 0;
    }
  }

  void record(const Transition<State>& transition) {
    ++metrics_.steps;
    metrics_.total_reward += transition.reward;
    metrics_.terminal = transition.terminal;
    if constexpr (Environment<E>) record_position(transition);
  }

  const EpisodeMetrics& metrics() const noexcept { return metrics_; }

 private:
  void record_position(const Transition<State>& transition) {
    if (env_->on_reef(transition.next)) ++metrics_.reef_steps;
    const double d = distance(transition.next);
    metrics_.final_distance = d;
    if (d < metrics_.min_distance) metrics_.min_distance = d;
    if (!metrics_.first_step_at_goal && env_->position(transition.next) == env_->goal()) {
      metrics_.first_step_at_goal = metrics_.steps;
    }
  }

  double distance(const State& state) const { return euclidean_distance(env_->position(state), env_->goal()); }

  const E* env_;
  EpisodeMetrics metrics_;
};

}  // namespace aags
