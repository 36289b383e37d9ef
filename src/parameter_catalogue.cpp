// Every parameter table, described (aags/parameter_catalogue.hpp).
#include "aags/parameter_catalogue.hpp"

#include <string_view>

#include "aags/env/grid_world.hpp"
#include "aags/env/sailing.hpp"
#include "aags/env/textbook.hpp"
#include "aags/error.hpp"
#include "aags/planners/aags_config.hpp"
#include "aags/planners/gbop_config.hpp"
#include "aags/planners/uct_config.hpp"

namespace aags {

std::vector<TableDescription> parameter_catalogue() {
  std::vector<TableDescription> all = {
      {"planner", "aags", AagsConfig::parameters().describe()},
      {"planner", "gbop", GbopConfig::parameters().describe()},
      {"planner", "uct", UctConfig::parameters().describe()},
      {"environment", "sailing", SailingConfig::parameters().describe()},
      {"environment", "grid_world", GridConfig::parameters().describe()},
      {"environment", "grid_tunnel", GridConfig::parameters().describe(grid_tunnel_config())}};
  for (std::string_view name : textbook_names()) all.push_back({"environment", std::string(name), describe_textbook(name)});
  return all;
}

const TableDescription& parameter_table(const std::string& name) {
  static const std::vector<TableDescription> all = parameter_catalogue();
  std::vector<std::string_view> names;
  for (const TableDescription& t : all) {
    if (t.name == name) return t;
    names.push_back(t.name);
  }
  std::string list;
  for (std::string_view n : names) list += (list.empty() ? "" : ", ") + std::string(n);
  throw_invalid("parameter table", name, "expected one of " + list + did_you_mean(name, names));
}

}  // namespace aags
