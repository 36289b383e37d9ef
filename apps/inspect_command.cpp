// `aags inspect FILE.json [--html OUT.html]`: reads and validates a decision graph (written by
// `aags plan --graph` or Python's planner.last_graph(); schema: docs/INSPECT.md) and writes
// the self-contained inspector page. A malformed, truncated or inconsistent file is one
// error line naming the file and the fault (exit 2), and no page is written.
#include <iostream>
#include <memory>
#include <string>

#include "aags/experiment/files.hpp"
#include "aags/inspect.hpp"
#include "commands.hpp"

namespace aags::cli {
namespace {

struct InspectArguments {
  std::string graph;
  std::string html;
};

void run_inspect(const InspectArguments& args) {
  const nlohmann::json graph = inspect::read_decision_graph(args.graph);
  const std::size_t root_actions = graph["nodes"][graph["root"].get<std::size_t>()]["edges"].size();
  if (!args.html.empty()) experiment::write_file_atomically("--html", args.html, inspect::inspector_html(graph));
  std::cout << args.graph << ": decision graph (schema " << graph["schema_version"] << ") of "
            << graph["planner"].get<std::string>() << ", " << graph["nodes"].size() << " nodes, "
            << graph["edges"].size() << " edges, " << root_actions << " root actions, action "
            << graph["decision"]["action"];
  if (!args.html.empty()) std::cout << "; page written to " << args.html;
  std::cout << '\n';
}

}  // namespace

void add_inspect_command(CLI::App& app) {
  auto args = std::make_shared<InspectArguments>();
  CLI::App* command = app.add_subcommand(
      "inspect", "Check a decision graph (aags plan --graph) and write its inspector page (docs/INSPECT.md)");
  command->add_option("graph", args->graph, "decision graph JSON file (schema_version 1)")->required();
  command->add_option("--html", args->html, "write the self-contained inspector page (HTML) to this file");
  command->callback([args] { run_inspect(*args); });
}

}  // namespace aags::cli
