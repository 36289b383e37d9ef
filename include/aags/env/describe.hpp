#pragma once
// How an environment describes itself in episode records and traces (the experiment
// runner's trials.jsonl and episodes/, read by scripts/plot_results.py). The Environment
// concept (aags/env/episode.hpp) requires none of this: each member below is optional, is
// used when present (checked by its concept, so a member with the wrong signature is a
// compile error in the environment's own static_assert, not silently ignored) and has a
// default made of the Environment members alone.
//
//   nlohmann::json pose_json(const State&) const;   // a JSON array, in the form of the
//                                                   // environment's config key "start"
//                                                   // (default [x, y] of position())
//   nlohmann::json state_json(const State&) const;  // a JSON object, one state of a trace
//                                                   // (default {"x", "y"} of position())
//   nlohmann::json trace_header() const;            // a JSON object, the world of a trace
//                                                   // (e.g. "width", "height"; default {})
//
// A model without positions (an EpisodicModel that is not an Environment) has no default:
// null unless it has the member.
//
// Sailing: pose [x, y, heading], states {"x", "y", "heading", "wind"}, header {"width",
// "height"}; GridWorld: the defaults for poses and states, header {"width", "height"[,
// "trap"]}.

#include <nlohmann/json.hpp>

#include "aags/env/episode.hpp"

namespace aags {

template <class E>
concept HasPoseJson = requires(const E& env, const typename E::State& state) {
  { env.pose_json(state) } -> std::convertible_to<nlohmann::json>;
};

template <class E>
concept HasStateJson = requires(const E& env, const typename E::State& state) {
  { env.state_json(state) } -> std::convertible_to<nlohmann::json>;
};

template <class E>
concept HasTraceHeader = requires(const E& env) {
  { env.trace_header() } -> std::convertible_to<nlohmann::json>;
};

template <EpisodicModel E>
nlohmann::json describe_pose(const E& env, const typename E::State& state) {
  if constexpr (HasPoseJson<E>) {
    return env.pose_json(state);
  } else if constexpr (!Environment<E>) {
    return nullptr;
  } else {
    const Cell p = env.position(state);
    return {p.x, p.y};
  }
}

template <EpisodicModel E>
nlohmann::json describe_state(const E& env, const typename E::State& state) {
  if constexpr (HasStateJson<E>) {
    return env.state_json(state);
  } else if constexpr (!Environment<E>) {
    return nullptr;
  } else {
    const Cell p = env.position(state);
    return {{"x", p.x}, {"y", p.y}};
  }
}

template <EpisodicModel E>
nlohmann::json describe_world(const E& env) {
  if constexpr (HasTraceHeader<E>) {
    return env.trace_header();
  } else {
    return nlohmann::json::object();
  }
}

}  // namespace aags
