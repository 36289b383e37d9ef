// Benchmarks of the belief-function core (docs/ALGORITHMS.md §2-§3):
//   * dist2belief from counts, k = 2, 3, 4, 8, 12, non-negative and pseudo-inverse
//     (targets: <= 1 µs for k <= 4, <= 100 µs for k = 12, Release);
//   * lower + upper expectation of a cached belief function, k <= 4 (target <= 50 ns).
// Inputs are a fixed-seed pool of count vectors like those of a search: N = 5..60 samples
// of a random distribution, so most vectors have clipped intervals.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "aags/dist2belief.hpp"
#include "aags/rng.hpp"

namespace {

using Counts = std::vector<std::uint64_t>;

std::vector<Counts> count_pool(int k, int size) {
  aags::Rng rng(aags::derive_seed(12345, {static_cast<std::uint64_t>(k)}));
  std::vector<Counts> pool;
  for (int v = 0; v < size; ++v) {
    std::vector<double> weights(static_cast<std::size_t>(k));
    double sum = 0.0;
    for (double& w : weights) sum += (w = rng.exponential());
    Counts counts(static_cast<std::size_t>(k), 0);
    const std::uint64_t samples = 5 + rng.integer(56);
    for (std::uint64_t s = 0; s < samples; ++s) {
      double u = rng.uniform() * sum;
      std::size_t i = 0;
      while (i + 1 < counts.size() && u >= weights[i]) u -= weights[i++];
      ++counts[i];
    }
    pool.push_back(std::move(counts));
  }
  return pool;
}

void BM_Dist2Belief(benchmark::State& state, aags::Dist2BeliefMethod method) {
  const int k = static_cast<int>(state.range(0));
  const std::vector<Counts> pool = count_pool(k, 64);
  aags::Dist2BeliefOptions options;
  options.epsilon = 0.2;
  options.method = method;
  std::size_t next = 0;
  for (auto _ : state) {
    aags::BeliefFunction belief = aags::dist2belief(pool[next], options, 0.9);
    benchmark::DoNotOptimize(belief);
    next = (next + 1) % pool.size();
  }
}
void BM_Dist2BeliefNonNegative(benchmark::State& state) { BM_Dist2Belief(state, aags::Dist2BeliefMethod::kNonNegative); }
void BM_Dist2BeliefPseudoInverse(benchmark::State& state) {
  BM_Dist2Belief(state, aags::Dist2BeliefMethod::kPseudoInverse);
}
BENCHMARK(BM_Dist2BeliefNonNegative)->Arg(2)->Arg(3)->Arg(4)->Arg(8)->Arg(12);
BENCHMARK(BM_Dist2BeliefPseudoInverse)->Arg(2)->Arg(3)->Arg(4)->Arg(8)->Arg(12);

// Lower + upper expectation (one pass) of cached belief functions, as a planner's backup
// does once the structure is memoised.
void BM_Expectation(benchmark::State& state) {
  const int k = static_cast<int>(state.range(0));
  const std::vector<Counts> pool = count_pool(k, 16);
  aags::Dist2BeliefOptions options;
  options.epsilon = 0.2;
  std::vector<aags::BeliefFunction> beliefs;
  for (const Counts& counts : pool) beliefs.push_back(aags::dist2belief(counts, options, 0.9));
  std::vector<double> values(static_cast<std::size_t>(k));
  for (int i = 0; i < k; ++i) values[static_cast<std::size_t>(i)] = std::sin(1.0 + i);
  std::size_t next = 0;
  for (auto _ : state) {
    const aags::Interval e = beliefs[next].expectation(values, -20.0, 20.0);
    benchmark::DoNotOptimize(e);
    next = (next + 1) % beliefs.size();
  }
}
BENCHMARK(BM_Expectation)->Arg(2)->Arg(3)->Arg(4);

}  // namespace
