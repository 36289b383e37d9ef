#pragma once
// The textbook environments of the truth suite (docs/ENVIRONMENTS.md, "Textbook
// environments"): each is a config struct with its parameter table (aags/params.hpp) and a
// builder that returns the exact transition table as a FiniteMdp (aags/env/finite_mdp.hpp).
//
//   frozenlake  Gymnasium's FrozenLake-v1 (toy_text/frozen_lake.py): a map of S/F/H/G,
//               actions 0 left, 1 down, 2 right, 3 up; slippery: the intended move or either
//               perpendicular one, 1/3 each; reward 1 on entering G; H and G terminal;
//               state = row·ncol + col.
//   gambler     Sutton & Barto (2018), Example 4.3: capital 0..goal, stake a + 1 for action a
//               in 1..min(s, goal − s); heads (p_heads) wins the stake; reward 1 on reaching
//               the goal; 0 and the goal terminal.
//   riverswim   Strehl & Littman (2008), JCSS 74(8), Fig. 1 (left), `states` cells, rewards
//               5 and 10 000 scaled by 1/10 000.
//   sixarms     Strehl & Littman (2008), Fig. 1 (right), rewards 50 … 6 000 scaled by 1/6 000.
//   cliff       Gymnasium's CliffWalking (toy_text/cliffwalking.py), 4 × 12, actions 0 up,
//               1 right, 2 down, 3 left; −1 per step, −100 and back to the start on the cliff;
//               the goal terminal; with probability `slip` the move is a uniformly random one
//               of the four.
//   corridor    The windy corridor of docs/PLANNERS.md ("When AAGS or GBOP misbehave").
//
// Every table accepts "seed" (the layouts are fixed; the key lets the CLI and studies pass
// their seed to any environment) and checks its keys like the other environments': unknown
// keys, wrong types and values out of range throw InvalidArgument naming the key, the value
// and what is allowed.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "aags/env/finite_mdp.hpp"
#include "aags/params.hpp"

namespace aags {

// ---- frozenlake ---------------------------------------------------------------------------

struct FrozenLakeConfig {
  // The map as rows of S (start), F (frozen), H (hole), G (goal), top row first; "4x4" and
  // "8x8" are Gymnasium's MAPS. map_name is the name given ("" for a list of rows).
  std::string map_name = "4x4";
  std::vector<std::string> rows = {"SFFF", "FHFH", "FFFH", "HFFG"};
  bool slippery = true;
  std::optional<int> time_limit;  // null: Gymnasium's registration, 200 for "8x8", else 100
  std::uint64_t seed = 0;

  static const params::Table<FrozenLakeConfig>& parameters();
  int resolved_time_limit() const noexcept { return time_limit ? *time_limit : (map_name == "8x8" ? 200 : 100); }
};

// Gymnasium's named maps ("4x4", "8x8"); empty for another name.
std::vector<std::string> frozenlake_named_map(std::string_view name);
FiniteMdp build_frozenlake(const FrozenLakeConfig& config);

// ---- gambler --------------------------------------------------------------------------------

struct GamblerConfig {
  int goal = 100;
  double p_heads = 0.4;
  std::optional<int> start;  // null: max(1, goal / 4) (docs/ENVIRONMENTS.md says why)
  int time_limit = 100;
  std::uint64_t seed = 0;

  static const params::Table<GamblerConfig>& parameters();
  static void check_start(const GamblerConfig& config);
  int resolved_start() const noexcept { return start ? *start : (goal / 4 > 1 ? goal / 4 : 1); }
};
FiniteMdp build_gambler(const GamblerConfig& config);

// ---- riverswim, sixarms ---------------------------------------------------------------------

struct RiverSwimConfig {
  int states = 6;
  int time_limit = 100;
  std::uint64_t seed = 0;
  static const params::Table<RiverSwimConfig>& parameters();
};
FiniteMdp build_riverswim(const RiverSwimConfig& config);

struct SixArmsConfig {
  int time_limit = 100;
  std::uint64_t seed = 0;
  static const params::Table<SixArmsConfig>& parameters();
};
FiniteMdp build_sixarms(const SixArmsConfig& config);

// ---- cliff ------------------------------------------------------------------------------------

struct CliffConfig {
  double slip = 0.0;
  int time_limit = 100;
  std::uint64_t seed = 0;
  static const params::Table<CliffConfig>& parameters();
};
FiniteMdp build_cliff(const CliffConfig& config);

// ---- corridor ---------------------------------------------------------------------------------

struct CorridorConfig {
  int cells = 20;
  double push = 0.2;
  double reward_min = -1.0;
  int time_limit = 150;
  std::uint64_t seed = 0;
  static const params::Table<CorridorConfig>& parameters();
};
FiniteMdp build_corridor(const CorridorConfig& config);

// ---- by name ------------------------------------------------------------------------------------

// "frozenlake", "gambler", "riverswim", "sixarms", "cliff", "corridor".
const std::vector<std::string_view>& textbook_names();
bool is_textbook(std::string_view name);
// The JSON config read by the environment's table (messages "<name> env-config: <key> = …")
// and its FiniteMdp built; InvalidArgument for a bad key or value. `name` must be one of
// textbook_names().
FiniteMdp make_textbook(std::string_view name, const nlohmann::json& config);
// The table of `name`, described (aags/parameter_catalogue.hpp).
nlohmann::json describe_textbook(std::string_view name);

}  // namespace aags
