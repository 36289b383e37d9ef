// `aags plan`: one decision of a planner from an environment's start state, or from a
// recorded state of an episode (--from-trace FILE --step T, apps/trace_replay.hpp).
//   --json: {"action", "samples", "nodes", "trajectories", "seconds", "node_limit_reached",
//            "stop_reason", "diagnostics", "actions": [{"action", "lower", "upper", "value", "count"}, ...]}
//            (to_json(Decision), aags/planners/decision_json.hpp)
//   otherwise a short report and a table of the root actions.
// --graph FILE.json: also the search's decision graph (apps/plan_graph.hpp, docs/INSPECT.md).
// --decision-index D: the decision is number D of the planner's seeding contract
// (aags/planners/decision_rng.hpp); default 0, or T with --from-trace, so that with the
// trace's planner config (its default) the replayed decision is the recorded decision T.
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
#include "trace_replay.hpp"

namespace aags::cli {
namespace {

struct PlanArguments {
  PlannerArguments planner;
  std::string graph;
  std::string from_trace;
  std::string step;
  std::string decision_index;
  bool seed_given = false;
};

// With --from-trace: the environment, its config and the planner config taken from the
// trace where the command line gives none (apps/trace_replay.hpp); returns T.
std::uint64_t apply_trace(PlanArguments& args) {
  PlannerArguments& p = args.planner;
  if (args.seed_given) {
    throw_invalid("--seed", p.seed,
                  "cannot be combined with --from-trace: the trace's seeds are used (--planner-config '{\"seed\": N}' "
                  "plans with another planner seed)");
  }
  const TraceStart start = read_trace_start(args.from_trace, args.step);
  if (p.env.empty()) {
    p.env = start.env;
  } else if (p.env != start.env) {
    throw_invalid("--env", p.env, "the trace " + args.from_trace + " is an episode of \"" + start.env + "\"");
  }
  const nlohmann::json user_config =
      p.env_config.empty() ? nlohmann::json::object() : parse_json_argument("--env-config", p.env_config);
  if (!user_config.is_object()) throw_invalid("--env-config", user_config.dump(), "expected a JSON object");
  p.env_config = replay_env_config(start, user_config).dump();
  if (p.planner.empty()) p.planner = start.planner;
  if (p.planner == start.planner && start.planner_config.is_object()) {
    // --planner-config keys override the trace's config, as --budget etc. do.
    nlohmann::json config = start.planner_config;
    if (!p.planner_config.empty()) {
      const nlohmann::json user = parse_json_argument("--planner-config", p.planner_config);
      if (!user.is_object()) throw_invalid("--planner-config", user.dump(), "expected a JSON object");
      for (const auto& [key, value] : user.items()) config[key] = value;
    }
    p.planner_config = config.dump();
  }
  return start.step;
}

void print_readable(const PlanArguments& plan, std::uint64_t seed, std::uint64_t decision_index,
                    const Decision& decision) {
  const PlannerArguments& args = plan.planner;
  std::cout << args.planner << " on " << args.env;
  if (plan.from_trace.empty()) {
    std::cout << " (seed " << seed << ")";
  } else {
    std::cout << " (" << plan.from_trace << ", step " << plan.step << ", decision " << decision_index << ")";
  }
  std::cout << ": action " << decision.action << '\n'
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

void run_plan(PlanArguments args) {
  // Everything is validated before anything is printed.
  std::uint64_t decision_index = 0;
  if (!args.from_trace.empty()) {
    decision_index = apply_trace(args);
  } else if (!args.step.empty()) {
    throw_invalid("--step", args.step, "needs --from-trace FILE (the step of that trace to start from)");
  }
  PlannerArguments& p = args.planner;
  if (p.env.empty()) throw_invalid("--env", "(missing)", "required: sailing, grid_world, grid_tunnel or a textbook environment (frozenlake, gambler, riverswim, sixarms, cliff, corridor; or --from-trace FILE)");
  if (p.planner.empty()) {
    throw_invalid("--planner", "(missing)", "required: aags, gbop or uct (or --from-trace FILE of a trace naming one)");
  }
  if (!args.decision_index.empty()) {
    decision_index = parse_whole("--decision-index", args.decision_index, "expected a whole number >= 0");
  }
  const std::uint64_t seed = parse_seed(p.seed);
  const experiment::TrialSeeds seeds = episode_seeds(p, seed, 0);
  const AnyEnvironment env = [&] {
    if (args.from_trace.empty()) return make_episode_env(p, seeds.trial);
    try {
      return make_episode_env(p, seeds.trial);
    } catch (const InvalidArgument& error) {  // say which input the bad key came from
      throw InvalidArgument("--from-trace " + args.from_trace + " --step " + args.step +
                            " (the trace's env_config, --env-config and state " + args.step + "): " + error.what());
    }
  }();
  const nlohmann::json config = make_planner_config(p, seeds.planner);
  install_sigint_handler();
  const Decision decision = plan_decision(env, p.env, p.planner, config, decision_index, args.graph);
  if (p.json) {
    std::cout << to_json(decision).dump() << '\n';
  } else {
    print_readable(args, seed, decision_index, decision);
  }
  if (interrupt_requested()) throw Interrupted{};
}

}  // namespace

void add_plan_command(CLI::App& app) {
  auto args = std::make_shared<PlanArguments>();
  CLI::App* command = app.add_subcommand(
      "plan", "One decision of a planner (aags, gbop, uct) from an environment's start state or a recorded state");
  add_planner_options(*command, args->planner, /*required=*/false);
  CLI::Option* seed = command->add_option(
      "--seed", args->planner.seed, "master seed S (default 0): the first decision of episode 0 of `aags run --seed S`");
  command->add_option("--graph", args->graph,
                      "also write the decision graph of the search to this JSON file (docs/INSPECT.md)");
  command->add_option("--from-trace", args->from_trace,
                      "start from a recorded state of this trace (`aags run --trace` or a study's episodes/*.json); "
                      "its env, env and planner configs are the defaults");
  command->add_option("--step", args->step, "with --from-trace: the state T of the trace to start from (0 = its start)");
  command->add_option("--decision-index", args->decision_index,
                      "the decision's number D in the planner's seeding contract (default 0, or T with --from-trace)");
  command->callback([args, seed] {
    PlanArguments copy = *args;
    copy.seed_given = seed->count() > 0;
    run_plan(std::move(copy));
  });
}

}  // namespace aags::cli
