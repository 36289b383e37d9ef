#pragma once
// Reading planner configs from JSON (private to src/planners): a JSON object whose keys
// override a config's defaults. Unknown keys and values of the wrong type are user errors:
// InvalidArgument naming the key, the value and what is allowed (an unknown key gets the
// list of allowed keys and a "did you mean" for a near miss, as every other JSON reader).

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "aags/error.hpp"

namespace aags::detail {

class JsonConfigReader {
 public:
  JsonConfigReader(const nlohmann::json& json, std::string_view what, std::initializer_list<std::string_view> allowed)
      : json_(json) {
    std::string list;
    for (std::string_view key : allowed) {
      if (!list.empty()) list += ", ";
      list += key;
    }
    if (!json.is_object()) throw_invalid(what, json.dump(), "expected a JSON object with keys among: " + list);
    const std::vector<std::string_view> keys(allowed);
    for (const auto& [key, value] : json.items()) {
      bool known = false;
      for (std::string_view k : allowed) known = known || k == key;
      if (!known) {
        throw_invalid(std::string(what) + " key", '"' + key + '"', "unknown key; allowed keys: " + list + did_you_mean(key, keys));
      }
    }
  }

  void read(std::string_view key, double& out) const {
    if (const nlohmann::json* v = find(key)) {
      if (!v->is_number()) throw_invalid(key, v->dump(), "expected a number");
      out = v->get<double>();
    }
  }
  void read(std::string_view key, int& out) const {
    if (const nlohmann::json* v = find(key)) {
      const double x = whole(key, *v);
      if (x < std::numeric_limits<int>::min() || x > std::numeric_limits<int>::max()) {
        throw_invalid(key, v->dump(), "expected an integer within the range of int");
      }
      out = static_cast<int>(x);
    }
  }
  void read(std::string_view key, std::uint64_t& out) const {
    if (const nlohmann::json* v = find(key)) {
      if (v->is_number_unsigned()) {
        out = v->get<std::uint64_t>();
        return;
      }
      const double x = whole(key, *v);
      if (x < 0) throw_invalid(key, v->dump(), "expected a non-negative integer");
      out = static_cast<std::uint64_t>(x);
    }
  }
  void read(std::string_view key, bool& out) const {
    if (const nlohmann::json* v = find(key)) {
      if (!v->is_boolean()) throw_invalid(key, v->dump(), "expected true or false");
      out = v->get<bool>();
    }
  }
  void read(std::string_view key, std::string& out) const {
    if (const nlohmann::json* v = find(key)) {
      if (!v->is_string()) throw_invalid(key, v->dump(), "expected a string");
      out = v->get<std::string>();
    }
  }

 private:
  const nlohmann::json* find(std::string_view key) const {
    const auto it = json_.find(std::string(key));
    return it == json_.end() ? nullptr : &*it;
  }
  // A JSON integer, or a float with an integral value (e.g. 5e2).
  static double whole(std::string_view key, const nlohmann::json& v) {
    if (v.is_number_integer()) return static_cast<double>(v.get<std::int64_t>());
    if (v.is_number_float() && std::isfinite(v.get<double>()) && std::floor(v.get<double>()) == v.get<double>() &&
        std::abs(v.get<double>()) < 0x1.0p63) {
      return v.get<double>();
    }
    throw_invalid(key, v.dump(), "expected an integer");
  }

  const nlohmann::json& json_;
};

}  // namespace aags::detail
