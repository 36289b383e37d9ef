// Tests of src/dist2belief.cpp: counts -> belief function (paper Alg. 1, Eq. 6; docs/ALGORITHMS.md §3).
//
// Independent truth used here: closed forms of Eq. 6 derived by hand (below, per test), the
// KKT conditions of min ||x||² s.t. A x = B, x >= 0 checked from scratch, a second solver
// (Dykstra's alternating projections) for small k, and the exact bounds of the interval
// credal set by the greedy algorithm.
#include "aags/dist2belief.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "aags/confidence.hpp"
#include "aags/error.hpp"
#include "aags/rng.hpp"

namespace aags {
namespace {

using Counts = std::vector<std::uint64_t>;

Dist2BeliefOptions options_with(double epsilon, Dist2BeliefMethod method = Dist2BeliefMethod::kNonNegative,
                                int k_max = 12) {
  Dist2BeliefOptions options;
  options.epsilon = epsilon;
  options.method = method;
  options.k_max = k_max;
  return options;
}

// docs/ALGORITHMS.md §3 step 1, recomputed here.
struct Intervals {
  std::vector<double> bel, pl, p;
};
Intervals intervals_of(const Counts& counts, double epsilon) {
  const double total = static_cast<double>(std::accumulate(counts.begin(), counts.end(), std::uint64_t{0}));
  Intervals result;
  for (std::uint64_t n : counts) {
    const double p = static_cast<double>(n) / total;
    result.p.push_back(p);
    result.bel.push_back(std::max(0.0, p - epsilon / 2));
    result.pl.push_back(std::min(1.0, p + epsilon / 2));
  }
  return result;
}

FocalSet set_of(std::initializer_list<int> outcomes) {
  FocalSet set{};
  for (int i : outcomes) set.outcomes |= OutcomeMask{1} << i;
  return set;
}

// Random counts: N samples (1..max_n) of a random distribution over k outcomes, whose
// weights are exponential draws raised to a random power so that very uneven
// distributions (many zeros, one dominant outcome: clipping at 0 and 1) are common.
Counts random_counts(Rng& rng, int k, std::uint64_t max_n) {
  std::vector<double> weights(static_cast<std::size_t>(k));
  const double power = 0.2 + 4.0 * rng.uniform();
  double sum = 0.0;
  for (double& w : weights) sum += (w = std::pow(rng.exponential(), power));
  Counts counts(static_cast<std::size_t>(k), 0);
  const std::uint64_t samples = 1 + rng.integer(max_n);
  for (std::uint64_t s = 0; s < samples; ++s) {
    double u = rng.uniform() * sum;
    std::size_t i = 0;
    while (i + 1 < counts.size() && u >= weights[i]) u -= weights[i++];
    ++counts[i];
  }
  return counts;
}

double random_epsilon(Rng& rng) { return 1.0 - rng.uniform(); }  // (0, 1]

// ---- closed forms ---------------------------------------------------------------------

TEST(Dist2Belief, TwoOutcomesPutEpsilonOnThePair) {
  // p = (0.3, 0.7), ε = 0.2: Bel = (0.2, 0.6), x_12 = Pl_i - Bel_i = ε.
  const Counts counts{3, 7};
  const BeliefFunction b = dist2belief(counts, options_with(0.2), 1.0);
  EXPECT_EQ(b.num_cells(), 2);
  EXPECT_FALSE(b.merged());
  EXPECT_NEAR(b.mass().mass_of(set_of({0})), 0.2, 1e-15);
  EXPECT_NEAR(b.mass().mass_of(set_of({1})), 0.6, 1e-15);
  EXPECT_NEAR(b.mass().mass_of(set_of({0, 1})), 0.2, 1e-14);
  EXPECT_EQ(b.mass().size(), 3u);
  EXPECT_NEAR(b.belief_of(0), 0.2, 1e-15);
  EXPECT_NEAR(b.plausibility_of(0), 0.4, 1e-14);
  EXPECT_NEAR(b.plausibility_of(1), 0.8, 1e-14);

  // Clipped: p = (0.95, 0.05): Bel = (0.85, 0), Pl = (1, 0.15), so x_12 = 0.15.
  const BeliefFunction clipped = dist2belief(Counts{19, 1}, options_with(0.2), 1.0);
  EXPECT_NEAR(clipped.mass().mass_of(set_of({0})), 0.85, 1e-15);
  EXPECT_NEAR(clipped.mass().mass_of(set_of({0, 1})), 0.15, 1e-14);
  EXPECT_EQ(clipped.mass().size(), 2u);  // Bel_2 = 0 is not stored

  // A zero count is an outcome with p = 0: p = (0, 1), Bel = (0, 0.9), x_12 = 0.1.
  const BeliefFunction zero = dist2belief(Counts{0, 10}, options_with(0.2), 1.0);
  EXPECT_NEAR(zero.mass().mass_of(set_of({1})), 0.9, 1e-15);
  EXPECT_NEAR(zero.mass().mass_of(set_of({0, 1})), 0.1, 1e-14);
  EXPECT_NEAR(zero.plausibility_of(0), 0.1, 1e-14);
}

TEST(Dist2Belief, ThreeOutcomesUnclippedPutHalfEpsilonOnEveryPair) {
  // k = 3, A is square and invertible: x_{jl} = r - d_i, x_123 = Σd - 2r. Unclipped:
  // d_i = ε, r = 3ε/2, so every pair gets ε/2 and the triple 0.
  const double epsilon = 0.2;
  const BeliefFunction b = dist2belief(Counts{3, 3, 4}, options_with(epsilon), 1.0);
  EXPECT_NEAR(b.mass().mass_of(set_of({0})), 0.2, 1e-15);
  EXPECT_NEAR(b.mass().mass_of(set_of({2})), 0.3, 1e-15);
  for (const FocalSet pair : {set_of({0, 1}), set_of({0, 2}), set_of({1, 2})}) {
    EXPECT_NEAR(b.mass().mass_of(pair), epsilon / 2, 1e-14);
  }
  EXPECT_NEAR(b.mass().mass_of(set_of({0, 1, 2})), 0.0, 1e-14);
}

TEST(Dist2Belief, ThreeOutcomesClippedByHand) {
  // p = (0.9, 0.05, 0.05), ε = 0.2: Bel = (0.8, 0, 0), Pl = (1, 0.15, 0.15),
  // d = (0.2, 0.15, 0.15), r = 1 - 0.8 = 0.2. With A invertible (k = 3):
  // x_23 = r - d_1 = 0, x_13 = r - d_2 = 0.05, x_12 = r - d_3 = 0.05,
  // x_123 = Σd - 2r = 0.5 - 0.4 = 0.1.
  const BeliefFunction b = dist2belief(Counts{18, 1, 1}, options_with(0.2), 1.0);
  EXPECT_NEAR(b.belief_of(0), 0.8, 1e-15);
  EXPECT_NEAR(b.belief_of(1), 0.0, 1e-15);
  EXPECT_NEAR(b.belief_of(2), 0.0, 1e-15);
  EXPECT_NEAR(b.mass().mass_of(set_of({1, 2})), 0.0, 1e-14);
  EXPECT_NEAR(b.mass().mass_of(set_of({0, 1})), 0.05, 1e-14);
  EXPECT_NEAR(b.mass().mass_of(set_of({0, 2})), 0.05, 1e-14);
  EXPECT_NEAR(b.mass().mass_of(set_of({0, 1, 2})), 0.1, 1e-14);
  EXPECT_NEAR(b.plausibility_of(0), 1.0, 1e-14);
  EXPECT_NEAR(b.plausibility_of(1), 0.15, 1e-14);
  // The pseudo-inverse is the same solution when A is invertible.
  const BeliefFunction pinv = dist2belief(Counts{18, 1, 1}, options_with(0.2, Dist2BeliefMethod::kPseudoInverse), 1.0);
  EXPECT_NEAR(pinv.mass().mass_of(set_of({0, 1, 2})), 0.1, 1e-14);
  EXPECT_NEAR(pinv.mass().mass_of(set_of({0, 1})), 0.05, 1e-14);
}

TEST(Dist2Belief, UnclippedGeneralKPutsEpsilonOverKMinusOneOnEveryPair) {
  // Unclipped, d_i = ε and r = kε/2 = Σd/2: since Σ_i (A x)_i = Σ_θ |θ| x_θ >= 2 Σ_θ x_θ
  // with equality only if no set larger than a pair has mass, every feasible x lives on
  // pairs; the minimum norm one spreads it evenly: x_pair = ε/(k-1).
  for (int k = 4; k <= 12; ++k) {
    const double epsilon = 0.5 / k;  // p_i = 1/k > ε/2 and p_i + ε/2 < 1
    const Counts counts(static_cast<std::size_t>(k), 7);
    const auto solution = solve_ambiguous_masses_report(intervals_of(counts, epsilon).bel,
                                                        intervals_of(counts, epsilon).pl,
                                                        Dist2BeliefMethod::kNonNegative);
    ASSERT_EQ(solution.masses.size(), std::size_t{1} << k);
    for (std::size_t mask = 0; mask < solution.masses.size(); ++mask) {
      const double expected = std::popcount(mask) == 2 ? epsilon / (k - 1) : 0.0;
      EXPECT_NEAR(solution.masses[mask], expected, 1e-15) << "k = " << k << ", mask " << mask;
    }
    EXPECT_EQ(solution.frame_mass, 0.0);
  }
}

TEST(Dist2Belief, OneOutcomeGivesTheRestToTheFrame) {
  // k = 1: p = 1, Bel = 1 - ε/2; the ε/2 that Eq. 6 cannot place goes to Θ ∪ {L, U}.
  const BeliefFunction b = dist2belief(Counts{5}, options_with(0.2), 1.0);
  EXPECT_EQ(b.num_cells(), 1);
  EXPECT_NEAR(b.mass().mass_of(set_of({0})), 0.9, 1e-15);
  EXPECT_NEAR(b.mass().mass_of(b.mass().frame()), 0.1, 1e-15);
  EXPECT_NEAR(b.mass().total_mass(), 1.0, 1e-15);
  const std::array<double, 1> q{3.0};
  EXPECT_NEAR(b.lower_expectation(q, -10.0), 0.9 * 3.0 + 0.1 * -10.0, 1e-14);
  EXPECT_NEAR(b.upper_expectation(q, 10.0), 0.9 * 3.0 + 0.1 * 10.0, 1e-14);
  // Discounted by c = 0.5: {ω}: 0.45, frame: 0.5 · 0.1 + 0.5 = 0.55.
  const BeliefFunction discounted = dist2belief(Counts{5}, options_with(0.2), 0.5);
  EXPECT_NEAR(discounted.mass().mass_of(set_of({0})), 0.45, 1e-15);
  EXPECT_NEAR(discounted.mass().mass_of(discounted.mass().frame()), 0.55, 1e-15);
}

TEST(Dist2Belief, DiscountingScalesMassesAndFillsTheFrame) {
  const double c = 0.7;
  const BeliefFunction full = dist2belief(Counts{3, 3, 4}, options_with(0.2), 1.0);
  const BeliefFunction b = dist2belief(Counts{3, 3, 4}, options_with(0.2), c);
  EXPECT_DOUBLE_EQ(b.confidence(), c);
  EXPECT_NEAR(b.mass().mass_of(b.mass().frame()), 1.0 - c, 1e-15);
  EXPECT_NEAR(b.mass().total_mass(), 1.0, 1e-14);
  for (std::size_t i = 0; i < full.mass().size(); ++i) {
    EXPECT_NEAR(b.mass().mass_of(full.mass().focal_sets()[i]), c * full.mass().masses()[i], 1e-15);
  }
  EXPECT_NEAR(b.belief_of(2), c * 0.3, 1e-15);
  EXPECT_NEAR(b.plausibility_of(2), c * 0.5 + (1.0 - c), 1e-14);
  const std::array<double, 3> q{1.0, 2.0, 4.0};
  EXPECT_NEAR(b.lower_expectation(q, -20.0), c * full.lower_expectation(q, -20.0) + (1.0 - c) * -20.0, 1e-13);
  EXPECT_NEAR(b.upper_expectation(q, 30.0), c * full.upper_expectation(q, 30.0) + (1.0 - c) * 30.0, 1e-13);
}

// ---- the pseudo-inverse option --------------------------------------------------------

TEST(Dist2Belief, PseudoInverseHasNegativeMassForFourOutcomes) {
  // docs/ALGORITHMS.md §3 step 4, k = 4 unclipped: A⁺B gives pairs 4ε/13, triples ε/13 and the full
  // set -2ε/13. Check: per outcome 3·4ε/13 + 3·ε/13 - 2ε/13 = ε = d_i, and in total
  // 6·4ε/13 + 4·ε/13 - 2ε/13 = 2ε = r.
  const double epsilon = 0.2;
  const Counts counts{1, 1, 1, 1};
  const BeliefFunction b = dist2belief(counts, options_with(epsilon, Dist2BeliefMethod::kPseudoInverse), 1.0);
  for (std::size_t mask = 3; mask < 16; ++mask) {
    const int size = std::popcount(mask);
    if (size < 2) continue;
    const double expected = size == 2 ? 4 * epsilon / 13 : size == 3 ? epsilon / 13 : -2 * epsilon / 13;
    EXPECT_NEAR(b.mass().mass_of(FocalSet{mask, 0}), expected, 1e-14) << "mask " << mask;
  }
  EXPECT_NEAR(b.mass().total_mass(), 1.0, 1e-14);
  // The default keeps masses non-negative on the same input: pairs ε/3.
  const BeliefFunction nonneg = dist2belief(counts, options_with(epsilon), 1.0);
  for (std::size_t i = 0; i < nonneg.mass().size(); ++i) EXPECT_GE(nonneg.mass().masses()[i], 0.0);
  EXPECT_NEAR(nonneg.mass().mass_of(set_of({0, 1})), epsilon / 3, 1e-15);
  EXPECT_NEAR(nonneg.mass().mass_of(set_of({0, 1, 2, 3})), 0.0, 1e-15);
}

TEST(Dist2Belief, PseudoInverseSolvesEq6AndGoesNegativeForEveryKFromFour) {
  for (int k = 2; k <= 12; ++k) {
    const double epsilon = 0.5 / k;
    const Counts counts(static_cast<std::size_t>(k), 3);
    const Intervals iv = intervals_of(counts, epsilon);
    const auto solution = solve_ambiguous_masses_report(iv.bel, iv.pl, Dist2BeliefMethod::kPseudoInverse);
    EXPECT_LE(solution.residual, 1e-12) << "k = " << k;
    const double lowest = *std::min_element(solution.masses.begin(), solution.masses.end());
    if (k >= 4) {
      EXPECT_LT(lowest, -1e-6 * epsilon) << "k = " << k;
    } else {
      EXPECT_GE(lowest, -1e-15) << "k = " << k;
    }
  }
  // k = 2: A is 3×1 of rank 1; A⁺B = (r + d_1 + d_2)/3 = ε when consistent.
  const Intervals iv = intervals_of(Counts{3, 7}, 0.2);
  EXPECT_NEAR(solve_ambiguous_masses(iv.bel, iv.pl, Dist2BeliefMethod::kPseudoInverse)[3], 0.2, 1e-14);
}

// ---- the non-negative solution: certificates over random inputs -------------------------

// (A x)_0 = Σ_θ x_θ, (A x)_i = Σ_{θ ∋ i} x_θ, computed directly.
std::vector<double> apply_a(const std::vector<double>& x, int k) {
  std::vector<double> ax(static_cast<std::size_t>(k) + 1, 0.0);
  for (std::size_t mask = 0; mask < x.size(); ++mask) {
    if (std::popcount(mask) < 2) continue;
    ax[0] += x[mask];
    for (int i = 0; i < k; ++i) {
      if (mask >> i & 1) ax[static_cast<std::size_t>(i) + 1] += x[mask];
    }
  }
  return ax;
}

std::vector<double> rhs_of(const Intervals& iv) {
  std::vector<double> b{1.0};
  for (std::size_t i = 0; i < iv.bel.size(); ++i) {
    b[0] -= iv.bel[i];
    b.push_back(iv.pl[i] - iv.bel[i]);
  }
  return b;
}

TEST(Dist2Belief, NonNegativeSolutionSatisfiesTheKktConditions) {
  // For min ½||x||² s.t. A x = B, x >= 0, the KKT conditions (sufficient, the problem being
  // convex) are: A x = B, and x_θ = max(0, λ_0 + Σ_{i∈θ} λ_i) for some λ (stationarity
  // x = Aᵀλ + μ with μ >= 0 and μ_θ x_θ = 0). Checked here from the returned λ. For
  // k <= 3, A has full column rank, so a feasible x is the only one and feasibility is the
  // whole certificate (the solver then uses the closed form and returns no λ).
  Rng rng(7);
  int cases = 0;
  for (int trial = 0; trial < 1500; ++trial) {
    const int k = 2 + static_cast<int>(rng.integer(11));  // 2..12
    const Counts counts = random_counts(rng, k, 60);
    const double epsilon = random_epsilon(rng);
    const Intervals iv = intervals_of(counts, epsilon);
    const auto solution = solve_ambiguous_masses_report(iv.bel, iv.pl, Dist2BeliefMethod::kNonNegative);
    ASSERT_EQ(solution.dual.size(), k >= 4 ? static_cast<std::size_t>(k) + 1 : 0u);
    const std::vector<double> ax = apply_a(solution.masses, k);
    const std::vector<double> b = rhs_of(iv);
    for (int i = 0; i <= k; ++i) {
      ASSERT_NEAR(ax[static_cast<std::size_t>(i)], b[static_cast<std::size_t>(i)], 1e-12)
          << "trial " << trial << " k " << k << " row " << i;
    }
    for (std::size_t mask = 0; mask < solution.masses.size(); ++mask) {
      if (std::popcount(mask) < 2) {
        ASSERT_EQ(solution.masses[mask], 0.0);
        continue;
      }
      ASSERT_GE(solution.masses[mask], 0.0);
      if (k <= 3) continue;
      double t = solution.dual[0];
      for (int i = 0; i < k; ++i) {
        if (mask >> i & 1) t += solution.dual[static_cast<std::size_t>(i) + 1];
      }
      ASSERT_NEAR(solution.masses[mask], std::max(0.0, t), 1e-12) << "trial " << trial << " mask " << mask;
    }
    // The guard that repairs unmet constraints never triggers for intervals of step 1.
    ASSERT_LE(solution.residual, 1e-12);
    ASSERT_EQ(solution.frame_mass, 0.0);
    ASSERT_LT(solution.iterations, 100);
    ++cases;
  }
  EXPECT_EQ(cases, 1500);
}

// Dykstra's alternating projections onto {A x = B} and {x >= 0} from x = 0 converge to the
// projection of 0 onto their intersection, i.e. the minimum-norm non-negative solution: a
// solver that shares nothing with the Newton method. The affine projection uses (A Aᵀ)⁻¹,
// full rank for k >= 3, by Gaussian elimination.
std::vector<double> dykstra(const Intervals& iv, int iterations) {
  const int k = static_cast<int>(iv.bel.size());
  const int n = k + 1;
  const std::size_t masks = std::size_t{1} << k;
  const auto a = [&](int row, std::size_t mask) {
    return std::popcount(mask) >= 2 && (row == 0 || (mask >> (row - 1) & 1)) ? 1.0 : 0.0;
  };
  const std::vector<double> b = rhs_of(iv);
  std::vector<double> gram(static_cast<std::size_t>(n * n), 0.0);
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) {
      for (std::size_t m = 0; m < masks; ++m) gram[static_cast<std::size_t>(r * n + c)] += a(r, m) * a(c, m);
    }
  }
  const auto solve_gram = [&](std::vector<double> rhs) {
    std::vector<double> g = gram;
    for (int col = 0; col < n; ++col) {
      int pivot = col;
      for (int r = col + 1; r < n; ++r) {
        if (std::abs(g[static_cast<std::size_t>(r * n + col)]) > std::abs(g[static_cast<std::size_t>(pivot * n + col)])) pivot = r;
      }
      for (int c = 0; c < n; ++c) std::swap(g[static_cast<std::size_t>(col * n + c)], g[static_cast<std::size_t>(pivot * n + c)]);
      std::swap(rhs[static_cast<std::size_t>(col)], rhs[static_cast<std::size_t>(pivot)]);
      for (int r = 0; r < n; ++r) {
        if (r == col) continue;
        const double f = g[static_cast<std::size_t>(r * n + col)] / g[static_cast<std::size_t>(col * n + col)];
        for (int c = 0; c < n; ++c) g[static_cast<std::size_t>(r * n + c)] -= f * g[static_cast<std::size_t>(col * n + c)];
        rhs[static_cast<std::size_t>(r)] -= f * rhs[static_cast<std::size_t>(col)];
      }
    }
    for (int r = 0; r < n; ++r) rhs[static_cast<std::size_t>(r)] /= g[static_cast<std::size_t>(r * n + r)];
    return rhs;
  };
  std::vector<double> x(masks, 0.0), y(masks), q(masks, 0.0);
  for (int it = 0; it < iterations; ++it) {
    // y = P_affine(x) (no correction term is needed for an affine set).
    std::vector<double> residual(static_cast<std::size_t>(n));
    for (int r = 0; r < n; ++r) {
      double s = 0.0;
      for (std::size_t m = 0; m < masks; ++m) s += a(r, m) * x[m];
      residual[static_cast<std::size_t>(r)] = s - b[static_cast<std::size_t>(r)];
    }
    const std::vector<double> w = solve_gram(residual);
    for (std::size_t m = 0; m < masks; ++m) {
      double s = 0.0;
      for (int r = 0; r < n; ++r) s += a(r, m) * w[static_cast<std::size_t>(r)];
      y[m] = x[m] - s;
    }
    // x = P_{>=0}(y + q), q = y + q - x.
    for (std::size_t m = 0; m < masks; ++m) {
      const double z = y[m] + q[m];
      x[m] = std::popcount(m) >= 2 ? std::max(0.0, z) : 0.0;
      q[m] = z - x[m];
    }
  }
  return x;
}

// Dykstra converges linearly and slowly on degenerate problems, so the comparison is loose;
// the KKT test above is the tight check.
TEST(Dist2Belief, NonNegativeSolutionAgreesWithDykstraForSmallK) {
  Rng rng(99);
  for (int trial = 0; trial < 24; ++trial) {
    const int k = 3 + static_cast<int>(rng.integer(4));  // 3..6
    const Counts counts = random_counts(rng, k, 30);
    const Intervals iv = intervals_of(counts, random_epsilon(rng));
    const std::vector<double> newton = solve_ambiguous_masses(iv.bel, iv.pl, Dist2BeliefMethod::kNonNegative);
    const std::vector<double> reference = dykstra(iv, 20000);
    for (std::size_t m = 0; m < newton.size(); ++m) {
      EXPECT_NEAR(newton[m], reference[m], 1e-6) << "trial " << trial << " k " << k << " mask " << m;
    }
  }
}

// A plain reference for the non-negative solve: semismooth Newton on the same dual written
// directly over the 2^k masks (t, x, A x and the Hessian A_S A_Sᵀ by explicit loops,
// Gaussian elimination, a fixed small regularisation and Armijo backtracking from λ = 0).
// It shares no code with the library's solver (sorted subset-sum tables, warm starts,
// Cholesky), so agreement checks that machinery; uniqueness of the minimiser makes the
// comparison exact up to the convergence tolerance.
std::vector<double> reference_nonnegative(const Intervals& iv) {
  const int k = static_cast<int>(iv.bel.size());
  const int n = k + 1;
  const std::size_t masks = std::size_t{1} << k;
  const std::vector<double> b = rhs_of(iv);
  const auto t_of = [&](const std::vector<double>& lambda, std::size_t mask) {
    double t = lambda[0];
    for (int i = 0; i < k; ++i) {
      if (mask >> i & 1) t += lambda[static_cast<std::size_t>(i) + 1];
    }
    return t;
  };
  const auto residual_of = [&](const std::vector<double>& lambda) {
    std::vector<double> gradient = b;
    for (std::size_t m = 0; m < masks; ++m) {
      if (std::popcount(m) < 2) continue;
      const double x = std::max(0.0, t_of(lambda, m));
      gradient[0] -= x;
      for (int i = 0; i < k; ++i) {
        if (m >> i & 1) gradient[static_cast<std::size_t>(i) + 1] -= x;
      }
    }
    double residual = 0.0;
    for (double g : gradient) residual = std::max(residual, std::abs(g));
    return residual;
  };
  const auto dual_value = [&](const std::vector<double>& lambda) {
    double g = 0.0;
    for (int r = 0; r < n; ++r) g += b[static_cast<std::size_t>(r)] * lambda[static_cast<std::size_t>(r)];
    for (std::size_t m = 0; m < masks; ++m) {
      if (std::popcount(m) < 2) continue;
      const double x = std::max(0.0, t_of(lambda, m));
      g -= 0.5 * x * x;
    }
    return g;
  };
  std::vector<double> lambda(static_cast<std::size_t>(n), 0.0);
  std::vector<double> x(masks, 0.0);
  double best_residual = std::numeric_limits<double>::infinity();
  int since_best = 0;
  for (int iteration = 0; iteration < 200; ++iteration) {
    std::vector<double> gradient = b;
    std::vector<double> h(static_cast<std::size_t>(n * n), 0.0);
    for (std::size_t m = 0; m < masks; ++m) {
      if (std::popcount(m) < 2) continue;
      const double t = t_of(lambda, m);
      x[m] = std::max(0.0, t);
      std::vector<int> rows{0};
      for (int i = 0; i < k; ++i) {
        if (m >> i & 1) rows.push_back(i + 1);
      }
      for (int r : rows) gradient[static_cast<std::size_t>(r)] -= x[m];
      if (t < 0.0) continue;
      for (int r : rows) {
        for (int c : rows) h[static_cast<std::size_t>(r * n + c)] += 1.0;
      }
    }
    double residual = 0.0;
    for (double g : gradient) residual = std::max(residual, std::abs(g));
    // Converged, or no better residual for 8 iterations (stalled at rounding).
    if (residual < best_residual) {
      best_residual = residual;
      since_best = 0;
    }
    if (residual < 1e-15 || ++since_best > 8) break;
    for (int r = 0; r < n; ++r) h[static_cast<std::size_t>(r * n + r)] += 1e-13 * (1.0 + h[0]);
    // Gaussian elimination with partial pivoting: step = H⁻¹ gradient.
    std::vector<double> step = gradient;
    for (int col = 0; col < n; ++col) {
      int pivot = col;
      for (int r = col + 1; r < n; ++r) {
        if (std::abs(h[static_cast<std::size_t>(r * n + col)]) > std::abs(h[static_cast<std::size_t>(pivot * n + col)])) pivot = r;
      }
      for (int c = 0; c < n; ++c) std::swap(h[static_cast<std::size_t>(col * n + c)], h[static_cast<std::size_t>(pivot * n + c)]);
      std::swap(step[static_cast<std::size_t>(col)], step[static_cast<std::size_t>(pivot)]);
      for (int r = col + 1; r < n; ++r) {
        const double f = h[static_cast<std::size_t>(r * n + col)] / h[static_cast<std::size_t>(col * n + col)];
        for (int c = col; c < n; ++c) h[static_cast<std::size_t>(r * n + c)] -= f * h[static_cast<std::size_t>(col * n + c)];
        step[static_cast<std::size_t>(r)] -= f * step[static_cast<std::size_t>(col)];
      }
    }
    for (int r = n - 1; r >= 0; --r) {
      for (int c = r + 1; c < n; ++c) step[static_cast<std::size_t>(r)] -= h[static_cast<std::size_t>(r * n + c)] * step[static_cast<std::size_t>(c)];
      step[static_cast<std::size_t>(r)] /= h[static_cast<std::size_t>(r * n + r)];
    }
    double slope = 0.0;
    for (int r = 0; r < n; ++r) slope += gradient[static_cast<std::size_t>(r)] * step[static_cast<std::size_t>(r)];
    const double current = dual_value(lambda);
    std::vector<double> trial(static_cast<std::size_t>(n));
    double s = 1.0;
    for (int halving = 0; halving < 80; ++halving, s *= 0.5) {
      for (int r = 0; r < n; ++r) trial[static_cast<std::size_t>(r)] = lambda[static_cast<std::size_t>(r)] + s * step[static_cast<std::size_t>(r)];
      if (dual_value(trial) >= current + 1e-4 * s * slope) break;
      // Near the solution the gain in g is below its rounding: take the full step if it
      // reduces the residual.
      if (s == 1.0 && residual_of(trial) < residual) break;
    }
    lambda = trial;
  }
  for (std::size_t m = 0; m < masks; ++m) x[m] = std::popcount(m) < 2 ? 0.0 : std::max(0.0, t_of(lambda, m));
  return x;
}

TEST(Dist2Belief, NonNegativeSolutionAgreesWithAPlainReferenceSolver) {
  Rng rng(4242);
  for (int trial = 0; trial < 1000; ++trial) {
    const int k = 1 + static_cast<int>(rng.integer(12));  // 1..12
    const Counts counts = random_counts(rng, k, trial % 4 == 0 ? 2000 : 60);
    const double epsilon = random_epsilon(rng);
    const Intervals iv = intervals_of(counts, epsilon);
    const auto solution = solve_ambiguous_masses_report(iv.bel, iv.pl, Dist2BeliefMethod::kNonNegative);
    SCOPED_TRACE("trial " + std::to_string(trial) + ", k " + std::to_string(k));
    ASSERT_EQ(solution.masses.size(), std::size_t{1} << k);
    if (k == 1) {  // no unknowns: everything but Bel_1 goes to the frame
      EXPECT_EQ(solution.masses[0] + solution.masses[1], 0.0);
      EXPECT_NEAR(solution.frame_mass, 1.0 - iv.bel[0], 1e-15);
      continue;
    }
    const std::vector<double> reference = reference_nonnegative(iv);
    for (std::size_t m = 0; m < reference.size(); ++m) {
      ASSERT_NEAR(solution.masses[m], reference[m], 1e-12) << "mask " << m;
    }
  }
}

TEST(Dist2Belief, GuardPutsTheDeficitOnTheFrameForInconsistentIntervals) {
  // Not from step 1: Bel = (0.5, 0, 0), Pl = (0.6, 0.1, 0.1) ask for total ambiguous mass
  // r = 0.5 but allow only Σ d_i / 2 = 0.15 of it on sets of size >= 2: infeasible. The
  // guard keeps x >= 0 within the rows and reports the rest for the frame.
  const std::vector<double> bel{0.5, 0.0, 0.0};
  const std::vector<double> pl{0.6, 0.1, 0.1};
  const auto solution = solve_ambiguous_masses_report(bel, pl, Dist2BeliefMethod::kNonNegative);
  EXPECT_GT(solution.residual, kEq6Tolerance);
  double total = 0.0;
  for (double x : solution.masses) {
    EXPECT_GE(x, 0.0);
    total += x;
  }
  const std::vector<double> ax = apply_a(solution.masses, 3);
  for (int i = 1; i <= 3; ++i) EXPECT_LE(ax[static_cast<std::size_t>(i)], 0.1 + 1e-12);
  EXPECT_GT(solution.frame_mass, 0.0);
  EXPECT_NEAR(total + solution.frame_mass, 0.5, 1e-12);
}

// ---- properties of whole belief functions over random counts -----------------------------

// Exact lower (or upper) expectation over the probability-interval credal set
// {p : lo_j <= p_j <= hi_j, Σ p_j = 1} by the greedy algorithm: start from the lower
// bounds and give the remaining mass to the elements in increasing (for the upper:
// decreasing) order of value, each up to its upper bound.
//
// Which set is the right outer bound? With confidence 1 the belief function's credal set
// {p : p(B) >= Bel(B)} gives every observed outcome a probability in [Bel({ω_i}),
// Pl({ω_i})] = [Bel_i, Pl_i] (Eq. 6 makes Pl({ω_i}) = Bel_i + d_i), so it lies inside the
// interval set, and the interval set's bounds bracket the belief function's. But the
// credal set also reaches the phantoms L, U whenever the frame Θ ∪ {L, U} has mass: for
// k = 1 it holds 1 - Bel_1 (docs/ALGORITHMS.md §3 step 5), for k >= 2 none (Σ_i Bel_i + r = 1). So the
// interval set is taken over Θ ∪ {phantom} with the phantom in [0, m(frame)], m(frame) =
// 1 - Bel_1 for k = 1 and 0 otherwise, recomputed here from the rules, not read from
// the belief function; its value is V_min for the lower and V_max for the upper bound.
double interval_credal_bound(const Intervals& iv, const std::vector<double>& values, double phantom_cap,
                             double phantom_value, bool lower) {
  struct Item {
    double value, lo, hi;
  };
  std::vector<Item> items;
  for (std::size_t i = 0; i < values.size(); ++i) items.push_back({values[i], iv.bel[i], iv.pl[i]});
  items.push_back({phantom_value, 0.0, phantom_cap});
  std::sort(items.begin(), items.end(), [lower](const Item& a, const Item& b) {
    return lower ? a.value < b.value : a.value > b.value;
  });
  double remaining = 1.0;
  double result = 0.0;
  for (const Item& item : items) {
    remaining -= item.lo;
    result += item.lo * item.value;
  }
  for (const Item& item : items) {
    const double extra = std::min(item.hi - item.lo, std::max(0.0, remaining));
    result += extra * item.value;
    remaining -= extra;
  }
  EXPECT_NEAR(remaining, 0.0, 1e-12);  // the interval set is not empty
  return result;
}

TEST(Dist2Belief, RandomCountsGiveValidBeliefFunctionsInsideTheIntervalCredalSet) {
  Rng rng(2024);
  const double v_min = -50.0;
  const double v_max = 80.0;
  for (int trial = 0; trial < 4000; ++trial) {
    const int k = 1 + static_cast<int>(rng.integer(12));  // 1..12
    const Counts counts = random_counts(rng, k, 100);
    const double epsilon = random_epsilon(rng);
    const double c = trial % 2 == 0 ? 1.0 : rng.uniform();
    const BeliefFunction b = dist2belief(counts, options_with(epsilon), c);
    const Intervals iv = intervals_of(counts, epsilon);
    SCOPED_TRACE("trial " + std::to_string(trial) + ", k " + std::to_string(k) + ", eps " + std::to_string(epsilon));
    ASSERT_EQ(b.num_cells(), k);
    ASSERT_EQ(b.num_outcomes(), static_cast<std::size_t>(k));
    for (double m : b.mass().masses()) ASSERT_GE(m, 0.0);
    ASSERT_NEAR(b.mass().total_mass(), 1.0, 1e-9);

    // Eq. 6 (discounted): Bel({ω_i}) = c·Bel_i, Pl({ω_i}) = c·Pl_i + (1 - c); and the
    // ambiguous sets together hold c·(1 - Σ Bel_i) (k >= 2).
    double ambiguous = 0.0;
    for (std::size_t f = 0; f < b.mass().size(); ++f) {
      const FocalSet set = b.mass().focal_sets()[f];
      if (set.phantoms == 0 && std::popcount(set.outcomes) >= 2) ambiguous += b.mass().masses()[f];
    }
    if (k >= 2) {
      ASSERT_NEAR(ambiguous, c * (1.0 - std::accumulate(iv.bel.begin(), iv.bel.end(), 0.0)), 1e-9);
    }
    for (int i = 0; i < k; ++i) {
      const auto index = static_cast<std::size_t>(i);
      ASSERT_NEAR(b.belief_of(index), c * iv.bel[index], 1e-12);
      ASSERT_NEAR(b.plausibility_of(index), c * iv.pl[index] + (1.0 - c), 1e-9);
      ASSERT_LE(b.belief_of(index), b.plausibility_of(index));
    }

    std::vector<double> q(static_cast<std::size_t>(k));
    for (double& v : q) v = v_min + (v_max - v_min) * rng.uniform();
    const Interval e = b.expectation(q, v_min, v_max);
    ASSERT_NEAR(e.lower, b.lower_expectation(q, v_min), 1e-9);
    ASSERT_NEAR(e.upper, b.upper_expectation(q, v_max), 1e-9);
    ASSERT_LE(e.lower, e.upper + 1e-9);
    if (c == 1.0) {
      double mean = 0.0;
      for (int i = 0; i < k; ++i) mean += iv.p[static_cast<std::size_t>(i)] * q[static_cast<std::size_t>(i)];
      const double phantom_cap = k == 1 ? 1.0 - iv.bel[0] : 0.0;
      const double credal_lower = interval_credal_bound(iv, q, phantom_cap, v_min, true);
      const double credal_upper = interval_credal_bound(iv, q, phantom_cap, v_max, false);
      ASSERT_LE(credal_lower, e.lower + 1e-9);
      ASSERT_LE(e.lower, mean + 1e-9);
      ASSERT_LE(mean, e.upper + 1e-9);
      ASSERT_LE(e.upper, credal_upper + 1e-9);
    } else {
      // Discounting mixes in the vacuous [V_min, V_max]: E_c = c·E_1 + (1 - c)·V.
      const BeliefFunction full = dist2belief(counts, options_with(epsilon), 1.0);
      const Interval e1 = full.expectation(q, v_min, v_max);
      ASSERT_NEAR(e.lower, c * e1.lower + (1.0 - c) * v_min, 1e-9);
      ASSERT_NEAR(e.upper, c * e1.upper + (1.0 - c) * v_max, 1e-9);
    }
  }
}

// ---- merging for k > K_max ----------------------------------------------------------------

TEST(Dist2Belief, MergingKeepsTheMostFrequentOutcomesByHand) {
  // K_max = 2, counts (5, 3, 2): outcome 0 is kept, 1 and 2 form cell 1 with count 5.
  // p = (0.5, 0.5), ε = 0.2: Bel = (0.4, 0.4), x_{01} = 0.2. With q = (1, 4, 2):
  // lower = 0.4·1 + 0.4·min(4, 2) + 0.2·min(1, 2, 4) = 1.4,
  // upper = 0.4·1 + 0.4·max(4, 2) + 0.2·max(1, 4, 2) = 2.8.
  const BeliefFunction b = dist2belief(Counts{5, 3, 2}, options_with(0.2, Dist2BeliefMethod::kNonNegative, 2), 1.0);
  EXPECT_TRUE(b.merged());
  EXPECT_EQ(b.num_cells(), 2);
  EXPECT_EQ(b.num_outcomes(), 3u);
  EXPECT_EQ(b.cell_of(0), 0);
  EXPECT_EQ(b.cell_of(1), 1);
  EXPECT_EQ(b.cell_of(2), 1);
  const std::array<double, 3> q{1.0, 4.0, 2.0};
  EXPECT_NEAR(b.lower_expectation(q, -10.0), 1.4, 1e-14);
  EXPECT_NEAR(b.upper_expectation(q, 10.0), 2.8, 1e-14);
  const Interval e = b.expectation(q, -10.0, 10.0);
  EXPECT_NEAR(e.lower, 1.4, 1e-14);
  EXPECT_NEAR(e.upper, 2.8, 1e-14);
  // Singletons: the kept outcome has its own Bel/Pl; a member of the merged cell has Bel 0
  // and the cell's Pl.
  EXPECT_NEAR(b.belief_of(0), 0.4, 1e-15);
  EXPECT_NEAR(b.plausibility_of(0), 0.6, 1e-14);
  EXPECT_EQ(b.belief_of(1), 0.0);
  EXPECT_EQ(b.belief_of(2), 0.0);
  EXPECT_NEAR(b.plausibility_of(1), 0.6, 1e-14);
  EXPECT_NEAR(b.plausibility_of(2), 0.6, 1e-14);

  // Ties go to the lower index: K_max = 3, counts (1, 5, 2, 2, 0): keep 1 (5) and 2 (2,
  // before 3); cells in index order: outcome 1 -> 0, outcome 2 -> 1, the rest -> 2.
  const BeliefFunction tie = dist2belief(Counts{1, 5, 2, 2, 0}, options_with(0.2, Dist2BeliefMethod::kNonNegative, 3), 1.0);
  EXPECT_EQ(tie.num_cells(), 3);
  EXPECT_EQ(tie.cell_of(0), 2);
  EXPECT_EQ(tie.cell_of(1), 0);
  EXPECT_EQ(tie.cell_of(2), 1);
  EXPECT_EQ(tie.cell_of(3), 2);
  EXPECT_EQ(tie.cell_of(4), 2);
  // The merged cell has count 3 of 10: Bel = 0.2.
  EXPECT_NEAR(tie.mass().belief(FocalSet::singleton(2)), 0.2, 1e-15);
  // A kept outcome that is alone in its cell keeps its Bel.
  EXPECT_NEAR(tie.belief_of(2), 0.1, 1e-15);
}

TEST(Dist2Belief, MergingMatchesTheBeliefFunctionOfTheMergedCounts) {
  // The merged belief function is dist2belief of the cell counts, with values mapped to
  // the min (lower) / max (upper) of each cell.
  Rng rng(5);
  for (int trial = 0; trial < 200; ++trial) {
    const int k = 6 + static_cast<int>(rng.integer(10));  // 6..15
    const int k_max = 2 + static_cast<int>(rng.integer(4));  // 2..5
    const Counts counts = random_counts(rng, k, 80);
    const double epsilon = random_epsilon(rng);
    const BeliefFunction b = dist2belief(counts, options_with(epsilon, Dist2BeliefMethod::kNonNegative, k_max), 0.9);
    Counts cell_counts(static_cast<std::size_t>(k_max), 0);
    std::vector<double> low(static_cast<std::size_t>(k_max), 1e300), high(static_cast<std::size_t>(k_max), -1e300);
    std::vector<double> q(static_cast<std::size_t>(k));
    for (int i = 0; i < k; ++i) {
      q[static_cast<std::size_t>(i)] = rng.uniform();
      const auto cell = static_cast<std::size_t>(b.cell_of(static_cast<std::size_t>(i)));
      cell_counts[cell] += counts[static_cast<std::size_t>(i)];
      low[cell] = std::min(low[cell], q[static_cast<std::size_t>(i)]);
      high[cell] = std::max(high[cell], q[static_cast<std::size_t>(i)]);
    }
    // The kept outcomes are K_max - 1 of the most frequent: every merged count <= every kept.
    std::uint64_t smallest_kept = UINT64_MAX, largest_merged = 0;
    for (int i = 0; i < k; ++i) {
      const std::uint64_t n = counts[static_cast<std::size_t>(i)];
      if (b.cell_of(static_cast<std::size_t>(i)) == k_max - 1) {
        largest_merged = std::max(largest_merged, n);
      } else {
        smallest_kept = std::min(smallest_kept, n);
      }
    }
    EXPECT_LE(largest_merged, smallest_kept);
    const BeliefFunction cells = dist2belief(cell_counts, options_with(epsilon, Dist2BeliefMethod::kNonNegative, k_max), 0.9);
    EXPECT_NEAR(b.lower_expectation(q, -1.0), cells.lower_expectation(low, -1.0), 1e-12);
    EXPECT_NEAR(b.upper_expectation(q, 2.0), cells.upper_expectation(high, 2.0), 1e-12);
  }
}

TEST(Dist2Belief, BothExpectationsInOnePassEqualEachOnItsOwn) {
  // AAGS's backup takes Q⁻ over lower values and Q⁺ over upper values in one call; it must
  // give, to the last bit, what lower_expectation and upper_expectation give on their own,
  // merged (k > K_max: cells take the min of the lower, the max of the upper member values)
  // or not.
  Rng rng(47);
  for (int trial = 0; trial < 300; ++trial) {
    const int k = 1 + static_cast<int>(rng.integer(16));  // 1..16
    const int k_max = 2 + static_cast<int>(rng.integer(11));  // 2..12
    const Counts counts = random_counts(rng, k, 60);
    const BeliefFunction b =
        dist2belief(counts, options_with(random_epsilon(rng), Dist2BeliefMethod::kNonNegative, k_max), rng.uniform());
    ASSERT_EQ(b.merged(), k > k_max);
    std::vector<double> lower(static_cast<std::size_t>(k)), upper(static_cast<std::size_t>(k));
    for (int i = 0; i < k; ++i) {
      lower[static_cast<std::size_t>(i)] = -5.0 + 10.0 * rng.uniform();
      upper[static_cast<std::size_t>(i)] = lower[static_cast<std::size_t>(i)] + 5.0 * rng.uniform();
    }
    const Interval both = b.expectation(lower, upper, -5.0, 10.0);
    EXPECT_EQ(both.lower, b.lower_expectation(lower, -5.0)) << "trial " << trial;
    EXPECT_EQ(both.upper, b.upper_expectation(upper, 10.0)) << "trial " << trial;
  }
}

TEST(Dist2Belief, MergedCellValuesBoundEveryChoiceOfMemberValues) {
  // What the [R] merge does guarantee (docs/ALGORITHMS.md §3 step 6): for the belief function over
  // cells, taking the min (lower) / max (upper) of a cell's member values bounds the
  // expectation with any one member's value standing for the cell.
  Rng rng(31);
  for (int trial = 0; trial < 600; ++trial) {
    const int k = 3 + static_cast<int>(rng.integer(14));  // 3..16
    const int k_max = 2 + static_cast<int>(rng.integer(static_cast<std::uint64_t>(std::min(k - 2, 15))));
    const Counts counts = random_counts(rng, k, 100);
    const double epsilon = random_epsilon(rng);
    const BeliefFunction merged =
        dist2belief(counts, options_with(epsilon, Dist2BeliefMethod::kNonNegative, k_max), rng.uniform());
    ASSERT_TRUE(merged.merged());
    std::vector<double> q(static_cast<std::size_t>(k));
    for (double& v : q) v = rng.uniform();
    // One random member per cell stands for it.
    std::vector<double> representative(static_cast<std::size_t>(k_max), -1.0);
    for (int i = 0; i < k; ++i) {
      const auto cell = static_cast<std::size_t>(merged.cell_of(static_cast<std::size_t>(i)));
      if (representative[cell] < 0.0 || rng.bernoulli(0.5)) representative[cell] = q[static_cast<std::size_t>(i)];
    }
    const Interval e = merged.expectation(q, 0.0, 1.0);
    const Interval pick = merged.mass().expectation(representative, 0.0, 1.0);
    EXPECT_LE(e.lower, pick.lower + 1e-12) << "trial " << trial;
    EXPECT_GE(e.upper, pick.upper - 1e-12) << "trial " << trial;
  }
}

TEST(Dist2Belief, MergingIsNotOuterWithRespectToTheUnmergedBeliefFunction) {
  // A limitation of the [R] merge (count of the merged cell = sum of its members' counts),
  // recorded here so that it is not mistaken for soundness: merging shrinks the ambiguity
  // about the merged members' total mass. Counts (1, 1, 0, 0), ε = 0.2, K_max = 3: cells
  // {0}, {1}, {2, 3} with p = (0.5, 0.5, 0): Bel = (0.4, 0.4, 0), Pl = (0.6, 0.6, 0.1),
  // d = (0.2, 0.2, 0.1), r = 0.2, and (k = 3, A invertible) x_{01} = r - d_2 = 0.1,
  // x_{02} = x_{12} = 0, x_{012} = Σd - 2r = 0.1. With q = (1, 1, 0, 0) the merged lower is
  // 0.4 + 0.4 + 0.1 = 0.9, but unmerged the two unseen outcomes each have Pl = 0.1 and
  // together can take more than 0.1, so the unmerged lower is smaller.
  const Counts counts{1, 1, 0, 0};
  const std::array<double, 4> q{1.0, 1.0, 0.0, 0.0};
  const BeliefFunction merged = dist2belief(counts, options_with(0.2, Dist2BeliefMethod::kNonNegative, 3), 1.0);
  const BeliefFunction full = dist2belief(counts, options_with(0.2, Dist2BeliefMethod::kNonNegative, 16), 1.0);
  EXPECT_NEAR(merged.lower_expectation(q, 0.0), 0.9, 1e-14);
  EXPECT_LT(full.lower_expectation(q, 0.0), 0.9 - 0.01);
}

// ---- validation ------------------------------------------------------------------------------

std::string message_of(auto&& call) {
  try {
    call();
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "no exception";
}

TEST(Dist2Belief, InvalidInputsNameTheField) {
  const Counts counts{1, 2};
  EXPECT_NE(message_of([&] { (void)dist2belief(Counts{}, options_with(0.2), 1.0); }).find("counts"), std::string::npos);
  EXPECT_NE(message_of([&] { (void)dist2belief(Counts{0, 0}, options_with(0.2), 1.0); }).find("counts"),
            std::string::npos);
  EXPECT_NE(message_of([&] { (void)dist2belief(Counts{UINT64_MAX, 1}, options_with(0.2), 1.0); }).find("counts"),
            std::string::npos);
  for (double bad : {0.0, -0.1, 1.5, std::nan("")}) {
    EXPECT_NE(message_of([&] { (void)dist2belief(counts, options_with(bad), 1.0); }).find("epsilon"),
              std::string::npos);
  }
  EXPECT_NO_THROW((void)dist2belief(counts, options_with(1.0), 1.0));
  for (int bad : {1, 17, 0}) {
    EXPECT_NE(message_of([&] {
                (void)dist2belief(counts, options_with(0.2, Dist2BeliefMethod::kNonNegative, bad), 1.0);
              }).find("k_max"),
              std::string::npos);
  }
  for (double bad : {-0.01, 1.01, std::nan("")}) {
    EXPECT_NE(message_of([&] { (void)dist2belief(counts, options_with(0.2), bad); }).find("confidence"),
              std::string::npos);
  }
  EXPECT_THROW((void)solve_ambiguous_masses(std::vector<double>{0.1}, std::vector<double>{0.1, 0.2},
                                            Dist2BeliefMethod::kNonNegative),
               InvalidArgument);
  EXPECT_THROW((void)solve_ambiguous_masses(std::vector<double>(17, 0.0), std::vector<double>(17, 0.1),
                                            Dist2BeliefMethod::kNonNegative),
               InvalidArgument);
  EXPECT_THROW((void)solve_ambiguous_masses(std::vector<double>{0.3, 0.0}, std::vector<double>{0.2, 0.5},
                                            Dist2BeliefMethod::kNonNegative),
               InvalidArgument);
}

// ---- the memo ----------------------------------------------------------------------------

TEST(Dist2BeliefMemo, ReturnsTheSameObjectForTheSameCountsAndRecomputesOnChange) {
  Dist2Belief memo(options_with(0.2), ConfidenceModel::Kind::kLogistic, 0.8);
  Counts counts{3, 1, 2};
  const BeliefFunction& first = memo(counts);
  EXPECT_EQ(memo.cache_size(), 1u);
  EXPECT_EQ(&memo(counts), &first);
  EXPECT_EQ(memo.cache_size(), 1u);
  EXPECT_DOUBLE_EQ(first.confidence(), 0.8);
  EXPECT_NEAR(first.mass().mass_of(first.mass().frame()), 0.2, 1e-15);

  ++counts[1];  // a new sample of outcome 1
  const BeliefFunction& second = memo(counts);
  EXPECT_NE(&second, &first);
  EXPECT_EQ(memo.cache_size(), 2u);
  const BeliefFunction direct = dist2belief(counts, options_with(0.2), 0.8);
  ASSERT_EQ(second.mass().size(), direct.mass().size());
  for (std::size_t f = 0; f < direct.mass().size(); ++f) {
    EXPECT_EQ(second.mass().focal_sets()[f], direct.mass().focal_sets()[f]);
    EXPECT_EQ(second.mass().masses()[f], direct.mass().masses()[f]);
  }
  // The old entry stays valid and is found again.
  --counts[1];
  EXPECT_EQ(&memo(counts), &first);
  // A count vector with a new outcome is another key.
  counts.push_back(0);
  EXPECT_NE(&memo(counts), &first);
  EXPECT_EQ(memo.cache_size(), 3u);
  memo.clear();
  EXPECT_EQ(memo.cache_size(), 0u);
}

TEST(Dist2BeliefMemo, ValidatesItsOptions) {
  EXPECT_THROW(Dist2Belief(options_with(0.0), ConfidenceModel::Kind::kLogistic), InvalidArgument);
  EXPECT_THROW(Dist2Belief(options_with(0.2, Dist2BeliefMethod::kNonNegative, 20), ConfidenceModel::Kind::kLogistic),
               InvalidArgument);
  EXPECT_THROW(Dist2Belief(options_with(0.2), ConfidenceModel::Kind::kLogistic, 1.2), InvalidArgument);
  EXPECT_THROW(Dist2Belief(options_with(0.2), ConfidenceModel::Kind::kLogistic, -0.2), InvalidArgument);
}

TEST(Dist2BeliefMemo, LogisticConfidenceDiscounts) {
  // docs/ALGORITHMS.md §4 logistic model: c = 1.5·σ(k_l(ε)·N) - 0.5, k_l(ε) = ε·ln(1/((2/3)(1-ε)) + 1/2).
  const double epsilon = 0.2;
  Dist2Belief memo(options_with(epsilon), ConfidenceModel::Kind::kLogistic);
  for (std::uint64_t n : {1u, 4u, 10u, 40u}) {
    const Counts counts{n, 2 * n};
    const double samples = 3.0 * static_cast<double>(n);
    const double k_l = epsilon * std::log(1.0 / ((2.0 / 3.0) * (1.0 - epsilon)) + 0.5);
    const double expected = 1.5 / (1.0 + std::exp(-k_l * samples)) - 0.5;
    EXPECT_NEAR(memo.confidence_for(counts), expected, 1e-12) << "N = " << samples;
    const BeliefFunction& b = memo(counts);
    EXPECT_NEAR(b.confidence(), expected, 1e-12);
    EXPECT_NEAR(b.mass().mass_of(b.mass().frame()), 1.0 - expected, 1e-12);
    EXPECT_NEAR(b.mass().total_mass(), 1.0, 1e-12);
  }
}

}  // namespace
}  // namespace aags
