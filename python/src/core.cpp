// Python bindings of the belief-function core: the RNG, mass functions (docs/ALGORITHMS.md §2),
// dist2belief (§3), the confidence models (§4) and the α-Hurwicz criterion (§5); and the
// Python <-> JSON conversions used for configs.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "aags/confidence.hpp"
#include "aags/dist2belief.hpp"
#include "aags/error.hpp"
#include "aags/hurwicz.hpp"
#include "aags/mass_function.hpp"
#include "aags/parameter_catalogue.hpp"
#include "bindings.hpp"

namespace aags::python {

// ---- Python <-> JSON ------------------------------------------------------------------

nlohmann::json to_json(py::handle value, std::string_view what) {
  PyObject* p = value.ptr();
  if (p == Py_None) return nullptr;
  if (PyBool_Check(p)) return p == Py_True;
  if (PyLong_Check(p)) {
    int overflow = 0;
    const long long v = PyLong_AsLongLongAndOverflow(p, &overflow);
    if (overflow == 0) {
      if (v == -1 && PyErr_Occurred()) throw py::error_already_set();
      return v >= 0 ? nlohmann::json(static_cast<std::uint64_t>(v)) : nlohmann::json(static_cast<std::int64_t>(v));
    }
    if (overflow > 0) {
      const unsigned long long u = PyLong_AsUnsignedLongLong(p);
      if (!PyErr_Occurred()) return static_cast<std::uint64_t>(u);
      PyErr_Clear();
    }
    throw_invalid(what, py::repr(value).cast<std::string>(), "integer out of the 64-bit range");
  }
  if (PyFloat_Check(p)) return PyFloat_AS_DOUBLE(p);
  if (PyUnicode_Check(p)) return value.cast<std::string>();
  if (PyDict_Check(p)) {
    nlohmann::json object = nlohmann::json::object();
    for (auto [k, v] : value.cast<py::dict>()) {
      if (!PyUnicode_Check(k.ptr())) {
        throw py::type_error(std::string(what) + ": dictionary keys must be strings, got " +
                             py::repr(k).cast<std::string>());
      }
      const std::string key = k.cast<std::string>();
      object[key] = to_json(v, key);
    }
    return object;
  }
  if (PyList_Check(p) || PyTuple_Check(p)) {
    nlohmann::json array = nlohmann::json::array();
    for (py::handle item : value) array.push_back(to_json(item, what));
    return array;
  }
  // A numpy array as its nested lists (e.g. Sailing.wind_field(state) as initial_wind).
  if (py::isinstance<py::array>(value)) return to_json(value.attr("tolist")(), what);
  // numpy scalars and other number-like objects.
  if (py::hasattr(value, "__index__")) return to_json(py::reinterpret_steal<py::object>(PyNumber_Index(p)), what);
  if (py::hasattr(value, "__float__")) return value.cast<double>();
  throw py::type_error(std::string(what) + ": cannot be given as " + py::repr(value).cast<std::string>() +
                       " (expected None, bool, int, float, str, list, tuple, dict or a numpy array)");
}

py::object from_json(const nlohmann::json& value) {
  switch (value.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(value.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(value.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(value.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float: return py::float_(value.get<double>());
    case nlohmann::json::value_t::string: return py::str(value.get<std::string>());
    case nlohmann::json::value_t::array: {
      py::list list;
      for (const auto& item : value) list.append(from_json(item));
      return list;
    }
    case nlohmann::json::value_t::object: {
      py::dict dict;
      for (const auto& [k, v] : value.items()) dict[py::str(k)] = from_json(v);
      return dict;
    }
    default: return py::none();
  }
}

nlohmann::json config_json(py::handle config, const py::kwargs& kwargs, std::string_view what) {
  nlohmann::json json = nlohmann::json::object();
  if (!config.is_none()) {
    if (!PyDict_Check(config.ptr())) {
      throw py::type_error(std::string(what) + ": config must be a dict (or None), got " +
                           py::repr(config).cast<std::string>());
    }
    json = to_json(config, what);
  }
  for (auto [k, v] : kwargs) {
    const std::string key = k.cast<std::string>();
    json[key] = to_json(v, key);
  }
  return json;
}

std::string parameter_doc(const std::string& table) {
  std::string text = "Parameters (keyword = default: allowed; meaning; the keys of the JSON config):\n";
  for (const nlohmann::json& p : parameter_table(table).parameters) {
    const std::string allowed = p["allowed"].get<std::string>();
    text += "  " + p["name"].get<std::string>() + " = " + p["default"].dump() + ": " + (allowed.empty() ? "" : allowed + "; ") +
            p["doc"].get<std::string>() + "\n";
  }
  return text;
}

namespace {

// ---- Focal sets as tuples -------------------------------------------------------------
// A focal set is a tuple of outcome indices, ascending, followed by "L" and/or "U" for the
// phantom outcomes worth V_min and V_max (docs/ALGORITHMS.md §2). The frame of n outcomes is
// (0, ..., n-1, "L", "U").

FocalSet focal_set_from(py::handle spec, int num_outcomes) {
  FocalSet set;
  for (py::handle item : py::iter(spec)) {
    if (PyUnicode_Check(item.ptr())) {
      const std::string name = item.cast<std::string>();
      if (name == "L") {
        set.phantoms |= kPhantomLower;
      } else if (name == "U") {
        set.phantoms |= kPhantomUpper;
      } else {
        throw_invalid("focal set element", '"' + name + '"', "expected an outcome index, \"L\" or \"U\"");
      }
      continue;
    }
    const auto index = py::cast<long long>(py::reinterpret_steal<py::object>(PyNumber_Index(item.ptr())));
    if (index < 0 || index >= num_outcomes) {
      throw_invalid("focal set element", index, "expected an outcome index in 0.." + std::to_string(num_outcomes - 1));
    }
    set.outcomes |= OutcomeMask{1} << index;
  }
  if (set.empty()) throw_invalid("focal set", "()", "must not be empty");
  return set;
}

py::tuple focal_set_to(FocalSet set, int num_outcomes) {
  py::list items;
  for (int i = 0; i < num_outcomes; ++i) {
    if (set.outcomes >> i & 1U) items.append(i);
  }
  if (set.phantoms & kPhantomLower) items.append("L");
  if (set.phantoms & kPhantomUpper) items.append("U");
  return py::tuple(items);
}

// The members of a focal set of a belief function in observed outcomes (merged cells expanded).
py::tuple belief_focal_set(const BeliefFunction& belief, FocalSet set) {
  py::list items;
  for (std::size_t i = 0; i < belief.num_outcomes(); ++i) {
    if (set.outcomes >> belief.cell_of(i) & 1U) items.append(i);
  }
  if (set.phantoms & kPhantomLower) items.append("L");
  if (set.phantoms & kPhantomUpper) items.append("U");
  return py::tuple(items);
}

// A set of observed outcomes (and phantoms) as a set of cells of the belief function; with
// merged cells the set must be a union of whole cells.
FocalSet belief_cells(const BeliefFunction& belief, py::handle spec) {
  const FocalSet outcomes = focal_set_from(spec, static_cast<int>(belief.num_outcomes()));
  FocalSet cells{0, outcomes.phantoms};
  for (std::size_t i = 0; i < belief.num_outcomes(); ++i) {
    if (outcomes.outcomes >> i & 1U) cells.outcomes |= OutcomeMask{1} << belief.cell_of(i);
  }
  for (std::size_t i = 0; i < belief.num_outcomes(); ++i) {
    if ((cells.outcomes >> belief.cell_of(i) & 1U) && !(outcomes.outcomes >> i & 1U)) {
      throw_invalid("set", py::repr(spec).cast<std::string>(),
                    "must hold every outcome of a merged cell (outcome " + std::to_string(i) +
                        " shares a cell with a member; outcomes beyond k_max are merged)");
    }
  }
  return cells;
}

py::array_t<double> to_array(std::span<const double> values) {
  py::array_t<double> array(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), array.mutable_data());
  return array;
}

std::vector<double> to_values(py::handle values, std::size_t expected, std::string_view what) {
  std::vector<double> out;
  for (py::handle v : py::iter(values)) out.push_back(py::cast<double>(v));
  if (out.size() != expected) {
    throw_invalid(what, py::repr(values).cast<std::string>(),
                  "expected one value per outcome (" + std::to_string(expected) + " outcomes, " +
                      std::to_string(out.size()) + " values)");
  }
  for (double v : out) {
    if (!std::isfinite(v)) throw_invalid(what, v, "values must be finite");
  }
  return out;
}

// V_min / V_max defaulting to the smallest / largest value, and checked to bracket every
// value (Lemma 1 needs every outcome value in [V_min, V_max]), as `aags belief` does.
Interval value_bounds(const std::vector<double>& values, std::optional<double> v_min, std::optional<double> v_max) {
  const auto [low, high] = std::minmax_element(values.begin(), values.end());
  const double lo = v_min.value_or(values.empty() ? 0.0 : *low);
  const double hi = v_max.value_or(values.empty() ? 0.0 : *high);
  if (!values.empty() && lo > *low) throw_invalid("v_min", lo, "must be <= every value (smallest " + std::to_string(*low) + ")");
  if (!values.empty() && hi < *high) throw_invalid("v_max", hi, "must be >= every value (largest " + std::to_string(*high) + ")");
  if (lo > hi) throw_invalid("v_min", lo, "must be <= v_max (" + std::to_string(hi) + ")");
  return {lo, hi};
}

std::vector<std::uint64_t> to_counts(py::handle counts) {
  std::vector<std::uint64_t> out;
  for (py::handle item : py::iter(counts)) {
    if (PyFloat_Check(item.ptr())) {
      const double v = PyFloat_AS_DOUBLE(item.ptr());
      if (!(v >= 0 && std::floor(v) == v && v < 0x1.0p63)) throw_invalid("counts", v, "expected whole numbers >= 0");
      out.push_back(static_cast<std::uint64_t>(v));
      continue;
    }
    const auto index = py::reinterpret_steal<py::object>(PyNumber_Index(item.ptr()));
    if (!index) throw py::error_already_set();
    const auto v = index.cast<long long>();
    if (v < 0) throw_invalid("counts", v, "expected whole numbers >= 0");
    out.push_back(static_cast<std::uint64_t>(v));
  }
  return out;
}

Dist2BeliefMethod method_from(const std::string& name) { return dist2belief_method_from_name(name, "method"); }

double checked_alpha(double alpha) {
  if (!(alpha >= 0.0 && alpha <= 1.0)) throw_invalid("alpha", alpha, "must be in [0, 1]");
  return alpha;
}

// Standard normal variate by Marsaglia's polar method (the second variate is dropped, so
// every call is a pure function of the generator's state).
double standard_normal(Rng& rng) {
  for (;;) {
    const double u = 2.0 * rng.uniform() - 1.0;
    const double v = 2.0 * rng.uniform() - 1.0;
    const double s = u * u + v * v;
    if (s > 0.0 && s < 1.0) return u * std::sqrt(-2.0 * std::log(s) / s);
  }
}

std::string format_double(double x) {
  std::ostringstream out;
  out.precision(6);
  out << x;
  return out.str();
}

void bind_rng(py::module_& m) {
  py::class_<PyRng>(m, "Rng", R"doc(Seeded random number generator (xoshiro256**, aags/rng.hpp).

A Python simulator's step(state, action, rng) receives one: during planning it draws from
the planner's own generator, so a planner's seed fixes the simulator's draws as well and
results are reproducible. Create one yourself with aags.Rng(seed) to call a model's step
outside a planner. The numbers are identical on every platform.)doc")
      .def(py::init<std::uint64_t>(), py::arg("seed") = 0)
      .def("seed", &PyRng::reseed, py::arg("seed"), "Restarts the generator from `seed`.")
      .def("random", [](PyRng& r) { return r.get().uniform(); }, "Uniform float in [0, 1) (53 random bits).")
      .def(
          "integers",
          [](PyRng& r, long long low, std::optional<long long> high) {
            const long long lo = high ? low : 0;
            const long long hi = high ? *high : low;
            if (hi <= lo) throw_invalid("integers(low, high)", std::to_string(lo) + ", " + std::to_string(hi), "needs low < high");
            const auto span = static_cast<std::uint64_t>(hi) - static_cast<std::uint64_t>(lo);
            return static_cast<long long>(static_cast<std::uint64_t>(lo) + r.get().integer(span));
          },
          py::arg("low"), py::arg("high") = py::none(),
          "integers(n): uniform int in [0, n); integers(low, high): uniform int in [low, high) (no modulo bias).")
      .def(
          "uniform", [](PyRng& r, double low, double high) { return low + (high - low) * r.get().uniform(); },
          py::arg("low") = 0.0, py::arg("high") = 1.0, "Uniform float in [low, high).")
      .def(
          "normal", [](PyRng& r, double loc, double scale) { return loc + scale * standard_normal(r.get()); },
          py::arg("loc") = 0.0, py::arg("scale") = 1.0, "Normal variate (Marsaglia's polar method).")
      .def(
          "bernoulli", [](PyRng& r, double p) { return r.get().bernoulli(p); }, py::arg("p"),
          "True with probability p.")
      .def("exponential", [](PyRng& r) { return r.get().exponential(); }, "Standard exponential variate.")
      .def("bits", [](PyRng& r) { return r.get()(); }, "The next 64 raw random bits, as an int.");
  m.def(
      "derive_seed",
      [](std::uint64_t master, const std::vector<std::uint64_t>& path) {
        switch (path.size()) {
          case 0: return derive_seed(master, {});
          case 1: return derive_seed(master, {path[0]});
          case 2: return derive_seed(master, {path[0], path[1]});
          case 3: return derive_seed(master, {path[0], path[1], path[2]});
          default: throw_invalid("path", path.size(), "at most 3 indices");
        }
      },
      py::arg("master"), py::arg("path") = std::vector<std::uint64_t>{},
      "Seed of an independent stream, derive_seed(master, [i, j, ...]) (aags/rng.hpp; at most 3 indices).");
}

void bind_mass_function(py::module_& m) {
  py::class_<MassFunction>(m, "MassFunction", R"doc(Dempster–Shafer mass function (docs/ALGORITHMS.md §2).

Frame: outcomes 0..n-1 plus the phantoms "L" (value V_min) and "U" (value V_max). A focal
set is a tuple of outcome indices and/or "L", "U", e.g. (0, 1) or (0, 1, 2, "L", "U").

    Bel(B) = sum of m(C) over C ⊆ B,   Pl(B) = sum of m(C) over C ∩ B ≠ ∅
    E_lower = Σ m(C) min_{ω∈C} q(ω),   E_upper = Σ m(C) max_{ω∈C} q(ω)

Example (the paper's): m({0,1}) = 0.6, m({0}) = 0.1, m({1}) = 0.3 gives Bel({0}) = 0.1,
Pl({0}) = 0.7.)doc")
      .def(py::init<int>(), py::arg("num_outcomes"))
      .def(py::init([](int num_outcomes, const py::dict& masses) {
             MassFunction mass(num_outcomes);
             for (auto [set, value] : masses) mass.add(focal_set_from(set, num_outcomes), py::cast<double>(value));
             return mass;
           }),
           py::arg("num_outcomes"), py::arg("masses"), "MassFunction(n, {focal_set: mass, ...})")
      .def_property_readonly("num_outcomes", &MassFunction::num_outcomes)
      .def_property_readonly("frame", [](const MassFunction& mass) { return focal_set_to(mass.frame(), mass.num_outcomes()); })
      .def(
          "add", [](MassFunction& mass, py::handle set, double value) { mass.add(focal_set_from(set, mass.num_outcomes()), value); },
          py::arg("set"), py::arg("mass"), "Adds `mass` to a focal set (accumulating).")
      .def_property_readonly("masses", [](const MassFunction& mass) { return to_array(mass.masses()); },
                             "Masses as a numpy array, in the order of focal_sets.")
      .def_property_readonly(
          "focal_sets",
          [](const MassFunction& mass) {
            py::list sets;
            for (FocalSet set : mass.focal_sets()) sets.append(focal_set_to(set, mass.num_outcomes()));
            return sets;
          },
          "Focal sets as tuples, in the order of masses.")
      .def(
          "mass_of", [](const MassFunction& mass, py::handle set) { return mass.mass_of(focal_set_from(set, mass.num_outcomes())); },
          py::arg("set"))
      .def("total_mass", &MassFunction::total_mass)
      .def(
          "belief", [](const MassFunction& mass, py::handle set) { return mass.belief(focal_set_from(set, mass.num_outcomes())); },
          py::arg("set"), "Bel(set).")
      .def(
          "plausibility",
          [](const MassFunction& mass, py::handle set) { return mass.plausibility(focal_set_from(set, mass.num_outcomes())); },
          py::arg("set"), "Pl(set).")
      .def(
          "expectation",
          [](const MassFunction& mass, py::handle values, std::optional<double> v_min, std::optional<double> v_max) {
            const auto q = to_values(values, static_cast<std::size_t>(mass.num_outcomes()), "values");
            const Interval bounds = value_bounds(q, v_min, v_max);
            const Interval e = mass.expectation(q, bounds.lower, bounds.upper);
            return py::make_tuple(e.lower, e.upper);
          },
          py::arg("values"), py::arg("v_min") = py::none(), py::arg("v_max") = py::none(),
          "(E_lower, E_upper) of per-outcome values; V_min / V_max default to the smallest / largest value.")
      .def("discount", &MassFunction::discount, py::arg("confidence"),
           "Shafer discounting: m'(C) = c·m(C), m'(frame) += 1 - c.")
      .def("__len__", &MassFunction::size)
      .def("__repr__", [](const MassFunction& mass) {
        std::string text = "MassFunction(" + std::to_string(mass.num_outcomes()) + ", {";
        for (std::size_t j = 0; j < mass.size(); ++j) {
          text += (j ? ", " : "") + py::repr(focal_set_to(mass.focal_sets()[j], mass.num_outcomes())).cast<std::string>() +
                  ": " + format_double(mass.masses()[j]);
        }
        return text + "})";
      });
}

void bind_belief_function(py::module_& m) {
  py::class_<BeliefFunction>(m, "BeliefFunction", R"doc(The belief function dist2belief builds from outcome counts.

focal_sets are tuples of observed outcome indices (outcomes merged beyond k_max appear
together) and "L" / "U" for the phantoms; masses is a numpy array in the same order; bel and
pl hold Bel({i}) and Pl({i}) of every observed outcome.)doc")
      .def_property_readonly("confidence", &BeliefFunction::confidence, "The discount confidence c.")
      .def_property_readonly("num_outcomes", &BeliefFunction::num_outcomes)
      .def_property_readonly("num_cells", &BeliefFunction::num_cells)
      .def_property_readonly("merged", &BeliefFunction::merged, "Outcomes beyond k_max were merged into one cell.")
      .def_property_readonly("mass", [](const BeliefFunction& b) { return b.mass(); }, "The mass function over cells.")
      .def_property_readonly("masses", [](const BeliefFunction& b) { return to_array(b.mass().masses()); })
      .def_property_readonly("focal_sets",
                             [](const BeliefFunction& b) {
                               py::list sets;
                               for (FocalSet set : b.mass().focal_sets()) sets.append(belief_focal_set(b, set));
                               return sets;
                             })
      .def_property_readonly("bel",
                             [](const BeliefFunction& b) {
                               std::vector<double> v(b.num_outcomes());
                               for (std::size_t i = 0; i < v.size(); ++i) v[i] = b.belief_of(i);
                               return to_array(v);
                             })
      .def_property_readonly("pl",
                             [](const BeliefFunction& b) {
                               std::vector<double> v(b.num_outcomes());
                               for (std::size_t i = 0; i < v.size(); ++i) v[i] = b.plausibility_of(i);
                               return to_array(v);
                             })
      .def(
          "belief", [](const BeliefFunction& b, py::handle set) { return b.mass().belief(belief_cells(b, set)); },
          py::arg("set"), "Bel(set) of a set of observed outcomes (and \"L\", \"U\").")
      .def(
          "plausibility", [](const BeliefFunction& b, py::handle set) { return b.mass().plausibility(belief_cells(b, set)); },
          py::arg("set"), "Pl(set) of a set of observed outcomes (and \"L\", \"U\").")
      .def(
          "expectation",
          [](const BeliefFunction& b, py::handle values, std::optional<double> v_min, std::optional<double> v_max) {
            const auto q = to_values(values, b.num_outcomes(), "values");
            const Interval bounds = value_bounds(q, v_min, v_max);
            const Interval e = b.expectation(q, bounds.lower, bounds.upper);
            return py::make_tuple(e.lower, e.upper);
          },
          py::arg("values"), py::arg("v_min") = py::none(), py::arg("v_max") = py::none(),
          "(E_lower, E_upper) of per-outcome values (L worth V_min, U worth V_max; defaults: the smallest / "
          "largest value).")
      .def(
          "lower_expectation",
          [](const BeliefFunction& b, py::handle values, std::optional<double> v_min) {
            const auto q = to_values(values, b.num_outcomes(), "values");
            return b.lower_expectation(q, value_bounds(q, v_min, std::nullopt).lower);
          },
          py::arg("values"), py::arg("v_min") = py::none())
      .def(
          "upper_expectation",
          [](const BeliefFunction& b, py::handle values, std::optional<double> v_max) {
            const auto q = to_values(values, b.num_outcomes(), "values");
            return b.upper_expectation(q, value_bounds(q, std::nullopt, v_max).upper);
          },
          py::arg("values"), py::arg("v_max") = py::none())
      .def("__repr__", [](const BeliefFunction& b) {
        std::string text = "BeliefFunction(confidence=" + format_double(b.confidence()) + ", {";
        const auto sets = b.mass().focal_sets();
        for (std::size_t j = 0; j < sets.size(); ++j) {
          text += (j ? ", " : "") + py::repr(belief_focal_set(b, sets[j])).cast<std::string>() + ": " +
                  format_double(b.mass().masses()[j]);
        }
        return text + "})";
      });
}

void bind_dist2belief(py::module_& m) {
  m.def(
      "dist2belief",
      [](py::handle counts, double epsilon, const std::string& confidence_model, std::optional<double> confidence,
         int k_max, const std::string& method) {
        Dist2BeliefOptions options;
        options.epsilon = epsilon;
        options.k_max = k_max;
        options.method = method_from(method);
        options.validate();
        Dist2Belief to_belief(options, ConfidenceModel::from_name(confidence_model), confidence);
        return BeliefFunction(to_belief(to_counts(counts)));
      },
      py::arg("counts"), py::arg("epsilon") = 0.2, py::arg("confidence_model") = "logistic",
      py::arg("confidence") = py::none(), py::arg("k_max") = 12, py::arg("method") = "nonneg",
      R"doc(Outcome counts -> belief function (paper Alg. 1, Eq. 6; docs/ALGORITHMS.md §3).

p_i = n_i/N; Bel_i = max(0, p_i - ε/2), Pl_i = min(1, p_i + ε/2) on the singletons; the
masses of the larger sets solve Eq. 6 (method "nonneg": the non-negative minimum-norm
solution, the default; "pinv": the paper's literal pseudo-inverse, which has negative masses
for k >= 4); beyond k_max outcomes the least frequent are merged; finally Shafer discounting
by the confidence c = confidence_model(ε, N, 2) (k = 2: AAGS's default confidence_outcomes,
docs/CONFIDENCE.md), or by `confidence` if given.
The same computation as `aags belief --counts ... --json`.)doc");
}

void bind_mass_functions(py::module_& m) {
  bind_mass_function(m);
  bind_belief_function(m);
  bind_dist2belief(m);
}

void bind_confidence(py::module_& m) {
  py::class_<ConfidenceModel>(m, "ConfidenceModel", R"doc(A confidence model c(ε, N, k) (paper Appendix; docs/ALGORITHMS.md §4).

c is the probability that every estimated outcome probability is within ε/2 of the truth
after N samples of a k-outcome distribution. Names: "paper" (Eq. 7 verbatim), "logistic"
(the released code's, default), "hoeffding" (a true bound), "calibrated" (Monte-Carlo table).)doc")
      .def(py::init([](const std::string& name) { return ConfidenceModel::from_name(name); }), py::arg("name") = "logistic")
      .def_property_readonly("name", [](const ConfidenceModel& c) { return std::string(c.name()); })
      .def("confidence", &ConfidenceModel::confidence, py::arg("epsilon"), py::arg("samples"), py::arg("outcomes") = 2,
           "c(ε, N, k).")
      .def("samples_for", &ConfidenceModel::samples_for, py::arg("epsilon"), py::arg("confidence"),
           py::arg("outcomes") = 2, "Smallest real N with c(ε, N, k) >= confidence; None if never reached.")
      .def("samples_needed", &ConfidenceModel::samples_needed, py::arg("epsilon"), py::arg("confidence"),
           py::arg("outcomes") = 2, "Smallest whole N with c(ε, N, k) >= confidence; None if never reached.")
      .def("epsilon_for", &ConfidenceModel::epsilon_for, py::arg("confidence"), py::arg("samples"),
           py::arg("outcomes") = 2, "Smallest ε with c(ε, N, k) >= confidence; None if no ε in (0, 1] does.")
      .def("__eq__", [](const ConfidenceModel& a, const ConfidenceModel& b) { return a == b; })
      .def("__hash__", [](const ConfidenceModel& c) { return static_cast<int>(c.kind()); })
      .def("__repr__", [](const ConfidenceModel& c) { return "ConfidenceModel(\"" + std::string(c.name()) + "\")"; });

  m.def("confidence_models", &ConfidenceModel::names, "Names of the confidence models.");
  m.def(
      "confidence",
      [](const std::string& model, double epsilon, double samples, int outcomes) {
        return ConfidenceModel::from_name(model).confidence(epsilon, samples, outcomes);
      },
      py::arg("model"), py::arg("epsilon"), py::arg("samples"), py::arg("outcomes") = 2,
      "c(ε, N, k) of the named confidence model (see ConfidenceModel).");
  m.def(
      "samples_needed",
      [](const std::string& model, double epsilon, double confidence, int outcomes) {
        return ConfidenceModel::from_name(model).samples_needed(epsilon, confidence, outcomes);
      },
      py::arg("model"), py::arg("epsilon"), py::arg("confidence"), py::arg("outcomes") = 2,
      "Smallest whole N with c(ε, N, k) >= confidence (AAGS's \"known\" threshold); None if never reached.");
  m.def(
      "samples_for",
      [](const std::string& model, double epsilon, double confidence, int outcomes) {
        return ConfidenceModel::from_name(model).samples_for(epsilon, confidence, outcomes);
      },
      py::arg("model"), py::arg("epsilon"), py::arg("confidence"), py::arg("outcomes") = 2,
      "Smallest real N with c(ε, N, k) >= confidence; None if never reached.");
  m.def(
      "epsilon_for",
      [](const std::string& model, double confidence, double samples, int outcomes) {
        return ConfidenceModel::from_name(model).epsilon_for(confidence, samples, outcomes);
      },
      py::arg("model"), py::arg("confidence"), py::arg("samples"), py::arg("outcomes") = 2,
      "Smallest ε with c(ε, N, k) >= confidence; None if no ε in (0, 1] does.");
}

void bind_hurwicz(py::module_& m) {
  m.def(
      "hurwicz",
      [](py::object lower, py::object upper, double alpha) -> py::object {
        checked_alpha(alpha);
        if (PyFloat_Check(lower.ptr()) && PyFloat_Check(upper.ptr())) {
          return py::float_(hurwicz(PyFloat_AS_DOUBLE(lower.ptr()), PyFloat_AS_DOUBLE(upper.ptr()), alpha));
        }
        const auto lo = py::array_t<double, py::array::forcecast>::ensure(lower);
        const auto hi = py::array_t<double, py::array::forcecast>::ensure(upper);
        if (!lo || !hi) throw py::type_error("hurwicz: lower and upper must be numbers or arrays of numbers");
        if (lo.ndim() == 0 && hi.ndim() == 0) return py::float_(hurwicz(*lo.data(), *hi.data(), alpha));
        auto vectorized = py::vectorize([alpha](double l, double u) { return hurwicz(l, u, alpha); });
        return vectorized(lo, hi);
      },
      py::arg("lower"), py::arg("upper"), py::arg("alpha"),
      R"doc(The α-Hurwicz criterion, paper Eq. 3: H = (1 - α)·lower + α·upper, α ∈ [0, 1].

α = 0 is robust (the lower bound decides), α = 1 optimistic. Numbers or numpy arrays.)doc");
  m.def(
      "hurwicz_argmax",
      [](const std::vector<std::pair<double, double>>& bounds, double alpha) {
        checked_alpha(alpha);
        if (bounds.empty()) throw_invalid("bounds", "[]", "must not be empty");
        std::vector<Interval> intervals;
        for (const auto& [lo, hi] : bounds) intervals.push_back({lo, hi});
        return hurwicz_argmax(intervals, alpha);
      },
      py::arg("bounds"), py::arg("alpha"),
      "Index of the (lower, upper) pair with the greatest H (the first on ties).");
}

}  // namespace

void bind_core(py::module_& m) {
  bind_rng(m);
  bind_mass_functions(m);
  bind_confidence(m);
  bind_hurwicz(m);
}

}  // namespace aags::python
