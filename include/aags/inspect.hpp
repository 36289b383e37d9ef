#pragma once
// Decision-graph files (docs/INSPECT.md): the environment's part of a graph, the reader and
// validator behind `aags inspect`, and the self-contained inspector page.
//
// A graph file is the JSON of decision_graph_json (aags/planners/decision_graph.hpp),
// "schema_version": 1. The reader checks everything the page relies on (types, ids in
// range, an edge listed by exactly its own node, successor counts summing to the edge's
// count, belief masses in [0, 1] — any finite value for the literal pseudo-inverse, which
// is negative on purpose — summing to 1 with the frame) and reports the first violation as
// InvalidArgument "<source>: <field> = <value> is invalid: <what is allowed>": one line,
// the file and the place. Unknown keys are ignored (later versions may add fields).

#include <filesystem>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "aags/env/finite_mdp.hpp"
#include "aags/env/grid_world.hpp"
#include "aags/env/sailing.hpp"

namespace aags::inspect {

// {"name", "width", "height", "goal": [x, y], "reef": "border" | "none", "trap": [x, y] | null,
//  "heading_vectors": [[dx, dy], ...] (sailing's 8 headings; empty for a grid world)}.
nlohmann::ordered_json environment_view(const Sailing& env);
nlohmann::ordered_json environment_view(const GridWorld& env, std::string_view name);
// A textbook environment: its cells as position() lays them out (width × rows, or one row).
nlohmann::ordered_json environment_view(const FiniteMdp& env);

// Throws InvalidArgument naming `source` and the first field that breaks the schema.
void validate_decision_graph(const nlohmann::json& graph, std::string_view source);

// JSON text -> validated graph (malformed JSON: the line and column).
nlohmann::json parse_decision_graph(std::string_view source, const std::string& text);

// The file at `path`, read, parsed and validated.
nlohmann::json read_decision_graph(const std::filesystem::path& path);

// One self-contained HTML page (inline CSS and JavaScript, no network) showing `graph`,
// which must have passed validate_decision_graph. Every string of the graph reaches the
// page as data (a JSON script block with <, > and & escaped) and is inserted as text.
std::string inspector_html(const nlohmann::json& graph);

}  // namespace aags::inspect
