// Numerical edge cases of the belief side: dist2belief (docs/ALGORITHMS.md §3), mass
// functions (§2), confidence models (§4) and the α-Hurwicz criterion (§5) at ε → 0 (1e-12,
// 1e-300, subnormal) and ε = 1, counts up to 1e9 and totals near 2^64, k = 1 and k ≫ K_max,
// V_min = V_max, and values of mixed huge/tiny magnitude (1e300 with 1e-300, ±1e308).
//
// Invariants checked everywhere: no NaN or inf, masses >= 0 summing to 1 within 1e-9,
// Bel <= Pl, lower <= upper, V_min <= lower and upper <= V_max. Where a value can be derived
// by hand it is (closed forms at ε = 1, ε → 0 collapsing the belief function onto the
// empirical distribution, V_min = V_max = c giving c).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "aags/confidence.hpp"
#include "aags/dist2belief.hpp"
#include "aags/error.hpp"
#include "aags/hurwicz.hpp"
#include "aags/mass_function.hpp"
#include "aags/rng.hpp"

namespace aags {
namespace {

using Counts = std::vector<std::uint64_t>;

constexpr double kSubnormal = std::numeric_limits<double>::denorm_min();
const std::vector<double> kTinyEpsilons{1e-12, 1e-300, 1e-310, kSubnormal};

Dist2BeliefOptions options_with(double epsilon, int k_max = 12) {
  Dist2BeliefOptions options;
  options.epsilon = epsilon;
  options.k_max = k_max;
  return options;
}

// The invariants of a belief function, and of its expectation of `values` in [v_min, v_max].
void expect_valid(const BeliefFunction& b, const std::vector<double>& values, double v_min, double v_max) {
  double total = 0.0;
  for (double m : b.mass().masses()) {
    ASSERT_TRUE(std::isfinite(m));
    ASSERT_GE(m, 0.0);
    total += m;
  }
  ASSERT_NEAR(total, 1.0, 1e-9);
  for (std::size_t i = 0; i < b.num_outcomes(); ++i) {
    const double bel = b.belief_of(i);
    const double pl = b.plausibility_of(i);
    ASSERT_TRUE(std::isfinite(bel) && std::isfinite(pl));
    ASSERT_GE(bel, 0.0);
    ASSERT_LE(bel, pl + 1e-12);
    ASSERT_LE(pl, 1.0 + 1e-9);
  }
  const Interval e = b.expectation(values, v_min, v_max);
  ASSERT_TRUE(std::isfinite(e.lower) && std::isfinite(e.upper));
  ASSERT_LE(e.lower, e.upper);
  ASSERT_GE(e.lower, v_min);
  ASSERT_LE(e.upper, v_max);
  ASSERT_EQ(e.lower, b.lower_expectation(values, v_min));
  ASSERT_EQ(e.upper, b.upper_expectation(values, v_max));
}

std::vector<Counts> count_patterns(int k) {
  const auto size = static_cast<std::size_t>(k);
  std::vector<Counts> patterns;
  patterns.emplace_back(size, 1);  // uniform
  Counts skewed(size, 0);          // one dominant outcome, the rest unseen but one
  skewed[0] = 1000000000;
  skewed[size - 1] += 1;
  patterns.push_back(skewed);
  Counts large(size);  // counts up to 1e9, all different
  for (std::size_t i = 0; i < size; ++i) large[i] = 1000000000 - 7 * i * i;
  patterns.push_back(large);
  return patterns;
}

std::vector<double> spread_values(int k) {
  std::vector<double> values(static_cast<std::size_t>(k));
  for (int i = 0; i < k; ++i) values[static_cast<std::size_t>(i)] = std::sin(1.0 + i);
  return values;
}

// ---- ε → 0 ---------------------------------------------------------------------------------

TEST(NumericalEdgeBelief, TinyEpsilonGivesTheEmpiricalDistribution) {
  // As ε → 0 every interval [p_i - ε/2, p_i + ε/2] collapses onto p_i: with confidence 1,
  // Bel({ω_i}) -> p_i and both expectations -> the mean under p̂ (k >= 2; for k = 1 the
  // frame gets ε/2 -> 0).
  for (double epsilon : kTinyEpsilons) {
    for (int k : {1, 2, 3, 4, 5, 8, 12}) {
      for (const Counts& counts : count_patterns(k)) {
        SCOPED_TRACE("eps " + std::to_string(epsilon) + " k " + std::to_string(k) + " n0 " + std::to_string(counts[0]));
        const BeliefFunction b = dist2belief(counts, options_with(epsilon), 1.0);
        const std::vector<double> values = spread_values(k);
        expect_valid(b, values, -2.0, 2.0);
        const double total = static_cast<double>(std::accumulate(counts.begin(), counts.end(), std::uint64_t{0}));
        double mean = 0.0;
        for (int i = 0; i < k; ++i) {
          const double p = static_cast<double>(counts[static_cast<std::size_t>(i)]) / total;
          mean += p * values[static_cast<std::size_t>(i)];
          EXPECT_NEAR(b.belief_of(static_cast<std::size_t>(i)), p, 1e-11);
          EXPECT_NEAR(b.plausibility_of(static_cast<std::size_t>(i)), p, 1e-11);
        }
        const Interval e = b.expectation(values, -2.0, 2.0);
        EXPECT_NEAR(e.lower, mean, 1e-10);
        EXPECT_NEAR(e.upper, mean, 1e-10);
      }
    }
  }
}

TEST(NumericalEdgeBelief, TinyEpsilonSolveMeetsEq6) {
  // Eq. 6 directly at ε → 0: the ambiguous mass r = 1 - Σ Bel_i is of the order of ε (or
  // of the rounding of Σ p_i), never negative, and the solve neither fails nor reports a
  // deficit beyond rounding.
  for (double epsilon : kTinyEpsilons) {
    for (int k : {2, 3, 4, 7, 12}) {
      for (const Counts& counts : count_patterns(k)) {
        const double total = static_cast<double>(std::accumulate(counts.begin(), counts.end(), std::uint64_t{0}));
        std::vector<double> bel, pl;
        for (std::uint64_t n : counts) {
          const double p = static_cast<double>(n) / total;
          bel.push_back(std::max(0.0, p - epsilon / 2));
          pl.push_back(std::min(1.0, p + epsilon / 2));
        }
        const AmbiguousMassSolution s = solve_ambiguous_masses_report(bel, pl, Dist2BeliefMethod::kNonNegative);
        SCOPED_TRACE("eps " + std::to_string(epsilon) + " k " + std::to_string(k));
        for (double x : s.masses) {
          ASSERT_TRUE(std::isfinite(x));
          ASSERT_GE(x, 0.0);
        }
        EXPECT_TRUE(std::isfinite(s.residual));
        EXPECT_LE(s.residual, 1e-12);
        EXPECT_LE(s.frame_mass, 1e-12);
      }
    }
  }
}

// ---- ε = 1 ---------------------------------------------------------------------------------

TEST(NumericalEdgeBelief, EpsilonOneClosedForms) {
  const auto set_of = [](std::initializer_list<int> outcomes) {
    FocalSet set{};
    for (int i : outcomes) set.outcomes |= OutcomeMask{1} << i;
    return set;
  };
  // k = 1: Bel = 1 - 1/2, the frame gets 1/2.
  const BeliefFunction one = dist2belief(Counts{7}, options_with(1.0), 1.0);
  EXPECT_NEAR(one.mass().mass_of(set_of({0})), 0.5, 1e-15);
  EXPECT_NEAR(one.mass().mass_of(one.mass().frame()), 0.5, 1e-15);
  // k = 2, p = (0.3, 0.7): Bel = (0, 0.2), Pl = (0.8, 1): x_12 = r = 0.8.
  const BeliefFunction two = dist2belief(Counts{3, 7}, options_with(1.0), 1.0);
  EXPECT_NEAR(two.mass().mass_of(set_of({1})), 0.2, 1e-15);
  EXPECT_NEAR(two.mass().mass_of(set_of({0, 1})), 0.8, 1e-15);
  EXPECT_EQ(two.mass().size(), 2u);
  // k = 3, p = (0.5, 0.25, 0.25): Bel = 0, Pl = (1, 0.75, 0.75), d = Pl, r = 1 (A square):
  // x_23 = r - d_1 = 0, x_13 = x_12 = r - d_2 = 0.25, x_123 = Σd - 2r = 0.5.
  const BeliefFunction three = dist2belief(Counts{2, 1, 1}, options_with(1.0), 1.0);
  EXPECT_NEAR(three.mass().mass_of(set_of({1, 2})), 0.0, 1e-15);
  EXPECT_NEAR(three.mass().mass_of(set_of({0, 1})), 0.25, 1e-15);
  EXPECT_NEAR(three.mass().mass_of(set_of({0, 2})), 0.25, 1e-15);
  EXPECT_NEAR(three.mass().mass_of(set_of({0, 1, 2})), 0.5, 1e-15);
  // With values (1, 2, 3): lower = 0.25·1 + 0.25·1 + 0.5·1 = 1, upper = 0.25·2 + 0.25·3 + 0.5·3 = 2.75.
  const std::vector<double> q{1.0, 2.0, 3.0};
  EXPECT_NEAR(three.lower_expectation(q, 0.0), 1.0, 1e-15);
  EXPECT_NEAR(three.upper_expectation(q, 4.0), 2.75, 1e-15);
  // Every k: valid, and since every Bel_i = max(0, p_i - 1/2) nearly all mass is ambiguous.
  for (int k = 1; k <= 12; ++k) {
    for (const Counts& counts : count_patterns(k)) expect_valid(dist2belief(counts, options_with(1.0), 0.8), spread_values(k), -2.0, 2.0);
  }
}

// ---- large counts ----------------------------------------------------------------------------

TEST(NumericalEdgeBelief, CountsNearTheUint64LimitAreExactOrRejected) {
  const std::uint64_t max = std::numeric_limits<std::uint64_t>::max();
  // Totals that fit: p is computed in double, valid belief functions.
  for (const Counts& counts : {Counts{max - 1, 1}, Counts{max / 2, max / 2}, Counts{std::uint64_t{1} << 63, 0, 5},
                               Counts{max, 0, 0, 0}}) {
    const BeliefFunction b = dist2belief(counts, options_with(0.2), 0.9);
    expect_valid(b, spread_values(static_cast<int>(counts.size())), -2.0, 2.0);
  }
  // {2^63, 2^63} and {max, 1} wrap around: rejected, naming the counts, not wrapped.
  for (const Counts& counts : {Counts{std::uint64_t{1} << 63, std::uint64_t{1} << 63}, Counts{max, 1}, Counts{1, 2, max - 2}}) {
    try {
      (void)dist2belief(counts, options_with(0.2), 0.9);
      ADD_FAILURE() << "no exception";
    } catch (const InvalidArgument& error) {
      EXPECT_NE(std::string(error.what()).find("counts"), std::string::npos) << error.what();
    }
    Dist2Belief memo(options_with(0.2), ConfidenceModel::Kind::kLogistic);
    EXPECT_THROW((void)memo(counts), InvalidArgument);
  }
  // The memo with a confidence model at N ~ 1.8e19: c is finite and in [0, 1].
  for (const ConfidenceModel::Kind kind :
       {ConfidenceModel::Kind::kPaper, ConfidenceModel::Kind::kLogistic, ConfidenceModel::Kind::kHoeffding,
        ConfidenceModel::Kind::kCalibrated}) {
    Dist2Belief memo(options_with(0.2), kind);
    const BeliefFunction& b = memo(Counts{max - 1, 1});
    EXPECT_GE(b.confidence(), 0.0);
    EXPECT_LE(b.confidence(), 1.0);
    expect_valid(b, spread_values(2), -2.0, 2.0);
  }
}

// ---- k = 1 and k ≫ K_max -------------------------------------------------------------------

TEST(NumericalEdgeBelief, ManyOutcomesAreMergedIntoValidBeliefFunctions) {
  // 64 and 1000 outcomes with K_max = 2, 12 and 16 (the largest solve, 2^16 masks); every
  // ε; values of mixed magnitude.
  Rng rng(77);
  for (int outcomes : {64, 1000}) {
    for (int k_max : {2, 12, 16}) {
      for (double epsilon : {1e-300, 0.2, 1.0}) {
        Counts counts(static_cast<std::size_t>(outcomes));
        for (auto& n : counts) n = rng.integer(3) == 0 ? 0 : rng.integer(1000000000);
        counts[3] += 1;  // at least one sample
        std::vector<double> values(counts.size());
        for (std::size_t i = 0; i < values.size(); ++i) values[i] = (i % 2 == 0 ? 1e300 : -1e-300) * (i % 3 == 0 ? -1.0 : 1.0);
        const BeliefFunction b = dist2belief(counts, options_with(epsilon, k_max), 0.7);
        SCOPED_TRACE("outcomes " + std::to_string(outcomes) + " k_max " + std::to_string(k_max));
        EXPECT_EQ(b.num_cells(), k_max);
        EXPECT_EQ(b.num_outcomes(), counts.size());
        expect_valid(b, values, -1e308, 1e308);
      }
    }
  }
}

// ---- V_min = V_max and mixed magnitudes --------------------------------------------------------

TEST(NumericalEdgeBelief, EqualValueBoundsGiveThatValue) {
  // V_min = V_max = c and every value c: every focal set contributes c, so lower = upper = c
  // (up to the rounding of Σ m = 1), whatever the counts, ε and confidence.
  for (double c : {0.0, 3.5, -1e-300, 1e300, -1e308}) {
    for (int k : {1, 2, 4, 12}) {
      for (double epsilon : {1e-300, 0.2, 1.0}) {
        const BeliefFunction b = dist2belief(count_patterns(k)[1], options_with(epsilon), 0.6);
        const std::vector<double> values(static_cast<std::size_t>(k), c);
        const Interval e = b.expectation(values, c, c);
        EXPECT_NEAR(e.lower, c, 1e-14 * std::abs(c));
        EXPECT_NEAR(e.upper, c, 1e-14 * std::abs(c));
        EXPECT_LE(e.lower, e.upper);
        const double h = hurwicz(e, 0.3);
        EXPECT_TRUE(std::isfinite(h));
        EXPECT_GE(h, e.lower);
        EXPECT_LE(h, e.upper);
      }
    }
  }
}

TEST(NumericalEdgeBelief, MixedMagnitudeValuesStayFiniteAndOrdered) {
  // Values ±1e308 and 1e300 with 1e-300 under V_min = -1e308, V_max = 1e308: each focal set
  // contributes m·v with |v| <= 1e308 and Σ m = 1, so no partial sum overflows.
  Rng rng(11);
  const std::vector<double> palette{1e308, -1e308, 1e300, 1e-300, -1e-300, 0.0, 1.0};
  for (int trial = 0; trial < 300; ++trial) {
    const int k = 1 + static_cast<int>(rng.integer(12));
    Counts counts(static_cast<std::size_t>(k));
    for (auto& n : counts) n = rng.integer(50);
    counts[0] += 1;
    std::vector<double> values(static_cast<std::size_t>(k));
    for (double& v : values) v = palette[rng.integer(palette.size())];
    const double epsilon = trial % 3 == 0 ? 1e-300 : 1.0 - rng.uniform();
    const BeliefFunction b = dist2belief(counts, options_with(epsilon), rng.uniform());
    SCOPED_TRACE("trial " + std::to_string(trial));
    expect_valid(b, values, -1e308, 1e308);
    const Interval e = b.expectation(values, -1e308, 1e308);
    for (double alpha : {0.0, 0.05, 0.5, 0.95, 1.0}) {
      const double h = hurwicz(e, alpha);
      ASSERT_TRUE(std::isfinite(h));
      ASSERT_GE(h, e.lower);
      ASSERT_LE(h, e.upper);
    }
  }
}

// ---- Hurwicz -----------------------------------------------------------------------------

TEST(NumericalEdgeBelief, HurwiczStaysWithinItsBounds) {
  // H = (1-α)·lower + α·upper lies in [lower, upper] for α ∈ [0, 1] (Eq. 3), also when
  // rounding of the two products would push it out: lower = upper = c must give c, and
  // bounds at ±DBL_MAX must not overflow.
  const double big = std::numeric_limits<double>::max();
  Rng rng(3);
  for (int trial = 0; trial < 20000; ++trial) {
    const double alpha = trial % 100 == 0 ? static_cast<double>(trial % 3) / 2.0 : rng.uniform();
    const double c = (rng.uniform() - 0.5) * std::pow(10.0, static_cast<double>(rng.integer(600)) - 300.0);
    ASSERT_EQ(hurwicz(c, c, alpha), c) << "c " << c << " alpha " << alpha;
    const double other = c + std::abs(c) * rng.uniform();
    const double h = hurwicz(c, other, alpha);
    ASSERT_GE(h, c);
    ASSERT_LE(h, other);
  }
  for (double alpha : {0.0, 0.1, 0.3, 0.5, 0.7, 0.9, 1.0}) {
    EXPECT_EQ(hurwicz(big, big, alpha), big) << alpha;
    EXPECT_EQ(hurwicz(-big, -big, alpha), -big) << alpha;
    const double h = hurwicz(-big, big, alpha);
    EXPECT_TRUE(std::isfinite(h));
    EXPECT_NEAR(h, (2.0 * alpha - 1.0) * big, 1e-15 * big);
    EXPECT_EQ(hurwicz(-1e308, 1e308, alpha), (1.0 - alpha) * -1e308 + alpha * 1e308);
  }
}

// ---- mass functions -------------------------------------------------------------------------

TEST(NumericalEdgeBelief, PhantomOnlyFocalSetsHaveTheirBoundValue) {
  // {U} alone has the value V_max, {L} alone V_min (docs/ALGORITHMS.md §2: q(L) = V_min, q(U) = V_max),
  // in the lower as in the upper expectation.
  MassFunction m(2);
  m.add(FocalSet::singleton(0), 0.5);
  m.add(FocalSet{0, kPhantomUpper}, 0.3);
  m.add(FocalSet{0, kPhantomLower}, 0.2);
  const std::vector<double> q{1.0, 2.0};
  // lower = 0.5·1 + 0.3·V_max + 0.2·V_min, upper likewise (each set has one value).
  EXPECT_DOUBLE_EQ(m.lower_expectation(q, -10.0, 10.0), 0.5 + 3.0 - 2.0);
  EXPECT_DOUBLE_EQ(m.upper_expectation(q, -10.0, 10.0), 0.5 + 3.0 - 2.0);
  const Interval e = m.expectation(q, -10.0, 10.0);
  EXPECT_DOUBLE_EQ(e.lower, 1.5);
  EXPECT_DOUBLE_EQ(e.upper, 1.5);
  // A set with an outcome and U: min over {ω_1, U} = 2 (U >= every outcome), max = V_max.
  MassFunction n(2);
  n.add(FocalSet{0b10, kPhantomUpper}, 1.0);
  EXPECT_DOUBLE_EQ(n.lower_expectation(q, -10.0, 10.0), 2.0);
  EXPECT_DOUBLE_EQ(n.upper_expectation(q, -10.0, 10.0), 10.0);
  EXPECT_DOUBLE_EQ(n.lower_expectation(q, -10.0), 2.0);  // the two-argument form agrees
}

// ---- confidence models ----------------------------------------------------------------------

TEST(NumericalEdgeBelief, ConfidenceModelsAtExtremeArguments) {
  for (const std::string& name : ConfidenceModel::names()) {
    const ConfidenceModel model = ConfidenceModel::from_name(name);
    for (double epsilon : {1e-300, kSubnormal, 1e-12, 0.2, 1.0}) {
      for (double samples : {0.0, 1.0, 1e9, 1.8e19, 1e300}) {
        for (int k : {1, 2, 12, 16}) {
          SCOPED_TRACE(name + " eps " + std::to_string(epsilon) + " N " + std::to_string(samples) + " k " + std::to_string(k));
          const double c = model.confidence(epsilon, samples, k);
          ASSERT_TRUE(std::isfinite(c));
          ASSERT_GE(c, 0.0);
          ASSERT_LE(c, 1.0);
        }
      }
      for (double required : {0.0, 0.5, 0.9, 1.0}) {
        const std::optional<double> n = model.samples_for(epsilon, required, 2);
        if (n) {
          ASSERT_TRUE(std::isfinite(*n)) << name;
          ASSERT_GE(*n, 0.0);
        }
        const std::optional<std::uint64_t> whole = model.samples_needed(epsilon, required, 2);
        if (whole) {
          ASSERT_GE(model.confidence(epsilon, static_cast<double>(*whole), 2), required) << name;
        }
      }
    }
    for (double samples : {0.0, 1.0, 1e9, 1e300}) {
      for (double required : {0.0, 0.5, 0.9, 1.0}) {
        const std::optional<double> epsilon = model.epsilon_for(required, samples, 2);
        if (!epsilon) continue;
        ASSERT_TRUE(std::isfinite(*epsilon)) << name;
        ASSERT_GT(*epsilon, 0.0);
        ASSERT_LE(*epsilon, 1.0);
      }
    }
  }
  // Hand-derived at ε = 1: logistic k_l = ∞ so c = 1 for every N > 0; Hoeffding
  // c = 1 - 2k e^{-N/2}; paper k_p(1) = ln(1/3)² so c = 1 - (e^{-ln(3)² N} + 1/6)/1.25.
  const ConfidenceModel logistic(ConfidenceModel::Kind::kLogistic);
  EXPECT_EQ(logistic.confidence(1.0, 1e-300), 1.0);
  const ConfidenceModel hoeffding(ConfidenceModel::Kind::kHoeffding);
  EXPECT_NEAR(hoeffding.confidence(1.0, 20.0, 3), 1.0 - 6.0 * std::exp(-10.0), 1e-15);
  const ConfidenceModel paper(ConfidenceModel::Kind::kPaper);
  const double l3 = std::log(3.0);
  EXPECT_NEAR(paper.confidence(1.0, 2.0), 1.0 - (std::exp(-l3 * l3 * 2.0) + 1.0 / 6.0) / 1.25, 1e-15);
  // ε → 0: no information per sample: Hoeffding 0, logistic its N = 0 value 1/4.
  EXPECT_EQ(hoeffding.confidence(1e-300, 1e9, 2), 0.0);
  EXPECT_NEAR(logistic.confidence(1e-300, 1e9), 0.25, 1e-15);
}

}  // namespace
}  // namespace aags
