// The decision graph (aags/planners/decision_graph.hpp) against the planners' own views and
// an independent dist2belief, its reader and validator (aags/inspect.hpp), the inspector
// page's escaping, and `aags plan --graph` / `aags inspect` through the built binary.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "aags/confidence.hpp"
#include "aags/dist2belief.hpp"
#include "aags/error.hpp"
#include "aags/hurwicz.hpp"
#include "aags/inspect.hpp"
#include "aags/planners/decision_graph.hpp"

#include "cli_runner.hpp"
#include "test_models.hpp"
#include "paper_rules.hpp"

namespace aags {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;
using testing::CountedModel;
using testing::make_attitude;
using testing::make_chain;
using testing::make_stochastic;
using testing::TabularModel;

// The integer states of the tabular models as {"text": "<s>"}.
struct IntSummary {
  nlohmann::ordered_json operator()(const int& s) const { return {{"text", std::to_string(s)}}; }
};
static_assert(StateSummary<IntSummary, int>);

json export_json(const nlohmann::ordered_json& graph) { return json::parse(graph.dump()); }

std::size_t count_of(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (std::size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

// The planner's decision from state 0 and its decision graph, which the reader must accept.
template <class M, class Planner>
std::pair<Decision, json> plan_and_export(const M& model, Planner& planner) {
  const Decision decision = planner.plan(0);
  json graph = export_json(decision_graph_json(model, planner, decision, IntSummary{}));
  EXPECT_NO_THROW(inspect::validate_decision_graph(graph, "test"));
  return {decision, std::move(graph)};
}

// make_attitude: action 0 pays 0.5 and ends (one outcome), action 1 pays 1 or 0 with
// probability 1/2 each and ends. Every successor is terminal, so each edge's bounds are its
// belief function's expectations of the outcome rewards with the phantoms at V_min = 0 and
// V_max = 1/(1-γ) = 20: computed here from an independent dist2belief of the edge's counts.
TEST(DecisionGraph, AagsGraphMatchesViewsAndIndependentBeliefs) {
  const TabularModel model = make_attitude(0.5, 1.0, 0.0, 0.5);
  AagsConfig config = testing::paper_rules();
  config.budget = 40;
  config.seed = 3;
  AagsPlanner<TabularModel> planner(model, config);
  const auto [decision, graph] = plan_and_export(model, planner);

  EXPECT_EQ(graph["schema_version"], 1);
  EXPECT_EQ(graph["planner"], "aags");
  EXPECT_EQ(graph["value_name"], "H");
  EXPECT_DOUBLE_EQ(graph["v_min"].get<double>(), 0.0);
  EXPECT_NEAR(graph["v_max"].get<double>(), 20.0, 1e-9);
  const double v_max = graph["v_max"].get<double>();
  EXPECT_EQ(graph["phantom_values"], json::array({0.0, v_max}));  // the paper's phantoms: the range
  EXPECT_EQ(graph["decision"]["action"], decision.action);
  // Nodes: the root and the terminal successors 1 (known), 2 (high), 3 (low); one action each.
  ASSERT_EQ(graph["nodes"].size(), 4u);
  ASSERT_EQ(graph["edges"].size(), 2u + 3u);
  EXPECT_EQ(graph["root"], 0);
  EXPECT_EQ(graph["nodes"][0]["depth"], 0);
  for (std::size_t n = 1; n < 4; ++n) {
    EXPECT_EQ(graph["nodes"][n]["depth"], 1);
    // Never expanded (reached by terminal transitions only): vacuous [V_min, V_max].
    EXPECT_DOUBLE_EQ(graph["nodes"][n]["lower"].get<double>(), 0.0);
    EXPECT_DOUBLE_EQ(graph["nodes"][n]["upper"].get<double>(), v_max);
  }
  EXPECT_EQ(graph["nodes"][0]["visits"], decision.samples);

  const ConfidenceModel confidence_model = ConfidenceModel::from_name(config.confidence_model);
  const Dist2BeliefOptions options{config.epsilon, config.k_max, Dist2BeliefMethod::kNonNegative};
  for (NodeId n = 0; n < planner.graph().size(); ++n) {
    const json& node = graph["nodes"][n];
    EXPECT_DOUBLE_EQ(node["lower"].get<double>(), planner.node_bounds(n).lower);
    EXPECT_DOUBLE_EQ(node["upper"].get<double>(), planner.node_bounds(n).upper);
  }
  int edges_with_belief = 0;
  for (EdgeId id = 0; id < planner.graph().num_edges(); ++id) {
    const json& e = graph["edges"][id];
    const Edge& edge = planner.graph().edge(id);
    EXPECT_EQ(e["count"], edge.count);
    EXPECT_EQ(e["known"], planner.known(id));
    EXPECT_DOUBLE_EQ(e["lower"].get<double>(), planner.edge_bounds(id).lower);
    EXPECT_DOUBLE_EQ(e["upper"].get<double>(), planner.edge_bounds(id).upper);
    EXPECT_DOUBLE_EQ(e["value"].get<double>(),
                     hurwicz(planner.edge_bounds(id).lower, planner.edge_bounds(id).upper, config.alpha));
    if (edge.count == 0) {
      EXPECT_TRUE(e["belief"].is_null());
      continue;
    }
    ++edges_with_belief;
    // Independent belief: the confidence model's c for (ε, N, k), then dist2belief.
    std::vector<std::uint64_t> counts;
    std::vector<double> rewards;
    for (const json& s : e["successors"]) {
      counts.push_back(s["count"].get<std::uint64_t>());
      rewards.push_back(s["mean_reward"].get<double>());
      EXPECT_TRUE(s["terminal"].get<bool>());
    }
    const int k = static_cast<int>(counts.size());
    const double c = confidence_model.confidence(config.epsilon, static_cast<double>(edge.count), k);
    const BeliefFunction expected = dist2belief(counts, options, c);
    const json& b = e["belief"];
    EXPECT_DOUBLE_EQ(b["confidence"].get<double>(), c);
    double total = b["frame_mass"].get<double>();
    double lower = b["frame_mass"].get<double>() * 0.0;   // the frame holds L: V_min = 0
    double upper = b["frame_mass"].get<double>() * v_max;  // and U: V_max
    for (const json& f : b["focal_sets"]) {
      FocalSet set;
      double min_r = INFINITY, max_r = -INFINITY;
      for (const json& i : f["outcomes"]) {
        set.outcomes |= OutcomeMask{1} << i.get<int>();
        min_r = std::min(min_r, rewards[i.get<std::size_t>()]);
        max_r = std::max(max_r, rewards[i.get<std::size_t>()]);
      }
      EXPECT_TRUE(f["phantoms"].empty());
      EXPECT_DOUBLE_EQ(f["mass"].get<double>(), expected.mass().mass_of(set));
      total += f["mass"].get<double>();
      lower += f["mass"].get<double>() * min_r;
      upper += f["mass"].get<double>() * max_r;
    }
    EXPECT_NEAR(total, 1.0, 1e-12);
    EXPECT_DOUBLE_EQ(b["frame_mass"].get<double>(), expected.mass().mass_of(expected.mass().frame()));
    if (k == 1) {
      // m({ω}) = c·Bel = c·(1 - ε/2), the rest on the frame.
      EXPECT_NEAR(b["frame_mass"].get<double>(), 1.0 - c * (1.0 - config.epsilon / 2), 1e-12);
    } else {
      EXPECT_NEAR(b["frame_mass"].get<double>(), 1.0 - c, 1e-12);
    }
    EXPECT_NEAR(e["lower"].get<double>(), lower, 1e-9);
    EXPECT_NEAR(e["upper"].get<double>(), upper, 1e-9);
  }
  EXPECT_EQ(edges_with_belief, 2);  // the two root actions
}

TEST(DecisionGraph, GbopGraphMatchesViews) {
  const TabularModel model = make_stochastic();
  GbopConfig config;
  config.budget = 200;
  config.horizon = 6;
  config.seed = 5;
  GbopPlanner<TabularModel> planner(model, config);
  const auto [decision, graph] = plan_and_export(model, planner);
  EXPECT_EQ(graph["planner"], "gbop");
  EXPECT_TRUE(graph["phantom_values"].is_null());  // AAGS only
  ASSERT_EQ(graph["nodes"].size(), 3u);  // all three states
  ASSERT_EQ(graph["edges"].size(), 6u);
  std::uint64_t samples = 0;
  for (EdgeId id = 0; id < 6; ++id) {
    const json& e = graph["edges"][id];
    samples += e["count"].get<std::uint64_t>();
    EXPECT_DOUBLE_EQ(e["lower"].get<double>(), planner.edge_bounds(id).lower);
    EXPECT_DOUBLE_EQ(e["upper"].get<double>(), planner.edge_bounds(id).upper);
    EXPECT_DOUBLE_EQ(e["value"].get<double>(), planner.edge_bounds(id).lower);  // GBOP maximises Q⁻
    EXPECT_TRUE(e["known"].is_null());
    EXPECT_TRUE(e["belief"].is_null());
  }
  EXPECT_EQ(samples, decision.samples);  // every sample is one edge count
  for (NodeId n = 0; n < 3; ++n) {
    EXPECT_DOUBLE_EQ(graph["nodes"][n]["lower"].get<double>(), planner.node_bounds(n).lower);
    EXPECT_DOUBLE_EQ(graph["nodes"][n]["upper"].get<double>(), planner.node_bounds(n).upper);
    EXPECT_EQ(graph["nodes"][n]["state"]["text"], std::to_string(planner.graph().state(n)));
  }
}

// make_chain(3): quit (terminal) or advance; UCT's tree grows one node per simulation.
TEST(DecisionGraph, UctTreeMatchesViews) {
  const TabularModel model = make_chain(3, 0.1);
  UctConfig config;
  config.budget = 60;
  config.seed = 2;
  UctPlanner<TabularModel> planner(model, config);
  const auto [decision, graph] = plan_and_export(model, planner);
  EXPECT_EQ(graph["structure"], "tree");
  const auto& tree = planner.graph();
  ASSERT_EQ(graph["nodes"].size(), tree.size());
  std::size_t edges = 0;
  for (NodeId n = 0; n < tree.size(); ++n) {
    for (std::size_t a = 0; a < tree.num_actions(n); ++a, ++edges) {
      const json& e = graph["edges"][edges];
      const EdgeId id = tree.edge_id(n, a);
      EXPECT_EQ(e["node"], n);
      EXPECT_EQ(e["count"], planner.edge_visits(id));
      if (planner.edge_visits(id) > 0) {
        EXPECT_DOUBLE_EQ(e["value"].get<double>(), planner.edge_mean(id));
      } else {
        EXPECT_TRUE(e["value"].is_null());
      }
      EXPECT_EQ(e["successors"].size(), tree.edge(id).successors.size());
    }
  }
  EXPECT_EQ(graph["edges"].size(), edges);
  // Depths of a tree: one more than the parent's.
  for (const json& e : graph["edges"]) {
    for (const json& s : e["successors"]) {
      EXPECT_EQ(graph["nodes"][s["node"].get<std::size_t>()]["depth"].get<int>(),
                graph["nodes"][e["node"].get<std::size_t>()]["depth"].get<int>() + 1);
    }
  }
}

json small_graph() {
  const TabularModel model = make_attitude(0.5, 1.0, 0.0, 0.5);
  AagsConfig config = testing::paper_rules();
  config.budget = 30;
  AagsPlanner<TabularModel> planner(model, config);
  const Decision decision = planner.plan(0);
  return export_json(decision_graph_json(model, planner, decision, IntSummary{}));
}

std::string validation_error(const json& graph) {
  try {
    inspect::validate_decision_graph(graph, "g.json");
  } catch (const InvalidArgument& error) {
    return error.what();
  }
  return "";
}

TEST(DecisionGraphFile, RejectsBrokenGraphsNamingTheField) {
  const json good = small_graph();
  ASSERT_EQ(validation_error(good), "");
  json g = good;
  g["schema_version"] = 2;
  EXPECT_THAT(validation_error(g), HasSubstr("g.json: schema_version = 2 is invalid"));
  g = good;
  g["edges"][0]["successors"][0]["node"] = 99;
  EXPECT_THAT(validation_error(g), HasSubstr("g.json: edges[0].successors[0].node = 99 is invalid: expected a node id in [0, 4)"));
  g = good;
  g["edges"][0]["belief"]["frame_mass"] = g["edges"][0]["belief"]["frame_mass"].get<double>() + 0.01;
  EXPECT_THAT(validation_error(g), HasSubstr("summing to 1"));
  g = good;
  g["edges"][1]["belief"]["focal_sets"][0]["mass"] = 1.5;
  EXPECT_THAT(validation_error(g), HasSubstr("expected a mass in [0, 1]"));
  g = good;
  g["edges"][0]["count"] = g["edges"][0]["count"].get<std::uint64_t>() + 1;
  EXPECT_THAT(validation_error(g), HasSubstr("edges[0].count"));
  g = good;
  g["nodes"][0]["edges"].push_back(2);  // edge 2 belongs to node 1
  EXPECT_THAT(validation_error(g), HasSubstr("nodes[1].edges[0]"));
  g = good;
  g["nodes"][0].erase("visits");
  EXPECT_THAT(validation_error(g), HasSubstr("g.json: nodes[0].visits is missing"));
  g = good;
  g["nodes"][0]["state"]["text"] = 7;
  EXPECT_THAT(validation_error(g), HasSubstr("nodes[0].state.text = 7 is invalid: expected a string"));
  g = good;
  g["phantom_values"] = json::array({g["v_max"].get<double>() + 1.0, 0.0});
  EXPECT_THAT(validation_error(g), HasSubstr("phantom_values = ["));
  EXPECT_THAT(validation_error(g), HasSubstr("expected null or [L, U], numbers with v_min <= L <= U <= v_max"));
  g = good;
  g.erase("phantom_values");  // a file written before the key: still read
  EXPECT_EQ(validation_error(g), "");
}

TEST(DecisionGraph, AagsPhantomValuesAreTheLearntOnesOnceEveryStateIsMet) {
  // make_stochastic with its three states declared: under the default frame_value = states
  // the exported phantoms are the planner's, strictly inside [v_min, v_max].
  const CountedModel model(make_stochastic(), 3);
  AagsConfig config;
  config.budget = 2000;
  config.horizon = 20;
  AagsPlanner<CountedModel> planner(model, config);
  const json graph = plan_and_export(model, planner).second;
  const Interval p = planner.phantom_values();
  EXPECT_EQ(graph["phantom_values"], json::array({p.lower, p.upper}));
  EXPECT_LT(p.upper, graph["v_max"].get<double>() - 1.0);
  EXPECT_GE(p.lower, graph["v_min"].get<double>());
}

TEST(DecisionGraphFile, TruncatedTextIsOneClearError) {
  const std::string text = small_graph().dump();
  try {
    inspect::parse_decision_graph("g.json", text.substr(0, text.size() / 2));
    FAIL() << "a truncated graph was accepted";
  } catch (const InvalidArgument& error) {
    EXPECT_THAT(error.what(), HasSubstr("g.json: not a decision graph: malformed or truncated JSON at line 1"));
  }
  EXPECT_NO_THROW(inspect::parse_decision_graph("g.json", text));
}

// A state text with markup reaches the page only as escaped JSON data: the page has exactly
// the template's </script> tags plus the data block's own, and no raw <img.
TEST(InspectorPage, StateTextCannotCloseTheScriptOrInjectMarkup) {
  json graph = small_graph();
  graph["nodes"][1]["state"]["text"] = "</script><img src=x onerror=alert(1)><!-- & -->";
  ASSERT_EQ(validation_error(graph), "");
  const std::string html = inspect::inspector_html(graph);
  const std::string clean = inspect::inspector_html(small_graph());
  EXPECT_EQ(count_of(html, "</script"), count_of(clean, "</script"));
  EXPECT_EQ(count_of(html, "<img"), 0u);
  EXPECT_EQ(count_of(html, "<!--"), count_of(clean, "<!--"));
  EXPECT_THAT(html, HasSubstr("\\u003c/script\\u003e\\u003cimg src=x onerror=alert(1)\\u003e"));
  // The data block parses back to the graph.
  const std::string open = "<script type=\"application/json\" id=\"aags-graph\">";
  const std::size_t begin = html.find(open) + open.size();
  const std::size_t end = html.find("</script>", begin);
  EXPECT_EQ(json::parse(html.substr(begin, end - begin)), graph);
}

// ---- Through the binary ---------------------------------------------------------------

using testing_cli::CliRun;
using testing_cli::run_cli;

std::string temp_path(const std::string& name) {
  return (std::filesystem::path(::testing::TempDir()) / ("decision_graph_test_" + name)).string();
}

TEST(InspectCli, PlanWritesAGraphThatInspectRenders) {
  const std::string graph_path = temp_path("sailing.json");
  const std::string html_path = temp_path("sailing.html");
  std::filesystem::remove(html_path);
  const CliRun plan = run_cli("plan --env sailing --env-config '{\"size\": 12}' --planner aags --budget 200 --seed 4 "
                              "--json --graph " + graph_path);
  ASSERT_EQ(plan.exit_code, 0) << plan.err;
  const json decision = json::parse(plan.out);
  const json graph = inspect::read_decision_graph(graph_path);
  EXPECT_EQ(graph["decision"]["action"], decision["action"]);
  EXPECT_EQ(graph["nodes"].size(), decision["nodes"].get<std::size_t>());
  EXPECT_EQ(graph["environment"]["name"], "sailing");
  EXPECT_EQ(graph["environment"]["width"], 12);
  const json& root_state = graph["nodes"][0]["state"];
  EXPECT_TRUE(root_state.contains("x") && root_state.contains("y") && root_state.contains("heading"));
  // The same seed without --graph gives the same decision: writing the graph changes nothing.
  const CliRun again = run_cli("plan --env sailing --env-config '{\"size\": 12}' --planner aags --budget 200 --seed 4 --json");
  ASSERT_EQ(again.exit_code, 0);
  json a = json::parse(again.out), b = decision;
  a.erase("seconds");
  b.erase("seconds");
  EXPECT_EQ(a, b);

  const CliRun inspect = run_cli("inspect " + graph_path + " --html " + html_path);
  ASSERT_EQ(inspect.exit_code, 0) << inspect.err;
  EXPECT_THAT(inspect.out, HasSubstr("page written to " + html_path));
  std::ifstream in(html_path);
  std::stringstream page;
  page << in.rdbuf();
  EXPECT_THAT(page.str(), HasSubstr("id=\"aags-graph\""));
  EXPECT_EQ(count_of(page.str(), "http://") + count_of(page.str(), "https://"), 1u);  // the SVG namespace only

  for (const char* planner : {"gbop", "uct"}) {
    const CliRun other = run_cli(std::string("plan --env grid_tunnel --planner ") + planner + " --budget 100 --graph " +
                                 graph_path);
    ASSERT_EQ(other.exit_code, 0) << planner << ": " << other.err;
    EXPECT_EQ(inspect::read_decision_graph(graph_path)["planner"], planner);
  }
}

TEST(InspectCli, TruncatedGraphIsExitTwoWithNoPage) {
  const std::string graph_path = temp_path("truncated.json");
  const std::string html_path = temp_path("truncated.html");
  std::filesystem::remove(html_path);
  const std::string text = small_graph().dump();
  std::ofstream(graph_path) << text.substr(0, text.size() - 40);
  const CliRun run = run_cli("inspect " + graph_path + " --html " + html_path);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.out, "");
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  EXPECT_THAT(run.err, HasSubstr("aags: error: " + graph_path + ": not a decision graph: malformed or truncated JSON"));
  EXPECT_FALSE(std::filesystem::exists(html_path));

  const CliRun missing = run_cli("inspect " + temp_path("absent.json") + " --html " + html_path);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.err, HasSubstr("absent.json"));
  EXPECT_FALSE(std::filesystem::exists(html_path));
}

}  // namespace
}  // namespace aags
