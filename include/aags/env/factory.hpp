#pragma once
// Choosing an environment by name at run time (the CLI, the experiment runner, later
// Python) without making the planners virtual: make_env returns a std::variant of the
// concrete environment types, and the caller instantiates its planner template once per
// alternative with std::visit:
//
//   aags::AnyEnvironment env = aags::make_env("sailing", {{"wind_change_prob", 0.2}, {"seed", 7}});
//   std::visit([&](const auto& e) { run<std::decay_t<decltype(e)>>(e); }, env);
//
// Inside the visitor the environment has its concrete type, so step() and the state hash
// are inlined into the planner's loop.
//
// Config keys (every one optional): the tables SailingConfig::parameters() (sailing.hpp)
// and GridConfig::parameters() (grid_world.hpp; grid_tunnel has other defaults,
// grid_tunnel_config()), and the textbook environments' (aags/env/textbook.hpp: frozenlake,
// gambler, riverswim, sixarms, cliff, corridor, each a FiniteMdp), listed in
// docs/ENVIRONMENTS.md. `seed` draws whatever is random
// and not given: start, goal and (sailing) the initial wind field. Every unknown key,
// wrong type or out-of-range value throws InvalidArgument naming the environment, the key,
// the value and what is allowed (with a "did you mean" for a near miss of a key).

#include <string_view>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "aags/env/finite_mdp.hpp"
#include "aags/env/grid_world.hpp"
#include "aags/env/sailing.hpp"

namespace aags {

// One alternative for all textbook environments (FiniteMdp), so that each planner is
// instantiated once for them.
using AnyEnvironment = std::variant<Sailing, GridWorld, FiniteMdp>;

// The names make_env accepts: "sailing", "grid_world", "grid_tunnel", then the textbook
// environments "frozenlake", "gambler", "riverswim", "sixarms", "cliff", "corridor".
std::vector<std::string_view> environment_names();

AnyEnvironment make_env(std::string_view name, const nlohmann::json& config = nlohmann::json::object());

// The JSON -> config parsers behind make_env (keys, types and values checked by the
// tables); `name` ("grid_world", "grid_tunnel") prefixes the messages.
SailingConfig sailing_config_from_json(const nlohmann::json& config);
GridConfig grid_config_from_json(const nlohmann::json& config, const GridConfig& defaults,
                                 std::string_view name = "grid_world");

}  // namespace aags
