#include "aags/env/factory.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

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


// Reads the keys of one environment's JSON config; every read is checked for its type.
class ConfigReader {
 public:
  ConfigReader(const json& config, std::vector<std::string_view> allowed) : config_(config) {
    if (config.is_null()) return;
    if (!config.is_object()) throw_invalid("env-config", config.dump(), "expected a JSON object");
    for (const auto& [key, value] : config.items()) {
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
      const std::string message = "unknown key; allowed keys: " + join(allowed) + did_you_mean(key, allowed);
      throw_invalid(key, value.dump(), message);
    }
  }

  const json* find(std::string_view key) const {
    if (!config_.is_object()) return nullptr;
    const auto it = config_.find(key);
    return it == config_.end() ? nullptr : &*it;
  }

  static int as_int(std::string_view key, const json& value, std::string_view what = "expected an integer") {
    if (!value.is_number_integer()) throw_invalid(key, value.dump(), what);
    const auto wide = value.get<long long>();
    if (value.is_number_unsigned() && value.get<unsigned long long>() > static_cast<unsigned long long>(std::numeric_limits<int>::max())) {
      throw_invalid(key, value.dump(), "expected an integer that fits in 32 bits");
    }
    if (wide < std::numeric_limits<int>::min() || wide > std::numeric_limits<int>::max()) {
      throw_invalid(key, value.dump(), "expected an integer that fits in 32 bits");
    }
    return static_cast<int>(wide);
  }

  void read(std::string_view key, int& out) const {
    if (const json* v = find(key)) out = as_int(key, *v);
  }
  void read(std::string_view key, double& out) const {
    if (const json* v = find(key)) {
      if (!v->is_number()) throw_invalid(key, v->dump(), "expected a number");
      out = v->get<double>();
    }
  }
  void read(std::string_view key, bool& out) const {
    if (const json* v = find(key)) {
      if (!v->is_boolean()) throw_invalid(key, v->dump(), "expected true or false");
      out = v->get<bool>();
    }
  }
  void read_seed(std::uint64_t& out) const {
    if (const json* v = find("seed")) {
      if (!v->is_number_unsigned() && !(v->is_number_integer() && v->get<long long>() >= 0)) {
        throw_invalid("seed", v->dump(), "expected a non-negative integer (at most 2^64 - 1)");
      }
      out = v->get<std::uint64_t>();
    }
  }
  // N (a square) or [W, H].
  void read_size(int& width, int& height) const {
    const json* v = find("size");
    if (!v) return;
    constexpr std::string_view what = "expected an integer N (an N x N grid) or [W, H]";
    if (v->is_array()) {
      if (v->size() != 2) throw_invalid("size", v->dump(), what);
      width = as_int("size", (*v)[0], what);
      height = as_int("size", (*v)[1], what);
    } else {
      width = height = as_int("size", *v, what);
    }
  }
  std::optional<std::vector<int>> read_int_array(std::string_view key, std::size_t length, std::string_view what) const {
    const json* v = find(key);
    if (!v) return std::nullopt;
    if (!v->is_array() || v->size() != length) throw_invalid(key, v->dump(), what);
    std::vector<int> values;
    for (const json& element : *v) values.push_back(as_int(key, element, what));
    return values;
  }
  std::optional<Cell> read_cell(std::string_view key) const {
    const auto v = read_int_array(key, 2, "expected [x, y] with integer x and y");
    if (!v) return std::nullopt;
    return Cell{(*v)[0], (*v)[1]};
  }

 private:
  const json& config_;
};

const std::vector<std::string_view> kSailingKeys = {
    "size",        "wind_change_prob", "initial_wind",  "rudder",      "goal_terminal",
    "time_limit",  "start",            "goal",          "reef_reward", "goal_reward",
    "step_cost",   "shoal_penalty",    "shoal_width",   "goal_radius", "near_goal_bonus",
    "seed"};

const std::vector<std::string_view> kGridKeys = {"size",        "slip_prob",   "start",     "goal",       "trap",
                                                 "trap_radius", "goal_radius", "step_cost", "time_limit", "seed"};

template <class Build>
auto with_name(std::string_view name, Build build) {
  try {
    return build();
  } catch (const InvalidArgument& error) {
    throw InvalidArgument(std::string(name) + " env-config: " + error.what());
  }
}

}  // namespace

std::vector<std::string_view> environment_names() { return {"sailing", "grid_world", "grid_tunnel"}; }

SailingConfig sailing_config_from_json(const json& config) {
  const ConfigReader reader(config, kSailingKeys);
  SailingConfig out;
  reader.read_size(out.width, out.height);
  reader.read("wind_change_prob", out.wind_change_prob);
  if (const json* v = reader.find("initial_wind")) {
    constexpr std::string_view what = "expected \"random\" or a direction 0..7 for every cell";
    if (v->is_string()) {
      if (v->get<std::string>() != "random") throw_invalid("initial_wind", v->dump(), what);
    } else {
      out.initial_wind = ConfigReader::as_int("initial_wind", *v, what);
    }
  }
  if (const json* v = reader.find("rudder")) {
    constexpr std::string_view what = "expected \"broken\" (actions 0, 1, 2) or \"symmetric\" (actions -1, 0, 1)";
    if (!v->is_string()) throw_invalid("rudder", v->dump(), what);
    const auto text = v->get<std::string>();
    if (text == "broken") {
      out.rudder = Rudder::broken;
    } else if (text == "symmetric") {
      out.rudder = Rudder::symmetric;
    } else {
      throw_invalid("rudder", v->dump(), what);
    }
  }
  reader.read("goal_terminal", out.goal_terminal);
  reader.read("time_limit", out.time_limit);
  if (const auto start = reader.read_int_array("start", 3, "expected [x, y, heading] with integers")) {
    out.start = Pose{(*start)[0], (*start)[1], (*start)[2]};
  }
  out.goal = reader.read_cell("goal");
  reader.read("reef_reward", out.rewards.reef_reward);
  reader.read("goal_reward", out.rewards.goal_reward);
  reader.read("step_cost", out.rewards.step_cost);
  reader.read("shoal_penalty", out.rewards.shoal_penalty);
  reader.read("shoal_width", out.rewards.shoal_width);
  reader.read("goal_radius", out.rewards.goal_radius);
  reader.read("near_goal_bonus", out.rewards.near_goal_bonus);
  reader.read_seed(out.seed);
  return out;
}

GridConfig grid_config_from_json(const json& config, const GridConfig& defaults) {
  const ConfigReader reader(config, kGridKeys);
  GridConfig out = defaults;
  reader.read_size(out.width, out.height);
  reader.read("slip_prob", out.slip_prob);
  if (auto c = reader.read_cell("start")) out.start = c;
  if (auto c = reader.read_cell("goal")) out.goal = c;
  if (auto c = reader.read_cell("trap")) out.trap = c;
  reader.read("trap_radius", out.trap_radius);
  reader.read("goal_radius", out.goal_radius);
  reader.read("step_cost", out.step_cost);
  reader.read("time_limit", out.time_limit);
  reader.read_seed(out.seed);
  return out;
}

AnyEnvironment make_env(std::string_view name, const json& config) {
  if (name == "sailing") {
    return with_name(name, [&] { return AnyEnvironment(std::in_place_type<Sailing>, sailing_config_from_json(config)); });
  }
  if (name == "grid_world") {
    return with_name(name, [&] { return AnyEnvironment(std::in_place_type<GridWorld>, grid_config_from_json(config, GridConfig{})); });
  }
  if (name == "grid_tunnel") {
    return with_name(name, [&] {
      return AnyEnvironment(std::in_place_type<GridWorld>, grid_config_from_json(config, grid_tunnel_config()));
    });
  }
  throw_invalid("env", std::string(name), "expected one of: " + join(environment_names()) + did_you_mean(name, environment_names()));
}

}  // namespace aags
