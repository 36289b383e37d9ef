// Environment speed (targets: sailing 40x40 step <= 2 µs, state hash <= 200 ns).
// Run: build/bench/env_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <functional>
#include <unordered_set>

#include "aags/env/factory.hpp"

namespace {

aags::Sailing paper_sailing() {
  aags::SailingConfig config;  // 40x40, p_wind = 0.1, broken rudder
  config.seed = 1;
  return aags::Sailing(config);
}

// One generative call: copy the state, turn, move, update the wind, reward.
void BM_SailingStep(benchmark::State& bench) {
  const aags::Sailing env = paper_sailing();
  aags::Rng rng(2);
  aags::SailingState state = env.initial_state();
  aags::Action action = 0;
  for (auto _ : bench) {
    auto transition = env.step(state, action, rng);
    benchmark::DoNotOptimize(transition.reward);
    state = transition.next;
    action = (action + 1) % 3;
  }
  bench.counters["state_bytes"] = sizeof(aags::SailingState);
}
BENCHMARK(BM_SailingStep);

// The wind update alone is most of the step; with p_wind = 0 only copy + move + reward remain.
void BM_SailingStepCalm(benchmark::State& bench) {
  aags::SailingConfig config;
  config.seed = 1;
  config.wind_change_prob = 0.0;
  const aags::Sailing env(config);
  aags::Rng rng(2);
  aags::SailingState state = env.initial_state();
  for (auto _ : bench) {
    auto transition = env.step(state, 1, rng);
    benchmark::DoNotOptimize(transition.reward);
    state = transition.next;
  }
}
BENCHMARK(BM_SailingStepCalm);

void BM_SailingStateHash(benchmark::State& bench) {
  const aags::Sailing env = paper_sailing();
  aags::SailingState state = env.initial_state();
  const std::hash<aags::SailingState> hash;
  for (auto _ : bench) {
    benchmark::DoNotOptimize(state);
    benchmark::DoNotOptimize(hash(state));
  }
}
BENCHMARK(BM_SailingStateHash);

void BM_SailingStateCopy(benchmark::State& bench) {
  const aags::Sailing env = paper_sailing();
  const aags::SailingState state = env.initial_state();
  for (auto _ : bench) {
    aags::SailingState copy = state;
    benchmark::DoNotOptimize(copy);
  }
}
BENCHMARK(BM_SailingStateCopy);

// Equality of two equal states (the worst case: every word compared).
void BM_SailingStateEqual(benchmark::State& bench) {
  const aags::Sailing env = paper_sailing();
  const aags::SailingState a = env.initial_state();
  aags::SailingState b = a;
  for (auto _ : bench) {
    benchmark::DoNotOptimize(b);
    benchmark::DoNotOptimize(a == b);
  }
}
BENCHMARK(BM_SailingStateEqual);

void BM_GridWorldStep(benchmark::State& bench) {
  const aags::GridWorld env(aags::GridConfig{});
  aags::Rng rng(3);
  aags::GridState state = env.initial_state();
  aags::Action action = 0;
  for (auto _ : bench) {
    auto transition = env.step(state, action, rng);
    benchmark::DoNotOptimize(transition.reward);
    state = transition.next;
    action = (action + 1) % 5;
  }
}
BENCHMARK(BM_GridWorldStep);

}  // namespace
