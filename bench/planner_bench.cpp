// Planner speed on sailing 40×40 (docs/BENCHMARKS.md "Speed"): one AAGS / GBOP decision from a fixed
// start at budgets 100, 500, 5 000, 50 000 (horizon 50, γ = 0.95, ε = 0.2, c_req = 0.9,
// α = 0.5), against 500 bare environment steps measured in the same run. Counters: nodes of
// the final graph and the graph's bytes per node (state + bookkeeping, SearchGraph::
// bookkeeping_bytes; the planners' own bound arrays add 6 doubles per node and 2–4 words
// per edge). The planner is warmed up by one untimed decision (see run_planner).
// Ring: AAGS, GBOP and UCT at budget 500 on a 20-state stochastic ring whose actions()
// returns a std::vector, as model.hpp documents (a heap allocation per call): the cost of a
// planner that asks the model for a stored state's actions shows here.
//
//   build/bench/planner_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "aags/env/sailing.hpp"
#include "aags/planners/aags.hpp"
#include "aags/planners/gbop.hpp"
#include "aags/planners/uct.hpp"

#include <vector>

namespace {

aags::Sailing make_sailing() {
  aags::SailingConfig config;
  config.seed = 2023;
  return aags::Sailing(config);
}

void BM_SailingBareSteps500(benchmark::State& state) {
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
BENCHMARK(BM_SailingBareSteps500)->Unit(benchmark::kMillisecond);

template <class Planner, class Config>
void run_planner(benchmark::State& state, Config config) {
  const aags::Sailing env = make_sailing();
  config.budget = static_cast<std::uint64_t>(state.range(0));
  config.horizon = 50;
  config.gamma = 0.95;
  Planner planner(env, config);
  // One untimed decision first: a planner lives for a whole episode, and its graph keeps its
  // capacity between decisions, so only an episode's first decision pays the page faults of
  // fresh memory (the cold 50 000-sample decision is ~2× slower on this machine).
  aags::Decision d = planner.plan(env.initial_state());
  for (auto _ : state) {
    d = planner.plan(env.initial_state());
    benchmark::DoNotOptimize(d);
  }
  state.counters["nodes"] = static_cast<double>(d.nodes);
  state.counters["samples"] = static_cast<double>(d.samples);
  state.counters["bytes_per_node"] =
      static_cast<double>(planner.graph().bookkeeping_bytes()) / static_cast<double>(planner.graph().size());
}

void BM_AagsDecision(benchmark::State& state) {
  aags::AagsConfig config;
  config.alpha = 0.5;
  config.epsilon = 0.2;
  config.confidence = 0.9;
  run_planner<aags::AagsPlanner<aags::Sailing>>(state, config);
}
BENCHMARK(BM_AagsDecision)->Arg(100)->Arg(500)->Arg(5000)->Arg(50000)->Unit(benchmark::kMillisecond);

void BM_GbopDecision(benchmark::State& state) { run_planner<aags::GbopPlanner<aags::Sailing>>(state, aags::GbopConfig{}); }
BENCHMARK(BM_GbopDecision)->Arg(100)->Arg(500)->Arg(5000)->Arg(50000)->Unit(benchmark::kMillisecond);

// A ring of 20 states: action a ∈ {0, 1} moves 1 + a + coin cells, reward 0.5 (the model of
// python/bench_overhead.py on 20 states).
struct VectorRing {
  using State = int;
  std::vector<aags::Action> actions(const int&) const { return {0, 1}; }
  aags::Transition<int> step(const int& s, aags::Action a, aags::Rng& rng) const {
    return {(s + 1 + a + (rng.uniform() < 0.5 ? 1 : 0)) % 20, 0.5, false};
  }
  aags::RewardBounds reward_bounds() const { return {0.0, 1.0}; }
};

template <class Planner, class Config>
void run_ring(benchmark::State& state, Config config) {
  const VectorRing ring;
  config.budget = 500;
  config.seed = 1;
  Planner planner(ring, config);
  aags::Decision d = planner.plan(0);
  for (auto _ : state) {
    d = planner.plan(0);
    benchmark::DoNotOptimize(d);
  }
  state.counters["nodes"] = static_cast<double>(d.nodes);
  state.counters["samples"] = static_cast<double>(d.samples);
}

void BM_AagsRing500(benchmark::State& state) { run_ring<aags::AagsPlanner<VectorRing>>(state, aags::AagsConfig{}); }
BENCHMARK(BM_AagsRing500)->Unit(benchmark::kMicrosecond);
void BM_GbopRing500(benchmark::State& state) { run_ring<aags::GbopPlanner<VectorRing>>(state, aags::GbopConfig{}); }
BENCHMARK(BM_GbopRing500)->Unit(benchmark::kMicrosecond);
void BM_UctRing500(benchmark::State& state) { run_ring<aags::UctPlanner<VectorRing>>(state, aags::UctConfig{}); }
BENCHMARK(BM_UctRing500)->Unit(benchmark::kMicrosecond);

}  // namespace
