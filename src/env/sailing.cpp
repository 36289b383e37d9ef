#include "aags/env/sailing.hpp"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <cstring>
#include <string>

#include "aags/env/describe.hpp"
#include "aags/error.hpp"

namespace aags {
namespace {

constexpr std::array<Action, 3> kBrokenRudder = {0, 1, 2};
constexpr std::array<Action, 3> kSymmetricRudder = {-1, 0, 1};
constexpr double kSqrt2 = 1.4142135623730951;

constexpr std::uint64_t rotl(std::uint64_t x, int k) noexcept { return (x << k) | (x >> (64 - k)); }

std::string range_text(int low, int high) {
  return "expected an integer in [" + std::to_string(low) + ", " + std::to_string(high) + "]";
}

void require_in_range(std::string_view key, int value, int low, int high) {
  if (value < low || value > high) throw_invalid(key, value, range_text(low, high));
}

}  // namespace

bool operator==(const SailingState& a, const SailingState& b) noexcept {
  return a.x_ == b.x_ && a.y_ == b.y_ && a.heading_ == b.heading_ && a.words_used_ == b.words_used_ &&
         std::memcmp(a.wind_.data(), b.wind_.data(), sizeof(std::uint64_t) * a.words_used_) == 0;
}

std::size_t SailingState::hash() const noexcept {
  constexpr std::uint64_t kMul1 = 0x9e3779b185ebca87ULL;
  constexpr std::uint64_t kMul2 = 0xc2b2ae3d27d4eb4fULL;
  const std::uint64_t pose_word = static_cast<std::uint64_t>(static_cast<std::uint16_t>(x_)) |
                                  static_cast<std::uint64_t>(static_cast<std::uint16_t>(y_)) << 16 |
                                  static_cast<std::uint64_t>(heading_) << 32 |
                                  static_cast<std::uint64_t>(words_used_) << 40;
  std::array<std::uint64_t, 4> lane = {pose_word ^ 0x60bee2bee120fc15ULL, 0xa3b195354a39b70dULL,
                                       0x1b03738712fad5c9ULL, 0xd9b4bef92a8d4c1fULL};
  auto mix = [](std::uint64_t acc, std::uint64_t word) { return rotl(acc + word * kMul2, 31) * kMul1; };
  const int used = words_used_;
  int i = 0;
  for (; i + 4 <= used; i += 4) {
    lane[0] = mix(lane[0], wind_[i]);
    lane[1] = mix(lane[1], wind_[i + 1]);
    lane[2] = mix(lane[2], wind_[i + 2]);
    lane[3] = mix(lane[3], wind_[i + 3]);
  }
  for (; i < used; ++i) lane[i & 3] = mix(lane[i & 3], wind_[i]);
  std::uint64_t h = rotl(lane[0], 1) + rotl(lane[1], 7) + rotl(lane[2], 12) + rotl(lane[3], 18);
  std::uint64_t sm = h;
  return static_cast<std::size_t>(splitmix64(sm));
}

namespace detail {

params::Entry<SailingConfig> initial_wind_entry() {
  constexpr std::string_view what = "expected \"random\" or a direction 0..7 for every cell";
  return params::custom<SailingConfig>(
      "initial_wind", "Union[str, int]", "`\"random\"` (uniform per cell) or 0..7 for every cell",
      "the wind field at the start",
      [what](SailingConfig& c, const nlohmann::json& v) {
        if (v.is_string()) {
          if (v.get<std::string>() != "random") throw_invalid("initial_wind", v.dump(), what);
          c.initial_wind = std::nullopt;
        } else {
          c.initial_wind = env_params::read_int("initial_wind", v, what);
        }
      },
      [](const SailingConfig& c) { return c.initial_wind ? nlohmann::json(*c.initial_wind) : nlohmann::json("random"); },
      [](const SailingConfig& c) {
        if (c.initial_wind) require_in_range("initial_wind", *c.initial_wind, 0, 7);
      });
}

params::Entry<SailingConfig> sailing_start_entry() {
  return params::custom<SailingConfig>(
      "start", "Optional[Sequence[int]]", "`[x, y, heading]` in the grid, heading 0..7, or null",
      "start pose (null: drawn from the seed)",
      [](SailingConfig& c, const nlohmann::json& v) {
        if (v.is_null()) {
          c.start = std::nullopt;
          return;
        }
        const std::vector<int> p = env_params::read_ints("start", v, 3, "expected [x, y, heading] with integers");
        c.start = Pose{p[0], p[1], p[2]};
      },
      [](const SailingConfig& c) {
        return c.start ? nlohmann::json::array({c.start->x, c.start->y, c.start->heading}) : nlohmann::json();
      });
}

}  // namespace detail

void SailingConfig::check_cells(const SailingConfig& config) {
  const int w = config.width;
  const int h = config.height;
  if (config.start) {
    require_in_range("start[0] (x)", config.start->x, 0, w - 1);
    require_in_range("start[1] (y)", config.start->y, 0, h - 1);
    require_in_range("start[2] (heading)", config.start->heading, 0, 7);
  }
  if (config.goal) env_params::require_cell("goal", *config.goal, w, h);
}

Sailing::Sailing(const SailingConfig& config) : config_(config) {
  SailingConfig::parameters().validate(config);
  const int w = config.width;
  const int h = config.height;
  const SailingRewards& r = config.rewards;
  const double p = config.wind_change_prob;

  // The random parts, each from its own stream of `seed`.
  Pose start;
  if (config.start) {
    start = *config.start;
  } else {
    Rng rng(derive_seed(config.seed, {1}));
    start.x = static_cast<int>(rng.integer(static_cast<std::uint64_t>(w)));
    start.y = static_cast<int>(rng.integer(static_cast<std::uint64_t>(h)));
    start.heading = static_cast<int>(rng.integer(8));
  }
  if (config.goal) {
    goal_ = *config.goal;
  } else {
    Rng rng(derive_seed(config.seed, {2}));
    goal_.x = static_cast<int>(rng.integer(static_cast<std::uint64_t>(w)));
    goal_.y = static_cast<int>(rng.integer(static_cast<std::uint64_t>(h)));
  }
  initial_state_ = State(start, cells());
  Rng wind_rng(derive_seed(config.seed, {3}));
  for (int c = 0; c < cells(); ++c) {
    initial_state_.set_wind(c, config.initial_wind ? *config.initial_wind : static_cast<int>(wind_rng.integer(8)));
  }

  // Sound bounds: the shaping case lies in [-step_cost - 4√2 - shoal_penalty,
  // -step_cost + near_goal_bonus] (each of the two vector differences is at most 2√2).
  bounds_.min = std::min({r.reef_reward, r.goal_reward, -r.step_cost - 4.0 * kSqrt2 - r.shoal_penalty});
  bounds_.max = std::max({r.reef_reward, r.goal_reward, -r.step_cost + r.near_goal_bonus});
  changes_ = BinomialSampler(static_cast<std::uint32_t>(cells()), p);
}

std::span<const Action> Sailing::actions(const State&) const noexcept {
  return config_.rudder == Rudder::broken ? std::span<const Action>(kBrokenRudder)
                                          : std::span<const Action>(kSymmetricRudder);
}

bool Sailing::on_reef(Cell c) const noexcept {
  return c.x == 0 || c.x == config_.width - 1 || c.y == 0 || c.y == config_.height - 1;
}

bool Sailing::in_shoals(Cell c) const noexcept {
  const int band = config_.rewards.shoal_width;
  return c.x < band || c.x > config_.width - band || c.y < band || c.y > config_.height - band;
}

double Sailing::reward(int departure_wind, int new_heading, Cell next) const noexcept {
  const SailingRewards& r = config_.rewards;
  if (on_reef(next)) return r.reef_reward;
  const double gx = goal_.x - next.x;
  const double gy = goal_.y - next.y;
  const double d = std::hypot(gx, gy);
  if (d == 0.0) return r.goal_reward;
  const double hx = kDirectionDx[new_heading];
  const double hy = kDirectionDy[new_heading];
  const double wind_mismatch = std::hypot(kDirectionDx[departure_wind] - hx, kDirectionDy[departure_wind] - hy);
  const double goal_mismatch = std::hypot(gx * kSqrt2 / d - hx, gy * kSqrt2 / d - hy);
  double value = -r.step_cost - wind_mismatch - goal_mismatch;
  if (in_shoals(next)) value -= r.shoal_penalty;
  if (d <= r.goal_radius) value += r.near_goal_bonus * (1.0 - (d / r.goal_radius) * (d / r.goal_radius));
  return value;
}

void Sailing::update_wind(State& state, Rng& rng) const {
  const auto n = static_cast<std::uint32_t>(cells());
  const std::uint32_t k = changes_(rng);
  if (k == 0) return;
  std::uint64_t sign_bits = 0;
  int signs_left = 0;
  auto turn = [&](std::uint32_t cell) {
    if (signs_left == 0) {
      sign_bits = rng();
      signs_left = 64;
    }
    state.turn_wind(static_cast<int>(cell), (sign_bits & 1U) ? 1 : -1);
    sign_bits >>= 1;
    --signs_left;
  };
  // Floyd's algorithm: a uniform k-subset of {0..n-1} with exactly k draws.
  std::array<std::uint64_t, SailingState::kMaxCells / 64> chosen;
  std::fill_n(chosen.begin(), (n + 63) / 64, 0);
  for (std::uint32_t j = n - k; j < n; ++j) {
    auto t = static_cast<std::uint32_t>(rng.integer(j + 1));
    if ((chosen[t >> 6] >> (t & 63)) & 1U) t = j;
    chosen[t >> 6] |= std::uint64_t{1} << (t & 63);
    turn(t);
  }
}

Transition<SailingState> Sailing::step(const State& state, Action action, Rng& rng) const {
  assert(config_.rudder == Rudder::broken ? (action >= 0 && action <= 2) : (action >= -1 && action <= 1));
  const int heading = (state.heading() + action + 8) & 7;
  Cell next{state.x() + kDirectionDx[heading], state.y() + kDirectionDy[heading]};
  if (next.x < 0 || next.x >= config_.width || next.y < 0 || next.y >= config_.height) next = position(state);
  Transition<State> result{state, reward(state.wind(cell_index(position(state))), heading, next), false};
  result.next.set_pose({next.x, next.y, heading});
  update_wind(result.next, rng);
  result.terminal = config_.goal_terminal && next == goal_;
  return result;
}

nlohmann::json Sailing::to_json() const {
  SailingConfig resolved = config_;
  resolved.start = initial_state_.pose();
  resolved.goal = goal_;
  return SailingConfig::parameters().to_json(resolved);
}

nlohmann::json Sailing::pose_json(const State& state) const { return {state.x(), state.y(), state.heading()}; }

nlohmann::json Sailing::state_json(const State& state) const {
  std::string wind(static_cast<std::size_t>(cells()), '0');
  for (int c = 0; c < cells(); ++c) wind[static_cast<std::size_t>(c)] = static_cast<char>('0' + state.wind(c));
  return {{"x", state.x()}, {"y", state.y()}, {"heading", state.heading()}, {"wind", std::move(wind)}};
}

nlohmann::json Sailing::trace_header() const { return {{"width", config_.width}, {"height", config_.height}}; }

static_assert(HasPoseJson<Sailing> && HasStateJson<Sailing> && HasTraceHeader<Sailing>);

}  // namespace aags
