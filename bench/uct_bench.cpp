// UCT speed on sailing 40×40 (docs/BENCHMARKS.md "Speed"): one UCT decision from a fixed start at
// budgets 100, 500, 5 000, 50 000 (the paper's c = 8, rollout 25, γ = 0.95; tree depth limit
// 50), against 500 bare environment steps with random actions measured in the same run (the
// same seeded problem as bench/planner_bench.cpp). Counters: tree nodes, samples spent,
// trajectories, and the tree's bytes per node (storage bookkeeping + N, Q per edge). One
// untimed decision warms the tree's memory first (a planner lives for a whole episode).
//
//   build/bench/uct_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "aags/env/sailing.hpp"
#include "aags/planners/uct.hpp"

namespace {

aags::Sailing make_sailing() {
  aags::SailingConfig config;
  config.seed = 2023;
  return aags::Sailing(config);
}

void BM_UctSailingBareSteps500(benchmark::State& state) {
  const aags::Sailing env = make_sailing();
  aags::Rng rng(1);
  for (auto _ : state) {
    aags::SailingState s = env.initial_state();
    for (int i = 0; i < 500; ++i) {
      const auto actions = env.actions(s);
      auto t = env.step(s, actions[rng.integer(actions.size())], rng);
      s = std::move(t.next);
    }
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_UctSailingBareSteps500)->Unit(benchmark::kMillisecond);

void BM_UctDecision(benchmark::State& state) {
  const aags::Sailing env = make_sailing();
  aags::UctConfig config;  // c = 8, γ = 0.95, rollout 25: the paper's
  config.budget = static_cast<std::uint64_t>(state.range(0));
  config.horizon = 50;
  aags::UctPlanner<aags::Sailing> planner(env, config);
  aags::Decision d = planner.plan(env.initial_state());
  for (auto _ : state) {
    d = planner.plan(env.initial_state());
    benchmark::DoNotOptimize(d);
  }
  state.counters["nodes"] = static_cast<double>(d.nodes);
  state.counters["samples"] = static_cast<double>(d.samples);
  state.counters["trajectories"] = static_cast<double>(d.trajectories);
  // The tree's storage (state + bookkeeping, SearchGraph::bookkeeping_bytes) plus UCT's own
  // N(s, a) and Q(s, a) per edge.
  const auto& tree = planner.graph();
  const double per_node =
      (static_cast<double>(tree.bookkeeping_bytes()) +
       static_cast<double>(tree.num_edges()) * (sizeof(std::uint64_t) + sizeof(double))) /
      static_cast<double>(tree.size());
  state.counters["bytes_per_node"] = per_node;
}
BENCHMARK(BM_UctDecision)->Arg(100)->Arg(500)->Arg(5000)->Arg(50000)->Unit(benchmark::kMillisecond);

}  // namespace
