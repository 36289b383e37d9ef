// libFuzzer harness: the decision-graph reader behind `aags inspect` (aags/inspect.hpp,
// docs/INSPECT.md).
//
// The input is the bytes of a graph file. aags::inspect::parse_decision_graph must either
// throw aags::InvalidArgument (the one-line error of `aags inspect`, exit 2) or return a
// graph that keeps every promise the page relies on, checked here independently of the
// validator: node and edge ids are their positions, every id points into range, each edge
// is listed by exactly its own node, successor counts sum to the edge's count, masses lie in
// [0, 1] (any finite value for the literal pseudo-inverse) and sum to 1 with the frame. The
// page of an accepted graph is rendered, must hold exactly the template's </script> and
// <!-- (no graph string can close the data block or open markup), and its data block must
// parse back to the graph. Any other exception, a crash, a sanitizer report or a hang
// (libFuzzer -timeout) is a finding.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "aags/error.hpp"
#include "aags/inspect.hpp"
#include "fuzz_input.hpp"

namespace {

using aags::fuzz::require;
using nlohmann::json;
constexpr const char* kHarness = "decision_graph_fuzz";

std::size_t occurrences(std::string_view text, std::string_view needle) {
  std::size_t n = 0;
  for (std::size_t at = text.find(needle); at != std::string_view::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

bool is_id(const json& value, std::size_t size) {
  return value.is_number_integer() && value.get<std::int64_t>() >= 0 && value.get<std::uint64_t>() < size;
}

void check_belief(const json& belief, std::size_t outcomes) {
  if (belief.is_null()) return;
  const bool signed_masses = belief["method"] == "pinv";
  double total = belief["frame_mass"].get<double>();
  require(total >= -1e-6 && total <= 1.0 + 1e-6, kHarness, "frame mass in [0, 1]", total);
  for (const json& set : belief["focal_sets"]) {
    for (const json& o : set["outcomes"]) require(is_id(o, outcomes), kHarness, "focal-set outcome in range");
    const double m = set["mass"].get<double>();
    require(std::isfinite(m), kHarness, "finite mass", m);
    if (!signed_masses) require(m >= -1e-6 && m <= 1.0 + 1e-6, kHarness, "mass in [0, 1]", m);
    total += m;
  }
  require(std::abs(total - 1.0) <= 1e-6, kHarness, "masses sum to 1", total, 1.0);
}

// The promises of a validated graph, checked without the validator's code.
void check_graph(const json& graph) {
  const json& nodes = graph["nodes"];
  const json& edges = graph["edges"];
  require(!nodes.empty() && is_id(graph["root"], nodes.size()), kHarness, "root in range");
  std::vector<int> listed(edges.size(), -1);
  for (std::size_t n = 0; n < nodes.size(); ++n) {
    require(nodes[n]["id"] == json(n), kHarness, "node id is its position", static_cast<double>(n));
    for (const json& e : nodes[n]["edges"]) {
      require(is_id(e, edges.size()), kHarness, "node's edge in range");
      require(listed[e.get<std::size_t>()] == -1, kHarness, "edge listed once");
      listed[e.get<std::size_t>()] = static_cast<int>(n);
    }
  }
  for (std::size_t e = 0; e < edges.size(); ++e) {
    const json& edge = edges[e];
    require(edge["id"] == json(e), kHarness, "edge id is its position", static_cast<double>(e));
    require(listed[e] >= 0 && edge["node"] == json(listed[e]), kHarness, "edge listed by its own node");
    std::uint64_t total = 0;
    bool counted = true;
    for (const json& s : edge["successors"]) {
      require(is_id(s["node"], nodes.size()), kHarness, "successor in range");
      if (s["count"].is_null()) counted = false;
      else total += s["count"].get<std::uint64_t>();
    }
    require(!counted || total == edge["count"].get<std::uint64_t>(), kHarness, "successor counts sum to N");
    check_belief(edge["belief"], edge["successors"].size());
  }
}

void check_page(const json& graph) {
  static const json minimal = json::parse(
      R"({"schema_version":1,"planner":"uct","structure":"tree","value_name":"mean","config":{},"v_min":0,"v_max":1,
          "environment":null,"decision":{"action":0,"samples":0,"nodes":1,"trajectories":0,"node_limit_reached":false},
          "root":0,"nodes":[{"id":0,"depth":0,"state":{},"lower":null,"upper":null,"visits":0,"terminal":true,
          "chosen_action":null,"edges":[]}],"edges":[]})");
  static const std::string reference = aags::inspect::inspector_html(minimal);
  const std::string page = aags::inspect::inspector_html(graph);
  require(occurrences(page, "</script") == occurrences(reference, "</script"), kHarness,
          "the page has the template's </script> tags only");
  require(occurrences(page, "<!--") == occurrences(reference, "<!--"), kHarness, "the page has the template's comments only");
  const std::string open = "<script type=\"application/json\" id=\"aags-graph\">";
  const std::size_t begin = page.find(open) + open.size();
  const std::size_t end = page.find("</script>", begin);
  require(json::parse(page.substr(begin, end - begin)) == graph, kHarness, "the data block parses back to the graph");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  json graph;
  try {
    graph = aags::inspect::parse_decision_graph("fuzz input", text);
  } catch (const aags::InvalidArgument& error) {
    require(std::string_view(error.what()).starts_with("fuzz input: "), kHarness, "the error names the file");
    return 0;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "%s: parse_decision_graph threw something other than aags::InvalidArgument: %s\n", kHarness,
                 error.what());
    std::abort();
  }
  check_graph(graph);
  check_page(graph);
  return 0;
}
