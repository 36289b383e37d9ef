#include "aags/env/factory.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "aags/env/textbook.hpp"
#include "aags/error.hpp"

namespace aags {
namespace {

using nlohmann::json;

std::string join(const std::vector<std::string_view>& words) {
  std::string text;
  for (std::string_view word : words) {
    if (!text.empty()) text += ", ";
    text += word;
  }
  return text;
}


}  // namespace

std::vector<std::string_view> environment_names() {
  std::vector<std::string_view> names = {"sailing", "grid_world", "grid_tunnel"};
  for (std::string_view name : textbook_names()) names.push_back(name);
  return names;
}

SailingConfig sailing_config_from_json(const json& config) { return SailingConfig::parameters().from_json(config); }

GridConfig grid_config_from_json(const json& config, const GridConfig& defaults, std::string_view name) {
  return GridConfig::parameters().from_json(config, defaults, std::string(name) + " env-config");
}

AnyEnvironment make_env(std::string_view name, const json& config) {
  // from_json validates, so the constructors below cannot throw.
  if (name == "sailing") return AnyEnvironment(std::in_place_type<Sailing>, sailing_config_from_json(config));
  if (name == "grid_world") {
    return AnyEnvironment(std::in_place_type<GridWorld>, grid_config_from_json(config, GridConfig{}, name));
  }
  if (name == "grid_tunnel") {
    return AnyEnvironment(std::in_place_type<GridWorld>, grid_config_from_json(config, grid_tunnel_config(), name));
  }
  if (is_textbook(name)) return AnyEnvironment(std::in_place_type<FiniteMdp>, make_textbook(name, config));
  throw_invalid("env", std::string(name), "expected one of: " + join(environment_names()) + did_you_mean(name, environment_names()));
}

}  // namespace aags
