// Tests of src/mass_function.cpp: Dempster–Shafer mass functions (docs/ALGORITHMS.md §2).
#include "aags/mass_function.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "aags/error.hpp"
#include "aags/rng.hpp"

namespace aags {
namespace {

constexpr FocalSet kS1 = FocalSet::singleton(0);
constexpr FocalSet kS2 = FocalSet::singleton(1);
constexpr FocalSet kS12{0b11, 0};

// The paper's worked example (§II, docs/ALGORITHMS.md §2): m({s1,s2}) = 0.6, m({s1}) = 0.1, m({s2}) = 0.3.
MassFunction paper_example() {
  MassFunction m(2);
  m.add(kS12, 0.6);
  m.add(kS1, 0.1);
  m.add(kS2, 0.3);
  return m;
}

TEST(MassFunction, PaperWorkedExampleBeliefAndPlausibility) {
  const MassFunction m = paper_example();
  EXPECT_DOUBLE_EQ(m.belief(kS1), 0.1);
  EXPECT_DOUBLE_EQ(m.plausibility(kS1), 0.7);
  EXPECT_DOUBLE_EQ(m.belief(kS2), 0.3);
  EXPECT_DOUBLE_EQ(m.plausibility(kS2), 0.9);
  EXPECT_DOUBLE_EQ(m.belief(kS12), 1.0);
  EXPECT_DOUBLE_EQ(m.plausibility(kS12), 1.0);
  EXPECT_DOUBLE_EQ(m.belief(FocalSet{}), 0.0);
  EXPECT_DOUBLE_EQ(m.plausibility(FocalSet{}), 0.0);
  // Bel(B) = 1 - Pl(complement of B).
  EXPECT_NEAR(m.belief(kS1), 1.0 - m.plausibility(kS2), 1e-15);
  EXPECT_DOUBLE_EQ(m.total_mass(), 1.0);
}

TEST(MassFunction, AddAccumulatesDuplicatesAndSkipsZeros) {
  MassFunction m(3);
  m.add(kS1, 0.25);
  m.add(kS12, 0.5);
  m.add(kS1, 0.125);
  m.add(FocalSet::singleton(2), 0.0);
  EXPECT_EQ(m.size(), 2u);
  EXPECT_DOUBLE_EQ(m.mass_of(kS1), 0.375);
  EXPECT_DOUBLE_EQ(m.mass_of(kS12), 0.5);
  EXPECT_DOUBLE_EQ(m.mass_of(FocalSet::singleton(2)), 0.0);
  EXPECT_DOUBLE_EQ(m.total_mass(), 0.875);
  // A set whose mass cancels to zero stops being focal.
  m.add(kS12, -0.5);
  EXPECT_EQ(m.size(), 1u);
  EXPECT_EQ(m.focal_sets()[0], kS1);
  // append_new puts a new set at the end.
  m.append_new(FocalSet{0b110, 0}, 0.625);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m.focal_sets()[1], (FocalSet{0b110, 0}));
  EXPECT_DOUBLE_EQ(m.masses()[1], 0.625);
}

TEST(MassFunction, FrameHoldsAllOutcomesAndBothPhantoms) {
  const MassFunction m(5);
  EXPECT_EQ(m.frame().outcomes, 0b11111u);
  EXPECT_EQ(m.frame().phantoms, kPhantomBoth);
  EXPECT_EQ(MassFunction(64).frame().outcomes, ~OutcomeMask{0});
  EXPECT_THROW(MassFunction(65), InvalidArgument);
  EXPECT_THROW(MassFunction(-1), InvalidArgument);
}

TEST(MassFunction, ExpectationsOfThePaperExampleByHand) {
  const MassFunction m = paper_example();
  const std::array<double, 2> q{1.0, 3.0};
  // Lower: {s1,s2} -> min 1, {s1} -> 1, {s2} -> 3: 0.6 + 0.1 + 0.9 = 1.6.
  // Upper: {s1,s2} -> max 3: 1.8 + 0.1 + 0.9 = 2.8.
  EXPECT_DOUBLE_EQ(m.lower_expectation(q, -100.0), 1.6);
  EXPECT_DOUBLE_EQ(m.upper_expectation(q, 100.0), 2.8);
  const Interval both = m.expectation(q, -100.0, 100.0);
  EXPECT_DOUBLE_EQ(both.lower, 1.6);
  EXPECT_DOUBLE_EQ(both.upper, 2.8);
  // Separate lower / upper values (as for merged cells).
  const std::array<double, 2> q_low{0.0, 3.0};
  const std::array<double, 2> q_high{1.0, 5.0};
  const Interval split = m.expectation(q_low, q_high, -100.0, 100.0);
  EXPECT_DOUBLE_EQ(split.lower, 0.6 * 0.0 + 0.1 * 0.0 + 0.3 * 3.0);
  EXPECT_DOUBLE_EQ(split.upper, 0.6 * 5.0 + 0.1 * 1.0 + 0.3 * 5.0);
}

TEST(MassFunction, PhantomsContributeTheValueBounds) {
  // m({ω0}) = 0.2, m({ω1}) = 0.3, m({ω0, L}) = 0.1, m({ω1, U}) = 0.15, m(frame) = 0.25.
  MassFunction m(2);
  m.add(kS1, 0.2);
  m.add(kS2, 0.3);
  m.add(FocalSet{0b01, kPhantomLower}, 0.1);
  m.add(FocalSet{0b10, kPhantomUpper}, 0.15);
  m.add(m.frame(), 0.25);
  const std::array<double, 2> q{2.0, 5.0};
  const double v_min = -10.0;
  const double v_max = 20.0;
  // Lower: 0.2·2 + 0.3·5 + 0.1·V_min + 0.15·5 (U does not lower) + 0.25·V_min.
  const double lower = 0.4 + 1.5 - 1.0 + 0.75 - 2.5;
  // Upper: 0.2·2 + 0.3·5 + 0.1·2 (L does not raise) + 0.15·V_max + 0.25·V_max.
  const double upper = 0.4 + 1.5 + 0.2 + 3.0 + 5.0;
  EXPECT_DOUBLE_EQ(m.lower_expectation(q, v_min), lower);
  EXPECT_DOUBLE_EQ(m.upper_expectation(q, v_max), upper);
  const Interval both = m.expectation(q, v_min, v_max);
  EXPECT_DOUBLE_EQ(both.lower, lower);
  EXPECT_DOUBLE_EQ(both.upper, upper);
  // Pl and Bel of the phantoms themselves.
  EXPECT_DOUBLE_EQ(m.plausibility(FocalSet{0, kPhantomLower}), 0.35);
  EXPECT_DOUBLE_EQ(m.belief(FocalSet{0b01, kPhantomLower}), 0.3);
}

TEST(MassFunction, ShaferDiscounting) {
  MassFunction m = paper_example();
  m.discount(0.8);
  EXPECT_NEAR(m.mass_of(kS12), 0.48, 1e-15);
  EXPECT_NEAR(m.mass_of(kS1), 0.08, 1e-15);
  EXPECT_NEAR(m.mass_of(kS2), 0.24, 1e-15);
  EXPECT_NEAR(m.mass_of(m.frame()), 0.2, 1e-15);
  EXPECT_NEAR(m.total_mass(), 1.0, 1e-15);
  EXPECT_NEAR(m.belief(kS1), 0.08, 1e-15);
  EXPECT_NEAR(m.plausibility(kS1), 0.48 + 0.08 + 0.2, 1e-15);
  // The discounted mass widens the expectation to the value bounds.
  const std::array<double, 2> q{1.0, 3.0};
  EXPECT_NEAR(m.lower_expectation(q, -50.0), 0.8 * 1.6 + 0.2 * -50.0, 1e-12);
  EXPECT_NEAR(m.upper_expectation(q, 70.0), 0.8 * 2.8 + 0.2 * 70.0, 1e-12);

  // Discounting twice accumulates on the frame: c = 0.5 after 0.8 leaves 0.4 of the
  // original masses and 0.6 on the frame.
  m.discount(0.5);
  EXPECT_NEAR(m.mass_of(kS2), 0.12, 1e-15);
  EXPECT_NEAR(m.mass_of(m.frame()), 0.6, 1e-15);

  MassFunction same = paper_example();
  same.discount(1.0);
  EXPECT_EQ(same.size(), 3u);
  EXPECT_DOUBLE_EQ(same.mass_of(same.frame()), 0.0);

  MassFunction vacuous = paper_example();
  vacuous.discount(0.0);
  ASSERT_EQ(vacuous.size(), 1u);
  EXPECT_EQ(vacuous.focal_sets()[0], vacuous.frame());
  EXPECT_DOUBLE_EQ(vacuous.masses()[0], 1.0);

  EXPECT_THROW(m.discount(1.5), InvalidArgument);
  EXPECT_THROW(m.discount(-0.1), InvalidArgument);
  EXPECT_THROW(m.discount(std::nan("")), InvalidArgument);
}

// Independent truth for the expectations: the Choquet integral with respect to Bel (lower)
// and Pl (upper). With the elements e (outcomes, L, U) sorted by value v_(1) <= ... <= v_(n),
//   E_lower = v_(1) + Σ_{j>=2} (v_(j) - v_(j-1)) · Bel({e : q(e) >= v_(j)})
// and the same with Pl for the upper (for a mass function of total 1).
struct Element {
  double value;
  FocalSet set;
};

double choquet(const MassFunction& m, std::vector<Element> elements, bool lower) {
  std::sort(elements.begin(), elements.end(), [](const Element& a, const Element& b) { return a.value < b.value; });
  double result = elements[0].value;
  for (std::size_t j = 1; j < elements.size(); ++j) {
    FocalSet level{};
    for (std::size_t l = j; l < elements.size(); ++l) {
      level.outcomes |= elements[l].set.outcomes;
      level.phantoms |= elements[l].set.phantoms;
    }
    const double measure = lower ? m.belief(level) : m.plausibility(level);
    result += (elements[j].value - elements[j - 1].value) * measure;
  }
  return result;
}

TEST(MassFunction, ExpectationsEqualTheChoquetIntegralsOfBelAndPl) {
  Rng rng(20240611);
  for (int trial = 0; trial < 2000; ++trial) {
    const int k = 1 + static_cast<int>(rng.integer(6));
    MassFunction m(k);
    const int focal = 1 + static_cast<int>(rng.integer(8));
    std::vector<double> weights(static_cast<std::size_t>(focal));
    double sum = 0.0;
    for (double& w : weights) sum += (w = rng.uniform() + 0.01);
    for (int f = 0; f < focal; ++f) {
      FocalSet set{rng.integer(OutcomeMask{1} << k), static_cast<std::uint8_t>(rng.integer(4))};
      // Keep the preconditions: no {L} or {U} without an outcome, and no empty set.
      if (set.outcomes == 0) set.phantoms = kPhantomBoth;
      m.add(set, weights[static_cast<std::size_t>(f)] / sum);
    }
    const double v_min = -5.0;
    const double v_max = 9.0;
    std::vector<double> q(static_cast<std::size_t>(k));
    std::vector<Element> elements;
    for (int i = 0; i < k; ++i) {
      q[static_cast<std::size_t>(i)] = v_min + (v_max - v_min) * rng.uniform();
      elements.push_back({q[static_cast<std::size_t>(i)], FocalSet::singleton(i)});
    }
    elements.push_back({v_min, FocalSet{0, kPhantomLower}});
    elements.push_back({v_max, FocalSet{0, kPhantomUpper}});
    ASSERT_NEAR(m.total_mass(), 1.0, 1e-12);
    const double lower = choquet(m, elements, true);
    const double upper = choquet(m, elements, false);
    EXPECT_NEAR(m.lower_expectation(q, v_min), lower, 1e-12) << "trial " << trial;
    EXPECT_NEAR(m.upper_expectation(q, v_max), upper, 1e-12) << "trial " << trial;
    const Interval both = m.expectation(q, v_min, v_max);
    EXPECT_NEAR(both.lower, lower, 1e-12);
    EXPECT_NEAR(both.upper, upper, 1e-12);
    EXPECT_LE(both.lower, both.upper + 1e-12);
    for (int i = 0; i < k; ++i) EXPECT_LE(m.belief(FocalSet::singleton(i)), m.plausibility(FocalSet::singleton(i)));
  }
}

}  // namespace
}  // namespace aags
