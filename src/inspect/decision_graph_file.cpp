// Reading and validating decision-graph files (aags/inspect.hpp; schema: docs/INSPECT.md).
#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "aags/error.hpp"
#include "aags/experiment/files.hpp"
#include "aags/inspect.hpp"

namespace aags::inspect {
namespace {

using nlohmann::json;

constexpr double kMassTolerance = 1e-6;  // |Σ masses - 1|; the planner's own sums are exact to ~1e-15
constexpr std::int64_t kMaxGridSide = 4096;

// The value as the message shows it: its JSON, cut to a readable length.
std::string shown(const json& value) {
  std::string text = value.dump(-1, ' ', false, json::error_handler_t::replace);
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return text;
}

// Checks one document, naming the path of the first bad field ("edges[3].successors[0].node").
class Validator {
 public:
  explicit Validator(std::string_view source) : source_(source) {}

  [[noreturn]] void fail(const std::string& path, const json& value, std::string_view allowed) const {
    throw_invalid(std::string(source_) + ": " + path, shown(value), allowed);
  }

  const json& member(const json& object, const std::string& path, const char* key) const {
    const auto it = object.find(key);
    if (it == object.end()) {
      throw InvalidArgument(std::string(source_) + ": " + join(path, key) + " is missing (schema: docs/INSPECT.md)");
    }
    return *it;
  }
  static std::string join(const std::string& path, const char* key) { return path.empty() ? key : path + "." + key; }
  static std::string index(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

  const json& object(const json& parent, const std::string& path, const char* key) const {
    const json& value = member(parent, path, key);
    if (!value.is_object()) fail(join(path, key), value, "expected a JSON object");
    return value;
  }
  const json& array(const json& parent, const std::string& path, const char* key) const {
    const json& value = member(parent, path, key);
    if (!value.is_array()) fail(join(path, key), value, "expected a JSON array");
    return value;
  }
  std::int64_t integer(const json& value, const std::string& path, std::int64_t low, std::int64_t high) const {
    const std::string allowed = "expected an integer in [" + std::to_string(low) + ", " + std::to_string(high) + "]";
    if (value.is_number_unsigned()) {
      if (value.get<std::uint64_t>() > static_cast<std::uint64_t>(high)) fail(path, value, allowed);
      return static_cast<std::int64_t>(value.get<std::uint64_t>());
    }
    if (!value.is_number_integer()) fail(path, value, allowed);
    const auto v = value.get<std::int64_t>();
    if (v < low || v > high) fail(path, value, allowed);
    return v;
  }
  // A JSON integer >= 0 (parsed text gives unsigned, a document built in code may hold signed).
  static bool whole(const json& value) {
    return value.is_number_unsigned() || (value.is_number_integer() && value.get<std::int64_t>() >= 0);
  }
  std::uint64_t count(const json& value, const std::string& path) const {
    if (!whole(value)) fail(path, value, "expected a whole number >= 0");
    return value.get<std::uint64_t>();
  }
  std::size_t id(const json& value, const std::string& path, std::size_t size, const char* what) const {
    if (!whole(value) || value.get<std::uint64_t>() >= size) {
      fail(path, value, std::string("expected ") + what + " id in [0, " + std::to_string(size) + ")");
    }
    return static_cast<std::size_t>(value.get<std::uint64_t>());
  }
  double number(const json& value, const std::string& path) const {
    if (!value.is_number()) fail(path, value, "expected a number");
    return value.get<double>();
  }
  void nullable_number(const json& value, const std::string& path) const {
    if (!value.is_null() && !value.is_number()) fail(path, value, "expected a number or null");
  }
  void nullable_bool(const json& value, const std::string& path) const {
    if (!value.is_null() && !value.is_boolean()) fail(path, value, "expected true, false or null");
  }
  void boolean(const json& value, const std::string& path) const {
    if (!value.is_boolean()) fail(path, value, "expected true or false");
  }
  void one_of(const json& value, const std::string& path, std::initializer_list<const char*> allowed) const {
    std::string list;
    for (const char* a : allowed) {
      if (value.is_string() && value.get<std::string>() == a) return;
      list += std::string(list.empty() ? "" : ", ") + a;
    }
    fail(path, value, "expected one of " + list);
  }

  void run(const json& graph) {
    if (!graph.is_object()) fail("document", graph, "expected a JSON object (a decision graph, docs/INSPECT.md)");
    const json& version = member(graph, "", "schema_version");
    if (!version.is_number_integer() || version.get<std::int64_t>() != 1) {
      fail("schema_version", version, "expected 1 (this aags reads decision graphs of schema version 1)");
    }
    one_of(member(graph, "", "planner"), "planner", {"aags", "gbop", "uct"});
    one_of(member(graph, "", "structure"), "structure", {"graph", "tree"});
    one_of(member(graph, "", "value_name"), "value_name", {"H", "Q-", "mean"});
    object(graph, "", "config");
    const double v_min = number(member(graph, "", "v_min"), "v_min");
    const double v_max = number(member(graph, "", "v_max"), "v_max");
    if (!(v_min <= v_max)) fail("v_max", graph["v_max"], "expected v_max >= v_min");
    // Optional (files written before it have none): AAGS's phantom values [L, U].
    if (graph.contains("phantom_values") && !graph["phantom_values"].is_null()) {
      const json& p = graph["phantom_values"];
      const bool pair = p.is_array() && p.size() == 2 && p[0].is_number() && p[1].is_number();
      if (!pair || !(v_min <= p[0].get<double>() && p[0].get<double>() <= p[1].get<double>() && p[1].get<double>() <= v_max)) {
        fail("phantom_values", p, "expected null or [L, U], numbers with v_min <= L <= U <= v_max");
      }
    }
    check_environment(member(graph, "", "environment"));
    check_decision(object(graph, "", "decision"));
    const json& nodes = array(graph, "", "nodes");
    const json& edges = array(graph, "", "edges");
    if (nodes.empty()) fail("nodes", nodes, "expected at least the root node");
    const std::size_t root = id(member(graph, "", "root"), "root", nodes.size(), "a node");
    owner_.assign(edges.size(), kUnlisted);
    for (std::size_t n = 0; n < nodes.size(); ++n) check_node(nodes[n], index("nodes", n), n, nodes.size(), edges.size());
    if (!nodes[root]["depth"].is_number() || nodes[root]["depth"].get<std::int64_t>() != 0) {
      fail(index("nodes", root) + ".depth", nodes[root]["depth"], "expected 0 (the root)");
    }
    for (std::size_t e = 0; e < edges.size(); ++e) check_edge(edges[e], index("edges", e), e, nodes.size());
  }

 private:
  static constexpr std::size_t kUnlisted = std::numeric_limits<std::size_t>::max();

  void check_environment(const json& env) const {
    if (env.is_null()) return;
    if (!env.is_object()) fail("environment", env, "expected a JSON object or null");
    const json& name = member(env, "environment", "name");
    if (!name.is_string()) fail("environment.name", name, "expected a string");
    integer(member(env, "environment", "width"), "environment.width", 1, kMaxGridSide);
    integer(member(env, "environment", "height"), "environment.height", 1, kMaxGridSide);
    for (const char* key : {"goal", "trap"}) {
      const auto it = env.find(key);
      if (it == env.end() || it->is_null()) continue;
      const std::string path = join("environment", key);
      if (!it->is_array() || it->size() != 2) fail(path, *it, "expected [x, y] or null");
      for (std::size_t i = 0; i < 2; ++i) integer((*it)[i], index(path, i), -kMaxGridSide, kMaxGridSide);
    }
    if (const auto it = env.find("reef"); it != env.end()) one_of(*it, "environment.reef", {"border", "none"});
    if (const auto it = env.find("heading_vectors"); it != env.end()) {
      if (!it->is_array() || it->size() > 16) fail("environment.heading_vectors", *it, "expected at most 16 [dx, dy]");
      for (std::size_t h = 0; h < it->size(); ++h) {
        const json& v = (*it)[h];
        const std::string path = index("environment.heading_vectors", h);
        if (!v.is_array() || v.size() != 2) fail(path, v, "expected [dx, dy]");
        for (std::size_t i = 0; i < 2; ++i) integer(v[i], index(path, i), -1, 1);
      }
    }
  }

  void check_decision(const json& decision) const {
    integer(member(decision, "decision", "action"), "decision.action", std::numeric_limits<int>::min(),
            std::numeric_limits<int>::max());
    for (const char* key : {"samples", "nodes", "trajectories"}) count(member(decision, "decision", key), join("decision", key));
    boolean(member(decision, "decision", "node_limit_reached"), "decision.node_limit_reached");
  }

  void check_state(const json& state, const std::string& path) const {
    if (!state.is_object()) fail(path, state, "expected a JSON object ({\"x\", \"y\", \"heading\"} or {\"text\"})");
    for (const char* key : {"x", "y"}) {
      if (const auto it = state.find(key); it != state.end()) integer(*it, join(path, key), -kMaxGridSide, kMaxGridSide);
    }
    if (const auto it = state.find("heading"); it != state.end()) integer(*it, join(path, "heading"), 0, 15);
    if (const auto it = state.find("text"); it != state.end() && !it->is_string()) {
      fail(join(path, "text"), *it, "expected a string");
    }
  }

  void check_node(const json& node, const std::string& path, std::size_t n, std::size_t num_nodes,
                  std::size_t num_edges) {
    if (!node.is_object()) fail(path, node, "expected a JSON object");
    if (id(member(node, path, "id"), join(path, "id"), num_nodes, "a node") != n) {
      fail(join(path, "id"), node["id"], "expected " + std::to_string(n) + " (nodes are listed in id order)");
    }
    const json& depth = member(node, path, "depth");
    if (!depth.is_null()) integer(depth, join(path, "depth"), 0, static_cast<std::int64_t>(num_nodes));
    check_state(member(node, path, "state"), join(path, "state"));
    nullable_number(member(node, path, "lower"), join(path, "lower"));
    nullable_number(member(node, path, "upper"), join(path, "upper"));
    count(member(node, path, "visits"), join(path, "visits"));
    boolean(member(node, path, "terminal"), join(path, "terminal"));
    const json& node_edges = array(node, path, "edges");
    for (std::size_t i = 0; i < node_edges.size(); ++i) {
      const std::string edge_path = index(join(path, "edges"), i);
      const std::size_t e = id(node_edges[i], edge_path, num_edges, "an edge");
      if (owner_[e] != kUnlisted) fail(edge_path, node_edges[i], "expected an edge no node lists yet");
      owner_[e] = n;
    }
    const json& chosen = member(node, path, "chosen_action");
    if (!chosen.is_null()) id(chosen, join(path, "chosen_action"), node_edges.size(), "an action index (of the node's edges) as");
  }

  void check_edge(const json& edge, const std::string& path, std::size_t e, std::size_t num_nodes) const {
    if (!edge.is_object()) fail(path, edge, "expected a JSON object");
    if (member(edge, path, "id") != json(e)) fail(join(path, "id"), edge["id"], "expected " + std::to_string(e) + " (edges are listed in id order)");
    const json& node = member(edge, path, "node");
    if (owner_[e] == kUnlisted) fail(path, json(e), "expected an edge listed by its node's \"edges\"");
    if (id(node, join(path, "node"), num_nodes, "a node") != owner_[e]) {
      fail(join(path, "node"), node, "expected " + std::to_string(owner_[e]) + ", the node whose \"edges\" list it");
    }
    count(member(edge, path, "action_index"), join(path, "action_index"));
    integer(member(edge, path, "action"), join(path, "action"), std::numeric_limits<int>::min(),
            std::numeric_limits<int>::max());
    const std::uint64_t n = count(member(edge, path, "count"), join(path, "count"));
    nullable_bool(member(edge, path, "known"), join(path, "known"));
    for (const char* key : {"lower", "upper", "value"}) nullable_number(member(edge, path, key), join(path, key));
    const json& successors = array(edge, path, "successors");
    bool all_counted = true;
    std::uint64_t total = 0;
    for (std::size_t i = 0; i < successors.size(); ++i) {
      const std::string s_path = index(join(path, "successors"), i);
      const json& s = successors[i];
      if (!s.is_object()) fail(s_path, s, "expected a JSON object");
      id(member(s, s_path, "node"), join(s_path, "node"), num_nodes, "a node");
      const json& c = member(s, s_path, "count");
      if (c.is_null()) {
        all_counted = false;
      } else {
        const std::uint64_t k = count(c, join(s_path, "count"));
        if (k == 0 || k > std::numeric_limits<std::uint64_t>::max() - total) fail(join(s_path, "count"), c, "expected a count >= 1 whose sum with the others fits 64 bits");
        total += k;
      }
      nullable_number(member(s, s_path, "mean_reward"), join(s_path, "mean_reward"));
      nullable_bool(member(s, s_path, "terminal"), join(s_path, "terminal"));
    }
    if (all_counted && total != n) {
      fail(join(path, "count"), edge["count"], "expected the sum of the successors' counts, " + std::to_string(total));
    }
    const json& belief = member(edge, path, "belief");
    if (!belief.is_null()) check_belief(belief, join(path, "belief"), successors.size());
  }

  void check_belief(const json& belief, const std::string& path, std::size_t outcomes) const {
    if (!belief.is_object()) fail(path, belief, "expected a JSON object or null");
    if (outcomes == 0) fail(path, belief, "expected null for an edge without successors");
    const json& method = member(belief, path, "method");
    one_of(method, join(path, "method"), {"nonneg", "pinv"});
    const bool signed_masses = method == "pinv";  // the literal pseudo-inverse has negative masses on purpose
    const double c = number(member(belief, path, "confidence"), join(path, "confidence"));
    if (!(c >= 0.0 && c <= 1.0)) fail(join(path, "confidence"), belief["confidence"], "expected a number in [0, 1]");
    boolean(member(belief, path, "merged"), join(path, "merged"));
    const json& sets = array(belief, path, "focal_sets");
    double total = mass(member(belief, path, "frame_mass"), join(path, "frame_mass"), false);
    for (std::size_t f = 0; f < sets.size(); ++f) {
      const std::string f_path = index(join(path, "focal_sets"), f);
      const json& set = sets[f];
      if (!set.is_object()) fail(f_path, set, "expected a JSON object");
      const json& members = array(set, f_path, "outcomes");
      std::size_t previous = 0;
      for (std::size_t i = 0; i < members.size(); ++i) {
        const std::size_t o = id(members[i], index(join(f_path, "outcomes"), i), outcomes, "a successor index as");
        if (i > 0 && o <= previous) fail(index(join(f_path, "outcomes"), i), members[i], "expected increasing successor indices");
        previous = o;
      }
      const json& phantoms = array(set, f_path, "phantoms");
      std::set<std::string> seen;
      for (std::size_t i = 0; i < phantoms.size(); ++i) {
        const std::string p_path = index(join(f_path, "phantoms"), i);
        one_of(phantoms[i], p_path, {"L", "U"});
        if (!seen.insert(phantoms[i].get<std::string>()).second) fail(p_path, phantoms[i], "expected each phantom once");
      }
      if (members.empty() && phantoms.empty()) fail(f_path, set, "expected a non-empty focal set");
      total += mass(member(set, f_path, "mass"), join(f_path, "mass"), signed_masses);
    }
    if (!(std::abs(total - 1.0) <= kMassTolerance)) {
      fail(join(path, "focal_sets"), json(total), "expected masses (with frame_mass) summing to 1");
    }
  }

  double mass(const json& value, const std::string& path, bool signed_allowed) const {
    const double m = number(value, path);
    if (signed_allowed) {
      if (!(std::abs(m) <= 1e6)) fail(path, value, "expected a mass of magnitude at most 1e6");
    } else if (!(m >= -kMassTolerance && m <= 1.0 + kMassTolerance)) {
      fail(path, value, "expected a mass in [0, 1]");
    }
    return m;
  }

  std::string_view source_;
  std::vector<std::size_t> owner_;  // per edge: the node whose "edges" list it
};

}  // namespace

void validate_decision_graph(const nlohmann::json& graph, std::string_view source) { Validator(source).run(graph); }

nlohmann::json parse_decision_graph(std::string_view source, const std::string& text) {
  nlohmann::json graph;
  try {
    graph = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& error) {
    // "[json.exception.parse_error.101] parse error at line L, column C: <detail>" -> <detail>
    std::string detail = error.what();
    const std::size_t colon = detail.find(": ", detail.find("parse error"));
    if (colon != std::string::npos) detail = detail.substr(colon + 2);
    throw InvalidArgument(std::string(source) + ": not a decision graph: malformed or truncated JSON at " +
                          experiment::line_column(text, error.byte) + ": " + detail);
  } catch (const nlohmann::json::out_of_range&) {  // a number beyond the double range, e.g. 1e999
    throw InvalidArgument(std::string(source) + ": not a decision graph: a JSON number is out of range");
  }
  validate_decision_graph(graph, source);
  return graph;
}

nlohmann::json read_decision_graph(const std::filesystem::path& path) {
  return parse_decision_graph(path.string(), experiment::read_text_file("graph file", path));
}

}  // namespace aags::inspect
