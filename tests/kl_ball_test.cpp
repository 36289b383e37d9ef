// Tests of the KL-ball maximiser (include/aags/planners/kl_ball.hpp) against independent
// truth: closed forms, a one-dimensional bisection on the KL constraint (k = 2), a dense grid
// over the simplex and a boundary scan by direction (k = 3), and the small-radius expansion
// max ≈ mean + sqrt(2·ε·Var_p̂(v)).
#include "aags/planners/kl_ball.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include "aags/error.hpp"
#include "aags/rng.hpp"

namespace aags {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double dot(const std::vector<double>& p, const std::vector<double>& v) {
  double total = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) total += p[i] * v[i];
  return total;
}

double max_of(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }

double mean_of(const std::vector<double>& p, const std::vector<double>& v) { return dot(p, v); }

// A solution must be a distribution inside the ball whose value is the one reported.
void expect_feasible(const std::vector<double>& p_hat, const std::vector<double>& v, double radius,
                     const KlBallSolution& solution) {
  double total = 0.0;
  for (double pi : solution.p) {
    EXPECT_GE(pi, 0.0);
    total += pi;
  }
  EXPECT_NEAR(total, 1.0, 1e-12);
  EXPECT_LE(kl_divergence(p_hat, solution.p), radius * (1.0 + 1e-9) + 1e-14);
  EXPECT_NEAR(dot(solution.p, v), solution.value, 1e-10 * (1.0 + std::abs(solution.value)));
}

// k = 2, by an independent route: the feasible set {q : KL(p̂ ‖ (q, 1−q)) ≤ ε} is an interval
// around p̂_0 (KL is convex in q); find its ends by bisection and take the better end.
double two_outcome_truth(const std::vector<double>& p_hat, const std::vector<double>& v, double radius) {
  auto kl_at = [&](double q) { return kl_divergence(p_hat, std::vector<double>{q, 1.0 - q}); };
  auto end_towards = [&](double target) {
    if (kl_at(target) <= radius) return target;
    double inside = p_hat[0];
    double outside = target;
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (inside + outside);
      (kl_at(mid) <= radius ? inside : outside) = mid;
    }
    return inside;
  };
  const double q_high = end_towards(1.0);
  const double q_low = end_towards(0.0);
  return std::max(q_high * v[0] + (1 - q_high) * v[1], q_low * v[0] + (1 - q_low) * v[1]);
}

// k = 3, by an independent route. The ball is convex and contains p̂, so every direction u
// of the plane Σ p_i = 1 meets its boundary (or the simplex's) at p̂ + ρ(u)·u, ρ found by
// bisection; a linear objective is maximised on that boundary. Scan the directions on a fine
// angle grid, then refine the best one by golden-section search.
double three_outcome_truth(const std::vector<double>& p_hat, const std::vector<double>& v, double radius) {
  const double pi = std::acos(-1.0);
  auto point = [&](double angle, double rho) {
    // Orthonormal basis of {Σ x_i = 0}: (1,−1,0)/√2 and (1,1,−2)/√6.
    const double a = std::cos(angle) / std::sqrt(2.0);
    const double b = std::sin(angle) / std::sqrt(6.0);
    return std::vector<double>{p_hat[0] + rho * (a + b), p_hat[1] + rho * (-a + b), p_hat[2] - rho * 2.0 * b};
  };
  auto feasible = [&](const std::vector<double>& p) {
    for (double x : p) {
      if (x < 0.0) return false;
    }
    return kl_divergence(p_hat, p) <= radius;
  };
  auto boundary_value = [&](double angle) {
    double inside = 0.0;
    double outside = 2.0;  // beyond the simplex in every direction
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (inside + outside);
      (feasible(point(angle, mid)) ? inside : outside) = mid;
    }
    return dot(point(angle, inside), v);
  };
  const int directions = 3000;
  int best = 0;
  double best_value = -kInf;
  for (int i = 0; i < directions; ++i) {
    const double value = boundary_value(2.0 * pi * i / directions);
    if (value > best_value) {
      best_value = value;
      best = i;
    }
  }
  double lo = 2.0 * pi * (best - 1) / directions;
  double hi = 2.0 * pi * (best + 1) / directions;
  // The boundary may have a kink (where it meets an edge of the simplex), so keep the best
  // value seen rather than the value at the final bracket.
  for (int i = 0; i < 100; ++i) {
    const double m1 = lo + (hi - lo) * 0.382;
    const double m2 = lo + (hi - lo) * 0.618;
    const double v1 = boundary_value(m1);
    const double v2 = boundary_value(m2);
    best_value = std::max({best_value, v1, v2});
    if (v1 < v2) {
      lo = m1;
    } else {
      hi = m2;
    }
  }
  return best_value;
}

// The best point of a grid of spacing 1/300 over the simplex that lies in the ball: a
// feasible point, so the maximiser must never be below it.
double three_outcome_grid(const std::vector<double>& p_hat, const std::vector<double>& v, double radius) {
  const int n = 300;
  double best_value = dot(p_hat, v);
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; i + j <= n; ++j) {
      std::vector<double> p{double(i) / n, double(j) / n, double(n - i - j) / n};
      const double value = dot(p, v);
      if (value > best_value && kl_divergence(p_hat, p) <= radius) best_value = value;
    }
  }
  return best_value;
}

std::vector<double> random_distribution(Rng& rng, std::size_t k, bool allow_zeros) {
  std::vector<double> p(k);
  double total = 0.0;
  for (auto& pi : p) {
    pi = (allow_zeros && rng.bernoulli(0.3)) ? 0.0 : rng.exponential();
    total += pi;
  }
  if (total == 0.0) {
    p[rng.integer(k)] = 1.0;
    return p;
  }
  for (auto& pi : p) pi /= total;
  return p;
}

std::vector<double> random_values(Rng& rng, std::size_t k) {
  std::vector<double> v(k);
  for (auto& vi : v) vi = rng.bernoulli(0.15) ? 1.0 : -5.0 + 10.0 * rng.uniform();  // some ties at 1
  return v;
}

double random_radius(Rng& rng) { return std::exp(std::log(1e-3) + rng.uniform() * (std::log(3.0) - std::log(1e-3))); }

TEST(KlBall, HalfHalfClosedForm) {
  // p̂ = (½, ½), v = (1, 0): −½ log(4q(1−q)) = ε  ⇒  q = (1 + sqrt(1 − e^{−2ε}))/2.
  const std::vector<double> p_hat{0.5, 0.5};
  const std::vector<double> v{1.0, 0.0};
  for (double radius : {1e-10, 1e-4, 0.01, 0.1, 0.5, 2.0, 10.0}) {
    const double q = 0.5 * (1.0 + std::sqrt(-std::expm1(-2.0 * radius)));
    EXPECT_NEAR(kl_ball_max(p_hat, v, radius), q, 1e-12) << radius;
    EXPECT_NEAR(kl_ball_min(p_hat, v, radius), 1.0 - q, 1e-12) << radius;
  }
}

TEST(KlBall, TwoOutcomesAgainstBisection) {
  Rng rng(11);
  for (int instance = 0; instance < 300; ++instance) {
    const auto p_hat = random_distribution(rng, 2, true);
    const auto v = random_values(rng, 2);
    const double radius = random_radius(rng);
    const double truth = two_outcome_truth(p_hat, v, radius);
    const double scale = 1.0 + std::abs(v[0]) + std::abs(v[1]);
    EXPECT_NEAR(kl_ball_max(p_hat, v, radius), truth, 1e-9 * scale)
        << "p̂ = " << p_hat[0] << "," << p_hat[1] << " v = " << v[0] << "," << v[1] << " ε = " << radius;
    expect_feasible(p_hat, v, radius, kl_ball_argmax(p_hat, v, radius));
  }
}

TEST(KlBall, ThreeOutcomesAgainstGridAndBoundaryScan) {
  Rng rng(12);
  for (int instance = 0; instance < 25; ++instance) {
    const auto p_hat = random_distribution(rng, 3, true);
    const auto v = random_values(rng, 3);
    const double radius = random_radius(rng);
    const auto solution = kl_ball_argmax(p_hat, v, radius);
    expect_feasible(p_hat, v, radius, solution);
    const double scale = 1.0 + max_of(v) - *std::min_element(v.begin(), v.end());
    EXPECT_LE(three_outcome_grid(p_hat, v, radius), solution.value + 1e-12 * scale) << instance;
    EXPECT_NEAR(three_outcome_truth(p_hat, v, radius), solution.value, 1e-8 * scale)
        << instance;
  }
}

TEST(KlBall, LargerSupportsAreLocallyOptimal) {
  // k = 4..8: random feasible perturbations of the maximiser never improve it.
  Rng rng(14);
  for (int instance = 0; instance < 40; ++instance) {
    const std::size_t k = 4 + rng.integer(5);
    const auto p_hat = random_distribution(rng, k, true);
    const auto v = random_values(rng, k);
    const double radius = random_radius(rng);
    const auto solution = kl_ball_argmax(p_hat, v, radius);
    expect_feasible(p_hat, v, radius, solution);
    for (int trial = 0; trial < 2000; ++trial) {
      std::vector<double> p = solution.p;
      const auto from = rng.integer(k);
      const auto to = rng.integer(k);
      const double moved = std::min(p[from], 1e-3 * rng.uniform());
      p[from] -= moved;
      p[to] += moved;
      if (kl_divergence(p_hat, p) <= radius) {
        EXPECT_LE(dot(p, v), solution.value + 1e-12);
      }
    }
  }
}

TEST(KlBall, ConstraintIsActiveUnlessUnconstrained) {
  Rng rng(15);
  for (int instance = 0; instance < 300; ++instance) {
    const std::size_t k = 2 + rng.integer(5);
    const auto p_hat = random_distribution(rng, k, true);
    const auto v = random_values(rng, k);
    const double radius = random_radius(rng);
    const auto solution = kl_ball_argmax(p_hat, v, radius);
    if (solution.value < max_of(v) - 1e-9) {
      EXPECT_NEAR(kl_divergence(p_hat, solution.p), radius, 1e-9 * radius) << instance;
    }
  }
}

TEST(KlBall, SmallRadiusExpansion) {
  // KL(p̂‖p) ≈ χ²/2 near p̂, so max = mean + sqrt(2 ε Var_p̂(v)) + O(ε).
  const std::vector<double> p_hat{0.2, 0.5, 0.3};
  const std::vector<double> v{3.0, -1.0, 0.5};
  const double mean = mean_of(p_hat, v);
  double variance = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) variance += p_hat[i] * (v[i] - mean) * (v[i] - mean);
  for (double radius : {1e-12, 1e-9, 1e-6}) {
    const double expected = mean + std::sqrt(2.0 * radius * variance);
    EXPECT_NEAR(kl_ball_max(p_hat, v, radius), expected, 20.0 * radius) << radius;
    EXPECT_NEAR(kl_ball_min(p_hat, v, radius), mean - std::sqrt(2.0 * radius * variance), 20.0 * radius);
  }
}

TEST(KlBall, RadiusZeroGivesTheMean) {
  const std::vector<double> p_hat{0.25, 0.0, 0.75};
  const std::vector<double> v{4.0, 100.0, -2.0};
  EXPECT_DOUBLE_EQ(kl_ball_max(p_hat, v, 0.0), 0.25 * 4.0 - 0.75 * 2.0);
  EXPECT_DOUBLE_EQ(kl_ball_min(p_hat, v, 0.0), 0.25 * 4.0 - 0.75 * 2.0);
}

TEST(KlBall, HugeRadiusGivesTheLargestValue) {
  const std::vector<double> p_hat{0.25, 0.0, 0.75};
  const std::vector<double> v{4.0, 100.0, -2.0};
  EXPECT_DOUBLE_EQ(kl_ball_max(p_hat, v, kInf), 100.0);   // the unseen outcome takes all mass
  EXPECT_NEAR(kl_ball_max(p_hat, v, 50.0), 100.0, 1e-15 * 100 + 200 * std::exp(-50.0));
  EXPECT_DOUBLE_EQ(kl_ball_min(p_hat, v, kInf), -2.0);    // minimising: all mass on the worst outcome
  const std::vector<double> seen_only{0.25, 0.75};
  const std::vector<double> w{4.0, -2.0};
  EXPECT_DOUBLE_EQ(kl_ball_max(seen_only, w, kInf), 4.0);
  EXPECT_NEAR(kl_ball_max(seen_only, w, 1e3), 4.0, 1e-12);
  EXPECT_NEAR(kl_ball_min(seen_only, w, 1e3), -2.0, 1e-12);
}

TEST(KlBall, MassMovesToTheBestUnseenOutcome) {
  // p̂ = (1, 0, 0), v = (0, 1, 3): p = (s, 0, 1−s) with KL = −log s = ε ⇒ value 3(1 − e^{−ε}).
  const std::vector<double> p_hat{1.0, 0.0, 0.0};
  const std::vector<double> v{0.0, 1.0, 3.0};
  for (double radius : {0.01, 0.3, 2.0}) {
    const auto solution = kl_ball_argmax(p_hat, v, radius);
    EXPECT_NEAR(solution.value, 3.0 * (1.0 - std::exp(-radius)), 1e-13);
    EXPECT_NEAR(solution.p[0], std::exp(-radius), 1e-13);
    EXPECT_EQ(solution.p[1], 0.0);
  }
  // p̂ = (½, ½, 0), v = (0, 2, 3): mass moves to the unseen outcome exactly when the radius
  // exceeds f(ν = 3) = ½ log 3 + ½ log 1 + log(½/3 + ½/1); values checked by the k = 3 scan.
  const std::vector<double> half{0.5, 0.5, 0.0};
  const std::vector<double> u{0.0, 2.0, 3.0};
  const double f_at_three = 0.5 * std::log(3.0) + std::log(0.5 / 3.0 + 0.5);
  for (double radius : {0.5 * f_at_three, 0.9 * f_at_three, 1.1 * f_at_three, 4.0 * f_at_three}) {
    const auto solution = kl_ball_argmax(half, u, radius);
    expect_feasible(half, u, radius, solution);
    EXPECT_NEAR(solution.value, three_outcome_truth(half, u, radius), 1e-8) << radius;
    if (radius > f_at_three) {
      EXPECT_GT(solution.p[2], 0.0);
    } else {
      EXPECT_EQ(solution.p[2], 0.0);
    }
  }
}

TEST(KlBall, EqualValuesAndTies) {
  const std::vector<double> p_hat{0.3, 0.7};
  const std::vector<double> same{2.5, 2.5};
  EXPECT_DOUBLE_EQ(kl_ball_max(p_hat, same, 0.7), 2.5);
  EXPECT_DOUBLE_EQ(kl_ball_min(p_hat, same, 0.7), 2.5);
  // Equal seen values and a better unseen one: s = e^{−ε} stays on the seen outcomes.
  const std::vector<double> with_unseen{0.3, 0.7, 0.0};
  const std::vector<double> v{2.5, 2.5, 4.0};
  EXPECT_NEAR(kl_ball_max(with_unseen, v, 0.7), 2.5 * std::exp(-0.7) + 4.0 * (1 - std::exp(-0.7)), 1e-13);
  // An unseen outcome tied with the best seen one cannot raise the maximum above it.
  const std::vector<double> tied{0.4, 0.6, 0.0};
  const std::vector<double> tv{1.0, 0.0, 1.0};
  EXPECT_LE(kl_ball_max(tied, tv, 5.0), 1.0);
  EXPECT_NEAR(kl_ball_max(tied, tv, 5.0), two_outcome_truth({0.4, 0.6}, {1.0, 0.0}, 5.0), 1e-12);
  // Ties at the top of the support: mass concentrates on them in proportion to p̂.
  const std::vector<double> top_tie{0.2, 0.3, 0.5};
  const std::vector<double> tt{1.0, 1.0, 0.0};
  const auto solution = kl_ball_argmax(top_tie, tt, 0.2);
  EXPECT_NEAR(solution.p[0] / solution.p[1], 0.2 / 0.3, 1e-12);
  EXPECT_NEAR(solution.value, two_outcome_truth({0.5, 0.5}, {1.0, 0.0}, 0.2), 1e-10);
}

TEST(KlBall, MinIsTheNegatedMaxAndOrdered) {
  Rng rng(16);
  for (int instance = 0; instance < 200; ++instance) {
    const std::size_t k = 1 + rng.integer(6);
    const auto p_hat = random_distribution(rng, k, true);
    auto v = random_values(rng, k);
    const double radius = random_radius(rng);
    std::vector<double> minus(v);
    for (double& x : minus) x = -x;
    const double low = kl_ball_min(p_hat, v, radius);
    const double high = kl_ball_max(p_hat, v, radius);
    EXPECT_DOUBLE_EQ(low, -kl_ball_max(p_hat, minus, radius));
    EXPECT_LE(low, mean_of(p_hat, v) + 1e-12);
    EXPECT_GE(high, mean_of(p_hat, v) - 1e-12);
    EXPECT_LE(high, kl_ball_max(p_hat, v, 2.0 * radius) + 1e-12);  // monotone in the radius
    expect_feasible(p_hat, v, radius, kl_ball_argmin(p_hat, v, radius));
  }
}

TEST(KlBall, LargeValueScalesAreHandled) {
  // Sailing-like values (V_min = −8000, V_max = 22000) and many outcomes with one sample each.
  std::vector<double> p_hat(20, 1.0 / 20);
  std::vector<double> v(20);
  Rng rng(17);
  for (auto& vi : v) vi = -8000.0 + 18000.0 * rng.uniform();
  p_hat.push_back(0.0);
  v.push_back(22000.0);
  const double radius = std::log(500.0) / 20.0;
  const auto solution = kl_ball_argmax(p_hat, v, radius);
  expect_feasible(p_hat, v, radius, solution);
  EXPECT_NEAR(kl_divergence(p_hat, solution.p), radius, 1e-9 * radius);
  EXPECT_GT(solution.p.back(), 0.0);
}

TEST(KlBall, NearTiesFarBelowDoublePrecisionKeepTheirMass) {
  // fuzz/kl_ball_fuzz's finding: the best value is a subnormal, 1.4e-314, only ~5e-188 · range
  // above 0, where 99.7% of p̂ lies. The solver used to return its t -> 0 limit, q = 0 on
  // that 99.7% (KL = ∞ > radius); such offsets now count as ties.
  const std::vector<double> p_hat{1.1335426608780422e-05, 0.0033892925560253459, 0.71676169532640366,
                                  0.27856810891077888, 0.0012695677801834071};
  const std::vector<double> v{-2.4980436796592892e-127, 1.3730560997166631e-314, 0.0, 0.0, 0.0};
  double total = 0.0;
  for (double pi : p_hat) total += pi;
  std::vector<double> p = p_hat;
  for (double& pi : p) pi /= total;
  // (At these radii the exact q of the lowest outcome, p̂ = 1.1e-5, is below e^-8000 and
  // rounds to 0, so KL over all entries is ∞ in double; the near-tied 99.7% must keep mass.)
  for (const double radius : {0.096090623226219155, 2.0}) {
    const auto solution = kl_ball_argmax(p, v, radius);
    double tied = 0.0;
    for (std::size_t i = 2; i < 5; ++i) tied += solution.p[i];
    EXPECT_GT(tied, 0.5) << radius;
    EXPECT_NEAR(solution.p[0] + solution.p[1] + tied, 1.0, 1e-12);
    EXPECT_NEAR(solution.value, 0.0, 1e-126) << radius;
  }
}

TEST(KlBall, UnseenOutcomesFarOutsideATinySupportRange) {
  // fuzz/kl_ball_fuzz's finding: support range 7.4e-200, an unseen outcome worth 1.6e29 and
  // one at −4e232 (offset ∞ in units of the range; 0 · ∞ made d̄ NaN, case Z was missed and
  // KL came out 0.118 > radius). Case Z by hand: the support keeps e^{−r} of its mass (f at
  // t_Z underflows to 0), the best unseen outcome gets the rest.
  const std::vector<double> p_hat{0.014369, 0.0, 0.0, 0.985631};
  const std::vector<double> v{-7.3774315856767638e-200, 1.5842357600794396e+29, -4.037148745198702e+232,
                              6.2746337021838311e-322};
  const double radius = 0.1;
  const auto solution = kl_ball_argmax(p_hat, v, radius);
  expect_feasible(p_hat, v, radius, solution);
  EXPECT_NEAR(solution.p[1], 1.0 - std::exp(-radius), 1e-12);
  EXPECT_EQ(solution.p[2], 0.0);
  EXPECT_NEAR(solution.value, (1.0 - std::exp(-radius)) * 1.5842357600794396e+29, 1e-12 * 1.6e29);
  // The minimiser's best unseen outcome, −4e232, is ∞ range units away (t_Z = ∞: f(t_Z) was
  // NaN): the t -> ∞ limit, q = e^{−r} p̂ + (1 − e^{−r}) e_Z.
  const auto lowest = kl_ball_argmin(p_hat, v, radius);
  expect_feasible(p_hat, v, radius, lowest);
  EXPECT_NEAR(lowest.p[2], 1.0 - std::exp(-radius), 1e-12);
  EXPECT_NEAR(lowest.p[3], std::exp(-radius) * p_hat[3], 1e-12);
  EXPECT_NEAR(lowest.value, (1.0 - std::exp(-radius)) * -4.037148745198702e+232, 1e-12 * 4.1e232);
}

TEST(KlBall, UnseenOutcomeASubnormalAmountAboveTheSupport) {
  // fuzz/kl_ball_fuzz's finding: the best unseen outcome, 2.0062e-319, lies a subnormal gap
  // above the support's best value 0 (t_Z = 4.4e-313 range units). The weights p̂_i/(t_Z + d_i)
  // overflowed on the tie (p̂ = 0.99994, weight ∞) and the value was ∞ · 0 = NaN. Truth from
  // the KKT conditions of case Z (kl_ball.hpp): ν* = v_Z, the constraint is active (KL = ε),
  // q_i ∝ p̂_i/(v_Z − v_i) on the support, the rest of the mass on the unseen outcome; here
  // f(v_Z) = p̂_0 log((v_Z − v_0)/v_Z) + log(p̂_3 + O(1e-312)) in closed form.
  const std::vector<double> p_hat{6.1031431187061336e-05, 0.0, 0.0, 0.9999389685688129, 0.0};
  const std::vector<double> v{-4.5626771216287343e-07, 2.0062e-319, 0.0, 0.0, 0.0};
  const double radius = 0.10001756914136939;
  const auto solution = kl_ball_argmax(p_hat, v, radius);
  ASSERT_TRUE(std::isfinite(solution.value));
  const double f_unseen = p_hat[0] * (std::log(-v[0]) - std::log(v[1])) + std::log(p_hat[3]);
  ASSERT_LT(f_unseen, radius);  // so case Z holds
  const double support_mass = std::exp(f_unseen - radius);
  EXPECT_NEAR(solution.p[1], 1.0 - support_mass, 1e-12);
  EXPECT_NEAR(solution.p[3], support_mass, 1e-12);
  // Stationarity q_i (v_Z − v_i)/p̂_i equal on the support (q_0 ≈ 2.5e-317 is subnormal, so
  // only ~23 bits: relative 1e-6).
  EXPECT_NEAR(solution.p[0] * (v[1] - v[0]) / p_hat[0], solution.p[3] * (v[1] - v[3]) / p_hat[3], 1e-6);
  EXPECT_NEAR(kl_divergence(p_hat, solution.p), radius, 1e-10);
  EXPECT_NEAR(solution.value, (1.0 - support_mass) * v[1], 1e-323);
  // Another reproducer: support values −1.1e42, −1.4e-309 and 3.2e-319 (the last two tie to
  // double precision next to v_Z − v_i), v_Z = 3.8e-270: t_Z = 3.3e-312. The outlier's
  // q_0 = s p̂_0 (v_Z − v̄)/(v_Z − v_0)/M ≈ 8e-317 is subnormal, so its share of the value is
  // computed through logarithms.
  const std::vector<double> r_hat{2.5567600736346902e-05, 0.014343424013090612, 0.0, 0.0, 0.985631008386173};
  const std::vector<double> u{-1.1433504730317595e+42, -1.390695450738493e-309, 3.785766995747458e-270,
                              -4.320769382259119e+43, 3.23796e-319};
  const auto far = kl_ball_argmax(r_hat, u, radius);
  ASSERT_TRUE(std::isfinite(far.value));
  const double log_share = std::log(u[2]) - std::log(u[2] - u[0]);  // log (v_Z − v̄)/(v_Z − v_0)
  const double tied = r_hat[1] + r_hat[4];
  const double f_far = r_hat[0] * -log_share + std::log(tied);
  ASSERT_LT(f_far, radius);
  const double keep = std::exp(f_far - radius);
  const double outlier_value = -std::exp(std::log(keep) + std::log(r_hat[0]) + log_share - std::log(tied) + std::log(-u[0]));
  EXPECT_NEAR(far.p[2], 1.0 - keep, 1e-12);
  EXPECT_NEAR(far.p[1] + far.p[4], keep, 1e-12);
  EXPECT_NEAR(far.value, (1.0 - keep) * u[2] + outlier_value, 1e-9 * std::abs(far.value));
  EXPECT_NEAR(kl_divergence(r_hat, far.p), radius, 1e-10);
  // The minimisers of the other two reproducers (support's best −1.59e-309, unseen 0 above
  // it, an outlier 2.32 below): finite, inside the ball, the constraint active.
  const std::vector<double> w{2.3235294117647056, 1.59181514317019e-309, 2.482549403549886e-309,
                              3.6852807001854056e-308, 0.0};
  for (const std::vector<double>& q_hat : {std::vector<double>{1.931881846106292e-05, 0.010837857156656298,
                                                               0.9891428240248826, 0.0, 0.0},
                                           std::vector<double>{8.244702778464837e-05, 0.9538296644405969,
                                                               0.04608788853161844, 0.0, 0.0}}) {
    const auto lowest = kl_ball_argmin(q_hat, w, radius);
    ASSERT_TRUE(std::isfinite(lowest.value));
    EXPECT_NEAR(kl_divergence(q_hat, lowest.p), radius, 1e-10);
    EXPECT_GT(lowest.p[4], 0.0);  // case Z: mass moves to the unseen 0
    EXPECT_GE(lowest.value, 0.0);
    EXPECT_LE(lowest.value, w[1]);  // below the support's smallest value
  }
}

TEST(KlBall, MinimiserOfAHugeRadiusOverASubnormalRangeStaysInsideTheBall) {
  // Found by fuzz/kl_ball_fuzz (fuzz/corpus/kl_ball_fuzz/regression-subnormal-weights): the
  // support's values are 0 and the least subnormal, an unseen outcome lies 1e-23 below, the
  // radius is 43.3. The minimiser moves all but e^{-43.3} ≈ 1.6e-19 of the mass to the unseen
  // outcome (t ≈ 2e300 in the solver's units); its support weights p̂_i/(t + d_i) ≈ 1e-301
  // times that scale were subnormal, kept 12 bits, and gave KL(p̂ ‖ q) = radius + 4e-6.
  const std::vector<double> p_hat{0.0, 0.3369480743397994, 0.33597533672676366, 0.32609355780068655,
                                  0.00098303113275037698};
  const std::vector<double> v{-1.0341606919438468e-23, 4.9406564584124654e-324, 0.0, 0.0, 0.0};
  const double radius = 43.304207832195672;
  for (const KlBallSolution& s : {kl_ball_argmin(p_hat, v, radius), kl_ball_argmax(p_hat, v, radius)}) {
    EXPECT_LE(kl_divergence(p_hat, s.p), radius * (1.0 + 1e-12));
    double total = 0.0;
    for (double q : s.p) total += q;
    EXPECT_NEAR(total, 1.0, 1e-15);
  }
  // The minimiser's support keeps p̂ in proportion, scaled by e^{-radius} (f ≈ 0 that far out).
  const KlBallSolution low = kl_ball_argmin(p_hat, v, radius);
  for (std::size_t i = 1; i < p_hat.size(); ++i) EXPECT_NEAR(low.p[i] / p_hat[i], std::exp(-radius), 1e-12 * std::exp(-radius));
}

TEST(KlBall, TrustedInputGivesTheCheckedResult) {
  // KlBallInput::kTrusted only skips the checks (GBOP's backups): on valid input every value
  // is the checked call's to the last bit, across the solver's cases (Newton, mass moving to
  // an unseen outcome, equal values, radius 0 and ∞).
  Rng rng(58);
  for (int instance = 0; instance < 400; ++instance) {
    const std::size_t k = 1 + rng.integer(12);
    const auto p_hat = random_distribution(rng, k, rng.bernoulli(0.5));
    auto v = random_values(rng, k);
    if (rng.bernoulli(0.2)) std::fill(v.begin(), v.end(), v[0]);
    const double radius = instance % 10 == 0 ? 0.0 : instance % 10 == 1 ? kInf : random_radius(rng);
    EXPECT_EQ(kl_ball_max(p_hat, v, radius, KlBallInput::kTrusted), kl_ball_max(p_hat, v, radius)) << instance;
    EXPECT_EQ(kl_ball_min(p_hat, v, radius, KlBallInput::kTrusted), kl_ball_min(p_hat, v, radius)) << instance;
  }
#ifndef NDEBUG
  // Builds with assertions (the sanitizer pass) still check trusted input, as the header says.
  EXPECT_THROW(kl_ball_max(std::vector<double>{0.5, 0.6}, std::vector<double>{1.0, 0.0}, 0.1, KlBallInput::kTrusted),
               InvalidArgument);
  EXPECT_THROW(kl_ball_min(std::vector<double>{0.5, 0.5}, std::vector<double>{1.0, 0.0}, -1.0, KlBallInput::kTrusted),
               InvalidArgument);
#endif
}

TEST(KlBall, RejectsBadInput) {
  const std::vector<double> p_hat{0.5, 0.5};
  const std::vector<double> v{1.0, 0.0};
  EXPECT_THROW(kl_ball_max(p_hat, v, -0.1), InvalidArgument);
  EXPECT_THROW(kl_ball_max(p_hat, v, std::nan("")), InvalidArgument);
  EXPECT_THROW(kl_ball_max(std::vector<double>{0.5, 0.6}, v, 0.1), InvalidArgument);
  EXPECT_THROW(kl_ball_max(std::vector<double>{1.5, -0.5}, v, 0.1), InvalidArgument);
  EXPECT_THROW(kl_ball_max(p_hat, std::vector<double>{1.0}, 0.1), InvalidArgument);
  EXPECT_THROW(kl_ball_max(std::vector<double>{}, std::vector<double>{}, 0.1), InvalidArgument);
  EXPECT_THROW(kl_ball_max(p_hat, std::vector<double>{1.0, kInf}, 0.1), InvalidArgument);
  // Found by fuzz/kl_ball_fuzz (fuzz/corpus/kl_ball_fuzz/raw_values_near_double_max): each
  // value is finite but max - min overflows, which used to return NaN.
  EXPECT_THROW(kl_ball_max(p_hat, std::vector<double>{-1e308, 1e308}, 0.1), InvalidArgument);
  EXPECT_DOUBLE_EQ(kl_ball_max(p_hat, std::vector<double>{0.0, 1e308}, 0.0), 0.5e308);
}

// ---- KlBallMoments: the series for edges of many outcomes -------------------------------

// The direct solver's problem for counts c_i, values v_i and one unseen outcome.
struct DirectProblem {
  std::vector<double> p_hat, values;
};
DirectProblem direct_problem(const std::vector<double>& counts, const std::vector<double>& values, double unseen) {
  double total = 0.0;
  for (double c : counts) total += c;
  DirectProblem d;
  for (std::size_t i = 0; i < counts.size(); ++i) d.p_hat.push_back(counts[i] / total);
  d.values = values;
  d.p_hat.push_back(0.0);
  d.values.push_back(unseen);
  return d;
}

// Random sets like GBOP's edges (values in [V_min, V_max] = [-10, 30] around a centre with a
// spread from 1e-6 to 10, counts 1..5, k up to 2000), built in pieces: a rebuild from half,
// additions of the rest, then a quarter of the outcomes moved (removed and added again).
// Where the series applies, both optima agree with kl_ball_min / kl_ball_max to 1e-13 of
// the values' scale; the series must apply in most instances.
TEST(KlBallMoments, AgreesWithTheDirectSolverAfterAdditionsAndRemovals) {
  Rng rng(515);
  int applied = 0, instances = 0;
  for (int instance = 0; instance < 400; ++instance) {
    const std::size_t k = 1 + rng.integer(2000);
    const double v_min = -10.0, v_max = 30.0;
    const double centre = v_min + 40.0 * rng.uniform();
    const double spread = std::pow(10.0, -6.0 + 7.0 * rng.uniform());
    std::vector<double> counts(k), values(k);
    for (std::size_t i = 0; i < k; ++i) {
      counts[i] = static_cast<double>(1 + rng.integer(5));
      values[i] = std::clamp(centre + spread * (2.0 * rng.uniform() - 1.0), v_min, v_max);
    }
    KlBallMoments lower, upper;
    const std::size_t half = k / 2;
    lower.rebuild(std::span(counts).first(half), std::span(values).first(half));
    upper.rebuild(std::span(counts).first(half), std::span(values).first(half));
    for (std::size_t i = half; i < k; ++i) {
      lower.add(counts[i], values[i]);
      upper.add(counts[i], values[i]);
    }
    for (std::size_t move = 0; move < k / 4; ++move) {
      const std::size_t i = rng.integer(k);
      lower.remove(counts[i], values[i]);
      upper.remove(counts[i], values[i]);
      values[i] = std::clamp(values[i] + 0.1 * spread * (2.0 * rng.uniform() - 1.0), v_min, v_max);
      counts[i] += 1.0;
      lower.add(counts[i], values[i]);
      upper.add(counts[i], values[i]);
    }
    ASSERT_FALSE(lower.stale());
    const double radius = std::pow(10.0, -7.0 + 6.5 * rng.uniform());
    const DirectProblem low = direct_problem(counts, values, v_min), high = direct_problem(counts, values, v_max);
    const double scale = 30.0;  // max |v|
    const std::optional<double> min = lower.min(v_min, radius), max = upper.max(v_max, radius);
    instances += 2;
    if (min) {
      ++applied;
      EXPECT_NEAR(*min, kl_ball_min(low.p_hat, low.values, radius), 1e-13 * scale) << instance << " k " << k;
    }
    if (max) {
      ++applied;
      EXPECT_NEAR(*max, kl_ball_max(high.p_hat, high.values, radius), 1e-13 * scale) << instance << " k " << k;
    }
  }
  EXPECT_GT(applied, instances * 3 / 4) << applied << " of " << instances;
}

// An independent truth: two outcomes without a better unseen one (bisection on the KL
// constraint, two_outcome_truth above), at radii where ν* lies far beyond the values.
TEST(KlBallMoments, TwoOutcomesAgainstBisection) {
  for (double p0 : {0.1, 0.5, 0.8}) {
    for (double radius : {1e-6, 1e-5, 1e-4}) {
      const std::vector<double> counts{1000.0 * p0, 1000.0 * (1.0 - p0)}, v{2.0, -1.0};
      KlBallMoments m;
      m.rebuild(counts, v);
      const std::optional<double> max = m.max(-5.0, radius);  // the unseen outcome is the worst
      ASSERT_TRUE(max.has_value()) << p0 << " " << radius;
      EXPECT_NEAR(*max, two_outcome_truth({p0, 1.0 - p0}, v, radius), 1e-12) << p0 << " " << radius;
      const std::optional<double> min = m.min(5.0, radius);  // for the minimum, the unseen is no help
      ASSERT_TRUE(min.has_value());
      EXPECT_NEAR(*min, -two_outcome_truth({p0, 1.0 - p0}, {-2.0, 1.0}, radius), 1e-12) << p0 << " " << radius;
    }
  }
}

// Closed forms: radius 0 is the mean; equal values with a better unseen outcome are
// e^{-r}·v + (1 − e^{-r})·unseen (case Z with f ≡ 0); with no better unseen one, v itself.
TEST(KlBallMoments, ClosedFormsAndWhereItDeclines) {
  const std::vector<double> counts{1.0, 3.0}, v{4.0, -2.0};
  KlBallMoments m;
  m.rebuild(counts, v);
  EXPECT_DOUBLE_EQ(*m.max(10.0, 0.0), 0.25 * 4.0 - 0.75 * 2.0);
  EXPECT_DOUBLE_EQ(*m.min(-10.0, 0.0), 0.25 * 4.0 - 0.75 * 2.0);
  const std::vector<double> same_counts{2.0, 5.0}, same{2.5, 2.5};
  KlBallMoments equal;
  equal.rebuild(same_counts, same);
  EXPECT_DOUBLE_EQ(*equal.max(4.0, 0.7), 2.5 * std::exp(-0.7) + 4.0 * (1.0 - std::exp(-0.7)));
  EXPECT_DOUBLE_EQ(*equal.min(1.0, 0.7), 2.5 * std::exp(-0.7) + 1.0 * (1.0 - std::exp(-0.7)));
  EXPECT_DOUBLE_EQ(*equal.max(2.0, 0.7), 2.5);
  // Declined, so the caller solves directly: an infinite radius, an empty set, a root of f
  // within a few spreads of the values (a large radius), a stale set.
  EXPECT_FALSE(m.max(10.0, kInf).has_value());
  EXPECT_FALSE(KlBallMoments{}.max(10.0, 0.1).has_value());
  EXPECT_FALSE(m.max(-10.0, 1.0).has_value());
  KlBallMoments stale;
  stale.rebuild(counts, v);
  stale.add(1.0, 100.0);  // 32 scales from the centre
  EXPECT_TRUE(stale.stale());
  EXPECT_FALSE(stale.max(200.0, 1e-6).has_value());
  stale.rebuild(std::vector<double>{1.0, 3.0, 1.0}, std::vector<double>{4.0, -2.0, 100.0});
  EXPECT_FALSE(stale.stale());
}

// The sums are compensated: after 5 000 terms were added and all but three removed again,
// the moments are those of the three (the same optimum as a set built from them alone).
TEST(KlBallMoments, RemovedTermsLeaveNoTrace) {
  Rng rng(77);
  KlBallMoments kept, built;
  const std::vector<double> counts{2.0, 1.0, 4.0}, v{0.3, 0.9, 0.5};
  kept.rebuild(counts, v);
  built.rebuild(counts, v);
  std::vector<std::pair<double, double>> extra;
  for (int i = 0; i < 5000; ++i) extra.emplace_back(static_cast<double>(1 + rng.integer(9)), 0.2 + 0.9 * rng.uniform());
  for (const auto& [c, x] : extra) kept.add(c, x);
  for (const auto& [c, x] : extra) kept.remove(c, x);
  for (double radius : {1e-6, 1e-5, 1e-4}) {
    ASSERT_TRUE(kept.max(2.0, radius).has_value());
    EXPECT_NEAR(*kept.max(2.0, radius), *built.max(2.0, radius), 1e-15) << radius;
    EXPECT_NEAR(*kept.min(-1.0, radius), *built.min(-1.0, radius), 1e-15) << radius;
  }
}

}  // namespace
}  // namespace aags
