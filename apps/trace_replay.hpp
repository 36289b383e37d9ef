#pragma once
// `aags plan --from-trace FILE --step T`: the problem and planner of a recorded episode,
// started from its state T (docs/INSPECT.md "Replaying a decision").
//
// FILE is a trace written by `aags run --trace` or by `aags experiment --record-episodes`
// (DIR/episodes/trial-<i>_<label>.json): an object with "env", "states" (describe_state of
// every step, aags/env/describe.hpp) and "goal", and, from these writers, "env_config"
// (make_env's input, seed included), "planner" and "planner_config" (resolved, seed
// included). State T becomes environment config keys, so the environment's initial state
// is exactly the recorded one:
//   sailing      {"x", "y", "heading", "wind"} -> "start": [x, y, heading], "initial_wind":
//                wind (the W·H-digit string, cell y·W + x);
//   grid_world,
//   grid_tunnel  {"x", "y"}                    -> "start": [x, y];
// and the trace's goal -> "goal". A state that lacks a key is an error naming it (the trace
// does not describe the whole state).

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

namespace aags::cli {

struct TraceStart {
  std::string env;                // the trace's environment name
  nlohmann::json env_config;      // the trace's env_config ({} when absent) with its "goal"
  nlohmann::json state_config;    // state T's keys (start, and initial_wind for sailing)
  std::string planner;            // the trace's planner ("" when absent)
  nlohmann::json planner_config;  // the trace's planner_config (null when absent)
  std::uint64_t step = 0;         // T
};

// Reads FILE (`path`, named --from-trace in messages) and its state `step_text` (--step,
// 0 .. number of states - 1). Throws InvalidArgument for a missing or malformed file, a
// bad step, a trace without states or with a state that lacks a key.
TraceStart read_trace_start(const std::string& path, const std::string& step_text);

// The environment config that starts in the state of `start`: `user_config` (the
// --env-config object, may be empty) over the trace's env_config and goal, then state T's
// keys (the recorded state wins: it is what is replayed).
nlohmann::json replay_env_config(const TraceStart& start, const nlohmann::json& user_config);

}  // namespace aags::cli
