// The trivial model of python/bench_overhead.py (a 50-state ring: each action moves
// 1 + action + coin cells, reward 0.5) written as a C++ model, so that the planners' own
// cost on it can be told apart from the binding's (docs/PYTHON.md, "Speed"). It draws the
// coin as uniform() < 0.5, like the Python model's rng.random() < 0.5, so the searches are
// the same. Prints the median CPU time per sample at budget 500 over 31 repeats, and AAGS's
// bound recomputations per sample and backpropagation passes stopped by their cap (on this
// model every action ties in exact arithmetic, see aags.hpp: before a* took ties within the
// tolerance, every pass ran to its cap, ~70 recomputations per sample instead of ~10).
//   cmake --build build --target aags_ring_reference && build/python/aags_ring_reference
#include <algorithm>
#include <array>
#include <cstdio>
#include <ctime>
#include <span>
#include <vector>

#include "aags/planners/aags.hpp"
#include "aags/planners/gbop.hpp"
#include "aags/planners/uct.hpp"

namespace {

struct Ring {
  using State = int;
  std::array<aags::Action, 2> moves{0, 1};
  std::span<const aags::Action> actions(const int&) const { return moves; }
  aags::Transition<int> step(const int& s, aags::Action a, aags::Rng& rng) const {
    return {(s + 1 + a + (rng.uniform() < 0.5 ? 1 : 0)) % 50, 0.5, false};
  }
  aags::RewardBounds reward_bounds() const { return {0.0, 1.0}; }
};

double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

template <class Planner>
void measure(const char* name, Planner planner) {
  std::vector<double> per_sample;
  for (int repeat = 0; repeat < 31; ++repeat) {
    const double start = cpu_seconds();
    std::uint64_t samples = 0;
    for (int i = 0; i < 5; ++i) samples += planner.plan(0).samples;
    per_sample.push_back((cpu_seconds() - start) / static_cast<double>(samples));
  }
  std::nth_element(per_sample.begin(), per_sample.begin() + 15, per_sample.end());
  std::printf("%-6s %10.3f\n", name, per_sample[15] * 1e6);
}

}  // namespace

int main() {
  const Ring ring;
  aags::AagsConfig aags_config;
  aags_config.seed = 1;
  aags::UctConfig uct_config;
  uct_config.seed = 1;
  aags::GbopConfig gbop_config;
  gbop_config.seed = 1;
  std::printf("C++ ring model, budget 500, median CPU µs/sample\n");
  measure("AAGS", aags::AagsPlanner<Ring>(ring, aags_config));
  {
    aags::AagsPlanner<Ring> planner(ring, aags_config);
    const aags::Decision d = planner.plan(0);
    std::printf("       AAGS: %.1f recomputations per sample, %llu of %llu passes cut off\n",
                static_cast<double>(planner.statistics().recomputations) / static_cast<double>(d.samples),
                static_cast<unsigned long long>(planner.statistics().propagation_cutoffs),
                static_cast<unsigned long long>(d.trajectories));
  }
  measure("UCT", aags::UctPlanner<Ring>(ring, uct_config));
  measure("GBOP", aags::GbopPlanner<Ring>(ring, gbop_config));
}
