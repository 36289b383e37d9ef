#pragma once
// planner.last_graph(): the decision graph of the planner's last plan() (docs/INSPECT.md,
// aags/planners/decision_graph.hpp), shared by planners.cpp (Python simulators: states are
// summarised by their repr) and planners_env.cpp (built-in environments: poses).

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "aags/planners/decision_graph.hpp"
#include "bindings.hpp"

namespace aags::python {

inline constexpr std::size_t kMaxStateText = 500;  // bytes of a repr kept in the graph

// repr(value) as UTF-8 (characters UTF-8 cannot hold, e.g. lone surrogates, backslash-escaped),
// cut at kMaxStateText bytes on a character boundary with "…" appended. The GIL must be held.
inline std::string state_repr(py::handle value) {
  const py::object repr = py::reinterpret_steal<py::object>(PyObject_Repr(value.ptr()));
  if (!repr) throw py::error_already_set();
  const py::object bytes =
      py::reinterpret_steal<py::object>(PyUnicode_AsEncodedString(repr.ptr(), "utf-8", "backslashreplace"));
  if (!bytes) throw py::error_already_set();
  std::string text(PyBytes_AS_STRING(bytes.ptr()), static_cast<std::size_t>(PyBytes_GET_SIZE(bytes.ptr())));
  if (text.size() <= kMaxStateText) return text;
  std::size_t cut = kMaxStateText;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;  // not inside a character
  return text.substr(0, cut) + "\u2026";
}

// The graph of `planner`'s search that produced `last`; ValueError when there is none.
template <class M, class Planner, class Summary>
nlohmann::ordered_json last_graph_json(const M& model, const Planner& planner, const std::optional<Decision>& last,
                                       const Summary& summary, nlohmann::ordered_json environment = nullptr) {
  if (!last) {
    throw py::value_error("last_graph(): no decision to show: call plan(state) first (reset() and run_episode() "
                          "clear the last decision)");
  }
  return decision_graph_json(model, planner, *last, summary, std::move(environment));
}

}  // namespace aags::python
