// The textbook environments' tables and builders (aags/env/textbook.hpp; their definitions
// and sources: docs/ENVIRONMENTS.md, "Textbook environments").
#include "aags/env/textbook.hpp"

#include <algorithm>
#include <array>
#include <string>

#include "aags/error.hpp"

namespace aags {
namespace {

using nlohmann::json;
using Table3 = std::vector<std::vector<std::vector<FiniteOutcome>>>;

// "time_limit": steps of an episode, an integer >= 1.
template <class C>
params::Entry<C> time_limit_entry(int C::*m) {
  return params::number("time_limit", m, params::at_least(1), "steps of an episode");
}

template <class C>
params::Entry<C> seed_entry(std::uint64_t C::*m) {
  return params::number("seed", m, params::any(), "unused (the layout is fixed); accepted like every environment's seed");
}

// ---- frozenlake -----------------------------------------------------------------------------

constexpr int kMaxLakeSide = 1000;
constexpr int kMaxLakeCells = 100'000;

std::string rows_text(const std::vector<std::string>& rows) { return json(rows).dump(); }

void check_lake(const FrozenLakeConfig& c) {
  const auto fail = [&](const std::string& what) { throw_invalid("map", rows_text(c.rows), what); };
  if (c.rows.empty()) fail("expected at least one row");
  if (c.rows.size() > static_cast<std::size_t>(kMaxLakeSide)) fail("expected at most " + std::to_string(kMaxLakeSide) + " rows");
  const std::size_t ncol = c.rows[0].size();
  if (ncol == 0) fail("expected rows of at least one letter");
  if (ncol > static_cast<std::size_t>(kMaxLakeSide)) fail("expected rows of at most " + std::to_string(kMaxLakeSide) + " letters");
  if (ncol * c.rows.size() > static_cast<std::size_t>(kMaxLakeCells)) {
    fail("expected at most " + std::to_string(kMaxLakeCells) + " cells");
  }
  int starts = 0;
  int goals = 0;
  for (std::size_t r = 0; r < c.rows.size(); ++r) {
    if (c.rows[r].size() != ncol) {
      fail("expected rows of equal length (row 0 has " + std::to_string(ncol) + " letters, row " + std::to_string(r) +
           " has " + std::to_string(c.rows[r].size()) + ")");
    }
    for (std::size_t col = 0; col < ncol; ++col) {
      const char letter = c.rows[r][col];
      if (letter == 'S') ++starts;
      else if (letter == 'G') ++goals;
      else if (letter != 'F' && letter != 'H') {
        fail("expected only the letters S, F, H, G (row " + std::to_string(r) + " column " + std::to_string(col) + ")");
      }
    }
  }
  if (starts != 1) fail("expected exactly one S (found " + std::to_string(starts) + ")");
  if (goals < 1) fail("expected at least one G");
}

// ---- gambler ---------------------------------------------------------------------------------

constexpr int kMaxGamblerGoal = 1000;  // the table has about goal²/4 stakes

}  // namespace

// ---- Tables ----------------------------------------------------------------------------------

std::vector<std::string> frozenlake_named_map(std::string_view name) {
  // Gymnasium's MAPS (toy_text/frozen_lake.py).
  if (name == "4x4") return {"SFFF", "FHFH", "FFFH", "HFFG"};
  if (name == "8x8") {
    return {"SFFFFFFF", "FFFFFFFF", "FFFHFFFF", "FFFFFHFF", "FFFHFFFF", "FHHFFFHF", "FHFFHFHF", "FFFHFFFG"};
  }
  return {};
}

const params::Table<FrozenLakeConfig>& FrozenLakeConfig::parameters() {
  using namespace params;
  using C = FrozenLakeConfig;
  static const Table<C> table(
      "frozenlake env-config",
      {custom<C>(
           "map", "Union[str, Sequence[str]]",
           "`\"4x4\"`, `\"8x8\"`, or a list of equal-length rows of S/F/H/G with one S and at least one G",
           "the lake, top row first: S start, F frozen, H hole, G goal (Gymnasium's MAPS by name)",
           [](C& c, const json& v) {
             if (v.is_string()) {
               const std::string name = v.get<std::string>();
               std::vector<std::string> rows = frozenlake_named_map(name);
               if (rows.empty()) {
                 throw_invalid("map", v.dump(),
                               "expected \"4x4\", \"8x8\" or a list of rows of S/F/H/G" + did_you_mean(name, {"4x4", "8x8"}));
               }
               c.map_name = name;
               c.rows = std::move(rows);
               return;
             }
             const auto bad = [&] {
               throw_invalid("map", v.dump(), "expected \"4x4\", \"8x8\" or a list of rows of S/F/H/G, e.g. [\"SF\", \"HG\"]");
             };
             if (!v.is_array()) bad();
             std::vector<std::string> rows;
             for (const json& row : v) {
               if (!row.is_string()) bad();
               rows.push_back(row.get<std::string>());
             }
             c.map_name.clear();
             c.rows = std::move(rows);
           },
           [](const C& c) { return c.map_name.empty() ? json(c.rows) : json(c.map_name); }, &check_lake),
       flag("slippery", &C::slippery, "the intended move or either perpendicular one, 1/3 each (false: the intended move)"),
       custom<C>(
           "time_limit", "Optional[int]", "≥ 1, or null", "steps of an episode (null: Gymnasium's, 200 for \"8x8\", else 100)",
           [](C& c, const json& v) {
             if (v.is_null()) {
               c.time_limit.reset();
               return;
             }
             int steps = 0;
             read_value("time_limit", v, steps);
             c.time_limit = steps;
           },
           [](const C& c) { return c.time_limit ? json(*c.time_limit) : json(); },
           [](const C& c) {
             if (c.time_limit && *c.time_limit < 1) throw_invalid("time_limit", *c.time_limit, "must be >= 1 (or null)");
           }),
       seed_entry<C>(&C::seed)});
  return table;
}

void GamblerConfig::check_start(const GamblerConfig& c) {
  if (c.start && (*c.start < 1 || *c.start > c.goal - 1)) {
    throw_invalid("start", *c.start,
                  "expected a capital in 1..goal-1 = 1.." + std::to_string(c.goal - 1) + " (0 and the goal are terminal)");
  }
}

const params::Table<GamblerConfig>& GamblerConfig::parameters() {
  using namespace params;
  using C = GamblerConfig;
  static const Table<C> table(
      "gambler env-config",
      {number("goal", &C::goal, closed(2, kMaxGamblerGoal), "capital that wins (reward 1, terminal)"),
       number("p_heads", &C::p_heads, open(0, 1), "probability that a flip wins the stake"),
       custom<C>(
           "start", "Optional[int]", "1..goal-1, or null", "capital at the start (null: max(1, goal / 4))",
           [](C& c, const json& v) {
             if (v.is_null()) {
               c.start.reset();
               return;
             }
             int capital = 0;
             read_value("start", v, capital);
             c.start = capital;
           },
           [](const C& c) { return c.start ? json(*c.start) : json(); }),
       time_limit_entry<C>(&C::time_limit), seed_entry<C>(&C::seed)},
      &GamblerConfig::check_start);
  return table;
}

const params::Table<RiverSwimConfig>& RiverSwimConfig::parameters() {
  using namespace params;
  using C = RiverSwimConfig;
  static const Table<C> table("riverswim env-config",
                              {number("states", &C::states, closed(2, 4096), "cells of the river (the paper's: 6)"),
                               time_limit_entry<C>(&C::time_limit), seed_entry<C>(&C::seed)});
  return table;
}

const params::Table<SixArmsConfig>& SixArmsConfig::parameters() {
  using namespace params;
  using C = SixArmsConfig;
  static const Table<C> table("sixarms env-config", {time_limit_entry<C>(&C::time_limit), seed_entry<C>(&C::seed)});
  return table;
}

const params::Table<CliffConfig>& CliffConfig::parameters() {
  using namespace params;
  using C = CliffConfig;
  static const Table<C> table(
      "cliff env-config",
      {number("slip", &C::slip, closed(0, 1), "probability that the move is a uniformly random one of the four instead"),
       time_limit_entry<C>(&C::time_limit), seed_entry<C>(&C::seed)});
  return table;
}

const params::Table<CorridorConfig>& CorridorConfig::parameters() {
  using namespace params;
  using C = CorridorConfig;
  static const Table<C> table(
      "corridor env-config",
      {number("cells", &C::cells, closed(2, 4096), "cells; the start is cell 0, the goal (terminal) the last"),
       number("push", &C::push, Interval{0.0, 1.0, false, true}, "probability that the wind pushes a right move one cell back"),
       number("reward_min", &C::reward_min, Interval{std::nullopt, -1.0, false, false},
              "declared R_min (the rewards are −1 and +10; below −1 declares looser bounds than the rewards)"),
       time_limit_entry<C>(&C::time_limit), seed_entry<C>(&C::seed)});
  return table;
}

// ---- Builders --------------------------------------------------------------------------------

FiniteMdp build_frozenlake(const FrozenLakeConfig& config) {
  FrozenLakeConfig::parameters().validate(config);
  const int nrow = static_cast<int>(config.rows.size());
  const int ncol = static_cast<int>(config.rows[0].size());
  const auto letter = [&](int r, int c) { return config.rows[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)]; };
  // Gymnasium's inc(): 0 left, 1 down, 2 right, 3 up, clamped at the edges.
  const auto move = [&](int r, int c, int a) {
    if (a == 0) c = std::max(c - 1, 0);
    if (a == 1) r = std::min(r + 1, nrow - 1);
    if (a == 2) c = std::min(c + 1, ncol - 1);
    if (a == 3) r = std::max(r - 1, 0);
    return std::array<int, 2>{r, c};
  };
  FiniteMdpSpec spec;
  spec.name = "frozenlake";
  spec.table.assign(static_cast<std::size_t>(nrow * ncol), std::vector<std::vector<FiniteOutcome>>(4));
  for (int r = 0; r < nrow; ++r) {
    for (int c = 0; c < ncol; ++c) {
      const int s = r * ncol + c;
      if (letter(r, c) == 'S') spec.start = s;
      if (letter(r, c) == 'G' && !spec.goal) spec.goal = s;
      for (int a = 0; a < 4; ++a) {
        auto& list = spec.table[static_cast<std::size_t>(s)][static_cast<std::size_t>(a)];
        if (letter(r, c) == 'H' || letter(r, c) == 'G') {  // only entered by a terminal step
          list.push_back({1.0, s, 0.0, true});
          continue;
        }
        // Slippery: directions (a − 1) mod 4, a, (a + 1) mod 4 (the two perpendicular ones), 1/3 each.
        const std::vector<int> directions = config.slippery ? std::vector<int>{(a + 3) % 4, a, (a + 1) % 4} : std::vector<int>{a};
        for (const int b : directions) {
          const auto [nr, nc] = move(r, c, b);
          const char target = letter(nr, nc);
          list.push_back({1.0 / static_cast<double>(directions.size()), nr * ncol + nc, target == 'G' ? 1.0 : 0.0,
                          target == 'G' || target == 'H'});
        }
      }
    }
  }
  spec.bounds = {0.0, 1.0};
  spec.time_limit = config.resolved_time_limit();
  spec.width = ncol;
  spec.action_names = {"left", "down", "right", "up"};
  spec.config = FrozenLakeConfig::parameters().to_json(config);
  return FiniteMdp(std::move(spec));
}

FiniteMdp build_gambler(const GamblerConfig& config) {
  GamblerConfig::parameters().validate(config);
  const int goal = config.goal;
  const double p = config.p_heads;
  FiniteMdpSpec spec;
  spec.name = "gambler";
  spec.table.resize(static_cast<std::size_t>(goal + 1));
  for (int s = 0; s <= goal; ++s) {
    auto& row = spec.table[static_cast<std::size_t>(s)];
    if (s == 0 || s == goal) {  // terminal: one action, only entered by a terminal step
      row.push_back({{1.0, s, 0.0, true}});
      continue;
    }
    for (int stake = 1; stake <= std::min(s, goal - s); ++stake) {
      const int win = s + stake;
      const int loss = s - stake;
      row.push_back({{p, win, win == goal ? 1.0 : 0.0, win == goal}, {1.0 - p, loss, 0.0, loss == 0}});
    }
  }
  spec.start = config.resolved_start();
  spec.goal = goal;
  spec.bounds = {0.0, 1.0};
  spec.time_limit = config.time_limit;
  for (int stake = 1; stake <= goal / 2; ++stake) spec.action_names.push_back("stake " + std::to_string(stake));
  spec.config = GamblerConfig::parameters().to_json(config);
  return FiniteMdp(std::move(spec));
}

// Strehl & Littman (2008), Fig. 1: action 0 swims left (with the current, always succeeds),
// action 1 right (against it). Rewards 5 (left in the first cell) and 10 000 (right in the
// last cell, staying there), scaled by 1/10 000 so that the largest is 1.
FiniteMdp build_riverswim(const RiverSwimConfig& config) {
  RiverSwimConfig::parameters().validate(config);
  const int n = config.states;
  FiniteMdpSpec spec;
  spec.name = "riverswim";
  spec.table.resize(static_cast<std::size_t>(n));
  for (int s = 0; s < n; ++s) {
    auto& row = spec.table[static_cast<std::size_t>(s)];
    row.push_back({{1.0, std::max(s - 1, 0), s == 0 ? 5.0 / 10000.0 : 0.0, false}});
    if (s == 0) {
      row.push_back({{0.7, 0, 0.0, false}, {0.3, 1, 0.0, false}});
    } else if (s == n - 1) {
      row.push_back({{0.7, s - 1, 0.0, false}, {0.3, s, 1.0, false}});
    } else {
      row.push_back({{0.1, s - 1, 0.0, false}, {0.6, s, 0.0, false}, {0.3, s + 1, 0.0, false}});
    }
  }
  spec.start = 1;  // the paper starts in cell 1 or 2 at random; fixed so that Q*(start, ·) is exact
  spec.goal = n - 1;
  spec.bounds = {0.0, 1.0};
  spec.time_limit = config.time_limit;
  spec.action_names = {"left", "right"};
  spec.config = RiverSwimConfig::parameters().to_json(config);
  return FiniteMdp(std::move(spec));
}

// Strehl & Littman (2008), Fig. 1: from the centre (state 0) action i enters room i + 1 with
// probability p_i, else stays; in room j the arm that stays pays r_j (room 1: every action
// but 4 stays; action 4 returns), any other action returns to the centre with 0. Rewards
// scaled by 1/6 000.
FiniteMdp build_sixarms(const SixArmsConfig& config) {
  SixArmsConfig::parameters().validate(config);
  constexpr std::array<double, 6> kEnter = {1.0, 0.15, 0.10, 0.05, 0.03, 0.01};
  constexpr std::array<double, 6> kPay = {50.0, 133.0, 300.0, 800.0, 1660.0, 6000.0};
  FiniteMdpSpec spec;
  spec.name = "sixarms";
  spec.table.assign(7, std::vector<std::vector<FiniteOutcome>>(6));
  for (int a = 0; a < 6; ++a) {
    auto& from_centre = spec.table[0][static_cast<std::size_t>(a)];
    from_centre.push_back({kEnter[static_cast<std::size_t>(a)], a + 1, 0.0, false});
    if (kEnter[static_cast<std::size_t>(a)] < 1.0) from_centre.push_back({1.0 - kEnter[static_cast<std::size_t>(a)], 0, 0.0, false});
  }
  for (int room = 1; room <= 6; ++room) {
    const double pay = kPay[static_cast<std::size_t>(room - 1)] / 6000.0;
    for (int a = 0; a < 6; ++a) {
      const bool stays = room == 1 ? a != 4 : a == room - 1;
      spec.table[static_cast<std::size_t>(room)][static_cast<std::size_t>(a)] = {
          stays ? FiniteOutcome{1.0, room, pay, false} : FiniteOutcome{1.0, 0, 0.0, false}};
    }
  }
  spec.start = 0;
  spec.bounds = {0.0, 1.0};
  spec.time_limit = config.time_limit;
  spec.action_names = {"arm 0", "arm 1", "arm 2", "arm 3", "arm 4", "arm 5"};
  spec.config = SixArmsConfig::parameters().to_json(config);
  return FiniteMdp(std::move(spec));
}

// Gymnasium's CliffWalking: every cell's table as its _calculate_transition_prob, the cliff
// cells and the goal included (they are only entered by a reset to the start or a terminal step).
FiniteMdp build_cliff(const CliffConfig& config) {
  CliffConfig::parameters().validate(config);
  constexpr int kRows = 4;
  constexpr int kCols = 12;
  constexpr std::array<int, 4> kDr = {-1, 0, 1, 0};  // 0 up, 1 right, 2 down, 3 left
  constexpr std::array<int, 4> kDc = {0, 1, 0, -1};
  constexpr int kStart = 3 * kCols;
  constexpr int kGoal = kRows * kCols - 1;
  FiniteMdpSpec spec;
  spec.name = "cliff";
  spec.table.assign(kRows * kCols, std::vector<std::vector<FiniteOutcome>>(4));
  for (int r = 0; r < kRows; ++r) {
    for (int c = 0; c < kCols; ++c) {
      for (int a = 0; a < 4; ++a) {
        auto& list = spec.table[static_cast<std::size_t>(r * kCols + c)][static_cast<std::size_t>(a)];
        for (int b = 0; b < 4; ++b) {
          // slip: a uniformly random direction (the intended one among them) instead of the intended one.
          const double p = (b == a ? 1.0 - config.slip : 0.0) + config.slip / 4.0;
          if (p == 0.0) continue;
          const int nr = std::clamp(r + kDr[static_cast<std::size_t>(b)], 0, kRows - 1);
          const int nc = std::clamp(c + kDc[static_cast<std::size_t>(b)], 0, kCols - 1);
          const int next = nr * kCols + nc;
          const bool cliff = nr == kRows - 1 && nc >= 1 && nc <= kCols - 2;
          if (cliff) {
            list.push_back({p, kStart, -100.0, false});
          } else {
            list.push_back({p, next, -1.0, next == kGoal});
          }
        }
      }
    }
  }
  spec.start = kStart;
  spec.goal = kGoal;
  spec.bounds = {-100.0, -1.0};
  spec.time_limit = config.time_limit;
  spec.width = kCols;
  spec.action_names = {"up", "right", "down", "left"};
  spec.config = CliffConfig::parameters().to_json(config);
  return FiniteMdp(std::move(spec));
}

// docs/PLANNERS.md, "When AAGS or GBOP misbehave": 0 left (one cell back, a sure self-loop at
// the wall), 1 right (on, but pushed one cell back with probability push); −1 per step, +10
// for the step onto the goal.
FiniteMdp build_corridor(const CorridorConfig& config) {
  CorridorConfig::parameters().validate(config);
  const int goal = config.cells - 1;
  FiniteMdpSpec spec;
  spec.name = "corridor";
  spec.table.resize(static_cast<std::size_t>(config.cells));
  for (int s = 0; s < config.cells; ++s) {
    auto& row = spec.table[static_cast<std::size_t>(s)];
    if (s == goal) {  // only entered by a terminal step
      row = {{{1.0, s, 0.0, true}}, {{1.0, s, 0.0, true}}};
      continue;
    }
    const int back = std::max(s - 1, 0);
    row.push_back({{1.0, back, -1.0, false}});
    row.push_back({{1.0 - config.push, s + 1, s + 1 == goal ? 10.0 : -1.0, s + 1 == goal}, {config.push, back, -1.0, false}});
  }
  spec.start = 0;
  spec.goal = goal;
  spec.bounds = {config.reward_min, 10.0};
  spec.time_limit = config.time_limit;
  spec.action_names = {"left", "right"};
  spec.config = CorridorConfig::parameters().to_json(config);
  return FiniteMdp(std::move(spec));
}

// ---- By name ------------------------------------------------------------------------------------

const std::vector<std::string_view>& textbook_names() {
  static const std::vector<std::string_view> names = {"frozenlake", "gambler", "riverswim", "sixarms", "cliff", "corridor"};
  return names;
}

bool is_textbook(std::string_view name) {
  const auto& names = textbook_names();
  return std::find(names.begin(), names.end(), name) != names.end();
}

FiniteMdp make_textbook(std::string_view name, const json& config) {
  if (name == "frozenlake") return build_frozenlake(FrozenLakeConfig::parameters().from_json(config));
  if (name == "gambler") return build_gambler(GamblerConfig::parameters().from_json(config));
  if (name == "riverswim") return build_riverswim(RiverSwimConfig::parameters().from_json(config));
  if (name == "sixarms") return build_sixarms(SixArmsConfig::parameters().from_json(config));
  if (name == "cliff") return build_cliff(CliffConfig::parameters().from_json(config));
  if (name == "corridor") return build_corridor(CorridorConfig::parameters().from_json(config));
  throw_invalid("env", std::string(name), "not a textbook environment");
}

json describe_textbook(std::string_view name) {
  if (name == "frozenlake") return FrozenLakeConfig::parameters().describe();
  if (name == "gambler") return GamblerConfig::parameters().describe();
  if (name == "riverswim") return RiverSwimConfig::parameters().describe();
  if (name == "sixarms") return SixArmsConfig::parameters().describe();
  if (name == "cliff") return CliffConfig::parameters().describe();
  if (name == "corridor") return CorridorConfig::parameters().describe();
  throw_invalid("env", std::string(name), "not a textbook environment");
}

}  // namespace aags
