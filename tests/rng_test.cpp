// Tests of aags/rng.hpp: the generator against published reference outputs, determinism,
// and each sampler against its distribution with fixed seeds (tolerances are at least
// 5 standard deviations of the estimate, so a correct sampler fails with probability
// well below 1e-6, and the seeds are fixed anyway).
#include "aags/rng.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

namespace aags {
namespace {

TEST(SplitMix64, MatchesReferenceOutputs) {
  // First outputs of SplitMix64 seeded with 1234567 (Vigna's reference splitmix64.c).
  std::uint64_t state = 1234567;
  const std::array<std::uint64_t, 5> expected = {6457827717110365317ULL, 3203168211198807973ULL,
                                                 9817491932198370423ULL, 4593380528125082431ULL,
                                                 16408922859458223821ULL};
  for (std::uint64_t value : expected) EXPECT_EQ(splitmix64(state), value);
}

TEST(Rng, MatchesXoshiro256StarStarReferenceOutputs) {
  // Reference xoshiro256** from the raw state {1, 2, 3, 4} (the test vector used by,
  // e.g., the rand_xoshiro crate).
  Rng rng = Rng::from_state({1, 2, 3, 4});
  const std::array<std::uint64_t, 10> expected = {11520ULL,
                                                  0ULL,
                                                  1509978240ULL,
                                                  1215971899390074240ULL,
                                                  1216172134540287360ULL,
                                                  607988272756665600ULL,
                                                  16172922978634559625ULL,
                                                  8476171486693032832ULL,
                                                  10595114339597558777ULL,
                                                  2904607092377533576ULL};
  for (std::uint64_t value : expected) EXPECT_EQ(rng(), value);
}

TEST(Rng, SameSeedSameSequenceDifferentSeedDifferentSequence) {
  Rng a(42), b(42), c(43);
  int differences = 0;
  for (int i = 0; i < 1000; ++i) {
    const auto x = a();
    EXPECT_EQ(x, b());
    differences += x != c();
  }
  EXPECT_EQ(differences, 1000);
  Rng d(42);
  d.reseed(7);
  Rng e(7);
  EXPECT_EQ(d(), e());
}

TEST(Rng, UniformIsInUnitIntervalAndFlat) {
  Rng rng(1);
  constexpr int kBins = 16;
  constexpr int kDraws = 160000;
  std::array<int, kBins> counts{};
  double sum = 0.0;
  for (int i = 0; i < kDraws; ++i) {
    const double u = rng.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    ++counts[static_cast<int>(u * kBins)];
  }
  // Mean: sd = sqrt(1/12 / n) = 7.2e-4.
  EXPECT_NEAR(sum / kDraws, 0.5, 0.004);
  // Chi-square with 15 degrees of freedom: P(X > 45) < 1e-4.
  double chi2 = 0.0;
  for (int c : counts) chi2 += (c - kDraws / kBins) * (c - kDraws / kBins) / double(kDraws / kBins);
  EXPECT_LT(chi2, 45.0);
}

TEST(Rng, IntegerSmallRangeIsUniform) {
  Rng rng(2);
  constexpr int kDraws = 60000;
  std::array<int, 6> counts{};
  for (int i = 0; i < kDraws; ++i) {
    const auto v = rng.integer(6);
    ASSERT_LT(v, 6U);
    ++counts[v];
  }
  double chi2 = 0.0;
  for (int c : counts) chi2 += (c - kDraws / 6.0) * (c - kDraws / 6.0) / (kDraws / 6.0);
  EXPECT_LT(chi2, 25.0);  // 5 degrees of freedom: P(X > 25) ~ 1e-4
  Rng one(3);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(one.integer(1), 0U);
}

TEST(Rng, IntegerHasNoModuloOrMultiplyShiftBias) {
  // n = 3·2^62 is where cheap reductions are most biased: `x % n` gives P(v < 2^62) = 1/2
  // and multiply-shift without rejection gives P(v ≡ 0 mod 3) = 1/2; a fair sampler gives
  // 1/3 for both. With 100000 draws the sd of a frequency is 0.0015.
  const std::uint64_t n = 3ULL << 62;
  Rng rng(4);
  constexpr int kDraws = 100000;
  int low = 0, multiple_of_three = 0;
  for (int i = 0; i < kDraws; ++i) {
    const std::uint64_t v = rng.integer(n);
    ASSERT_LT(v, n);
    low += v < (1ULL << 62);
    multiple_of_three += v % 3 == 0;
  }
  EXPECT_NEAR(low / double(kDraws), 1.0 / 3.0, 0.01);
  EXPECT_NEAR(multiple_of_three / double(kDraws), 1.0 / 3.0, 0.01);
}

TEST(Rng, BernoulliFrequencyAndEdges) {
  Rng rng(5);
  constexpr int kDraws = 100000;
  int hits = 0;
  for (int i = 0; i < kDraws; ++i) hits += rng.bernoulli(0.3);
  EXPECT_NEAR(hits / double(kDraws), 0.3, 0.0075);  // sd 0.00145
  for (int i = 0; i < 1000; ++i) {
    EXPECT_FALSE(rng.bernoulli(0.0));
    EXPECT_TRUE(rng.bernoulli(1.0));
  }
}

TEST(Rng, GeometricMeanVarianceAndEdges) {
  // Failures before the first success: mean (1-p)/p = 9, variance (1-p)/p² = 90 at p = 0.1;
  // P(G = 0) = p.
  Rng rng(6);
  constexpr int kDraws = 100000;
  double sum = 0.0, sum_sq = 0.0;
  int zeros = 0;
  for (int i = 0; i < kDraws; ++i) {
    const double g = static_cast<double>(rng.geometric(0.1));
    sum += g;
    sum_sq += g * g;
    zeros += g == 0.0;
  }
  const double mean = sum / kDraws;
  EXPECT_NEAR(mean, 9.0, 0.15);                               // sd 0.03
  EXPECT_NEAR(sum_sq / kDraws - mean * mean, 90.0, 90 * 0.05);  // relative sd ~1.4%
  EXPECT_NEAR(zeros / double(kDraws), 0.1, 0.005);
  EXPECT_EQ(rng.geometric(1.0), 0U);
  EXPECT_EQ(rng.geometric(0.0), std::numeric_limits<std::uint64_t>::max());
}

TEST(Rng, ExponentialMean) {
  Rng rng(7);
  double sum = 0.0;
  for (int i = 0; i < 100000; ++i) sum += rng.exponential();
  EXPECT_NEAR(sum / 100000, 1.0, 0.016);  // sd 0.0032
}

TEST(DeriveSeed, DeterministicAndDistinctPerPath) {
  static_assert(derive_seed(1, {2, 3}) == derive_seed(1, {2, 3}));
  EXPECT_NE(derive_seed(1, {0}), derive_seed(1, {1}));
  EXPECT_NE(derive_seed(1, {1, 2}), derive_seed(1, {2, 1}));
  EXPECT_NE(derive_seed(1, {1}), derive_seed(1, {1, 0}));
  EXPECT_NE(derive_seed(1, {5}), derive_seed(2, {5}));
  EXPECT_NE(derive_seed(1, {}), derive_seed(1, {0}));
}

TEST(DeriveSeed, NeighbouringStreamsAreUncorrelated) {
  // Streams of trial i and i+1 (and of master and a child): sample correlation of their
  // uniforms must be within 5/sqrt(n) of 0, and their bits must agree half the time.
  constexpr int kDraws = 50000;
  for (std::uint64_t i : {0ULL, 1ULL, 1000ULL}) {
    Rng a(derive_seed(99, {i})), b(derive_seed(99, {i + 1})), c(derive_seed(99, {i, 0}));
    double sab = 0.0, sac = 0.0, sa = 0.0, sb = 0.0, sc = 0.0, saa = 0.0, sbb = 0.0, scc = 0.0;
    long long agreeing_bits = 0;
    for (int k = 0; k < kDraws; ++k) {
      const std::uint64_t ra = a(), rb = b();
      agreeing_bits += 64 - std::popcount(ra ^ rb);
      const double x = (ra >> 11) * 0x1.0p-53, y = (rb >> 11) * 0x1.0p-53, z = c.uniform();
      sa += x, sb += y, sc += z, sab += x * y, sac += x * z, saa += x * x, sbb += y * y, scc += z * z;
    }
    auto correlation = [&](double sxy, double sx, double sy, double sxx, double syy) {
      const double n = kDraws;
      return (sxy / n - sx / n * sy / n) / std::sqrt((sxx / n - sx * sx / n / n) * (syy / n - sy * sy / n / n));
    };
    EXPECT_NEAR(correlation(sab, sa, sb, saa, sbb), 0.0, 5.0 / std::sqrt(kDraws));
    EXPECT_NEAR(correlation(sac, sa, sc, saa, scc), 0.0, 5.0 / std::sqrt(kDraws));
    // 3.2e6 bits, sd of the agreeing fraction 2.8e-4.
    EXPECT_NEAR(agreeing_bits / (64.0 * kDraws), 0.5, 0.0015);
  }
}

TEST(BinomialSampler, MatchesExactProbabilitiesOfSmallCase) {
  // Binomial(5, 0.3): 0.16807, 0.36015, 0.3087, 0.1323, 0.02835, 0.00243.
  const std::array<double, 6> pmf = {0.16807, 0.36015, 0.3087, 0.1323, 0.02835, 0.00243};
  const BinomialSampler sampler(5, 0.3);
  Rng rng(8);
  constexpr int kDraws = 200000;
  std::array<int, 6> counts{};
  for (int i = 0; i < kDraws; ++i) {
    const auto k = sampler(rng);
    ASSERT_LE(k, 5U);
    ++counts[k];
  }
  for (int k = 0; k < 6; ++k) {
    const double sd = std::sqrt(pmf[k] * (1 - pmf[k]) / kDraws);
    EXPECT_NEAR(counts[k] / double(kDraws), pmf[k], 5 * sd + 1e-4) << "k = " << k;
  }
}

TEST(BinomialSampler, MeanAndVarianceOfTheSailingWindCount) {
  // Binomial(1600, 0.1): mean 160, variance 144.
  const BinomialSampler sampler(1600, 0.1);
  Rng rng(9);
  constexpr int kDraws = 50000;
  double sum = 0.0, sum_sq = 0.0;
  for (int i = 0; i < kDraws; ++i) {
    const double k = sampler(rng);
    sum += k;
    sum_sq += k * k;
  }
  const double mean = sum / kDraws;
  EXPECT_NEAR(mean, 160.0, 0.3);                              // sd 0.054
  EXPECT_NEAR(sum_sq / kDraws - mean * mean, 144.0, 144 * 0.04);  // relative sd ~0.6%
}

TEST(BinomialSampler, DegenerateCasesAndLargeN) {
  Rng rng(10);
  const BinomialSampler never(100, 0.0), always(100, 1.0), empty(0, 0.5);
  for (int i = 0; i < 100; ++i) {
    EXPECT_EQ(never(rng), 0U);
    EXPECT_EQ(always(rng), 100U);
    EXPECT_EQ(empty(rng), 0U);
  }
  // (1-p)^n underflows a direct computation here; the mode-outwards table does not.
  const BinomialSampler large(4096, 0.5);
  double sum = 0.0;
  for (int i = 0; i < 10000; ++i) sum += large(rng);
  EXPECT_NEAR(sum / 10000, 2048.0, 1.0);  // sd 0.32
}

}  // namespace
}  // namespace aags
