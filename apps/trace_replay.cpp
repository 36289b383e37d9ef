// `aags plan --from-trace` (trace_replay.hpp).
#include "trace_replay.hpp"

#include <charconv>
#include <system_error>

#include "aags/error.hpp"
#include "aags/experiment/files.hpp"

namespace aags::cli {
namespace {

constexpr std::string_view kWriters =
    "expected a trace written by `aags run --trace` or `aags experiment --record-episodes`";

[[noreturn]] void bad_trace(const std::string& path, const std::string& why) {
  throw_invalid("--from-trace", path, why + " (" + std::string(kWriters) + ")");
}

// State T's keys of the environment config (the table of trace_replay.hpp).
nlohmann::json state_keys(const std::string& path, const std::string& env, const nlohmann::json& state,
                          std::uint64_t step) {
  const bool sailing = env == "sailing";
  if (!sailing && env != "grid_world" && env != "grid_tunnel") {
    bad_trace(path, "its env \"" + env + "\" is not one whose state can be rebuilt (sailing, grid_world, grid_tunnel)");
  }
  const std::string where = "states[" + std::to_string(step) + "]";
  if (!state.is_object()) bad_trace(path, where + " is not a JSON object");
  for (const char* key : {"x", "y", "heading", "wind"}) {
    if (!sailing && std::string_view(key) == "heading") break;
    if (!state.contains(key)) {
      bad_trace(path, where + " has no \"" + key + "\": the trace does not describe the whole " + env + " state " +
                          (sailing ? "{x, y, heading, wind}" : "{x, y}"));
    }
  }
  if (!sailing) return {{"start", {state.at("x"), state.at("y")}}};
  return {{"start", {state.at("x"), state.at("y"), state.at("heading")}}, {"initial_wind", state.at("wind")}};
}

}  // namespace

TraceStart read_trace_start(const std::string& path, const std::string& step_text) {
  const std::string text = experiment::read_text_file("--from-trace", path);
  const nlohmann::json trace = experiment::parse_json_text("--from-trace", "file " + path, text);
  if (!trace.is_object()) bad_trace(path, "not a JSON object");
  if (!trace.contains("env") || !trace.at("env").is_string()) bad_trace(path, "it names no \"env\"");
  if (!trace.contains("states") || !trace.at("states").is_array() || trace.at("states").empty()) {
    bad_trace(path, "it holds no \"states\"");
  }
  const nlohmann::json& states = trace.at("states");
  const std::string allowed = "expected a whole number in 0.." + std::to_string(states.size() - 1) +
                              " (the trace holds states 0.." + std::to_string(states.size() - 1) + ")";
  std::uint64_t step = 0;
  const char* end = step_text.data() + step_text.size();
  const auto [ptr, error] = std::from_chars(step_text.data(), end, step);
  if (step_text.empty() || error != std::errc() || ptr != end || step >= states.size()) {
    throw_invalid("--step", step_text.empty() ? std::string("(missing)") : step_text, allowed);
  }

  TraceStart start;
  start.env = trace.at("env").get<std::string>();
  start.step = step;
  start.env_config = trace.value("env_config", nlohmann::json::object());
  if (!start.env_config.is_object()) bad_trace(path, "its \"env_config\" is not a JSON object");
  start.state_config = state_keys(path, start.env, states.at(step), step);
  if (trace.contains("goal")) start.env_config["goal"] = trace.at("goal");
  if (trace.contains("planner") && trace.at("planner").is_string()) start.planner = trace.at("planner").get<std::string>();
  if (trace.contains("planner_config")) start.planner_config = trace.at("planner_config");
  return start;
}

nlohmann::json replay_env_config(const TraceStart& start, const nlohmann::json& user_config) {
  nlohmann::json config = start.env_config;
  for (const auto& [key, value] : user_config.items()) config[key] = value;
  for (const auto& [key, value] : start.state_config.items()) config[key] = value;
  return config;
}

}  // namespace aags::cli
