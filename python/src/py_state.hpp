#pragma once
// What the two adapters of a user's Python model share, the planners' simulator (PyModel,
// planners.cpp) and the solver's explicit model (PyExplicitModel, solve.cpp): its states, its
// repr in messages, the check of its members and its reward bounds.
//
// PyState: a Python object as a state, the object and its hash, mixed (small ints hash to
// themselves), with Python's == for equality. Equal objects have equal hashes (Python's
// rule), so unequal hashes decide without a call.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <ostream>
#include <initializer_list>
#include <optional>
#include <string>

#include "aags/error.hpp"
#include "aags/model.hpp"
#include "aags/rng.hpp"
#include "bindings.hpp"

namespace aags::python {

inline std::string repr_of(py::handle value) { return py::repr(value).cast<std::string>(); }

// The names among `members` that `model` lacks, comma-separated ("" when it has them all).
inline std::string missing_members(py::handle model, std::initializer_list<const char*> members) {
  std::string missing;
  for (const char* name : members) {
    if (!py::hasattr(model, name)) missing += std::string(missing.empty() ? "" : ", ") + name;
  }
  return missing;
}

// model.reward_bounds, an attribute or a method: (R_min, R_max), finite, R_min <= R_max;
// otherwise InvalidArgument naming reward_bounds.
inline RewardBounds reward_bounds_of(const py::object& model) {
  py::object bounds = model.attr("reward_bounds");
  if (PyCallable_Check(bounds.ptr())) bounds = bounds();
  RewardBounds result;
  bool ok = py::isinstance<py::sequence>(bounds) && !py::isinstance<py::str>(bounds) && py::len(bounds) == 2;
  if (ok) {
    result.min = py::cast<double>(bounds[py::int_(0)]);
    result.max = py::cast<double>(bounds[py::int_(1)]);
    ok = std::isfinite(result.min) && std::isfinite(result.max) && result.min <= result.max;
  }
  if (!ok) throw_invalid("reward_bounds", repr_of(bounds), "expected (R_min, R_max), finite numbers with R_min <= R_max");
  return result;
}

// An optional member of a model, an attribute or a method: its value, called if callable;
// None when absent.
inline py::object optional_member(const py::object& model, const char* name) {
  if (!py::hasattr(model, name)) return py::none();
  py::object value = model.attr(name);
  return PyCallable_Check(value.ptr()) ? value() : value;
}

// model.value_bounds, optional: None, or (V_min, V_max) finite with V_min < V_max
// (aags/model.hpp); otherwise InvalidArgument naming value_bounds.
inline std::optional<ValueBounds> value_bounds_of(const py::object& model) {
  const py::object bounds = optional_member(model, "value_bounds");
  if (bounds.is_none()) return std::nullopt;
  const bool pair = py::isinstance<py::sequence>(bounds) && !py::isinstance<py::str>(bounds) && py::len(bounds) == 2;
  ValueBounds result{std::nan(""), std::nan("")};
  if (pair) {
    result.min = py::cast<double>(bounds[py::int_(0)]);
    result.max = py::cast<double>(bounds[py::int_(1)]);
  }
  if (!(pair && std::isfinite(result.min) && std::isfinite(result.max) && result.min < result.max))
    throw_invalid("value_bounds", repr_of(bounds), "expected None or (V_min, V_max), finite numbers with V_min < V_max");
  return result;
}

// model.state_count, optional: None, or how many states an episode can be in, an integer
// >= 1 (aags/model.hpp); otherwise InvalidArgument naming state_count.
inline std::optional<std::size_t> state_count_of(const py::object& model) {
  const py::object count = optional_member(model, "state_count");
  if (count.is_none()) return std::nullopt;
  if (!py::isinstance<py::int_>(count) || py::isinstance<py::bool_>(count) || py::cast<long long>(count) < 1)
    throw_invalid("state_count", repr_of(count), "expected None or an integer >= 1 (the states an episode can be in)");
  return static_cast<std::size_t>(py::cast<long long>(count));
}

struct PyState {
  py::object value;
  std::size_t hash = 0;

  static PyState from(py::handle value) {
    const Py_hash_t h = PyObject_Hash(value.ptr());
    if (h == -1 && PyErr_Occurred()) throw py::error_already_set();
    std::uint64_t word = static_cast<std::uint64_t>(h);
    return {py::reinterpret_borrow<py::object>(value), static_cast<std::size_t>(splitmix64(word))};
  }

  friend bool operator==(const PyState& a, const PyState& b) {
    if (a.value.ptr() == b.value.ptr()) return true;
    if (a.hash != b.hash) return false;
    const int equal = PyObject_RichCompareBool(a.value.ptr(), b.value.ptr(), Py_EQ);
    if (equal < 0) throw py::error_already_set();
    return equal == 1;
  }
  // aags::solve names states in its messages by operator<<: the repr.
  friend std::ostream& operator<<(std::ostream& out, const PyState& s) { return out << repr_of(s.value); }
};

}  // namespace aags::python

template <>
struct std::hash<aags::python::PyState> {
  std::size_t operator()(const aags::python::PyState& s) const noexcept { return s.hash; }
};
