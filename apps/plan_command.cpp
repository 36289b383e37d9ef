// `aags plan`: one decision of a planner from an environment's start state.
//   --json: {"action", "samples", "nodes", "trajectories", "seconds", "node_limit_reached",
//            "stop_reason", "actions": [{"action", "lower", "upper", "value", "count"}, ...]}
//   otherwise a short report and a table of the root actions.
// --graph FILE.json: also the search's decision graph (apps/plan_graph.hpp, docs/INSPECT.md).
// Seeds and flag overrides: apps/planner_options.hpp. Ctrl-C stops the search after its current
// trajectory; its decision is printed (stop_reason "interrupted") and the exit code is 130.
#include <iomanip>
#include <iostream>
#include <memory>

#include "aags/planners/decision_json.hpp"
#include "commands.hpp"
#include "interrupt.hpp"
#include "plan_graph.hpp"
#include "planner_options.hpp"

namespace aags::cli {
namespace {

void print_decision(const PlannerArguments& args, std::uint64_t seed, const Decision& decision);

void run_plan(const PlannerArguments& args, const std::string& graph_path) {
  // Everything is validated before anything is printed.
  const std::uint64_t seed = parse_seed(args.seed);
  const experiment::TrialSeeds seeds = episode_seeds(args, seed, 0);
  const AnyEnvironment env = make_episode_env(args, seeds.trial);
  const nlohmann::json config = make_planner_config(args, seeds.planner);
  install_sigint_handler();
  const Decision decision = graph_path.empty() ? plan_from_start(env, args.planner, config)
                                               : plan_and_write_graph(env, args.env, args.planner, config, graph_path);
  if (args.json) {
    std::cout << to_json(decision).dump() << '\n';
  } else {
    print_decision(args, seed, decision);
  }
  if (interrupt_requested()) throw Interrupted{};
}

void print_decision(const PlannerArguments& args, std::uint64_t seed, const Decision& decision) {
  std::cout << args.planner << " on " << args.env << " (seed " << seed << "): action " << decision.action << '\n'
            << "samples " << decision.samples << ", nodes " << decision.nodes << ", trajectories "
            << decision.trajectories << ", " << std::fixed << std::setprecision(3) << decision.seconds * 1e3 << " ms"
            << (decision.node_limit_reached ? " (node limit reached)" : "") << ", stopped by "
            << to_string(decision.stop_reason) << '\n';
  std::cout << std::setw(8) << "action" << std::setw(14) << "lower" << std::setw(14) << "upper" << std::setw(14)
            << "value" << std::setw(10) << "count" << '\n';
  for (const ActionStatistics& a : decision.actions) {
    std::cout << std::setw(8) << a.action << std::setprecision(4) << std::setw(14) << a.lower << std::setw(14)
              << a.upper << std::setw(14) << a.value << std::setw(10) << a.count
              << (a.action == decision.action ? "  <-" : "") << '\n';
  }
}

}  // namespace

void add_plan_command(CLI::App& app) {
  auto args = std::make_shared<PlannerArguments>();
  CLI::App* command =
      app.add_subcommand("plan", "One decision of a planner (aags, gbop, uct) from an environment's start state");
  add_planner_options(*command, *args);
  command->add_option("--seed", args->seed,
                      "master seed S (default 0): the first decision of episode 0 of `aags run --seed S`");
  auto graph_path = std::make_shared<std::string>();
  command->add_option("--graph", *graph_path,
                      "also write the decision graph of the search to this JSON file (docs/INSPECT.md)");
  command->callback([args, graph_path] { run_plan(*args, *graph_path); });
}

}  // namespace aags::cli
