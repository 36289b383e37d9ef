// `aags simulate`: runs one episode of an environment with given or uniformly random
// actions and prints it (docs/ALGORITHMS.md §8, docs/ENVIRONMENTS.md):
//   --json: {"t": 0, "x", "y", "heading" (sailing), "goal": [gx, gy]}, then per step
//   {"t", "action", "x", "y", "heading" (sailing), "reward", "reef" (sailing), "distance",
//   "terminal"}, then {"summary": {episode metrics}}; otherwise a table (and, for grids, an
//   ASCII picture of the path).
// Seeds: the environment's own "seed" (random start, goal, wind) defaults to --seed; the
// dynamics draw from derive_seed(S, {1}) and the random actions from derive_seed(S, {2}).
#include <charconv>
#include <cstdint>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "aags/env/factory.hpp"
#include "aags/error.hpp"
#include "cli_util.hpp"
#include "commands.hpp"

namespace aags::cli {
namespace {

struct SimulateArguments {
  std::string env;
  std::string env_config;
  std::string seed = "0";
  std::string actions;
  std::string steps;
  bool json = false;
};

template <class E>
constexpr bool kIsSailing = std::is_same_v<E, Sailing>;
template <class E>
constexpr bool kIsFinite = std::is_same_v<E, FiniteMdp>;  // the textbook environments: a state index

std::uint64_t parse_seed(const std::string& text) {
  std::uint64_t value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, error] = std::from_chars(text.data(), end, value);
  if (text.empty() || error != std::errc() || ptr != end) throw_invalid("--seed", text, "expected a whole number in [0, 2^64 - 1]");
  return value;
}

constexpr int kMaxSteps = 1'000'000;

int parse_steps(const std::string& text) {
  int value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, error] = std::from_chars(text.data(), end, value);
  if (text.empty() || error != std::errc() || ptr != end || value < 1 || value > kMaxSteps) {
    throw_invalid("--steps", text, "expected a whole number in 1.." + std::to_string(kMaxSteps));
  }
  return value;
}

// JSON lines keep the documented key order (nlohmann::json would sort the keys).
using OrderedJson = nlohmann::ordered_json;
void print_ordered_line(const OrderedJson& value) { std::cout << value.dump() << '\n'; }

std::string action_list(std::span<const Action> actions) {
  std::string text;
  for (Action a : actions) {
    if (!text.empty()) text += ", ";
    text += std::to_string(a);
  }
  return text;
}

// ASCII picture of a grid episode, north up: S start, G goal, T trap, * visited, @ final.
void print_grid_picture(const GridWorld& env, const std::vector<Cell>& path) {
  const int w = env.config().width;
  const int h = env.config().height;
  std::vector<std::string> rows(static_cast<std::size_t>(h), std::string(static_cast<std::size_t>(w), '.'));
  auto mark = [&](Cell c, char symbol) { rows[static_cast<std::size_t>(c.y)][static_cast<std::size_t>(c.x)] = symbol; };
  if (env.trap()) mark(*env.trap(), 'T');
  for (Cell c : path) mark(c, '*');
  mark(path.front(), 'S');
  mark(env.goal(), 'G');
  mark(path.back(), '@');
  std::cout << "\npath (north up; S start, G goal, T trap, * visited, @ final):\n";
  for (int y = h - 1; y >= 0; --y) std::cout << rows[static_cast<std::size_t>(y)] << '\n';
}

// Every given action must be one of the environment's (from its start state).
template <Environment E>
void check_given_actions(const E& env, const SimulateArguments& args, const std::vector<Action>& given) {
  const auto allowed = env.actions(env.initial_state());
  for (std::size_t i = 0; i < given.size(); ++i) {
    if (std::find(allowed.begin(), allowed.end(), given[i]) == allowed.end()) {
      throw_invalid("--actions", args.actions,
                    "element " + std::to_string(i + 1) + " (" + std::to_string(given[i]) + ") is not an action of " +
                        args.env + "; allowed: " + action_list(allowed));
    }
  }
}

// The first line (JSON) or the header and column titles (table).
template <Environment E>
void print_start(const E& env, const SimulateArguments& args, const typename E::State& start, int steps) {
  const Cell p0 = env.position(start);
  const Cell goal = env.goal();
  if (args.json) {
    OrderedJson first = {{"t", 0}, {"x", p0.x}, {"y", p0.y}};
    if constexpr (kIsSailing<E>) first["heading"] = start.heading();
    if constexpr (kIsFinite<E>) first["state"] = start.index;
    first["goal"] = {goal.x, goal.y};
    print_ordered_line(first);
    return;
  }
  std::cout << args.env << ": start (" << p0.x << ", " << p0.y;
  if constexpr (kIsSailing<E>) std::cout << ", heading " << start.heading();
  if constexpr (kIsFinite<E>) std::cout << ", state " << start.index;
  std::cout << "), goal (" << goal.x << ", " << goal.y << "), " << steps << " steps\n";
  std::cout << std::setw(5) << "t" << std::setw(8) << "action" << std::setw(5) << "x" << std::setw(5) << "y";
  if constexpr (kIsSailing<E>) std::cout << std::setw(9) << "heading";
  if constexpr (kIsFinite<E>) std::cout << std::setw(7) << "state";
  std::cout << std::setw(12) << "reward";
  if constexpr (kIsSailing<E>) std::cout << std::setw(6) << "reef";
  std::cout << std::setw(10) << "distance" << std::setw(10) << "terminal" << '\n';
}

// One step: a JSON line or a table row.
template <Environment E>
void print_step(const E& env, const SimulateArguments& args, int t, Action action,
                const Transition<typename E::State>& transition) {
  const auto& state = transition.next;
  const Cell p = env.position(state);
  const double distance = euclidean_distance(p, env.goal());
  if (args.json) {
    OrderedJson line = {{"t", t}, {"action", action}, {"x", p.x}, {"y", p.y}};
    if constexpr (kIsSailing<E>) line["heading"] = state.heading();
    if constexpr (kIsFinite<E>) line["state"] = state.index;
    line["reward"] = transition.reward;
    if constexpr (kIsSailing<E>) line["reef"] = env.on_reef(state);
    line["distance"] = distance;
    line["terminal"] = transition.terminal;
    print_ordered_line(line);
    return;
  }
  std::cout << std::setw(5) << t << std::setw(8) << action << std::setw(5) << p.x << std::setw(5) << p.y;
  if constexpr (kIsSailing<E>) std::cout << std::setw(9) << state.heading();
  if constexpr (kIsFinite<E>) std::cout << std::setw(7) << state.index;
  std::cout << std::setw(12) << std::fixed << std::setprecision(4) << transition.reward;
  if constexpr (kIsSailing<E>) std::cout << std::setw(6) << (env.on_reef(state) ? "yes" : "no");
  std::cout << std::setw(10) << std::setprecision(3) << distance << std::setw(10) << (transition.terminal ? "yes" : "no")
            << '\n';
  std::cout.unsetf(std::ios::fixed);
  std::cout << std::setprecision(6);
}

// The episode metrics: a {"summary": ...} line or a paragraph (and the grid's picture).
template <Environment E>
void print_summary(const E& env, const SimulateArguments& args, const EpisodeMetrics& m, const std::vector<Cell>& path) {
  if (args.json) {
    const nlohmann::json metrics = to_json(m);
    OrderedJson summary;
    for (const char* key : {"total_reward", "steps", "reef_steps", "initial_distance", "final_distance", "min_distance",
                            "first_step_at_goal", "terminal"}) {
      summary[key] = metrics.at(key);
    }
    print_ordered_line({{"summary", summary}});
    return;
  }
  std::cout << "\ntotal reward " << m.total_reward << ", steps " << m.steps;
  if constexpr (kIsSailing<E>) std::cout << ", reef steps " << m.reef_steps;
  std::cout << "\ndistance: initial " << m.initial_distance << ", final " << m.final_distance << ", minimum "
            << m.min_distance << "\nfirst step at goal: "
            << (m.first_step_at_goal ? std::to_string(*m.first_step_at_goal) : std::string("never"))
            << (m.terminal ? " (episode ended in a terminal state)" : "") << '\n';
  if constexpr (std::is_same_v<E, GridWorld>) print_grid_picture(env, path);
}

template <Environment E>
void simulate(const E& env, const SimulateArguments& args, std::uint64_t seed, const std::vector<Action>& given,
              int steps) {
  using State = typename E::State;
  check_given_actions(env, args, given);
  Rng dynamics(derive_seed(seed, {1}));
  Rng chooser(derive_seed(seed, {2}));
  const State start = env.initial_state();
  EpisodeTracker<E> tracker(env, start);
  std::vector<Cell> path = {env.position(start)};
  print_start(env, args, start, steps);
  State state = start;
  for (int t = 1; t <= steps; ++t) {
    Action action = 0;
    if (!given.empty()) {
      action = given[static_cast<std::size_t>(t - 1)];
    } else {
      const auto choices = env.actions(state);
      const auto n = static_cast<std::uint64_t>(std::ranges::distance(choices));
      action = *std::ranges::next(choices.begin(), static_cast<std::ptrdiff_t>(chooser.integer(n)));
    }
    if constexpr (kIsFinite<E>) {  // the gambler's stakes depend on the state
      const auto allowed = env.actions(state);
      if (std::find(allowed.begin(), allowed.end(), action) == allowed.end()) {
        throw_invalid("--actions", args.actions,
                      "element " + std::to_string(t) + " (" + std::to_string(action) + ") is not an action of " + args.env +
                          " in state " + std::to_string(state.index) + "; allowed: " + action_list(allowed));
      }
    }
    const Transition<State> transition = env.step(state, action, dynamics);
    tracker.record(transition);
    state = transition.next;
    path.push_back(env.position(state));
    print_step(env, args, t, action, transition);
    if (transition.terminal) break;
  }
  print_summary(env, args, tracker.metrics(), path);
}

void run_simulate(const SimulateArguments& args, bool have_actions, bool have_steps) {
  // Everything is validated before anything is printed.
  if (have_actions && have_steps) {
    throw_invalid("--actions/--steps", "both given", "give --actions (run those) or --steps T (T random actions), not both");
  }
  const std::uint64_t seed = parse_seed(args.seed);
  nlohmann::json config = args.env_config.empty() ? nlohmann::json::object()
                                                  : parse_json_argument("--env-config", args.env_config);
  if (config.is_object() && !config.contains("seed")) config["seed"] = seed;
  const AnyEnvironment any = make_env(args.env, config);
  const std::vector<Action> given = have_actions ? parse_int_list("--actions", args.actions) : std::vector<Action>{};
  std::visit(
      [&](const auto& env) {
        const int steps = have_actions ? static_cast<int>(given.size())
                          : have_steps ? parse_steps(args.steps)
                                       : env.time_limit();
        simulate(env, args, seed, given, steps);
      },
      any);
}

}  // namespace

void add_simulate_command(CLI::App& app) {
  auto args = std::make_shared<SimulateArguments>();
  CLI::App* command = app.add_subcommand(
      "simulate", "Run one episode of an environment with given or uniformly random actions");
  command->add_option("--env", args->env,
                      "sailing, grid_world, grid_tunnel, frozenlake, gambler, riverswim, sixarms, cliff or corridor")->required();
  command->add_option("--env-config", args->env_config,
                      "environment config: inline JSON object or a file holding one (keys: docs/ENVIRONMENTS.md)");
  command->add_option("--seed", args->seed, "seed S (default 0): env seed if the config has none, dynamics, actions");
  CLI::Option* actions = command->add_option("--actions", args->actions, "comma-separated actions a1,a2,... to run");
  CLI::Option* steps =
      command->add_option("--steps", args->steps, "number T of uniformly random actions (default: the time limit)");
  command->add_flag("--json", args->json, "one JSON object per line");
  command->callback([args, actions, steps] { run_simulate(*args, actions->count() > 0, steps->count() > 0); });
}

}  // namespace aags::cli
