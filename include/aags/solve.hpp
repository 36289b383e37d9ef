#pragma once
// Exact solution of an explicit model (aags/model.hpp, ExplicitModel) from one start state:
// the truth the truth suite scores planners against (docs/ENVIRONMENTS.md, "Exact solutions
// (`aags solve`)"). `aags solve` and Python's aags.solve call it.
//
//   1. Enumerate the states reachable from `start` (breadth first over transitions();
//      a terminal transition's successor is not expanded: its value is 0, and it is not
//      counted in `states` unless a non-terminal transition also reaches it). More than
//      max_states throws InvalidArgument naming max_states.
//   2. Value iteration, V(s) = max_a Σ p (r + γ·[¬terminal]·V(s')), Gauss–Seidel sweeps in
//      the order of discovery from V = 0, until the Bellman residual max_s |ΔV| of a sweep is
//      below `tolerance`. The Gauss–Seidel operator is a γ-contraction with fixed point V*
//      (Bertsekas & Tsitsiklis 1989, §2.3), so for γ < 1 the error of V is then below
//      tolerance·γ/(1-γ).
//   3. The uniform-random policy's value by the same iteration with the mean over actions.
//
// γ = 1 is allowed, for models whose episodes end (the gambler, FrozenLake, the cliff):
// from V = 0 the iteration then converges when every policy's expected return is bounded
// (a stochastic shortest-path problem), but no error bound follows from the residual. A model
// where it does not converge within max_iterations sweeps (a loop with rewards that never
// ends, e.g. RiverSwim at γ = 1) throws InvalidArgument naming max_iterations, the residual
// reached and the hint to use γ < 1. The cap applies at γ < 1 too.
//
// Checks (InvalidArgument naming the state and action): probabilities in [0, 1] summing to 1
// within 1e-9, finite rewards inside model.reward_bounds(), at least one action in every
// expanded state. States are named by operator<< where the State type has one, else by the
// model's state_json(state) where it has one, else by their order of discovery ("#k", the
// start is #0).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <sstream>
#include <ostream>
#include <string>
#include <tuple>
#include <unordered_map>
#include <utility>
#include <vector>

#include "aags/error.hpp"
#include "aags/model.hpp"

namespace aags {

struct SolveOptions {
  double gamma = 0.95;            // in (0, 1]; 1 only for models whose episodes end (above)
  double tolerance = 1e-10;       // Bellman residual at which the iteration stops, > 0
  std::size_t max_states = 1'000'000;
  int max_iterations = 100'000;    // sweeps of each iteration before it is declared divergent
};

struct Solution {
  double value = 0.0;              // V*(start)
  std::vector<Action> actions;     // the start's actions, in the model's order
  std::vector<double> q;           // Q*(start, a), one per entry of `actions`
  std::vector<Action> optimal;     // every action within 1e-9·(1 + |V*|) of V*(start)
  double random_value = 0.0;       // value of the uniform-random policy at the start
  std::vector<double> random_q;    // Q^random(start, a), one per entry of `actions`
  std::size_t states = 0;          // states reachable from the start (expanded)
  int iterations = 0;              // sweeps of the optimal-value iteration
  double residual = 0.0;           // its final Bellman residual
  int random_iterations = 0;       // sweeps of the random policy's evaluation
  double random_residual = 0.0;    // its final residual
};

template <ExplicitModel M>
Solution solve(const M& model, const typename M::State& start, const SolveOptions& options = {});

// Checks the options alone (solve() calls it): InvalidArgument naming gamma, tolerance,
// max_states or max_iterations.
inline void check_solve_options(const SolveOptions& options) {
  if (!(options.gamma > 0.0 && options.gamma <= 1.0)) {
    throw_invalid("gamma", options.gamma,
                  "expected a discount in (0, 1] (1 only for models whose episodes end under every policy)");
  }
  if (!(options.tolerance > 0.0 && std::isfinite(options.tolerance))) {
    throw_invalid("tolerance", options.tolerance, "expected a finite number > 0");
  }
  if (options.max_states < 1) throw_invalid("max_states", options.max_states, "expected >= 1");
  if (options.max_iterations < 1) throw_invalid("max_iterations", options.max_iterations, "expected >= 1");
}

namespace solve_detail {

template <class S>
concept Streamable = requires(std::ostream& out, const S& s) { out << s; };
template <class M>
concept HasStateJson = requires(const M& model, const typename M::State& s) { model.state_json(s).dump(); };

template <class M>
std::string state_text(const M& model, const typename M::State& state, std::size_t order) {
  if constexpr (Streamable<typename M::State>) {
    std::ostringstream out;
    out.precision(17);
    out << state;
    return out.str();
  } else if constexpr (HasStateJson<M>) {
    return model.state_json(state).dump();
  } else {
    return "#" + std::to_string(order);
  }
}

struct Edge {
  double probability;
  double reward;
  std::size_t next;  // kTerminal: the episode ends (value 0 after the reward)
};
inline constexpr std::size_t kTerminal = std::numeric_limits<std::size_t>::max();

// The explored MDP: state s has actions [action_begin[s], action_begin[s+1]), action k has
// edges [edge_begin[k], edge_begin[k+1]).
struct Table {
  std::vector<std::size_t> action_begin{0};
  std::vector<std::size_t> edge_begin{0};
  std::vector<Edge> edges;
  std::size_t size() const noexcept { return action_begin.size() - 1; }
};

inline double q_value(const Table& t, std::size_t k, const std::vector<double>& v, double gamma) noexcept {
  double q = 0.0;
  for (std::size_t e = t.edge_begin[k]; e < t.edge_begin[k + 1]; ++e) {
    const Edge& edge = t.edges[e];
    q += edge.probability * (edge.reward + (edge.next == kTerminal ? 0.0 : gamma * v[edge.next]));
  }
  return q;
}

// Gauss–Seidel sweeps of V(s) = max_a Q(s, a) (optimal) or mean_a Q(s, a) (random policy).
// Returns {sweeps, residual}; throws naming max_iterations when it does not converge.
inline std::pair<int, double> iterate(const Table& t, std::vector<double>& v, const SolveOptions& options,
                                      bool optimal) {
  double residual = std::numeric_limits<double>::infinity();
  int sweep = 0;
  while (sweep < options.max_iterations) {
    ++sweep;
    residual = 0.0;
    for (std::size_t s = 0; s < t.size(); ++s) {
      const std::size_t first = t.action_begin[s], last = t.action_begin[s + 1];
      double value = optimal ? -std::numeric_limits<double>::infinity() : 0.0;
      for (std::size_t k = first; k < last; ++k) {
        const double q = q_value(t, k, v, options.gamma);
        value = optimal ? (q > value ? q : value) : value + q;
      }
      if (!optimal) value /= static_cast<double>(last - first);
      const double change = std::abs(value - v[s]);
      if (change > residual || std::isnan(change)) residual = std::isnan(change) ? INFINITY : change;
      v[s] = value;
    }
    if (residual < options.tolerance) return {sweep, residual};
    if (!std::isfinite(residual)) break;
  }
  std::ostringstream allowed;
  allowed.precision(6);
  allowed << (optimal ? "value iteration" : "the uniform-random policy's evaluation") << " did not reach residual < "
          << options.tolerance << " (residual " << residual << " after " << sweep << " sweeps at gamma = "
          << options.gamma << ")"
          << (options.gamma >= 1.0 ? "; at gamma = 1 it converges only if every policy's episodes end, and slowly "
                                     "where they take long: use gamma < 1 (or raise max_iterations)"
                                   : "; raise max_iterations or the tolerance");
  throw_invalid("max_iterations", options.max_iterations, allowed.str());
}

}  // namespace solve_detail

template <ExplicitModel M>
Solution solve(const M& model, const typename M::State& start, const SolveOptions& options) {
  using State = typename M::State;
  using namespace solve_detail;
  check_solve_options(options);
  const RewardBounds bounds = model.reward_bounds();

  // 1. Breadth-first enumeration; `states[i]` is the state of index i (discovery order).
  std::vector<State> states{start};
  std::unordered_map<State, std::size_t> index{{start, 0}};
  Table table;
  std::vector<Action> start_actions;
  auto name = [&](std::size_t s) { return "state " + state_text(model, states[s], s); };
  for (std::size_t s = 0; s < states.size(); ++s) {
    // A copy: `states` grows below, and an actions() range may refer to its argument.
    const State state = states[s];
    std::size_t count = 0;
    for (const Action action : model.actions(state)) {
      if (s == 0) start_actions.push_back(action);
      ++count;
      // The outcomes are copied into a vector: transitions() may return a temporary.
      const std::vector<Outcome<State>> outcomes = model.transitions(state, action);
      const auto where = [&](std::size_t i) {
        return "outcome " + std::to_string(i) + " of transitions(" + name(s) + ", action " + std::to_string(action) +
               ")";
      };
      if (outcomes.empty()) {
        throw_invalid("transitions(" + name(s) + ", action " + std::to_string(action) + ")", "[]",
                      "expected at least one outcome");
      }
      double total = 0.0;
      for (std::size_t i = 0; i < outcomes.size(); ++i) {
        const Outcome<State>& o = outcomes[i];
        if (!(o.probability >= 0.0 && o.probability <= 1.0)) {
          throw_invalid("probability of " + where(i), o.probability, "expected a probability in [0, 1]");
        }
        if (!(o.reward >= bounds.min && o.reward <= bounds.max)) {
          std::ostringstream allowed;
          allowed.precision(17);
          allowed << "must be within reward_bounds() = [" << bounds.min << ", " << bounds.max << "]";
          throw_invalid("reward of " + where(i), o.reward, allowed.str());
        }
        total += o.probability;
        std::size_t next = kTerminal;
        if (!o.terminal) {
          const auto [it, inserted] = index.try_emplace(o.next, states.size());
          if (inserted) {
            if (states.size() >= options.max_states) {
              throw_invalid("max_states", options.max_states,
                            "more states are reachable from the start: " + std::to_string(states.size() + 1) +
                                " found before the enumeration stopped; raise the cap (or give a smaller model)");
            }
            states.push_back(o.next);
          }
          next = it->second;
        }
        table.edges.push_back({o.probability, o.reward, next});
      }
      if (!(std::abs(total - 1.0) <= 1e-9)) {
        std::ostringstream value;
        value.precision(17);
        value << total;
        throw_invalid("sum of the probabilities of transitions(" + name(s) + ", action " + std::to_string(action) + ")",
                      value.str(), "expected 1 (within 1e-9)");
      }
      table.edge_begin.push_back(table.edges.size());
    }
    if (count == 0) {
      throw_invalid("actions(" + name(s) + ")", "[]",
                    "every state reached by a non-terminal transition needs at least one action");
    }
    table.action_begin.push_back(table.edge_begin.size() - 1);
  }

  Solution solution;
  solution.states = table.size();
  solution.actions = start_actions;

  // 2. Optimal values.
  std::vector<double> v(table.size(), 0.0);
  std::tie(solution.iterations, solution.residual) = iterate(table, v, options, /*optimal=*/true);
  for (std::size_t k = table.action_begin[0]; k < table.action_begin[1]; ++k) {
    solution.q.push_back(q_value(table, k, v, options.gamma));
  }
  solution.value = -std::numeric_limits<double>::infinity();
  for (const double q : solution.q) solution.value = std::max(solution.value, q);
  const double tie = 1e-9 * (1.0 + std::abs(solution.value));
  for (std::size_t i = 0; i < solution.q.size(); ++i) {
    if (solution.q[i] >= solution.value - tie) solution.optimal.push_back(solution.actions[i]);
  }

  // 3. The uniform-random policy.
  std::vector<double> r(table.size(), 0.0);
  std::tie(solution.random_iterations, solution.random_residual) = iterate(table, r, options, /*optimal=*/false);
  double sum = 0.0;
  for (std::size_t k = table.action_begin[0]; k < table.action_begin[1]; ++k) {
    solution.random_q.push_back(q_value(table, k, r, options.gamma));
    sum += solution.random_q.back();
  }
  solution.random_value = sum / static_cast<double>(solution.random_q.size());
  return solution;
}

}  // namespace aags
