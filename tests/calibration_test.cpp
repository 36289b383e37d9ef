// Tests of the Monte-Carlo calibration (include/aags/calibration.hpp): the samplers against
// their theoretical moments and distributions (fixed seeds), the estimator against the exact
// k = 2 integral, the shipped table against a fresh estimate within its stated error, the
// table's monotonicity, interpolation and CSV round trip, and `aags calibrate`.
#include "aags/calibration.hpp"

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "aags/confidence.hpp"
#include "aags/error.hpp"

#include "cli_runner.hpp"

namespace aags::detail {
std::string_view calibrated_confidence_csv();
}

namespace aags::calibration {
namespace {

using ::testing::HasSubstr;

double binomial_pmf(std::uint64_t n, std::uint64_t x, double p) {
  const double nd = static_cast<double>(n);
  const double xd = static_cast<double>(x);
  return std::exp(std::lgamma(nd + 1) - std::lgamma(xd + 1) - std::lgamma(nd - xd + 1) + xd * std::log(p) +
                  (nd - xd) * std::log1p(-p));
}

// --- Samplers -----------------------------------------------------------------------------------

TEST(BinomialSampler, MeanAndVarianceMatchTheory) {
  // (n, p) chosen to cover every branch: inversion from 0 (n p < 30), search from the mode,
  // and the reflection p > 1/2.
  const struct {
    std::uint64_t n;
    double p;
  } cases[] = {{1, 0.3}, {10, 0.3}, {1000, 0.01}, {60, 0.45}, {200, 0.4}, {1000, 0.5}, {5000, 0.2}, {50, 0.9}, {700, 0.97}};
  constexpr int kDraws = 200000;
  Rng rng(12345);
  for (const auto& c : cases) {
    double sum = 0;
    double sum_squares = 0;
    for (int i = 0; i < kDraws; ++i) {
      const std::uint64_t x = sample_binomial(rng, c.n, c.p);
      ASSERT_LE(x, c.n);
      sum += static_cast<double>(x);
      sum_squares += static_cast<double>(x) * static_cast<double>(x);
    }
    const double mean = sum / kDraws;
    const double variance = sum_squares / kDraws - mean * mean;
    const double n = static_cast<double>(c.n);
    const double true_variance = n * c.p * (1 - c.p);
    // Standard errors: of the mean sqrt(σ²/M); of the sample variance sqrt((2σ⁴ + κ4)/M) with
    // the binomial fourth cumulant κ4 = σ²(1 - 6p(1-p)). Tolerance 5 standard errors.
    const double kappa4 = true_variance * (1 - 6 * c.p * (1 - c.p));
    EXPECT_NEAR(mean, n * c.p, 5 * std::sqrt(true_variance / kDraws)) << c.n << " " << c.p;
    EXPECT_NEAR(variance, true_variance, 5 * std::sqrt((2 * true_variance * true_variance + kappa4) / kDraws))
        << c.n << " " << c.p;
  }
}

TEST(BinomialSampler, FrequenciesMatchTheProbabilityMassFunction) {
  constexpr int kDraws = 200000;
  for (const auto& [n, p] : {std::pair<std::uint64_t, double>{10, 0.3}, {200, 0.4}, {40, 0.8}}) {
    Rng rng(99 + n);
    std::vector<int> frequency(n + 1, 0);
    for (int i = 0; i < kDraws; ++i) ++frequency[sample_binomial(rng, n, p)];
    for (std::uint64_t x = 0; x <= n; ++x) {
      const double probability = binomial_pmf(n, x, p);
      // 5 binomial standard errors of a frequency, plus 1/M for cells of tiny probability.
      EXPECT_NEAR(frequency[x] / double(kDraws), probability,
                  5 * std::sqrt(probability * (1 - probability) / kDraws) + 1.0 / kDraws)
          << "n=" << n << " p=" << p << " x=" << x;
    }
  }
}

TEST(BinomialSampler, DegenerateCases) {
  Rng rng(1);
  EXPECT_EQ(sample_binomial(rng, 0, 0.5), 0u);
  EXPECT_EQ(sample_binomial(rng, 17, 0.0), 0u);
  EXPECT_EQ(sample_binomial(rng, 17, 1.0), 17u);
  EXPECT_EQ(sample_binomial(rng, 17, -0.1), 0u);
  // Same seed, same draws.
  Rng a(5);
  Rng b(5);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(sample_binomial(a, 300, 0.37), sample_binomial(b, 300, 0.37));
}

TEST(MultinomialSampler, MomentsMatchTheory) {
  const std::vector<double> p{0.1, 0.2, 0.3, 0.4};
  constexpr std::uint64_t kN = 50;
  constexpr int kDraws = 100000;
  Rng rng(2024);
  std::vector<double> sum(4, 0.0);
  std::vector<double> sum_squares(4, 0.0);
  double sum_cross = 0;  // n_0 · n_3
  std::vector<std::uint64_t> counts(4);
  for (int i = 0; i < kDraws; ++i) {
    sample_multinomial(rng, kN, p, counts);
    ASSERT_EQ(std::accumulate(counts.begin(), counts.end(), std::uint64_t{0}), kN);
    for (int j = 0; j < 4; ++j) {
      sum[j] += counts[j];
      sum_squares[j] += double(counts[j]) * counts[j];
    }
    sum_cross += double(counts[0]) * counts[3];
  }
  for (int j = 0; j < 4; ++j) {
    const double mean = sum[j] / kDraws;
    const double variance = sum_squares[j] / kDraws - mean * mean;
    const double true_variance = kN * p[j] * (1 - p[j]);
    EXPECT_NEAR(mean, kN * p[j], 5 * std::sqrt(true_variance / kDraws));
    // SE of a sample variance sqrt((2σ⁴ + κ4)/M), κ4 = σ²(1 - 6p(1-p)) <= σ² <= σ⁴/4.5 here.
    EXPECT_NEAR(variance, true_variance, 5 * std::sqrt(3 * true_variance * true_variance / kDraws));
  }
  // Cov(n_0, n_3) = -N p_0 p_3 = -2; the standard error of the sample covariance is below
  // sqrt(Var(n_0) Var(n_3) (1 + ρ²)/M) <= sqrt(2 · 4.5 · 12/M).
  const double covariance = sum_cross / kDraws - (sum[0] / kDraws) * (sum[3] / kDraws);
  EXPECT_NEAR(covariance, -double(kN) * p[0] * p[3], 5 * std::sqrt(2 * 4.5 * 12 / double(kDraws)));
}

TEST(DirichletSampler, FlatDirichletMomentsAndMarginal) {
  // Dirichlet(1_k): E p_1 = 1/k, Var p_1 = (k-1)/(k²(k+1)), P(p_1 < x) = 1 - (1-x)^{k-1}.
  constexpr int kDraws = 100000;
  for (int k : {2, 3, 7}) {
    Rng rng(77 + k);
    std::vector<double> p(k);
    double sum = 0;
    double sum_squares = 0;
    int below = 0;
    for (int i = 0; i < kDraws; ++i) {
      sample_flat_dirichlet(rng, p);
      ASSERT_NEAR(std::accumulate(p.begin(), p.end(), 0.0), 1.0, 1e-12);
      ASSERT_TRUE(std::all_of(p.begin(), p.end(), [](double v) { return v >= 0.0; }));
      sum += p[0];
      sum_squares += p[0] * p[0];
      below += p[0] < 0.1;
    }
    const double variance = (k - 1.0) / (k * k * (k + 1.0));
    const double mean = sum / kDraws;
    EXPECT_NEAR(mean, 1.0 / k, 5 * std::sqrt(variance / kDraws));
    // Sample variance SE sqrt((μ4 - σ⁴)/M) <= 2σ² sqrt(2/M): Beta(1, k-1) has excess kurtosis
    // below 6 (its limit, the exponential), so μ4 <= 9σ⁴.
    EXPECT_NEAR(sum_squares / kDraws - mean * mean, variance, 5 * 2 * variance * std::sqrt(2.0 / kDraws));
    const double tail = 1 - std::pow(0.9, k - 1);
    EXPECT_NEAR(below / double(kDraws), tail, 5 * std::sqrt(tail * (1 - tail) / kDraws));
  }
}

// --- The estimator against the exact k = 2 value ---------------------------------------------

// For k = 2, c(ε, N) = ∫_0^1 Σ_n C(N,n) p^n (1-p)^{N-n} 1[|n/N - p| < ε/2] dp
//                    = 1/(N+1) Σ_n P(n/N - ε/2 < Beta(n+1, N-n+1) < n/N + ε/2),
// since C(N,n) B(n+1, N-n+1) = 1/(N+1), and P(Beta(n+1, N-n+1) <= x) = P(Bin(N+1, x) >= n+1).
double exact_two_outcome_confidence(double epsilon, std::uint64_t n_samples) {
  auto beta_cdf = [&](double x, std::uint64_t n) {
    x = std::clamp(x, 0.0, 1.0);
    if (x == 0.0) return 0.0;
    if (x == 1.0) return 1.0;
    double tail = 0;
    for (std::uint64_t j = n + 1; j <= n_samples + 1; ++j) tail += binomial_pmf(n_samples + 1, j, x);
    return tail;
  };
  double total = 0;
  for (std::uint64_t n = 0; n <= n_samples; ++n) {
    const double centre = double(n) / double(n_samples);
    total += beta_cdf(centre + epsilon / 2, n) - beta_cdf(centre - epsilon / 2, n);
  }
  return std::clamp(total / double(n_samples + 1), 0.0, 1.0);  // rounding can pass 1 by 1e-14
}

TEST(ConfidenceEstimate, MatchesTheExactTwoOutcomeIntegral) {
  // Hand check of the integral: N = 1, ε = 1/2 is 2∫_0^{1/4}(1-p)dp = 7/16.
  EXPECT_NEAR(exact_two_outcome_confidence(0.5, 1), 7.0 / 16.0, 1e-12);
  const std::vector<double> epsilons{0.1, 0.2, 0.3, 0.5, 1.0};
  constexpr std::uint64_t kTrials = 100000;
  for (std::uint64_t n : {1, 2, 5, 20, 60}) {
    const std::vector<double> estimate = estimate_confidence(2, n, epsilons, kTrials, 4242);
    for (std::size_t j = 0; j < epsilons.size(); ++j) {
      const double exact = exact_two_outcome_confidence(epsilons[j], n);
      // 4.5 binomial standard errors, plus one trial's resolution for c within 1/M of 0 or 1.
      EXPECT_NEAR(estimate[j], exact, 4.5 * std::sqrt(exact * (1 - exact) / kTrials) + 1.0 / kTrials)
          << "N=" << n << " eps=" << epsilons[j];
    }
  }
}

TEST(ConfidenceEstimate, IsMonotoneInEpsilonAndReproducible) {
  std::vector<double> epsilons;
  for (int j = 1; j <= 100; ++j) epsilons.push_back(j / 100.0);
  const std::vector<double> a = estimate_confidence(5, 30, epsilons, 3000, 1);
  EXPECT_TRUE(std::is_sorted(a.begin(), a.end()));
  EXPECT_EQ(a, estimate_confidence(5, 30, epsilons, 3000, 1));
  EXPECT_NE(a, estimate_confidence(5, 30, epsilons, 3000, 2));
  EXPECT_THROW(estimate_confidence(0, 30, epsilons, 10, 1), InvalidArgument);
  EXPECT_THROW(estimate_confidence(2, 0, epsilons, 10, 1), InvalidArgument);
}

// --- The shipped table ------------------------------------------------------------------------------

const ConfidenceTable& shipped_table() {
  static const ConfidenceTable table = parse_table_csv(aags::detail::calibrated_confidence_csv());
  return table;
}

TEST(ShippedTable, HeaderAndGrid) {
  const ConfidenceTable& table = shipped_table();
  const TableSpec spec = default_table_spec();
  EXPECT_EQ(table.seed, kDefaultTableSeed);
  EXPECT_EQ(table.trials, kDefaultTableTrials);
  EXPECT_EQ(table.outcomes, spec.outcomes);
  EXPECT_EQ(table.samples, std::vector<double>(spec.samples.begin(), spec.samples.end()));
  EXPECT_EQ(table.epsilons, spec.epsilons);
  EXPECT_GT(table.max_standard_error, 0.0);
  EXPECT_LE(table.max_standard_error, 0.5 / std::sqrt(double(table.trials)) + 1e-6);
  EXPECT_LT(aags::detail::calibrated_confidence_csv().size(), 1u << 20);
}

TEST(ShippedTable, MonotoneInSamplesAndEpsilon) {
  const ConfidenceTable& table = shipped_table();
  for (std::size_t ki = 0; ki < table.outcomes.size(); ++ki) {
    for (std::size_t ni = 0; ni < table.samples.size(); ++ni) {
      for (std::size_t ei = 0; ei < table.epsilons.size(); ++ei) {
        const double c = table.at(ki, ni, ei);
        if (ei > 0) {
          ASSERT_GE(c, table.at(ki, ni, ei - 1));
        }
        if (ni > 0) {
          ASSERT_GE(c, table.at(ki, ni - 1, ei));
        }
      }
    }
  }
}

TEST(ShippedTable, MatchesTheExactTwoOutcomeIntegral) {
  // Tolerance: 4.5 standard errors of the table plus the 4-decimal rounding (5e-5).
  const ConfidenceModel calibrated(ConfidenceModel::Kind::kCalibrated);
  const double se = shipped_table().max_standard_error;
  for (std::uint64_t n : {1, 2, 3, 5, 10, 20, 47}) {
    for (double epsilon : {0.05, 0.1, 0.2, 0.3, 0.5, 0.8, 1.0}) {
      EXPECT_NEAR(calibrated.confidence(epsilon, double(n), 2), exact_two_outcome_confidence(epsilon, n), 4.5 * se + 5e-5)
          << "N=" << n << " eps=" << epsilon;
    }
  }
}

TEST(ShippedTable, AgreesWithAFreshMonteCarloEstimate) {
  // A fresh estimate with another seed (and stream) than the table's. On grid nodes the two
  // differ by MC noise only: tolerance 4.5·sqrt(se_table² + se_fresh²) + 5e-5 (rounding). Off
  // the grid, linear interpolation adds at most the rise of c between the two bracketing
  // nodes (the true c and the interpolant both lie between the node values, c being
  // monotone in N), which is added to the tolerance.
  const ConfidenceModel calibrated(ConfidenceModel::Kind::kCalibrated);
  const ConfidenceTable& table = shipped_table();
  constexpr std::uint64_t kTrials = 40000;
  const struct {
    int k;
    double epsilon;
    std::uint64_t n;
  } points[] = {{2, 0.2, 5},  {2, 0.2, 20}, {3, 0.3, 10},  {4, 0.1, 100}, {8, 0.5, 7},   {8, 0.2, 150},
                {12, 0.1, 1000}, {16, 0.3, 62}, {3, 0.25, 35}, {5, 0.15, 140}, {8, 0.07, 700}, {2, 0.5, 3}};
  for (const auto& point : points) {
    const std::vector<double> fresh = estimate_confidence(point.k, point.n, {&point.epsilon, 1}, kTrials, 31337);
    const double model = calibrated.confidence(point.epsilon, double(point.n), point.k);
    double interpolation = 0.0;
    const auto upper = std::lower_bound(table.samples.begin(), table.samples.end(), double(point.n));
    if (*upper != double(point.n)) {
      interpolation = calibrated.confidence(point.epsilon, *upper, point.k) -
                      calibrated.confidence(point.epsilon, *(upper - 1), point.k);
    }
    const double fresh_se = std::sqrt(fresh[0] * (1 - fresh[0]) / kTrials);
    const double tolerance =
        4.5 * std::sqrt(table.max_standard_error * table.max_standard_error + fresh_se * fresh_se) + 5e-5 + interpolation;
    EXPECT_NEAR(model, fresh[0], tolerance) << "k=" << point.k << " eps=" << point.epsilon << " N=" << point.n;
  }
}

TEST(ShippedTable, LookupInterpolatesAndExtrapolates) {
  const ConfidenceTable& table = shipped_table();
  // Nodes are returned exactly.
  EXPECT_EQ(table.lookup(0.2, 5, 2), table.at(0, 4, 19));
  EXPECT_EQ(table.lookup(1.0, 1000, 16), table.at(14, table.samples.size() - 1, 99));
  // Linear between nodes: N = 21 is halfway between 20 and 22 (at ε = 0.3, a node).
  const std::size_t n20 = 19;
  EXPECT_DOUBLE_EQ(table.lookup(0.3, 21, 3), 0.5 * (table.at(1, n20, 29) + table.at(1, n20 + 1, 29)));
  // Between ε = 0 (c = 0) and the first node, and between N = 0 (c = 0) and N = 1.
  EXPECT_DOUBLE_EQ(table.lookup(0.005, 10, 2), 0.5 * table.at(0, 9, 0));
  EXPECT_DOUBLE_EQ(table.lookup(0.4, 0.25, 2), 0.25 * table.at(0, 0, 39));
  // Beyond N_max = 1000: c(ε, N) = c(min(1, ε sqrt(N/1000)), 1000).
  EXPECT_DOUBLE_EQ(table.lookup(0.02, 9000, 4), table.lookup(0.06, 1000, 4));
  EXPECT_DOUBLE_EQ(table.lookup(0.5, 1e9, 4), table.lookup(1.0, 1000, 4));
}

TEST(TableCsv, RoundTripAndReproducibleGeneration) {
  TableSpec spec;
  spec.outcomes = {2, 3};
  spec.samples = {1, 2, 5, 10};
  spec.epsilons = {0.25, 0.5, 0.75, 1.0};
  spec.trials = 500;
  spec.seed = 9;
  const ConfidenceTable table = generate_table(spec);
  const std::string csv = table_to_csv(table);
  EXPECT_EQ(csv, table_to_csv(generate_table(spec)));  // same seed, same bytes
  spec.seed = 10;
  EXPECT_NE(csv, table_to_csv(generate_table(spec)));
  EXPECT_THAT(csv, HasSubstr("# seed: 9\n"));
  EXPECT_THAT(csv, HasSubstr("# trials: 500\n"));
  EXPECT_THAT(csv, HasSubstr("--seed 9 --trials 500"));
  const ConfidenceTable parsed = parse_table_csv(csv);
  EXPECT_EQ(parsed.outcomes, table.outcomes);
  EXPECT_EQ(parsed.samples, table.samples);
  EXPECT_EQ(parsed.epsilons, table.epsilons);
  EXPECT_EQ(parsed.seed, 9u);
  EXPECT_EQ(parsed.trials, 500u);
  ASSERT_EQ(parsed.values.size(), table.values.size());
  for (std::size_t i = 0; i < table.values.size(); ++i) EXPECT_NEAR(parsed.values[i], table.values[i], 5e-5);
  EXPECT_EQ(table_to_csv(parsed), csv);
  // Monotone after the isotonic fit even with very noisy estimates.
  for (std::size_t ki = 0; ki < 2; ++ki) {
    for (std::size_t ni = 0; ni < 4; ++ni) {
      for (std::size_t ei = 0; ei < 4; ++ei) {
        if (ni > 0) {
          EXPECT_GE(table.at(ki, ni, ei), table.at(ki, ni - 1, ei));
        }
        if (ei > 0) {
          EXPECT_GE(table.at(ki, ni, ei), table.at(ki, ni, ei - 1));
        }
      }
    }
  }
}

TEST(TableCsv, RejectsMalformedInput) {
  EXPECT_THROW(parse_table_csv("# placeholder\n"), std::runtime_error);
  EXPECT_THROW(parse_table_csv("k,N,0.5,1\n2,1,0.3\n"), std::runtime_error);      // missing column
  EXPECT_THROW(parse_table_csv("k,N,0.5,1\n2,1,0.3,x\n"), std::runtime_error);    // not a number
  EXPECT_THROW(parse_table_csv("k,N,0.5,1\n2,1,0.3,1.2\n"), std::runtime_error);  // outside [0, 1]
  EXPECT_THROW(parse_table_csv("k,N,0.5,0.9\n2,1,0.3,0.4\n"), std::runtime_error);  // ε grid must end at 1
  EXPECT_NO_THROW(parse_table_csv("k,N,0.5,1\n2,1,0.3,0.4\n2,3,0.5,0.6\n3,1,0.2,0.3\n3,3,0.4,0.5\n"));
  EXPECT_THROW(parse_table_csv("k,N,0.5,1\n2,1,0.3,0.4\n2,3,0.5,0.6\n3,1,0.2,0.3\n"), std::runtime_error);
}

// --- `aags calibrate` --------------------------------------------------------------------------------

using CliResult = testing_cli::CliRun;
using testing_cli::run_cli;

std::string read_file(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  std::stringstream content;
  content << file.rdbuf();
  return content.str();
}

TEST(CalibrateCli, SameSeedSameBytes) {
  const std::string a = ::testing::TempDir() + "calibration_a.csv";
  const std::string b = ::testing::TempDir() + "calibration_b.csv";
  ASSERT_EQ(run_cli("calibrate --out " + a + " --seed 5 --trials 3").exit_code, 0);
  ASSERT_EQ(run_cli("calibrate --out " + b + " --seed 5 --trials 3").exit_code, 0);
  const std::string text = read_file(a);
  EXPECT_EQ(text, read_file(b));
  const ConfidenceTable table = parse_table_csv(text);
  EXPECT_EQ(table.seed, 5u);
  EXPECT_EQ(table.trials, 3u);
  EXPECT_EQ(table.outcomes, default_table_spec().outcomes);
}

TEST(ObservedOutcomeEstimate, SplitsTheSameDrawsAsEstimateConfidenceByTheOutcomesSeen) {
  const std::vector<double> epsilons{0.1, 0.2, 0.5, 1.0};
  for (const auto& [k, n] : std::vector<std::pair<int, std::uint64_t>>{{2, 1}, {3, 2}, {4, 7}, {8, 30}}) {
    const std::vector<double> whole = estimate_confidence(k, n, epsilons, 3000, 99);
    const ObservedOutcomeEstimate split = estimate_confidence_by_observed_outcomes(k, n, epsilons, 3000, 99);
    ASSERT_EQ(split.trials.size(), static_cast<std::size_t>(std::min<std::uint64_t>(k, n)) + 1);
    EXPECT_EQ(split.trials[0], 0u);  // N >= 1 samples always show an outcome
    std::uint64_t total = 0;
    for (std::uint64_t t : split.trials) total += t;
    EXPECT_EQ(total, 3000u);
    for (std::size_t j = 0; j < epsilons.size(); ++j) {
      std::uint64_t successes = 0;
      for (std::size_t seen = 0; seen < split.trials.size(); ++seen) {
        EXPECT_LE(split.successes[seen][j], split.trials[seen]);
        successes += split.successes[seen][j];
      }
      EXPECT_EQ(static_cast<double>(successes) / 3000.0, whole[j]) << k << " " << n << " " << j;
    }
  }
  // One sample shows one outcome (say ω_1, chosen with probability p_1 ~ U(0, 1)): p̂ = (1, 0),
  // D = 1 - p_1, so P(D < ε/2) = 2∫_{1-ε/2}^1 p dp = ε - ε²/4 (0.19 at ε = 0.2).
  const ObservedOutcomeEstimate one = estimate_confidence_by_observed_outcomes(2, 1, epsilons, 20000, 5);
  EXPECT_EQ(one.trials[1], 20000u);
  EXPECT_NEAR(static_cast<double>(one.successes[1][1]) / 20000.0, 0.19, 4 * std::sqrt(0.19 * 0.81 / 20000));
}

TEST(CalibrateCli, ReportJsonShape) {
  const CliResult result = run_cli("calibrate --report --json --trials 100");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const nlohmann::json json = nlohmann::json::parse(result.out);
  EXPECT_EQ(json.at("reference").at("seed").get<std::uint64_t>(), kDefaultReportSeed);
  EXPECT_EQ(json.at("reference").at("trials").get<int>(), 100);
  ASSERT_EQ(json.at("models").size(), 4u);
  for (const nlohmann::json& model : json.at("models")) {
    EXPECT_EQ(model.at("points").get<int>(), 4 * 4 * 200);
    EXPECT_GE(model.at("max_abs_error").get<double>(), model.at("mean_abs_error").get<double>());
    EXPECT_LE(std::abs(model.at("mean_signed_error").get<double>()), model.at("mean_abs_error").get<double>() + 1e-12);
    EXPECT_EQ(model.at("by_outcomes").size(), 4u);
    // The confidence_outcomes rules: each with its two summaries over the same points; the
    // k-free models (paper, logistic) score the same under every rule.
    const nlohmann::json& rules = model.at("confidence_outcomes");
    ASSERT_EQ(rules.size(), 3u);
    for (const char* rule : {"two", "k_max", "observed"}) {
      EXPECT_EQ(rules.at(rule).at("in_the_large").at("points").get<int>(), 4 * 4 * 200);
      EXPECT_GE(rules.at(rule).at("conditional_on_observed").at("mean_signed_error").get<double>(), 0.0);
    }
    if (model.at("model") == "paper" || model.at("model") == "logistic") {
      EXPECT_EQ(rules.at("two"), rules.at("observed"));
      EXPECT_EQ(rules.at("k_max"), rules.at("observed"));
      // In the large with k free of the observed count = the model's error at the true k.
      EXPECT_NEAR(rules.at("two").at("in_the_large").at("mean_signed_error").get<double>(),
                  model.at("mean_signed_error").get<double>(), 1e-12);
    }
  }
  EXPECT_EQ(json.at("models")[0].at("model"), "paper");
}

TEST(CalibrateCli, BadInputExitsTwoWithNoStdout) {
  for (const auto& [arguments, message] : std::vector<std::pair<std::string, std::string>>{
           {"calibrate", "neither given"},
           {"calibrate --report --seed " + std::to_string(kDefaultTableSeed), "--seed"},
           {"calibrate --report --trials 0", "--trials = 0"},
           {"calibrate --report --trials x", "--trials = x"},
           {"calibrate --out /nonexistent-dir/table.csv --trials 1", "--out = /nonexistent-dir/table.csv"},
       }) {
    const CliResult result = run_cli(arguments);
    EXPECT_EQ(result.exit_code, 2) << arguments;
    EXPECT_EQ(result.out, "") << arguments;
    EXPECT_THAT(result.err, HasSubstr(message)) << arguments;
  }
}

}  // namespace
}  // namespace aags::calibration
