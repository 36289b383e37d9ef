#pragma once
// Parameter tables: one declarative description of a config struct (a planner's or an
// environment's), from which everything else about its keys is derived.
//
// A table is a list of entries, one per JSON key, each bound to a member of the struct:
//   name, type, the allowed values (an interval with open or closed ends, a list of
//   choices, or a custom check), a one-line doc; the default is the member's initialiser,
//   read from a default-constructed struct.
// From the table alone:
//   validate(config)      every single-field rule in table order, then the table's
//                         cross-field hook (if any), InvalidArgument on the first violation;
//   from_json(json)       unknown keys (with the allowed keys and a "did you mean"), wrong
//                         types and out-of-range values are InvalidArgument naming the key,
//                         the value and what is allowed;
//   to_json(config)       every key;
//   describe()            the machine-readable description (name, type, default, allowed,
//                         doc, in table order) behind the Python docstrings, the .pyi stub
//                         and the key tables of docs/PLANNERS.md and docs/ENVIRONMENTS.md
//                         (`aags params --update`).
// Profiles (optional, Profiles below): one string key of the table names a profile, a JSON
// object of key values. from_json first resets every key some profile sets to its default,
// applies the named profile's values, then the JSON's own keys, so explicit keys override
// the profile. The profile key's doc lists each profile's values. to_json writes the
// profile's name and every key, so from_json(to_json(c)) == c.
// The shape follows OpenSpiel's parameter_specification + ValidateParams (a game declares
// its parameters and their defaults once; a generic check rejects unknown and mistyped
// ones), extended by ranges, docs and member binding.
//
// A table lives in the struct's header, right below the struct, so that adding a key is
// one edit (the member and its row) plus its test.

#include <algorithm>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "aags/error.hpp"

namespace aags::params {

// ---- Single-key reading and checking (src/params.cpp) -----------------------------------

// Throws for the first key of `object` (a JSON object) not among `allowed`:
// "<prefix><key> = <value> is invalid: unknown key; allowed keys: a, b, ... (did you mean
// "x"?)". The one unknown-key check of the project (planner and environment tables, the
// study reader).
void check_keys(const nlohmann::json& object, const std::vector<std::string_view>& allowed,
                std::string_view prefix = {});

// JSON -> C++ value for one key; the wrong type throws naming the key and the value.
void read_value(std::string_view key, const nlohmann::json& value, double& out);         // a number
void read_value(std::string_view key, const nlohmann::json& value, int& out);            // an integer
void read_value(std::string_view key, const nlohmann::json& value, std::uint64_t& out);  // >= 0 integer
void read_value(std::string_view key, const nlohmann::json& value, bool& out);
void read_value(std::string_view key, const nlohmann::json& value, std::string& out);

// The numbers a numeric key accepts: an interval whose ends are each absent, open or
// closed. Real-valued keys must also be finite.
struct Interval {
  std::optional<double> low;
  std::optional<double> high;
  bool low_open = false;
  bool high_open = false;

  bool contains(double x, bool integer) const;
  // The violation text: "must be in [0, 1]", "must be in 2..16", "must be >= 1", "must be
  // finite and > 0", "must be finite"; "" when every value is allowed.
  std::string message(bool integer) const;
  // The docs' form: "[0, 1]", "2..16", "≥ 1", "finite, > 0", "finite", "".
  std::string doc(bool integer) const;
};

inline Interval any() { return {}; }
inline Interval at_least(double low) { return {low, std::nullopt, false, false}; }
inline Interval above(double low) { return {low, std::nullopt, true, false}; }
inline Interval closed(double low, double high) { return {low, high, false, false}; }
inline Interval open(double low, double high) { return {low, high, true, true}; }
inline Interval open_closed(double low, double high) { return {low, high, true, false}; }

// "<key> = <shown> is invalid: expected one of a, b, c (did you mean \"x\"?)" for a `word`
// not among `names` (`shown`: how the message writes the value; the word itself if empty).
[[noreturn]] void throw_not_a_choice(std::string_view key, std::string_view word, const std::vector<std::string>& names,
                                     std::string_view shown = {});

// One key of a config struct C, type-erased.
template <class C>
struct Entry {
  std::string name;
  std::string type;     // the Python type of the keyword: "float", "int", "bool", "str", ...
  std::string allowed;  // what the docs say is allowed ("[0, 1]", "`a`, `b`", ...)
  std::string doc;      // one line
  std::function<void(C&, const nlohmann::json&)> read;  // type checks; throws naming the key
  std::function<nlohmann::json(const C&)> write;
  std::function<void(const C&)> check;  // the single-field rule; may be empty
};

// ---- Binding an entry to a member -----------------------------------------------------

// A member of C, directly (&C::alpha) or one level down (&C::rewards, &Rewards::step_cost).
template <class C, class T>
struct Field {
  std::function<T&(C&)> get;
  const T& operator()(const C& c) const { return get(const_cast<C&>(c)); }  // read only
  T& operator()(C& c) const { return get(c); }
};
template <class C, class T>
Field<C, T> member(T C::*m) {
  return {[m](C& c) -> T& { return c.*m; }};
}
template <class C, class M, class T>
Field<C, T> member(M C::*outer, T M::*inner) {
  return {[outer, inner](C& c) -> T& { return (c.*outer).*inner; }};
}

template <class T>
constexpr const char* python_type() {
  if constexpr (std::is_same_v<T, bool>) return "bool";
  else if constexpr (std::is_same_v<T, std::string>) return "str";
  else if constexpr (std::is_integral_v<T>) return "int";
  else return "float";
}

// A number (double, int or std::uint64_t) in an interval.
template <class C, class T>
Entry<C> number(std::string name, Field<C, T> field, Interval range, std::string doc) {
  static_assert(std::is_arithmetic_v<T> && !std::is_same_v<T, bool>);
  constexpr bool integer = std::is_integral_v<T>;
  Entry<C> e;
  e.name = name;
  e.type = python_type<T>();
  e.allowed = range.doc(integer);
  e.doc = std::move(doc);
  e.read = [name, field](C& c, const nlohmann::json& v) { read_value(name, v, field(c)); };
  e.write = [field](const C& c) { return nlohmann::json(field(c)); };
  if (!range.message(integer).empty()) {
    e.check = [name, field, range](const C& c) {
      const T value = field(c);
      if (!range.contains(static_cast<double>(value), integer)) throw_invalid(name, value, range.message(integer));
    };
  }
  return e;
}
template <class C, class T>
Entry<C> number(std::string name, T C::*m, Interval range, std::string doc) {
  return number(std::move(name), member(m), range, std::move(doc));
}

template <class C>
Entry<C> flag(std::string name, bool C::*m, std::string doc) {
  const Field<C, bool> field = member(m);
  Entry<C> e;
  e.name = name;
  e.type = "bool";
  e.allowed = "true or false";
  e.doc = std::move(doc);
  e.read = [name, field](C& c, const nlohmann::json& v) { read_value(name, v, field(c)); };
  e.write = [field](const C& c) { return nlohmann::json(field(c)); };
  return e;
}

// A string among `names` (held as the string itself).
template <class C>
Entry<C> choice(std::string name, std::string C::*m, std::vector<std::string> names, std::string doc) {
  const Field<C, std::string> field = member(m);
  Entry<C> e;
  e.name = name;
  e.type = "str";
  for (const std::string& n : names) e.allowed += (e.allowed.empty() ? "`" : ", `") + n + "`";
  e.doc = std::move(doc);
  e.read = [name, field](C& c, const nlohmann::json& v) { read_value(name, v, field(c)); };
  e.write = [field](const C& c) { return nlohmann::json(field(c)); };
  e.check = [name, field, names](const C& c) {
    for (const std::string& n : names) {
      if (field(c) == n) return;
    }
    throw_not_a_choice(name, field(c), names);
  };
  return e;
}

// A string in JSON naming a value of an enum E in C++.
template <class C, class E>
Entry<C> named(std::string name, E C::*m, std::vector<std::pair<std::string, E>> names, std::string doc) {
  const Field<C, E> field = member(m);
  std::vector<std::string> words;
  for (const auto& [word, value] : names) words.push_back(word);
  Entry<C> e;
  e.name = name;
  e.type = "str";
  for (const std::string& w : words) e.allowed += (e.allowed.empty() ? "`" : ", `") + w + "`";
  e.doc = std::move(doc);
  e.read = [name, field, names, words](C& c, const nlohmann::json& v) {
    std::string word;
    read_value(name, v, word);
    for (const auto& [w, value] : names) {
      if (w == word) {
        field(c) = value;
        return;
      }
    }
    throw_not_a_choice(name, word, words, v.dump());
  };
  e.write = [field, names](const C& c) {
    for (const auto& [w, value] : names) {
      if (field(c) == value) return nlohmann::json(w);
    }
    return nlohmann::json();  // not a named value: cannot happen for a validated config
  };
  return e;
}

// Anything else (a key that maps to two members, an optional cell, ...): the row gives its
// own reader, writer, type, allowed text and (optionally) check.
template <class C>
Entry<C> custom(std::string name, std::string type, std::string allowed, std::string doc,
                std::function<void(C&, const nlohmann::json&)> read, std::function<nlohmann::json(const C&)> write,
                std::function<void(const C&)> check = {}) {
  return {std::move(name), std::move(type), std::move(allowed), std::move(doc),
          std::move(read), std::move(write), std::move(check)};
}

// ---- Profiles ---------------------------------------------------------------------------

// Named sets of key values (a JSON object each), selected by the string key `key` (which
// must be a row of the table, e.g. a choice() among the profiles' names).
struct Profiles {
  std::string key;
  std::vector<std::pair<std::string, nlohmann::json>> values;  // name -> {key: value, ...}

  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& [name, object] : values) out.push_back(name);
    return out;
  }
  // "`paper`: the defaults; `released`: a = true, b = 2" (for the profile key's doc).
  std::string doc() const {
    std::string out;
    for (const auto& [name, object] : values) {
      std::string settings;
      for (const auto& [k, v] : object.items()) settings += (settings.empty() ? "" : ", ") + k + " = " + v.dump();
      out += (out.empty() ? "`" : "; `") + name + "`: " + (settings.empty() ? "the defaults" : settings);
    }
    return out;
  }
};

// ---- The table ------------------------------------------------------------------------

template <class C>
class Table {
 public:
  // `name` ("aags config", "sailing env-config") prefixes the messages of from_json;
  // `cross_check` runs after every single-field rule has passed.
  // `profiles`: see Profiles; its key must be a row, and each profile may only set rows.
  Table(std::string name, std::vector<Entry<C>> entries, std::function<void(const C&)> cross_check = {},
        Profiles profiles = {})
      : name_(std::move(name)),
        entries_(std::move(entries)),
        cross_check_(std::move(cross_check)),
        profiles_(std::move(profiles)) {
    for (const Entry<C>& e : entries_) names_.push_back(e.name);
    if (!profiles_.key.empty()) {
      Entry<C>* key = find(profiles_.key);
      if (key == nullptr) throw InvalidArgument(name_ + ": profile key " + profiles_.key + " is not a row of the table");
      key->doc += " (" + profiles_.doc() + "; explicit keys override the profile)";
      for (const auto& [profile, object] : profiles_.values) {
        for (const auto& [k, v] : object.items()) {
          if (find(k) == nullptr || k == profiles_.key) {
            throw InvalidArgument(name_ + ": profile " + profile + " sets " + k + ", which is not a row of the table");
          }
          if (std::find(profile_keys_.begin(), profile_keys_.end(), k) == profile_keys_.end()) profile_keys_.push_back(k);
        }
      }
    }
  }
  Table(const Table&) = delete;  // names_ views the entries' strings
  Table& operator=(const Table&) = delete;

  const std::string& name() const noexcept { return name_; }
  const std::vector<Entry<C>>& entries() const noexcept { return entries_; }
  const std::vector<std::string_view>& names() const noexcept { return names_; }
  const Profiles& profiles() const noexcept { return profiles_; }

  void validate(const C& config) const {
    for (const Entry<C>& e : entries_) {
      if (e.check) e.check(config);
    }
    if (cross_check_) cross_check_(config);
  }

  // `defaults` overridden by the keys of `json` (an object, or null for none), validated.
  // Messages: "<name>: <key> = <value> is invalid: ..." (`name` defaults to the table's).
  C from_json(const nlohmann::json& json, const C& defaults = C{}, std::string_view name = {}) const {
    const std::string what(name.empty() ? std::string_view(name_) : name);
    if (!json.is_null() && !json.is_object()) {
      throw_invalid(what, json.dump(), "expected a JSON object with keys among: " + key_list());
    }
    C config = defaults;
    try {
      if (json.is_object()) {
        check_keys(json, names_);
        if (const auto it = profiles_.key.empty() ? json.end() : json.find(profiles_.key); it != json.end()) {
          apply_profile(config, *it);
        }
        for (const Entry<C>& e : entries_) {
          if (const auto it = json.find(e.name); it != json.end()) e.read(config, *it);
        }
      }
      validate(config);
    } catch (const InvalidArgument& error) {
      throw InvalidArgument(what + ": " + error.what());
    }
    return config;
  }

  nlohmann::json to_json(const C& config) const {
    nlohmann::json out = nlohmann::json::object();
    for (const Entry<C>& e : entries_) out[e.name] = e.write(config);
    return out;
  }

  // [{"name", "type", "default", "allowed", "doc"}, ...] in table order.
  nlohmann::json describe(const C& defaults = C{}) const {
    nlohmann::json out = nlohmann::json::array();
    for (const Entry<C>& e : entries_) {
      out.push_back({{"name", e.name}, {"type", e.type}, {"default", e.write(defaults)}, {"allowed", e.allowed}, {"doc", e.doc}});
    }
    return out;
  }

 private:
  Entry<C>* find(std::string_view key) {
    for (Entry<C>& e : entries_) {
      if (e.name == key) return &e;
    }
    return nullptr;
  }

  // Every key some profile sets back to its default, then the named profile's values (the
  // profile key itself is read with the JSON's other keys, which override these).
  void apply_profile(C& config, const nlohmann::json& value) const {
    std::string word;
    read_value(profiles_.key, value, word);
    const auto profile = std::find_if(profiles_.values.begin(), profiles_.values.end(),
                                      [&](const auto& p) { return p.first == word; });
    if (profile == profiles_.values.end()) throw_not_a_choice(profiles_.key, word, profiles_.names(), value.dump());
    const C defaults{};
    for (const Entry<C>& e : entries_) {
      if (std::find(profile_keys_.begin(), profile_keys_.end(), e.name) != profile_keys_.end()) {
        e.read(config, e.write(defaults));
      }
    }
    for (const Entry<C>& e : entries_) {
      if (const auto it = profile->second.find(e.name); it != profile->second.end()) e.read(config, *it);
    }
  }

  std::string key_list() const {
    std::string list;
    for (std::string_view n : names_) list += (list.empty() ? "" : ", ") + std::string(n);
    return list;
  }

  std::string name_;
  std::vector<Entry<C>> entries_;
  std::vector<std::string_view> names_;  // views of entries_' names (stable: entries_ is never changed)
  std::function<void(const C&)> cross_check_;
  Profiles profiles_;
  std::vector<std::string> profile_keys_;  // every key some profile sets
};

}  // namespace aags::params
