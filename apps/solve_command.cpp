// `aags solve`: the exact solution of an environment with exact transitions (an
// ExplicitModel, aags/model.hpp: the textbook environments) from its start state, by
// aags::solve (aags/solve.hpp; docs/ENVIRONMENTS.md, "Exact solutions (`aags solve`)").
//   --json: {"env", "gamma", "value", "actions", "q", "optimal", "random_value", "random_q",
//            "states", "iterations", "residual"} on one line
//   otherwise a short report and a table of the start's actions.
// An environment without exact transitions (sailing, grid_world, grid_tunnel) is a user
// error naming --env and the environments that have them.
#include <algorithm>
#include <charconv>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <variant>

#include "aags/env/factory.hpp"
#include "aags/error.hpp"
#include "aags/solve.hpp"
#include "cli_util.hpp"
#include "commands.hpp"

namespace aags::cli {
namespace {

struct SolveArguments {
  std::string env;
  std::string env_config;
  std::string gamma;
  std::string max_states;
  bool json = false;
};

template <class E>
constexpr bool kExplicit = ExplicitModel<E> && Environment<E>;

// The built-in environments whose type offers transitions(state, action), each made with
// its default config (only on the error path).
std::string explicit_environment_list() {
  std::string list;
  for (const std::string_view name : environment_names()) {
    const bool has = std::visit([](const auto& e) { return kExplicit<std::decay_t<decltype(e)>>; }, make_env(name));
    if (has) list += (list.empty() ? "" : ", ") + std::string(name);
  }
  return list.empty() ? "(none is built in)" : list;
}

SolveOptions parse_options(const SolveArguments& args) {
  SolveOptions options;
  if (!args.gamma.empty()) {
    const char* end = args.gamma.data() + args.gamma.size();
    const auto [ptr, error] = std::from_chars(args.gamma.data(), end, options.gamma);
    if (error != std::errc() || ptr != end || !(options.gamma > 0.0 && options.gamma <= 1.0)) {
      throw_invalid("--gamma", args.gamma,
                    "expected a discount in (0, 1] (1 only for environments whose episodes end under every policy)");
    }
  }
  if (!args.max_states.empty()) {
    std::uint64_t value = 0;
    const char* end = args.max_states.data() + args.max_states.size();
    const auto [ptr, error] = std::from_chars(args.max_states.data(), end, value);
    if (error != std::errc() || ptr != end || value < 1) {
      throw_invalid("--max-states", args.max_states, "expected a whole number >= 1");
    }
    options.max_states = static_cast<std::size_t>(value);
  }
  return options;
}

nlohmann::ordered_json to_json(const std::string& env, const SolveOptions& options, const Solution& s) {
  nlohmann::ordered_json out;
  out["env"] = env;
  out["gamma"] = options.gamma;
  out["value"] = s.value;
  out["actions"] = s.actions;
  out["q"] = s.q;
  out["optimal"] = s.optimal;
  out["random_value"] = s.random_value;
  out["random_q"] = s.random_q;
  out["states"] = s.states;
  out["iterations"] = s.iterations;
  out["residual"] = s.residual;
  return out;
}

void print_readable(const std::string& env, const SolveOptions& options, const Solution& s) {
  std::cout << env << " (gamma " << options.gamma << "): V*(start) = " << std::setprecision(10) << s.value
            << ", uniform-random policy " << s.random_value << '\n'
            << "states " << s.states << ", " << s.iterations << " sweeps, residual " << std::setprecision(3)
            << s.residual << '\n';
  std::cout << std::setw(8) << "action" << std::setw(18) << "Q*" << std::setw(18) << "Q_random" << '\n';
  for (std::size_t i = 0; i < s.actions.size(); ++i) {
    const bool optimal = std::find(s.optimal.begin(), s.optimal.end(), s.actions[i]) != s.optimal.end();
    std::cout << std::setw(8) << s.actions[i] << std::setprecision(10) << std::setw(18) << s.q[i] << std::setw(18)
              << s.random_q[i] << (optimal ? "  <- optimal" : "") << '\n';
  }
}

void run_solve(const SolveArguments& args) {
  const SolveOptions options = parse_options(args);
  nlohmann::json config = nlohmann::json::object();
  if (!args.env_config.empty()) {
    config = parse_json_argument("--env-config", args.env_config);
    if (!config.is_object()) throw_invalid("--env-config", config.dump(), "expected a JSON object");
  }
  const AnyEnvironment env = make_env(args.env, config);
  std::visit(
      [&](const auto& e) {
        using E = std::decay_t<decltype(e)>;
        if constexpr (kExplicit<E>) {
          Solution solution;
          try {
            with_flag_names({{"gamma", "--gamma"}, {"max_states", "--max-states"}},
                            [&] { solution = solve(e, e.initial_state(), options); });
          } catch (const InvalidArgument& error) {
            // The iteration cap is not a flag: a model that does not converge is the
            // discount's doing (γ = 1 on a model whose episodes need not end), so name --gamma.
            const std::string_view message = error.what();
            const std::string_view marker = " is invalid: ";
            if (!message.starts_with("max_iterations = ")) throw;
            std::ostringstream gamma;
            gamma.precision(17);
            gamma << options.gamma;
            std::string rest(message.substr(message.find(marker)));
            const std::string cap = " (or raise max_iterations)";  // not a flag of the command line
            if (const auto at = rest.find(cap); at != std::string::npos) rest.erase(at, cap.size());
            throw InvalidArgument("--gamma = " + gamma.str() + rest);
          }
          if (args.json) {
            std::cout << to_json(args.env, options, solution).dump() << '\n';
          } else {
            print_readable(args.env, options, solution);
          }
        } else {
          throw_invalid("--env", args.env,
                        "has no exact transitions (a simulator only); aags solve needs one of: " +
                            explicit_environment_list());
        }
      },
      env);
}

}  // namespace

void add_solve_command(CLI::App& app) {
  auto args = std::make_shared<SolveArguments>();
  CLI::App* command = app.add_subcommand(
      "solve", "Exact solution of an environment with exact transitions: V*, Q* and the random policy's value at its start");
  command->add_option("--env", args->env, "an environment with exact transitions (the textbook environments)")
      ->required();
  command->add_option("--env-config", args->env_config,
                      "environment config: inline JSON object or a file holding one (keys: docs/ENVIRONMENTS.md)");
  command->add_option("--gamma", args->gamma,
                      "discount in (0, 1], default 0.95; 1 only where every policy's episodes end");
  command->add_option("--max-states", args->max_states,
                      "most states to enumerate from the start, >= 1 (default 1000000)");
  command->add_flag("--json", args->json, "JSON output on one line");
  command->callback([args] { run_solve(*args); });
}

}  // namespace aags::cli
