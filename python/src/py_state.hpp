#pragma once
// A Python object as a planner's or the solver's state (planners.cpp, solve.cpp): the object
// and its hash, mixed (small ints hash to themselves), with Python's == for equality. Equal
// objects have equal hashes (Python's rule), so unequal hashes decide without a call.

#include <cstddef>
#include <cstdint>
#include <ostream>
#include <string>

#include "aags/rng.hpp"
#include "bindings.hpp"

namespace aags::python {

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
  friend std::ostream& operator<<(std::ostream& out, const PyState& s) {
    return out << py::repr(s.value).cast<std::string>();
  }
};

}  // namespace aags::python

template <>
struct std::hash<aags::python::PyState> {
  std::size_t operator()(const aags::python::PyState& s) const noexcept { return s.hash; }
};
