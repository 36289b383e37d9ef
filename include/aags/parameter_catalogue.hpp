#pragma once
// Every parameter table of the project (aags/params.hpp), described: the source of the
// Python docstrings, the .pyi stub and the key tables of docs/PLANNERS.md and
// docs/ENVIRONMENTS.md (`aags params --update`).

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace aags {

struct TableDescription {
  std::string kind;           // "planner" or "environment"
  std::string name;           // "aags", "gbop", "uct"; "sailing", "grid_world", "grid_tunnel"
  nlohmann::json parameters;  // Table::describe(): [{name, type, default, allowed, doc}]
};

// Planners in the order aags, gbop, uct; then sailing, grid_world, grid_tunnel (the
// tunnel: the grid table with grid_tunnel_config()'s defaults), then the textbook
// environments in textbook_names() order (aags/env/textbook.hpp).
std::vector<TableDescription> parameter_catalogue();

// The entry of `name` (throws InvalidArgument for an unknown one).
const TableDescription& parameter_table(const std::string& name);

}  // namespace aags
