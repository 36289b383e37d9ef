#pragma once
// Exact maximisation of a linear function over a Kullback–Leibler ball of distributions
// (Filippi, Cappé & Garivier 2010, "Optimism in reinforcement learning and Kullback-Leibler
// divergence", Appendix A, the inner problem of KL-UCRL). GBOP (docs/ALGORITHMS.md §7) uses it for the
// optimistic and pessimistic Bellman backups of every (node, action).
//
// Problem. Given an empirical distribution p̂ over k outcomes, their values v and a radius ε:
//
//     max  Σ_i p_i v_i   over p in the simplex,  subject to  KL(p̂ ‖ p) = Σ_i p̂_i log(p̂_i / p_i) ≤ ε.
//
// Solution (KKT conditions of the Lagrangian Σ p_i v_i − λ(KL − ε) − ν(Σ p_i − 1)):
//   Let S = {i : p̂_i > 0} (the support), Z = {i : p̂_i = 0}, v̄ = max_{i∈S} v_i, and
//
//     f(ν) = Σ_{i∈S} p̂_i log(ν − v_i) + log Σ_{i∈S} p̂_i / (ν − v_i),     ν > v̄,
//
//   which is KL(p̂ ‖ p(ν)) for p_i(ν) ∝ p̂_i / (ν − v_i) on S. f is decreasing and convex,
//   f(ν) → 0 as ν → ∞ and f(ν) → ∞ as ν ↓ v̄ (unless all values on S are equal, f ≡ 0).
//   * Case Z (mass moves to an unseen outcome): if v_Z = max_{i∈Z} v_i > v̄ and f(v_Z) < ε,
//     then ν* = v_Z, the support receives p_i = exp(f(ν*) − ε) · p̂_i/(ν* − v_i) / Σ_j p̂_j/(ν* − v_j),
//     and the rest 1 − exp(f(ν*) − ε) goes to the best outcome of Z (the first one if several
//     tie; the value does not depend on how ties split it).
//   * Otherwise ν* solves f(ν) = ε on (v̄, ∞) and p_i = p̂_i/(ν* − v_i) / Σ_j p̂_j/(ν* − v_j)
//     on S, 0 on Z.
//   The KL constraint is active (KL(p̂‖p*) = ε) in both cases unless the optimum is the
//   unconstrained one (all values on S equal and no better unseen outcome).
//
// The root of f(ν) = ε is found by Newton's method on t = (ν − v̄)/range, safeguarded by a
// bisection bracket; f is evaluated in a cancellation-free form (see kl_ball.cpp) so that
// small radii are accurate, and within a subnormal distance of ν = v̄ (case Z with v_Z just
// above v̄) in an overflow-free one. Edge cases: ε = 0 gives the mean under p̂; ε = +∞ gives the
// largest value among all outcomes (seen or not); equal values give that value.
//
// Inputs: p̂ non-negative and summing to 1 (within 1e-9), values finite with a finite range
// max − min, same length ≥ 1, radius ≥ 0 (may be +∞); otherwise InvalidArgument.

#include <array>
#include <optional>
#include <span>
#include <vector>

namespace aags {

// Whether the inputs are checked (InvalidArgument if not as required above). kTrusted skips
// the checks, a pass over p̂ and the values per call, for a caller whose input is valid by
// construction (GBOP's backups: p̂ = n_i/N from counts, values inside [V_min, V_max]); builds
// with assertions (NDEBUG undefined, e.g. the sanitizer build) still check.
enum class KlBallInput { kChecked, kTrusted };

// max { Σ p_i v_i : p ∈ simplex, KL(p̂ ‖ p) ≤ radius }. Allocation-free.
double kl_ball_max(std::span<const double> p_hat, std::span<const double> values, double radius,
                   KlBallInput input = KlBallInput::kChecked);

// min { Σ p_i v_i : p ∈ simplex, KL(p̂ ‖ p) ≤ radius } = −kl_ball_max(p̂, −v, radius).
double kl_ball_min(std::span<const double> p_hat, std::span<const double> values, double radius,
                   KlBallInput input = KlBallInput::kChecked);

struct KlBallSolution {
  double value = 0.0;      // Σ p_i v_i at the optimum
  std::vector<double> p;   // the maximising (or minimising) distribution
};

// The maximiser (and the minimiser) itself, for tests and diagnostics.
KlBallSolution kl_ball_argmax(std::span<const double> p_hat, std::span<const double> values, double radius);
KlBallSolution kl_ball_argmin(std::span<const double> p_hat, std::span<const double> values, double radius);

// The same optimum for an outcome set that changes a little at a time, in O(1) per change
// instead of O(k) per solve: GBOP's bounds of an edge with thousands of outcomes, whose
// problem changes by one outcome (and the radius) between two solves (docs/BENCHMARKS.md
// "Cost per sample").
//
// The set is kept as count-weighted moment sums of its values about a centre m, in units of
// a scale s: M_j = Σ_i c_i z_i^j, z_i = (v_i − m)/s, j = 0 … kOrder (M_0 = C = Σ c_i), each
// in double-double (a compensated sum: removing a term added before leaves ~1e-32 of it).
// With w = ν − v̄ (v̄ the mean) and the central moments κ_j of the y_i = (v̄ − v_i)/s (from
// the M_j by a binomial shift; κ_1 = 0), the function f of the header is, for A = w/s above
// the spread of the y_i, the convergent series
//     f = Σ_{j≥2} (−1)^{j+1} κ_j /(j A^j) + log1p(u),   u = Σ_{j≥2} (−1)^j κ_j / A^j,
// (log1p(y/A) and 1/(1 + y/A) expanded; the log A of both terms of f and the first-order
// terms cancel analytically, as in kl_ball.cpp's form), and the tilted mean of the header is
// v̄ + s·A·u/(1 + u). |κ_j| ≤ B^j for B the bound on the spread |y_i|, so with
// ρ = B/A ≤ kMaxRatio the truncated tail is below ρ^33/(1 − ρ)·34 ≈ 6e-19 (in f, u and the
// slope's sum), and a result agrees with kl_ball_max's to its rounding (~1e-14 of the values'
// magnitude, tested). Where that does not hold — ν* within 4 spreads of the values (a large
// radius or few samples), an infinite radius, an empty set — max()/min() return nullopt and
// the caller solves directly (kl_ball_max over its outcomes).
//
// One unseen outcome (p̂ = 0) of value `unseen` takes part, as in GBOP's backups; the
// case-Z test of the header is exact: it is only taken where ν = unseen lies beyond the
// bound of the spread (then unseen > v̄ surely).
class KlBallMoments {
 public:
  static constexpr int kOrder = 32;          // moments M_0 … M_32
  static constexpr double kMaxRatio = 0.25;  // the largest ρ at which the series is used: 0.25^33 ≈ 1.4e-20

  // Restarts from (count, value) pairs (counts > 0): centre = their count-weighted mean,
  // scale = the largest |v − centre| (1 if all values are equal).
  void rebuild(std::span<const double> counts, std::span<const double> values);
  // Adds (count > 0) or removes (a term added before, with the same count and value) one
  // outcome's term. A value beyond twice the scale from the centre makes the moments stale():
  // rebuild before the next solve.
  void add(double count, double value) { accumulate(count, value); }
  void remove(double count, double value) { accumulate(-count, value); }
  bool stale() const noexcept { return spread_ > kMaxSpread; }
  double total() const noexcept { return sums_[0].high + sums_[0].low; }  // C = Σ c_i

  // max / min { Σ p_i v_i : KL(p̂ ‖ p) ≤ radius } over the set (p̂_i = c_i / C) and one unseen
  // outcome of value `unseen`; nullopt where the series does not give it (above).
  std::optional<double> max(double unseen, double radius) const { return solve(unseen, radius, 1.0); }
  std::optional<double> min(double unseen, double radius) const { return solve(unseen, radius, -1.0); }

 private:
  static constexpr double kMaxSpread = 2.0;  // |z| bound past which the terms lose their scale
  struct Compensated {                       // high + low, low the rounding errors of high's sums
    double high = 0.0;
    double low = 0.0;
  };
  void accumulate(double count, double value);
  std::optional<double> solve(double unseen, double radius, double sign) const;

  double centre_ = 0.0;
  double scale_ = 1.0;
  double spread_ = 0.0;  // ≥ max |z_i| over the terms added since the last rebuild
  std::array<Compensated, kOrder + 1> sums_{};
};

// KL(p̂ ‖ p) = Σ_{p̂_i > 0} p̂_i log(p̂_i / p_i) (+∞ if some p_i = 0 where p̂_i > 0).
double kl_divergence(std::span<const double> p_hat, std::span<const double> p);

}  // namespace aags
