#pragma once
// GridWorld and GridTunnel (docs/ALGORITHMS.md §8; paper Fig. 1; released `GridWorldEnv`,
// `GridTunnelEnv`). One class: the tunnel is a grid world with a trap.
//
// Actions: 0 S (0,-1), 1 W (-1,0), 2 N (0,1), 3 E (1,0), 4 stay (0,0). With probability
// slip_prob the agent stays in place instead of moving; a move that leaves the grid stays.
// The goal is terminal unless goal_terminal is false (then standing on it pays 1 per step, the
// tunnel as its caption intends: the goal worth more than the trap). Reward of arriving at p', d = ||goal - p'||, d_trap = ||trap - p'||:
//   with a trap and d_trap < trap_radius:  -step_cost + (1 - (d_trap/trap_radius)²)/2
//   else if d < goal_radius:               1 - (d/goal_radius)²
//   else:                                  -step_cost
// Defaults: grid_world 50×50, slip 0.1, start and goal drawn from the seed, no trap;
// grid_tunnel 35×11, slip 0, goal (10,5), start (25,5), trap (27,5); radii 5, step cost 0.01.

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "aags/env/env_params.hpp"
#include "aags/env/episode.hpp"
#include "aags/model.hpp"
#include "aags/rng.hpp"

namespace aags {

inline constexpr std::array<int, 5> kGridMoveDx = {0, -1, 0, 1, 0};
inline constexpr std::array<int, 5> kGridMoveDy = {-1, 0, 1, 0, 0};
inline constexpr std::array<std::string_view, 5> kGridMoveNames = {"S", "W", "N", "E", "stay"};

struct GridState {
  int x = 0;
  int y = 0;
  friend bool operator==(const GridState&, const GridState&) = default;
};

// Absent start / goal are drawn uniformly from derive_seed(seed, {1}) / {2}.
struct GridConfig {
  int width = 50;
  int height = 50;
  double slip_prob = 0.1;
  std::optional<Cell> start;
  std::optional<Cell> goal;
  std::optional<Cell> trap;
  double trap_radius = 5.0;
  double goal_radius = 5.0;
  double step_cost = 0.01;
  bool goal_terminal = true;
  int time_limit = 100;
  std::uint64_t seed = 0;

  // The keys of make_env("grid_world") and make_env("grid_tunnel") (aags/params.hpp).
  static const params::Table<GridConfig>& parameters();
  // The rules between keys: start, goal and trap inside the grid.
  static void check_cells(const GridConfig& config);
};

inline const params::Table<GridConfig>& GridConfig::parameters() {
  using namespace params;
  using C = GridConfig;
  static const Table<C> table(
      "grid_world env-config",
      {env_params::size_entry<C>("`N` or `[W, H]`, W, H in 1..1000000",
                                 [](const C& c) {
                                   if (c.width < 1) throw_invalid("size", c.width, "expected a width >= 1");
                                   if (c.height < 1) throw_invalid("size", c.height, "expected a height >= 1");
                                   if (c.width > 1'000'000 || c.height > 1'000'000) {
                                     throw_invalid("size", std::to_string(c.width) + "x" + std::to_string(c.height),
                                                   "expected width and height <= 1000000");
                                   }
                                 }),
       number("slip_prob", &C::slip_prob, closed(0, 1), "probability of staying in place instead of moving"),
       env_params::cell_entry<C>("start", &C::start, "start cell (null: drawn from the seed)"),
       env_params::cell_entry<C>("goal", &C::goal, "goal cell (null: drawn from the seed)"),
       env_params::cell_entry<C>("trap", &C::trap, "centre of the trap's reward bump (null: no trap)"),
       number("trap_radius", &C::trap_radius, above(0), "radius of the trap's bump"),
       number("goal_radius", &C::goal_radius, above(0), "radius of the goal's reward bump"),
       number("step_cost", &C::step_cost, at_least(0), "cost of every step"),
       flag("goal_terminal", &C::goal_terminal, "the goal ends the episode (false: it pays each step spent on it)"),
       number("time_limit", &C::time_limit, at_least(1), "steps of an episode"),
       number("seed", &C::seed, any(), "draws an absent start (stream 1) and goal (stream 2)")},
      &GridConfig::check_cells);
  return table;
}

// The paper's tunnel (Fig. 1): 35×11, goal (10,5), start (25,5), trap (27,5), no slip.
GridConfig grid_tunnel_config();

class GridWorld {
 public:
  using State = GridState;

  // Throws InvalidArgument (naming the JSON key of the field) for an out-of-range value.
  explicit GridWorld(const GridConfig& config);

  std::span<const Action> actions(const State&) const noexcept;
  Transition<State> step(const State& state, Action action, Rng& rng) const;
  RewardBounds reward_bounds() const noexcept { return {-config_.step_cost, 1.0}; }
  double reward(Cell next) const noexcept;

  // Environment members (aags/env/episode.hpp).
  State initial_state() const noexcept { return {start_.x, start_.y}; }
  int time_limit() const noexcept { return config_.time_limit; }
  Cell goal() const noexcept { return goal_; }
  Cell position(const State& state) const noexcept { return {state.x, state.y}; }
  bool on_reef(const State&) const noexcept { return false; }  // no reefs in a grid world
  std::optional<Cell> trap() const noexcept { return config_.trap; }
  const GridConfig& config() const noexcept { return config_; }

  // The resolved configuration (drawn start and goal included) with make_env's keys.
  nlohmann::json to_json() const;

  // The world of a trace (aags/env/describe.hpp): {"width", "height"[, "trap": [x, y]]}.
  nlohmann::json trace_header() const;

 private:
  GridConfig config_;
  Cell start_;
  Cell goal_;
};

}  // namespace aags

template <>
struct std::hash<aags::GridState> {
  std::size_t operator()(const aags::GridState& s) const noexcept {
    std::uint64_t word = (static_cast<std::uint64_t>(static_cast<std::uint32_t>(s.x)) << 32) |
                         static_cast<std::uint32_t>(s.y);
    return static_cast<std::size_t>(aags::splitmix64(word));
  }
};
