#pragma once
// The decision graph: a planner's last search as JSON, for `aags plan --graph`, Python's
// planner.last_graph() and `aags inspect` (schema "schema_version": 1, docs/INSPECT.md).
//
//   decision_graph_json(model, planner, decision, summary, environment)
//
// reads only the planners' public read-only views of their last search. Everything that
// depends on one planner's storage is in the three `export_search` overloads below (AAGS,
// GBOP: the shared SearchGraph; UCT: its own tree), so a change of a planner's storage is
// confined to one small function. AAGS's belief function of an edge is recomputed from the
// edge's counts with the planner's own dist2belief options and confidence model
// (docs/ALGORITHMS.md §3, §4): the same function of the counts the planner used.
//
// A state summary is any callable State -> JSON object (concept StateSummary); the schema
// knows {"x", "y", "heading"} (poses, drawn by the inspector's grid panel) and {"text"}.
// position_summary(env) gives the built-in environments' poses from env.position(state)
// and the state's heading() where it has one.

#include <algorithm>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "aags/confidence.hpp"
#include "aags/dist2belief.hpp"
#include "aags/hurwicz.hpp"
#include "aags/model.hpp"
#include "aags/planners/aags.hpp"
#include "aags/planners/decision.hpp"
#include "aags/planners/gbop.hpp"
#include "aags/planners/decision_json.hpp"  // decision_summary_json
#include "aags/planners/search_graph.hpp"
#include "aags/planners/uct.hpp"
#include "aags/planners/value_bounds.hpp"

namespace aags {

inline constexpr int kDecisionGraphSchemaVersion = 1;

template <class F, class State>
concept StateSummary = requires(const F& f, const State& s) {
  { f(s) } -> std::convertible_to<nlohmann::ordered_json>;
};

// {"x", "y"} from env.position(state), plus "heading" when the state has heading().
template <class Env>
auto position_summary(const Env& env) {
  return [&env](const typename Env::State& state) {
    const auto cell = env.position(state);
    nlohmann::ordered_json summary{{"x", cell.x}, {"y", cell.y}};
    if constexpr (requires { state.heading(); }) summary["heading"] = state.heading();
    return summary;
  };
}

namespace decision_graph_detail {

using Json = nlohmann::ordered_json;

inline Json nullable(bool present, double value) { return present ? Json(value) : Json(nullptr); }

// Depth from the root (breadth-first over the successor lists); null for a node the root
// cannot reach (a reused graph keeps earlier decisions' nodes).
inline std::vector<Json> depths(std::size_t num_nodes, std::size_t root,
                                const std::vector<std::vector<std::size_t>>& successors) {
  std::vector<Json> depth(num_nodes, Json(nullptr));
  if (root >= num_nodes) return depth;
  std::vector<std::size_t> level(num_nodes, SIZE_MAX);
  std::deque<std::size_t> queue{root};
  level[root] = 0;
  while (!queue.empty()) {
    const std::size_t n = queue.front();
    queue.pop_front();
    for (std::size_t next : successors[n]) {
      if (level[next] != SIZE_MAX) continue;
      level[next] = level[n] + 1;
      queue.push_back(next);
    }
  }
  for (std::size_t n = 0; n < num_nodes; ++n) {
    if (level[n] != SIZE_MAX) depth[n] = level[n];
  }
  return depth;
}

inline void set_depths(Json& nodes, std::size_t root, const std::vector<std::vector<std::size_t>>& successors) {
  const std::vector<Json> depth = depths(nodes.size(), root, successors);
  for (std::size_t n = 0; n < nodes.size(); ++n) nodes[n]["depth"] = depth[n];
}

// The belief function of an AAGS edge as the schema writes it: focal sets other than the
// frame Θ ∪ {L, U} with their outcomes as successor indices (a merged cell stands for all
// its members), and the frame's mass on its own.
inline Json belief_json(const BeliefFunction& belief, const std::string& method) {
  const MassFunction& mass = belief.mass();
  const std::size_t outcomes = belief.num_outcomes();
  Json focal_sets = Json::array();
  double frame_mass = 0.0;
  for (std::size_t f = 0; f < mass.size(); ++f) {
    const FocalSet set = mass.focal_sets()[f];
    if (set == mass.frame()) {
      frame_mass += mass.masses()[f];
      continue;
    }
    Json members = Json::array();
    for (std::size_t i = 0; i < outcomes; ++i) {
      if ((set.outcomes >> belief.cell_of(i)) & 1U) members.push_back(i);
    }
    Json phantoms = Json::array();
    if (set.phantoms & kPhantomLower) phantoms.push_back("L");
    if (set.phantoms & kPhantomUpper) phantoms.push_back("U");
    focal_sets.push_back(Json{{"outcomes", std::move(members)}, {"phantoms", std::move(phantoms)},
                              {"mass", mass.masses()[f]}});
  }
  return Json{{"method", method}, {"confidence", belief.confidence()}, {"merged", belief.merged()},
              {"focal_sets", std::move(focal_sets)}, {"frame_mass", frame_mass}};
}

// Bounds of the graph planners; UCT has none (its export overwrites them with null).
template <class Planner>
Interval node_bounds_of(const Planner& planner, NodeId n) {
  if constexpr (requires { planner.node_bounds(n); }) return planner.node_bounds(n);
  return {0.0, 0.0};
}
template <class Planner>
Interval edge_bounds_of(const Planner& planner, EdgeId e) {
  if constexpr (requires { planner.edge_bounds(e); }) return planner.edge_bounds(e);
  return {0.0, 0.0};
}

// What AAGS, GBOP and UCT share: nodes and edges of the SearchGraph with L, U, Q⁻, Q⁺ and the
// successors. `edge_extra(json, edge_id, node, action_index)` fills the planner's own
// fields (known, value, belief); `node_extra(json, node)` the node's (chosen_action).
template <class Planner, class Summary, class EdgeExtra, class NodeExtra>
Json export_search_graph(const Planner& planner, const Summary& summary, EdgeExtra&& edge_extra,
                         NodeExtra&& node_extra) {
  const auto& graph = planner.graph();
  Json nodes = Json::array();
  Json edges = Json::array();
  std::vector<std::vector<std::size_t>> successors(graph.size());
  for (NodeId n = 0; n < graph.size(); ++n) {
    const Interval bounds = node_bounds_of(planner, n);
    Json node_edges = Json::array();
    std::uint64_t visits = 0;
    for (std::size_t a = 0; a < graph.num_actions(n); ++a) {
      const EdgeId id = graph.edge_id(n, a);
      const Edge& edge = graph.edge(id);
      const Interval q = edge_bounds_of(planner, id);
      visits += edge.count;
      Json outcome_list = Json::array();
      for (const Successor& o : edge.successors) {
        outcome_list.push_back(
            Json{{"node", o.node}, {"count", o.count}, {"mean_reward", o.mean_reward}, {"terminal", o.terminal}});
        successors[n].push_back(o.node);
      }
      Json e{{"id", id},          {"node", n},          {"action_index", a}, {"action", graph.actions(n)[a]},
             {"count", edge.count}, {"known", nullptr},  {"lower", q.lower},   {"upper", q.upper},
             {"value", nullptr},  {"successors", std::move(outcome_list)}, {"belief", nullptr}};
      edge_extra(e, id, n, a);
      edges.push_back(std::move(e));
      node_edges.push_back(id);
    }
    Json node{{"id", n},           {"depth", nullptr},   {"state", summary(graph.state(n))},
              {"lower", bounds.lower}, {"upper", bounds.upper}, {"visits", visits},
              {"terminal", graph.num_actions(n) == 0}, {"chosen_action", nullptr}, {"edges", std::move(node_edges)}};
    node_extra(node, n);
    nodes.push_back(std::move(node));
  }
  set_depths(nodes, planner.root(), successors);
  return Json{{"structure", "graph"}, {"root", planner.root()}, {"nodes", std::move(nodes)}, {"edges", std::move(edges)}};
}

// ---- Planner-specific access: one small function per planner ------------------------

template <class M, class Summary>
Json export_search(const AagsPlanner<M>& planner, const Summary& summary) {
  const AagsConfig& config = planner.config();
  Dist2Belief dist2belief(config.dist2belief_options(), ConfidenceModel::from_name(config.confidence_model));
  std::vector<std::uint64_t> counts;
  Json search = export_search_graph(
      planner, summary,
      [&](Json& e, EdgeId id, NodeId, std::size_t) {
        const Edge& edge = planner.graph().edge(id);
        const Interval q = planner.edge_bounds(id);
        e["known"] = planner.known(id);
        e["value"] = hurwicz(q.lower, q.upper, config.alpha);
        if (edge.count == 0) return;
        counts.clear();
        for (const Successor& o : edge.successors) counts.push_back(o.count);
        e["belief"] = belief_json(dist2belief(counts), config.dist2belief);
      },
      [&](Json& node, NodeId n) {
        if (planner.graph().num_actions(n) > 0) node["chosen_action"] = planner.chosen_action(n);
      });
  search["planner"] = "aags";
  search["value_name"] = "H";
  return search;
}

template <class M, class Summary>
Json export_search(const GbopPlanner<M>& planner, const Summary& summary) {
  Json search = export_search_graph(
      planner, summary, [&](Json& e, EdgeId id, NodeId, std::size_t) { e["value"] = planner.edge_bounds(id).lower; },
      [](Json&, NodeId) {});
  search["planner"] = "gbop";
  search["value_name"] = "Q-";
  return search;
}

// UCT's tree, on the same storage as the graph planners (one node per sampled history):
// an edge's count is N(s, a), the simulations backed up through it, and its value the mean
// return Q(s, a); UCT keeps no bounds, so node and edge bounds are null.
template <class M, class Summary>
Json export_search(const UctPlanner<M>& planner, const Summary& summary) {
  Json search = export_search_graph(
      planner, summary,
      [&](Json& e, EdgeId id, NodeId, std::size_t) {
        const std::uint64_t visits = planner.edge_visits(id);
        const Json mean = nullable(visits > 0, planner.edge_mean(id));
        e["count"] = visits;
        e["lower"] = mean;
        e["upper"] = mean;
        e["value"] = mean;
      },
      [](Json& node, NodeId) {
        node["lower"] = nullptr;
        node["upper"] = nullptr;
      });
  search["structure"] = "tree";
  search["planner"] = "uct";
  search["value_name"] = "mean";
  return search;
}

}  // namespace decision_graph_detail

// The decision graph of `planner`'s last search, which produced `decision`, on `model`.
// `environment`: null or the environment's view for the inspector (aags/inspect.hpp).
template <class M, class Planner, class Summary>
  requires StateSummary<Summary, typename M::State>
nlohmann::ordered_json decision_graph_json(const M& model, const Planner& planner, const Decision& decision,
                                           const Summary& summary,
                                           nlohmann::ordered_json environment = nullptr) {
  using decision_graph_detail::Json;
  Json search = decision_graph_detail::export_search(planner, summary);
  const Interval values = value_range(model, planner.config().gamma, planner.config().value_bounds);
  // AAGS: what the phantoms L and U of its belief functions were worth (docs/INSPECT.md).
  Json phantoms = nullptr;
  if constexpr (requires { planner.phantom_values(); }) {
    const Interval p = planner.phantom_values();
    phantoms = Json::array({p.lower, p.upper});
  }
  return Json{{"schema_version", kDecisionGraphSchemaVersion},
              {"planner", search["planner"]},
              {"structure", search["structure"]},
              {"value_name", search["value_name"]},
              {"config", planner.config().to_json()},
              {"v_min", values.lower},
              {"v_max", values.upper},
              {"phantom_values", std::move(phantoms)},
              {"environment", std::move(environment)},
              {"decision", decision_summary_json(decision)},
              {"root", search["root"]},
              {"nodes", std::move(search["nodes"])},
              {"edges", std::move(search["edges"])}};
}

}  // namespace aags
