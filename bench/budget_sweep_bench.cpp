// Cost per sample against the budget (docs/BENCHMARKS.md "Cost per sample"): one decision of
// AAGS, GBOP and UCT on sailing 40×40 from a fixed start (the seeded problem of
// bench/planner_bench.cpp; horizon 50, γ = 0.95, the paper's parameters otherwise) at budgets
// 500, 5 000, 50 000, 10⁶ and, for UCT, 10⁷, each in two modes:
//   warm  the planner object made one untimed decision first (its graph keeps its capacity:
//         the decisions 2, 3, … of an episode);
//   cold  every timed iteration constructs a new planner and makes its first decision (the
//         first decision of an episode, paying the page faults of fresh memory).
// Counters: seconds_per_sample (a rate counter, inverted: elapsed / samples spent), samples,
// nodes, graph_bytes_per_node (SearchGraph::bookkeeping_bytes / nodes), page_faults (minor
// faults per decision, getrusage), max_rss_mb (the process's peak
// resident set so far: run one configuration per process to read it per configuration, as
// scripts/budget_sweep.py does).
//
//   build/bench/budget_sweep_bench --benchmark_filter='^Aags/1000000/1/'   # 1 = warm, 0 = cold
//   build/bench/budget_sweep_bench --benchmark_filter='^FlatnessAags'      # warm 10⁶ / warm 500, paired
//   /usr/bin/python3 scripts/budget_sweep.py build/bench/budget_sweep_bench   # the whole sweep + figure
#include <sys/resource.h>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <ctime>
#include <memory>
#include <vector>

#include "aags/env/sailing.hpp"
#include "aags/planners/aags.hpp"
#include "aags/planners/gbop.hpp"
#include "aags/planners/uct.hpp"

namespace {

aags::Sailing make_sailing() {
  aags::SailingConfig config;
  config.seed = 2023;
  return aags::Sailing(config);
}

long minor_faults() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_minflt;
}

double max_rss_mb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in kB on Linux
}

aags::AagsConfig aags_config() {
  aags::AagsConfig config;  // α = 0.5, ε = 0.2, c_req = 0.9: the paper's
  return config;
}
aags::GbopConfig gbop_config() { return {}; }
aags::UctConfig uct_config() { return {}; }  // c = 8, rollout 25: the paper's

template <class Planner>
std::uint64_t planner_statistics_empirical(const Planner& planner) {
  return planner.statistics().empirical_steps;
}

template <class Planner, class Config>
void sweep(benchmark::State& state, Config config) {
  const aags::Sailing env = make_sailing();
  config.budget = static_cast<std::uint64_t>(state.range(0));
  config.horizon = 50;
  config.gamma = 0.95;
  config.max_nodes = std::max<std::uint64_t>(config.max_nodes, config.budget + 1);  // no node cap below the budget
  const bool warm = state.range(1) != 0;
  std::unique_ptr<Planner> planner;
  if (warm) {
    planner = std::make_unique<Planner>(env, config);
    benchmark::DoNotOptimize(planner->plan(env.initial_state()));
  }
  std::uint64_t samples = 0;
  long faults = 0;
  aags::Decision d;
  for (auto _ : state) {
    if (!warm && planner) {
      state.PauseTiming();  // freeing the last graph is not part of a first decision
      planner.reset();
      state.ResumeTiming();
    }
    const long faults_before = minor_faults();
    if (!warm) planner = std::make_unique<Planner>(env, config);
    d = planner->plan(env.initial_state());
    benchmark::DoNotOptimize(d);
    faults += minor_faults() - faults_before;
    samples += d.samples;
  }
  state.counters["seconds_per_sample"] =
      benchmark::Counter(static_cast<double>(samples), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["samples"] = static_cast<double>(d.samples);
  state.counters["nodes"] = static_cast<double>(d.nodes);
  state.counters["trajectories"] = static_cast<double>(d.trajectories);
  if constexpr (requires { planner->statistics().empirical_steps; }) {
    // AAGS: steps drawn from the empirical model of known pairs, free of budget but not of time.
    state.counters["empirical_steps"] = static_cast<double>(planner_statistics_empirical(*planner));
  }
  // The graph's own storage per node (states and bookkeeping, SearchGraph::bookkeeping_bytes,
  // by capacity); the planners' bounds and per-edge extras come on top.
  state.counters["graph_bytes_per_node"] =
      static_cast<double>(planner->graph().bookkeeping_bytes()) / static_cast<double>(planner->graph().size());
  state.counters["page_faults"] = static_cast<double>(faults) / static_cast<double>(state.iterations());
  state.counters["max_rss_mb"] = max_rss_mb();
}

void Aags(benchmark::State& state) { sweep<aags::AagsPlanner<aags::Sailing>>(state, aags_config()); }
void Gbop(benchmark::State& state) { sweep<aags::GbopPlanner<aags::Sailing>>(state, gbop_config()); }
void Uct(benchmark::State& state) { sweep<aags::UctPlanner<aags::Sailing>>(state, uct_config()); }

void budgets(benchmark::internal::Benchmark* b, bool ten_million) {
  for (const std::int64_t budget : {500, 5'000, 50'000, 1'000'000}) {
    for (const std::int64_t warm : {1, 0}) b->Args({budget, warm});
  }
  if (ten_million) {
    for (const std::int64_t warm : {1, 0}) b->Args({10'000'000, warm});
  }
  b->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();  // CPU time: the machine is shared
}

// The flatness ratio in one process: warm CPU time per sample at budget `large` over warm
// at 500, measured in alternating rounds (about a second of 500-sample decisions, then one
// decision at `large`) so that the load of a shared machine moves both alike; the counter
// `ratio` is the median of the rounds' ratios (range: ratio_min, ratio_max). Cheaper to trust
// than two separate processes of the sweep above.
template <class Planner, class Config>
void flatness(benchmark::State& state, Config config) {
  const aags::Sailing env = make_sailing();
  config.horizon = 50;
  config.gamma = 0.95;
  Config small = config, large = config;
  small.budget = 500;
  large.budget = static_cast<std::uint64_t>(state.range(0));
  large.max_nodes = std::max<std::uint64_t>(large.max_nodes, large.budget + 1);
  Planner small_planner(env, small), large_planner(env, large);
  benchmark::DoNotOptimize(small_planner.plan(env.initial_state()));  // warm: both have made a decision
  benchmark::DoNotOptimize(large_planner.plan(env.initial_state()));
  const auto cpu = [] {  // the process's CPU seconds
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
  };
  std::vector<double> ratios;
  for (auto _ : state) {
    double start = cpu();
    std::uint64_t samples = 0;
    while (cpu() - start < 1.0) samples += small_planner.plan(env.initial_state()).samples;
    const double small_per_sample = (cpu() - start) / static_cast<double>(samples);
    start = cpu();
    const aags::Decision d = large_planner.plan(env.initial_state());
    const double large_per_sample = (cpu() - start) / static_cast<double>(d.samples);
    ratios.push_back(large_per_sample / small_per_sample);
  }
  std::sort(ratios.begin(), ratios.end());
  state.counters["ratio"] = ratios[ratios.size() / 2];
  state.counters["ratio_min"] = ratios.front();
  state.counters["ratio_max"] = ratios.back();
}

void FlatnessAags(benchmark::State& state) { flatness<aags::AagsPlanner<aags::Sailing>>(state, aags_config()); }
void FlatnessGbop(benchmark::State& state) { flatness<aags::GbopPlanner<aags::Sailing>>(state, gbop_config()); }
void FlatnessUct(benchmark::State& state) { flatness<aags::UctPlanner<aags::Sailing>>(state, uct_config()); }

}  // namespace

// Names: <Planner>/<budget>/<1 = warm, 0 = cold>.
BENCHMARK(Aags)->Apply([](benchmark::internal::Benchmark* b) { budgets(b, false); });
BENCHMARK(Gbop)->Apply([](benchmark::internal::Benchmark* b) { budgets(b, false); });
BENCHMARK(Uct)->Apply([](benchmark::internal::Benchmark* b) { budgets(b, true); });
// Flatness<Planner>/<budget>: five rounds (about 5 s plus five decisions at the budget each).
BENCHMARK(FlatnessAags)->Arg(1'000'000)->Iterations(5)->Unit(benchmark::kSecond);
BENCHMARK(FlatnessGbop)->Arg(1'000'000)->Iterations(5)->Unit(benchmark::kSecond);
BENCHMARK(FlatnessUct)->Arg(1'000'000)->Arg(10'000'000)->Iterations(5)->Unit(benchmark::kSecond);
