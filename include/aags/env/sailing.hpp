#pragma once
// The sailing environment of the paper's main study (docs/ALGORITHMS.md §8; paper §V "Sailing", after
// Leurent & Maillard 2020; released code `SailingEnv`, 2023-02).
//
// State: pose (x, y, h) and a wind direction w(c) in 0..7 for every cell c.
// Direction vectors: 0:(0,-1) 1:(-1,-1) 2:(-1,0) 3:(-1,1) 4:(0,1) 5:(1,1) 6:(1,0) 7:(1,-1).
// One step from (x, y, h) with action a:
//   h' = (h + a) mod 8                 broken rudder a in {0, 1, 2}, symmetric a in {-1, 0, 1}
//                                      (heading_wrap "released": h + a > 7 gives 0, h + a < 0
//                                       gives 7, as the released SailingEnv._update_heading)
//   p' = p + vec(h'), or p' = p when p + vec(h') leaves the grid (the heading still turns)
//   r  = reward(w_old(p), h', p')      (below; w_old(p) = wind at the departure cell before
//                                       the wind update)
//   wind update: every cell independently, with probability p_wind, turns by +1 or -1
//   (equal odds) mod 8.
// Reward, d = ||goal - p'||, first matching case:
//   1. reef (x' = 0, x' = W-1, y' = 0 or y' = H-1):   reef_reward (R_min = -400), not terminal
//   2. d = 0:                                          goal_reward (R_max = 1100)
//   3. -step_cost - wind_penalty·||vec(w_old(p)) - vec(h')|| - ||(goal - p')·√2/d - vec(h')||
//      - shoal_penalty  if x' < shoal_width or x' > W - shoal_width
//                          or y' < shoal_width or y' > H - shoal_width
//      + near_goal_bonus·(1 - (d/goal_radius)²)   if 0 < d <= goal_radius
//   (defaults: step_cost 0.01, wind_penalty 1, shoal_penalty 0.1, shoal_width 10,
//   near_goal_bonus R_max - 100 = 1000, goal_radius 5.)
// The released code as it runs has wind_penalty 0: SailingEnv.reward guards the wind term
// with `a != []`, which for a NumPy integer action (every action its AOGS takes or returns
// comes from Generator.choice) is an empty array, hence false; heading_wrap "released" and
// wind_penalty 0 replay its dynamics and rewards exactly (docs/REPRODUCTION.md).
// [R] The goal is not terminal unless goal_terminal is set; the heading wraps mod 8 (the
// released code wrapped 7+2 to 0); episodes last time_limit = 100 steps (the episode
// runner's business: the step itself never ends an episode by time).
//
// Speed: the wind update is the hot loop of the whole study. The number K of cells that
// change is Binomial(W·H, p_wind) and, given K, which cells change is a uniform K-subset;
// so a step draws K from a precomputed table and the subset by Floyd's algorithm (K draws,
// no pass over the 1600 unchanged cells). The state packs the wind as 3 bits per cell, 21
// cells per 64-bit word, in a fixed array (no heap): copying and hashing are a few hundred
// bytes.

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "aags/env/env_params.hpp"
#include "aags/env/episode.hpp"
#include "aags/model.hpp"
#include "aags/rng.hpp"

namespace aags {

// Direction vectors of headings and winds, docs/ALGORITHMS.md §8 (not normalised: diagonals have
// length √2).
inline constexpr std::array<int, 8> kDirectionDx = {0, -1, -1, -1, 0, 1, 1, 1};
inline constexpr std::array<int, 8> kDirectionDy = {-1, -1, 0, 1, 1, 1, 0, -1};

struct Pose {
  int x = 0;
  int y = 0;
  int heading = 0;
  friend bool operator==(const Pose&, const Pose&) = default;
};

class SailingState {
 public:
  static constexpr int kMaxCells = 4096;  // e.g. 64 x 64; W·H above this is rejected
  static constexpr int kCellsPerWord = 21;
  static constexpr int kWords = (kMaxCells + kCellsPerWord - 1) / kCellsPerWord;

  SailingState() = default;
  // A state of a grid with `cells` cells, every wind 0.
  SailingState(Pose pose, int cells) noexcept
      : x_(static_cast<std::int16_t>(pose.x)),
        y_(static_cast<std::int16_t>(pose.y)),
        heading_(static_cast<std::uint8_t>(pose.heading)),
        words_used_(static_cast<std::uint16_t>((cells + kCellsPerWord - 1) / kCellsPerWord)) {}

  int x() const noexcept { return x_; }
  int y() const noexcept { return y_; }
  int heading() const noexcept { return heading_; }
  Pose pose() const noexcept { return {x_, y_, heading_}; }
  void set_pose(Pose pose) noexcept {
    x_ = static_cast<std::int16_t>(pose.x);
    y_ = static_cast<std::int16_t>(pose.y);
    heading_ = static_cast<std::uint8_t>(pose.heading);
  }

  // Wind direction 0..7 of cell index c = y·W + x.
  int wind(int cell) const noexcept {
    return static_cast<int>((wind_[word_of(cell)] >> shift_of(cell)) & 7U);
  }
  void set_wind(int cell, int direction) noexcept {
    const int shift = shift_of(cell);
    std::uint64_t& word = wind_[word_of(cell)];
    word = (word & ~(std::uint64_t{7} << shift)) | (static_cast<std::uint64_t>(direction & 7) << shift);
  }
  // w(c) <- (w(c) + delta) mod 8.
  void turn_wind(int cell, int delta) noexcept {
    const int shift = shift_of(cell);
    std::uint64_t& word = wind_[word_of(cell)];
    const std::uint64_t old_value = (word >> shift) & 7U;
    const std::uint64_t new_value = (old_value + static_cast<std::uint64_t>(delta)) & 7U;
    word ^= (old_value ^ new_value) << shift;
  }

  // Exact equality: pose and every wind cell.
  friend bool operator==(const SailingState& a, const SailingState& b) noexcept;
  // 64-bit multiply-rotate mixing over the pose word and the used wind words, four
  // independent lanes, then a final avalanche.
  std::size_t hash() const noexcept;

 private:
  static constexpr int word_of(int cell) noexcept { return cell / kCellsPerWord; }
  static constexpr int shift_of(int cell) noexcept { return (cell % kCellsPerWord) * 3; }

  std::int16_t x_ = 0;
  std::int16_t y_ = 0;
  std::uint8_t heading_ = 0;
  std::uint16_t words_used_ = 0;
  std::array<std::uint64_t, kWords> wind_{};  // words at and beyond words_used_ stay 0
};

enum class Rudder { broken, symmetric };
enum class HeadingWrap { mod8, released };

struct SailingRewards {
  double reef_reward = -400.0;
  double goal_reward = 1100.0;
  double step_cost = 0.01;
  double wind_penalty = 1.0;  // weight of ||vec(w_old(p)) - vec(h')||
  double shoal_penalty = 0.1;
  int shoal_width = 10;
  double goal_radius = 5.0;
  double near_goal_bonus = 1000.0;  // docs/ALGORITHMS.md §8: R_max - 100
};

// Everything that defines one sailing problem. Absent start / goal / initial_wind are drawn
// from `seed` at construction (start from derive_seed(seed, {1}), goal from {2}, the wind
// field from {3}), so one seed fixes the whole problem and giving, say, the start does not
// change the goal drawn for the same seed.
struct SailingConfig {
  int width = 40;
  int height = 40;
  double wind_change_prob = 0.1;
  std::optional<int> initial_wind;  // none: every cell uniform over 0..7; else this for every cell
  // A whole wind field, when "initial_wind" is H rows of W directions or a string of W·H
  // digits: w(c) for cell c = y·W + x, the order of a trace's "wind" (overrides
  // initial_wind; empty: none). initial_wind_row_length is the rows' length W for the rows
  // form, 0 for the string form (to_json writes the form it read).
  std::vector<std::uint8_t> initial_wind_field;
  int initial_wind_row_length = 0;
  Rudder rudder = Rudder::broken;
  HeadingWrap heading_wrap = HeadingWrap::mod8;
  bool goal_terminal = false;
  int time_limit = 100;
  std::optional<Pose> start;  // none: x, y, heading uniform
  std::optional<Cell> goal;   // none: uniform over the grid
  SailingRewards rewards;
  std::uint64_t seed = 0;

  // The keys of make_env("sailing") (aags/params.hpp).
  static const params::Table<SailingConfig>& parameters();
  // The rules between keys: start and goal inside the grid, a wind field of W×H cells.
  static void check_cells(const SailingConfig& config);
};

namespace detail {
// "initial_wind": "random" (none), one direction 0..7 for every cell, H rows of W
// directions (initial_wind[y][x]) or a string of W·H digits 0..7 (cell y·W + x, a trace's "wind").
params::Entry<SailingConfig> initial_wind_entry();
// "start": [x, y, heading] (null: drawn).
params::Entry<SailingConfig> sailing_start_entry();
}  // namespace detail

inline const params::Table<SailingConfig>& SailingConfig::parameters() {
  using namespace params;
  using C = SailingConfig;
  using R = SailingRewards;
  static const Table<C> table(
      "sailing env-config",
      {env_params::size_entry<C>("`N` or `[W, H]`, W, H ≥ 2, W·H ≤ 4096",
                                 [](const C& c) {
                                   if (c.width < 2) throw_invalid("size", c.width, "expected a width >= 2");
                                   if (c.height < 2) throw_invalid("size", c.height, "expected a height >= 2");
                                   if (static_cast<long long>(c.width) * c.height > SailingState::kMaxCells) {
                                     throw_invalid("size", std::to_string(c.width) + "x" + std::to_string(c.height),
                                                   "expected width * height <= " + std::to_string(SailingState::kMaxCells));
                                   }
                                 }),
       number("wind_change_prob", &C::wind_change_prob, closed(0, 1), "probability p_wind that a cell's wind turns per step"),
       detail::initial_wind_entry(),
       named("rudder", &C::rudder, {{"broken", Rudder::broken}, {"symmetric", Rudder::symmetric}},
             "actions 0, 1, 2 (broken) or -1, 0, 1 (symmetric)"),
       named("heading_wrap", &C::heading_wrap, {{"mod8", HeadingWrap::mod8}, {"released", HeadingWrap::released}},
             "new heading h + a: mod8 = (h + a) mod 8; released = 0 above 7, 7 below 0 (the released code's)"),
       flag("goal_terminal", &C::goal_terminal, "[R] the goal ends the episode"),
       number("time_limit", &C::time_limit, at_least(1), "steps of an episode"),
       detail::sailing_start_entry(),
       env_params::cell_entry<C>("goal", &C::goal, "goal cell (null: drawn from the seed)"),
       number("reef_reward", member(&C::rewards, &R::reef_reward), any(), "reward on a reef cell (R_min)"),
       number("goal_reward", member(&C::rewards, &R::goal_reward), any(), "reward at the goal (R_max)"),
       number("step_cost", member(&C::rewards, &R::step_cost), at_least(0), "cost of every other step"),
       number("wind_penalty", member(&C::rewards, &R::wind_penalty), at_least(0),
              "weight of the wind term (0 = the released code as it runs, which skips it)"),
       number("shoal_penalty", member(&C::rewards, &R::shoal_penalty), at_least(0), "penalty within shoal_width of the edge"),
       number("shoal_width", member(&C::rewards, &R::shoal_width), at_least(0), "width of the shoals"),
       number("goal_radius", member(&C::rewards, &R::goal_radius), at_least(0), "radius of the near-goal bonus"),
       number("near_goal_bonus", member(&C::rewards, &R::near_goal_bonus), at_least(0), "bonus at the goal's edge (R_max - 100)"),
       number("seed", &C::seed, any(), "draws an absent start (stream 1), goal (2) and wind field (3)")},
      &SailingConfig::check_cells);
  return table;
}

class Sailing {
 public:
  using State = SailingState;
  static constexpr std::string_view kName = "sailing";
  // step() is a pure function of (state, action, generator state): the planners' search
  // graph keeps a sampled node as that sample (41 bytes) rather than its 1.6 kB state and
  // rebuilds the state by replaying the step (planners/state_storage.hpp).
  static constexpr bool kReplayableStep = true;

  // Throws InvalidArgument (naming the JSON key of the field) for an out-of-range value.
  explicit Sailing(const SailingConfig& config);

  std::span<const Action> actions(const State&) const noexcept;
  Transition<State> step(const State& state, Action action, Rng& rng) const;
  RewardBounds reward_bounds() const noexcept { return bounds_; }

  // Environment members (aags/env/episode.hpp).
  const State& initial_state() const noexcept { return initial_state_; }
  int time_limit() const noexcept { return config_.time_limit; }
  Cell goal() const noexcept { return goal_; }
  Cell position(const State& state) const noexcept { return {state.x(), state.y()}; }
  bool on_reef(const State& state) const noexcept { return on_reef(position(state)); }

  // The reward of arriving at `next` with heading `new_heading` when the wind at the
  // departure cell was `departure_wind` (case analysis in the header comment).
  double reward(int departure_wind, int new_heading, Cell next) const noexcept;
  bool on_reef(Cell cell) const noexcept;
  bool in_shoals(Cell cell) const noexcept;
  int cell_index(Cell cell) const noexcept { return cell.y * config_.width + cell.x; }
  int cells() const noexcept { return config_.width * config_.height; }
  const SailingConfig& config() const noexcept { return config_; }

  // The resolved configuration (the drawn start and goal included) as JSON, with the keys
  // make_env accepts.
  nlohmann::json to_json() const;

  // Records and traces (aags/env/describe.hpp): the pose [x, y, heading]; a state
  // {"x", "y", "heading", "wind"}, wind being W·H digits 0..7, cell index y·W + x; the
  // world {"width", "height"}.
  nlohmann::json pose_json(const State& state) const;
  nlohmann::json state_json(const State& state) const;
  nlohmann::json trace_header() const;

 private:
  void update_wind(State& state, Rng& rng) const;

  SailingConfig config_;
  Cell goal_;
  State initial_state_;
  RewardBounds bounds_;
  BinomialSampler changes_;
};

}  // namespace aags

template <>
struct std::hash<aags::SailingState> {
  std::size_t operator()(const aags::SailingState& state) const noexcept { return state.hash(); }
};
