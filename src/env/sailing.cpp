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

namespace {

// A JSON value in a message, cut to 60 characters (a wind field has up to 4096 cells).
std::string brief(const nlohmann::json& value) {
  std::string text = value.dump();
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return text;
}

constexpr std::string_view kWindDirection = "expected an integer direction 0..7";

// initial_wind as H rows of W directions: the rows flattened row after row, so cell
// y·W + x is initial_wind[y][x] (the layout of a trace's "wind").
void read_wind_rows(SailingConfig& c, const nlohmann::json& rows) {
  if (rows.empty() || !rows[0].is_array() || rows[0].empty()) {
    throw_invalid("initial_wind", brief(rows), "expected H rows (y = 0..H-1), each an array of W directions 0..7");
  }
  const std::size_t width = rows[0].size();
  std::vector<std::uint8_t> field;
  for (std::size_t y = 0; y < rows.size(); ++y) {
    const std::string row_key = "initial_wind[" + std::to_string(y) + "]";
    if (!rows[y].is_array() || rows[y].size() != width) {
      throw_invalid(row_key, brief(rows[y]),
                    "expected a row of " + std::to_string(width) + " directions 0..7 (the length of row 0)");
    }
    for (std::size_t x = 0; x < width; ++x) {
      const std::string key = row_key + "[" + std::to_string(x) + "]";
      const int w = env_params::read_int(key, rows[y][x], kWindDirection);
      require_in_range(key, w, 0, 7);
      field.push_back(static_cast<std::uint8_t>(w));
    }
  }
  c.initial_wind = std::nullopt;
  c.initial_wind_field = std::move(field);
  c.initial_wind_row_length = static_cast<int>(width);
}

// initial_wind as a string of W·H digits 0..7 (a trace's "wind"), or "random".
void read_wind_string(SailingConfig& c, const std::string& text) {
  c.initial_wind = std::nullopt;
  c.initial_wind_field.clear();
  c.initial_wind_row_length = 0;
  if (text == "random") return;
  if (text.empty()) {
    throw_invalid("initial_wind", "\"\"", "expected \"random\", a direction 0..7 for every cell, H rows of W directions "
                                          "or a string of W·H digits 0..7");
  }
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] < '0' || text[i] > '7') {
      throw_invalid("initial_wind", brief(text),
                    "expected \"random\", a direction 0..7 for every cell, H rows of W directions or a string of "
                    "W·H digits 0..7 (character " + std::to_string(i) + " is '" + text.substr(i, 1) + "')");
    }
    c.initial_wind_field.push_back(static_cast<std::uint8_t>(text[i] - '0'));
  }
}

}  // namespace

params::Entry<SailingConfig> initial_wind_entry() {
  return params::custom<SailingConfig>(
      "initial_wind", "Union[str, int, Sequence[Sequence[int]]]",
      "`\"random\"` (uniform per cell), 0..7 for every cell, H rows of W directions 0..7 (`[y][x]`) or a string "
      "of W·H digits (cell y·W + x, a trace's `wind`)",
      "the wind field at the start",
      [](SailingConfig& c, const nlohmann::json& v) {
        if (v.is_string()) {
          read_wind_string(c, v.get<std::string>());
        } else if (v.is_array()) {
          read_wind_rows(c, v);
        } else {
          c.initial_wind = env_params::read_int(
              "initial_wind", v, "expected \"random\", a direction 0..7, H rows of W directions or a string of W·H digits");
          c.initial_wind_field.clear();
          c.initial_wind_row_length = 0;
        }
      },
      [](const SailingConfig& c) {
        if (!c.initial_wind_field.empty()) {
          if (c.initial_wind_row_length == 0) {
            std::string digits;
            for (std::uint8_t w : c.initial_wind_field) digits += static_cast<char>('0' + w);
            return nlohmann::json(digits);
          }
          nlohmann::json rows = nlohmann::json::array();
          const auto width = static_cast<std::size_t>(c.initial_wind_row_length);
          for (std::size_t i = 0; i < c.initial_wind_field.size(); i += width) {
            rows.push_back(std::vector<int>(c.initial_wind_field.begin() + static_cast<std::ptrdiff_t>(i),
                                            c.initial_wind_field.begin() + static_cast<std::ptrdiff_t>(
                                                                               std::min(i + width, c.initial_wind_field.size()))));
          }
          return rows;
        }
        return c.initial_wind ? nlohmann::json(*c.initial_wind) : nlohmann::json("random");
      },
      [](const SailingConfig& c) {
        if (c.initial_wind) require_in_range("initial_wind", *c.initial_wind, 0, 7);
        for (std::size_t i = 0; i < c.initial_wind_field.size(); ++i) {
          if (c.initial_wind_field[i] > 7) {
            throw_invalid("initial_wind (cell " + std::to_string(i) + ")", int{c.initial_wind_field[i]}, kWindDirection);
          }
        }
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

namespace {

// A whole initial wind field must cover the W×H grid exactly.
void check_wind_field(const SailingConfig& config) {
  const std::size_t cells = config.initial_wind_field.size();
  if (cells == 0) return;
  const int w = config.width;
  const int h = config.height;
  const std::string grid = std::to_string(w) + "x" + std::to_string(h) + " grid";
  const int row_length = config.initial_wind_row_length;
  if (row_length > 0) {
    const std::size_t rows = (cells + static_cast<std::size_t>(row_length) - 1) / static_cast<std::size_t>(row_length);
    if (rows != static_cast<std::size_t>(h) || row_length != w || cells != static_cast<std::size_t>(w) * rows) {
      throw_invalid("initial_wind", std::to_string(rows) + " rows of " + std::to_string(row_length) + " directions",
                    "expected " + std::to_string(h) + " rows (y = 0.." + std::to_string(h - 1) + ") of " +
                        std::to_string(w) + " directions (x = 0.." + std::to_string(w - 1) + ") for the " + grid);
    }
  } else if (cells != static_cast<std::size_t>(w) * static_cast<std::size_t>(h)) {
    throw_invalid("initial_wind", "a string of " + std::to_string(cells) + " digits",
                  "expected W·H = " + std::to_string(w * h) + " digits 0..7 (cell y·W + x) for the " + grid);
  }
}

}  // namespace

void SailingConfig::check_cells(const SailingConfig& config) {
  const int w = config.width;
  const int h = config.height;
  if (config.start) {
    require_in_range("start[0] (x)", config.start->x, 0, w - 1);
    require_in_range("start[1] (y)", config.start->y, 0, h - 1);
    require_in_range("start[2] (heading)", config.start->heading, 0, 7);
  }
  if (config.goal) env_params::require_cell("goal", *config.goal, w, h);
  check_wind_field(config);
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
    if (!config.initial_wind_field.empty()) {
      initial_state_.set_wind(c, config.initial_wind_field[static_cast<std::size_t>(c)]);
    } else {
      initial_state_.set_wind(c, config.initial_wind ? *config.initial_wind : static_cast<int>(wind_rng.integer(8)));
    }
  }

  // Sound bounds: the shaping case lies in [-step_cost - (1 + wind_penalty)·2√2 - shoal_penalty,
  // -step_cost + near_goal_bonus] (each of the two vector differences is at most 2√2).
  bounds_.min = std::min({r.reef_reward, r.goal_reward, -r.step_cost - (1.0 + r.wind_penalty) * 2.0 * kSqrt2 - r.shoal_penalty});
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
  double value = -r.step_cost - r.wind_penalty * wind_mismatch - goal_mismatch;
  if (in_shoals(next)) value -= r.shoal_penalty;
  if (d <= r.goal_radius) value += r.near_goal_bonus * (1.0 - (d / r.goal_radius) * (d / r.goal_radius));
  return value;
}

void Sailing::update_wind(State& state, Rng& shared_rng) const {
  const auto n = static_cast<std::uint32_t>(cells());
  // A local copy of the generator: the compiler cannot keep a referenced generator's state in
  // registers across the writes to the wind words (they might alias it), and this loop is
  // most of a study's time. The draws are the same; the state is written back at the end.
  Rng rng = shared_rng;
  const std::uint32_t k = changes_(rng);
  if (k == 0) {
    shared_rng = rng;
    return;
  }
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
  shared_rng = rng;
}

Transition<SailingState> Sailing::step(const State& state, Action action, Rng& rng) const {
  assert(config_.rudder == Rudder::broken ? (action >= 0 && action <= 2) : (action >= -1 && action <= 1));
  const int turned = state.heading() + action;
  const int heading = config_.heading_wrap == HeadingWrap::mod8 ? (turned + 8) & 7 : turned > 7 ? 0 : turned < 0 ? 7 : turned;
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
