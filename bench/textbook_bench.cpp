// Cost per sample of the planners on small models (docs/BENCHMARKS.md "Cost per sample",
// "Small models"): one decision from the start of each textbook environment
// (aags/env/textbook.hpp) by UCT, GBOP and AAGS at budgets 10³ and 10⁴, the paper's
// parameters otherwise (γ = 0.95, horizon 50; UCT c = 8, rollout 25; AAGS α = 0.5). The
// planner is warmed up by one untimed decision (a planner lives for an episode); every timed
// decision plans from scratch (reuse_graph off), so all are the same search. Counters:
// `per_sample` = CPU time per generative-model call (AAGS may stop before its budget: its
// idle rule; the counter divides by the calls it made), `samples`, `nodes`, and for GBOP
// `problems_kept` (the share of KL problems its clean rule kept) and `recomputations`
// per sample.
//
//   build/bench/textbook_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// scripts/textbook_cost.py runs it and prints GBOP / UCT and AAGS / UCT per environment.
#include <benchmark/benchmark.h>

#include <string>

#include "aags/env/textbook.hpp"
#include "aags/planners/aags.hpp"
#include "aags/planners/gbop.hpp"
#include "aags/planners/uct.hpp"

namespace {

// The environments as in docs/ENVIRONMENTS.md's defaults, except the gambler (goal 16 from
// capital 5, the truth suite's small instance) and a slippery cliff (slip 0.1).
aags::FiniteMdp make(int index) {
  switch (index) {
    case 0: return aags::make_textbook("frozenlake", nlohmann::json::object());
    case 1: return aags::make_textbook("gambler", {{"goal", 16}, {"start", 5}});
    case 2: return aags::make_textbook("riverswim", nlohmann::json::object());
    case 3: return aags::make_textbook("sixarms", nlohmann::json::object());
    case 4: return aags::make_textbook("cliff", {{"slip", 0.1}});
    default: return aags::make_textbook("corridor", nlohmann::json::object());
  }
}
constexpr const char* kNames[] = {"frozenlake", "gambler", "riverswim", "sixarms", "cliff", "corridor"};

template <class Planner, class Config>
void run(benchmark::State& state, Config config) {
  const aags::FiniteMdp env = make(static_cast<int>(state.range(0)));
  config.budget = static_cast<std::uint64_t>(state.range(1));
  Planner planner(env, config);
  aags::Decision d = planner.plan(env.initial_state());
  std::uint64_t samples = 0;
  for (auto _ : state) {
    d = planner.plan(env.initial_state());
    samples += d.samples;
    benchmark::DoNotOptimize(d);
  }
  state.SetLabel(kNames[state.range(0)]);
  state.counters["per_sample"] =
      benchmark::Counter(static_cast<double>(samples), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["samples"] = static_cast<double>(d.samples);
  state.counters["nodes"] = static_cast<double>(d.nodes);
  if constexpr (requires { planner.statistics().problems_kept; }) {
    const auto& s = planner.statistics();
    state.counters["problems_kept"] =
        static_cast<double>(s.problems_kept) / static_cast<double>(s.problems_kept + s.problems_solved);
    state.counters["recomputations"] = static_cast<double>(s.recomputations) / static_cast<double>(d.samples);
  }
}

void BM_Uct(benchmark::State& state) { run<aags::UctPlanner<aags::FiniteMdp>>(state, aags::UctConfig{}); }
void BM_Gbop(benchmark::State& state) { run<aags::GbopPlanner<aags::FiniteMdp>>(state, aags::GbopConfig{}); }
void BM_Aags(benchmark::State& state) { run<aags::AagsPlanner<aags::FiniteMdp>>(state, aags::AagsConfig{}); }

void arguments(benchmark::internal::Benchmark* b) {
  b->ArgNames({"env", "budget"});
  for (int env = 0; env < 6; ++env) {
    for (int budget : {1000, 10000}) b->Args({env, budget});
  }
  b->Unit(benchmark::kMicrosecond);
}
BENCHMARK(BM_Uct)->Apply(arguments);
BENCHMARK(BM_Gbop)->Apply(arguments);
BENCHMARK(BM_Aags)->Apply(arguments);

}  // namespace
