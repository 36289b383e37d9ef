// Parameter tables: the non-template parts (aags/params.hpp).
#include "aags/params.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace aags::params {
namespace {

std::string number_text(double x) {
  std::ostringstream out;
  out.precision(17);
  out << x;
  return out.str();
}

// A JSON integer, or a float with an integral value (e.g. 5e2).
double whole(std::string_view key, const nlohmann::json& v) {
  if (v.is_number_integer()) return static_cast<double>(v.get<std::int64_t>());
  if (v.is_number_float()) {
    const double x = v.get<double>();
    if (std::isfinite(x) && std::floor(x) == x && std::abs(x) < 0x1.0p63) return x;
  }
  throw_invalid(key, v.dump(), "expected an integer");
}

}  // namespace

void check_keys(const nlohmann::json& object, const std::vector<std::string_view>& allowed, std::string_view prefix) {
  for (const auto& [key, value] : object.items()) {
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    std::string list;
    for (std::string_view k : allowed) list += (list.empty() ? "" : ", ") + std::string(k);
    std::string shown = value.dump();
    if (shown.size() > 80) shown = shown.substr(0, 77) + "...";
    throw_invalid(std::string(prefix) + key, shown, "unknown key; allowed keys: " + list + did_you_mean(key, allowed));
  }
}

void read_value(std::string_view key, const nlohmann::json& v, double& out) {
  if (!v.is_number()) throw_invalid(key, v.dump(), "expected a number");
  out = v.get<double>();
}

void read_value(std::string_view key, const nlohmann::json& v, int& out) {
  if (v.is_number_unsigned() && v.get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<int>::max())) {
    throw_invalid(key, v.dump(), "expected an integer within the range of int");
  }
  const double x = whole(key, v);
  if (x < std::numeric_limits<int>::min() || x > std::numeric_limits<int>::max()) {
    throw_invalid(key, v.dump(), "expected an integer within the range of int");
  }
  out = static_cast<int>(x);
}

void read_value(std::string_view key, const nlohmann::json& v, std::uint64_t& out) {
  if (v.is_number_unsigned()) {
    out = v.get<std::uint64_t>();
    return;
  }
  const double x = whole(key, v);
  if (x < 0) throw_invalid(key, v.dump(), "expected a non-negative integer");
  out = static_cast<std::uint64_t>(x);
}

void read_value(std::string_view key, const nlohmann::json& v, bool& out) {
  if (!v.is_boolean()) throw_invalid(key, v.dump(), "expected true or false");
  out = v.get<bool>();
}

void read_value(std::string_view key, const nlohmann::json& v, std::string& out) {
  if (!v.is_string()) throw_invalid(key, v.dump(), "expected a string");
  out = v.get<std::string>();
}

bool Interval::contains(double x, bool integer) const {
  if (!integer && !std::isfinite(x)) return false;
  if (low && !(low_open ? x > *low : x >= *low)) return false;
  if (high && !(high_open ? x < *high : x <= *high)) return false;
  return true;
}

std::string Interval::message(bool integer) const {
  if (low && high) {
    if (integer) return "must be in " + number_text(*low) + ".." + number_text(*high);
    return std::string("must be in ") + (low_open ? "(" : "[") + number_text(*low) + ", " + number_text(*high) +
           (high_open ? ")" : "]");
  }
  const std::string finite = integer ? "" : "finite and ";
  if (low) return "must be " + finite + (low_open ? "> " : ">= ") + number_text(*low);
  if (high) return "must be " + finite + (high_open ? "< " : "<= ") + number_text(*high);
  return integer ? "" : "must be finite";
}

std::string Interval::doc(bool integer) const {
  if (low && high) {
    if (integer) return number_text(*low) + ".." + number_text(*high);
    return std::string(low_open ? "(" : "[") + number_text(*low) + ", " + number_text(*high) + (high_open ? ")" : "]");
  }
  const std::string finite = integer ? "" : "finite, ";
  if (low) return finite + (low_open ? "> " : "≥ ") + number_text(*low);
  if (high) return finite + (high_open ? "< " : "≤ ") + number_text(*high);
  return integer ? "" : "finite";
}

void throw_not_a_choice(std::string_view key, std::string_view word, const std::vector<std::string>& names,
                        std::string_view shown) {
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  const std::vector<std::string_view> views(names.begin(), names.end());
  throw_invalid(key, shown.empty() ? word : shown, "expected one of " + list + did_you_mean(word, views));
}

}  // namespace aags::params
