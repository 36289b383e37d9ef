#include "aags/env/grid_world.hpp"

#include <cassert>
#include <cmath>
#include <string>

#include "aags/env/describe.hpp"
#include "aags/error.hpp"

namespace aags {
namespace {

constexpr std::array<Action, 5> kGridActions = {0, 1, 2, 3, 4};

void require_cell(std::string_view key, Cell c, int width, int height) {
  if (c.x < 0 || c.x >= width) {
    throw_invalid(std::string(key) + "[0] (x)", c.x, "expected an integer in [0, " + std::to_string(width - 1) + "]");
  }
  if (c.y < 0 || c.y >= height) {
    throw_invalid(std::string(key) + "[1] (y)", c.y, "expected an integer in [0, " + std::to_string(height - 1) + "]");
  }
}

void require_positive(std::string_view key, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) throw_invalid(key, value, "expected a finite number > 0");
}

}  // namespace

GridConfig grid_tunnel_config() {
  GridConfig config;
  config.width = 35;
  config.height = 11;
  config.slip_prob = 0.0;
  config.goal = Cell{10, 5};
  config.start = Cell{25, 5};
  config.trap = Cell{27, 5};
  return config;
}

GridWorld::GridWorld(const GridConfig& config) : config_(config) {
  if (config.width < 1) throw_invalid("size", config.width, "expected a width >= 1");
  if (config.height < 1) throw_invalid("size", config.height, "expected a height >= 1");
  if (config.width > 1'000'000 || config.height > 1'000'000) {
    throw_invalid("size", std::to_string(config.width) + "x" + std::to_string(config.height),
                  "expected width and height <= 1000000");
  }
  if (!(config.slip_prob >= 0.0 && config.slip_prob <= 1.0)) {
    throw_invalid("slip_prob", config.slip_prob, "expected a probability in [0, 1]");
  }
  if (config.start) require_cell("start", *config.start, config.width, config.height);
  if (config.goal) require_cell("goal", *config.goal, config.width, config.height);
  if (config.trap) require_cell("trap", *config.trap, config.width, config.height);
  require_positive("trap_radius", config.trap_radius);
  require_positive("goal_radius", config.goal_radius);
  if (!(config.step_cost >= 0.0) || !std::isfinite(config.step_cost)) {
    throw_invalid("step_cost", config.step_cost, "expected a finite number >= 0");
  }
  if (config.time_limit < 1) throw_invalid("time_limit", config.time_limit, "expected an integer >= 1");

  auto draw = [&](std::uint64_t stream) {
    Rng rng(derive_seed(config.seed, {stream}));
    Cell c;
    c.x = static_cast<int>(rng.integer(static_cast<std::uint64_t>(config.width)));
    c.y = static_cast<int>(rng.integer(static_cast<std::uint64_t>(config.height)));
    return c;
  };
  start_ = config.start ? *config.start : draw(1);
  goal_ = config.goal ? *config.goal : draw(2);
}

std::span<const Action> GridWorld::actions(const State&) const noexcept { return kGridActions; }

double GridWorld::reward(Cell next) const noexcept {
  if (config_.trap) {
    const double d_trap = euclidean_distance(*config_.trap, next);
    if (d_trap < config_.trap_radius) {
      const double closeness = d_trap / config_.trap_radius;
      return -config_.step_cost + (1.0 - closeness * closeness) / 2.0;
    }
  }
  const double d = euclidean_distance(goal_, next);
  if (d < config_.goal_radius) {
    const double closeness = d / config_.goal_radius;
    return 1.0 - closeness * closeness;
  }
  return -config_.step_cost;
}

Transition<GridState> GridWorld::step(const State& state, Action action, Rng& rng) const {
  assert(action >= 0 && action <= 4);
  Cell next = position(state);
  const bool slipped = config_.slip_prob > 0.0 && rng.bernoulli(config_.slip_prob);
  if (!slipped) {
    const Cell moved{state.x + kGridMoveDx[action], state.y + kGridMoveDy[action]};
    if (moved.x >= 0 && moved.x < config_.width && moved.y >= 0 && moved.y < config_.height) next = moved;
  }
  return {{next.x, next.y}, reward(next), next == goal_};
}

nlohmann::json GridWorld::to_json() const {
  nlohmann::json out = {
      {"size", {config_.width, config_.height}},
      {"slip_prob", config_.slip_prob},
      {"start", {start_.x, start_.y}},
      {"goal", {goal_.x, goal_.y}},
      {"goal_radius", config_.goal_radius},
      {"step_cost", config_.step_cost},
      {"time_limit", config_.time_limit},
      {"seed", config_.seed},
  };
  if (config_.trap) {
    out["trap"] = {config_.trap->x, config_.trap->y};
    out["trap_radius"] = config_.trap_radius;
  }
  return out;
}

nlohmann::json GridWorld::trace_header() const {
  nlohmann::json header = {{"width", config_.width}, {"height", config_.height}};
  if (config_.trap) header["trap"] = {config_.trap->x, config_.trap->y};
  return header;
}

static_assert(HasTraceHeader<GridWorld>);

}  // namespace aags
