#pragma once
// Monte-Carlo calibration of the confidence c(ε, N, k) (docs/ALGORITHMS.md §4, model `calibrated`;
// docs/CONFIDENCE.md says how the shipped table was made and how to regenerate it).
//
//   c(ε, N, k) = P( max_i |p̂_i - p_i| < ε/2 ),   p ~ Dirichlet(1_k),   N p̂ ~ Multinomial(N, p).
//
// One Monte-Carlo run per (k, N) draws `trials` pairs (p, p̂), records the maximum deviation
// D = max_i |p̂_i - p_i| of each, and gives the whole ε curve at once: ĉ(ε) = #{D < ε/2} / trials
// (monotone in ε by construction). Its standard error is sqrt(c(1-c)/trials) <= 0.5/sqrt(trials).
//
// Samplers (built on aags::Rng only, never <random>):
//   Dirichlet(1_k)    normalised standard exponentials, p_i = E_i / Σ_j E_j;
//   Multinomial(N, p) sequential conditional binomials,
//                     n_i ~ Binomial(N - Σ_{j<i} n_j, p_i / (1 - Σ_{j<i} p_j)), n_k = the rest;
//   Binomial(n, p)    exact inversion of the distribution function (see sample_binomial).

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "aags/rng.hpp"

namespace aags::calibration {

// Exact Binomial(n, p) draw by inversion with one uniform per attempt: for p > 1/2 it
// returns n - Binomial(n, 1-p); for n·p < 30 it searches upward from 0 with
// P(x+1) = P(x)·(n-x)/(x+1)·p/(1-p), P(0) = (1-p)^n; otherwise it searches outward from
// the mode m = floor((n+1)p) (P(m) from lgamma), alternating above and below, so the cost
// is O(1 + sqrt(n p (1-p))). Each of these is the inversion of a fixed ordering of the
// support, hence exact up to floating-point rounding of the probabilities (a uniform that
// rounding leaves unplaced is redrawn). Same seed -> same draws on the same platform.
std::uint64_t sample_binomial(Rng& rng, std::uint64_t n, double p);

// counts ~ Multinomial(n, p) by sequential conditional binomials (header comment).
// `p` must be a probability vector (non-negative, summing to 1 up to rounding) and
// counts.size() == p.size() >= 1.
void sample_multinomial(Rng& rng, std::uint64_t n, std::span<const double> p, std::span<std::uint64_t> counts);

// p ~ Dirichlet(1, ..., 1), the uniform distribution on the simplex: normalised exponentials.
void sample_flat_dirichlet(Rng& rng, std::span<double> p);

// One draw of D = max_i |n_i/N - p_i| with p ~ Dirichlet(1_k), n ~ Multinomial(N, p);
// outcomes >= 1, samples >= 1.
double sample_max_deviation(Rng& rng, int outcomes, std::uint64_t samples);

// Monte-Carlo estimate of c(ε, N, k) for every ε of `epsilons` (ascending) from `trials`
// draws of D with Rng(derive_seed(seed, {k, N})): element j is #{D < ε_j/2} / trials.
// Throws InvalidArgument for outcomes < 1, samples < 1, trials < 1 or unsorted epsilons.
std::vector<double> estimate_confidence(int outcomes, std::uint64_t samples, std::span<const double> epsilons,
                                        std::uint64_t trials, std::uint64_t seed);

// The same Monte-Carlo run as estimate_confidence (the same draws from the same stream, so
// the totals equal its counts), split by the number of outcomes the N samples showed,
// k_obs = #{i : n_i > 0} (1..min(k, N)): what a planner sees instead of the true k.
struct ObservedOutcomeEstimate {
  std::vector<std::uint64_t> trials;                  // [k_obs] trials that showed k_obs outcomes
  std::vector<std::vector<std::uint64_t>> successes;  // [k_obs][j] of those, #{D < ε_j/2}
};
ObservedOutcomeEstimate estimate_confidence_by_observed_outcomes(int outcomes, std::uint64_t samples,
                                                                 std::span<const double> epsilons,
                                                                 std::uint64_t trials, std::uint64_t seed);

// --- The calibrated table ------------------------------------------------------------------

inline constexpr std::uint64_t kDefaultTableSeed = 20230227;  // fixed: the shipped table
inline constexpr std::uint64_t kDefaultTableTrials = 50000;
inline constexpr std::uint64_t kDefaultReportSeed = 777;  // a fresh estimate, never the table's seed
inline constexpr std::uint64_t kDefaultReportTrials = 20000;

// Grid of the table: which k, N and ε are estimated.
struct TableSpec {
  std::vector<int> outcomes;             // k, contiguous and ascending (2..16: dist2belief's K_max <= 16)
  std::vector<std::uint64_t> samples;    // N, ascending, >= 1 (1..20, then ~10% steps to 1000)
  std::vector<double> epsilons;          // ε, ascending in (0, 1] (0.01, 0.02, ..., 1.00)
  std::uint64_t trials = kDefaultTableTrials;
  std::uint64_t seed = kDefaultTableSeed;
};
TableSpec default_table_spec();

// c(ε, N, k) on a grid, monotone non-decreasing in N and in ε, with bilinear interpolation.
struct ConfidenceTable {
  std::vector<int> outcomes;
  std::vector<double> samples;
  std::vector<double> epsilons;
  std::vector<double> values;  // values[(ki * samples.size() + ni) * epsilons.size() + ei]
  std::uint64_t seed = 0;
  std::uint64_t trials = 0;
  double max_standard_error = 0;  // max over cells of sqrt(ĉ(1-ĉ)/trials) of the raw estimates

  double at(std::size_t ki, std::size_t ni, std::size_t ei) const {
    return values[(ki * samples.size() + ni) * epsilons.size() + ei];
  }
  int max_outcomes() const { return outcomes.empty() ? 0 : outcomes.back(); }

  // Interpolated c(ε, N, k) for ε ∈ (0, 1], N >= 0 and k within the table (callers map
  // k to max(k, 2) and validate). Bilinear in (ε, N) between grid nodes, with c = 0 on the
  // virtual lines ε = 0 and N = 0 (no accuracy, no samples: no confidence). Beyond the
  // largest N the deviation scales as 1/sqrt(N): c(ε, N) = c(min(1, ε·sqrt(N/N_max)), N_max).
  // Bilinear interpolation of a table monotone in both arguments is monotone in both.
  double lookup(double epsilon, double samples, int outcomes) const;
};

// Runs the Monte-Carlo estimate of every (k, N) of the spec, then makes each ε column
// monotone in N by isotonic regression (pool-adjacent-violators: the least-squares monotone
// fit, which keeps the ε order) and finally takes a running max in ε.
ConfidenceTable generate_table(const TableSpec& spec);

// CSV: '#' comment lines (how it was made: command, seed, trials, standard error), a header
// "k,N,<ε_1>,...,<ε_m>", then one row per (k, N) with c at each ε, 4 decimals.
std::string table_to_csv(const ConfidenceTable& table);
// Parses table_to_csv's output; throws std::runtime_error naming the line on bad input
// (including a file without data rows, such as the placeholder of a fresh checkout).
ConfidenceTable parse_table_csv(std::string_view text);

}  // namespace aags::calibration
