#include "aags/env/grid_world.hpp"

#include <cassert>
#include <cmath>
#include <string>

#include "aags/env/describe.hpp"
#include "aags/error.hpp"

namespace aags {
namespace {

constexpr std::array<Action, 5> kGridActions = {0, 1, 2, 3, 4};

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

void GridConfig::check_cells(const GridConfig& config) {
  if (config.start) env_params::require_cell("start", *config.start, config.width, config.height);
  if (config.goal) env_params::require_cell("goal", *config.goal, config.width, config.height);
  if (config.trap) env_params::require_cell("trap", *config.trap, config.width, config.height);
}

GridWorld::GridWorld(const GridConfig& config) : config_(config) {
  GridConfig::parameters().validate(config);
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
  return {{next.x, next.y}, reward(next), config_.goal_terminal && next == goal_};
}

nlohmann::json GridWorld::to_json() const {
  GridConfig resolved = config_;
  resolved.start = start_;
  resolved.goal = goal_;
  nlohmann::json out = GridConfig::parameters().to_json(resolved);
  if (!config_.trap) {  // the records of trap-less grids have never carried the trap keys
    out.erase("trap");
    out.erase("trap_radius");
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
