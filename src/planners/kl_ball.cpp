// KL-ball maximisation (Filippi, Cappé & Garivier 2010, Appendix A); the equations are in
// include/aags/planners/kl_ball.hpp.
//
// Numerics. With d_i = (v̄ − v_i)/range ∈ [0, 1] and t = (ν − v̄)/range > 0 the function of
// the header becomes f(t) = Σ p̂_i log(t + d_i) + log Σ p̂_i/(t + d_i). Written like that, both
// terms are ≈ log t and cancel: for a small radius (large t) the difference would be lost.
// With d̄ = Σ p̂_i d_i and a = t + d̄ the same function is
//     f(t) = Σ p̂_i log1p((d_i − d̄)/a) + log1p(Σ p̂_i (d̄ − d_i)/(t + d_i)),
// whose first-order parts vanish analytically, so f keeps its relative accuracy down to
// radii of 1e-15. Its derivative f'(t) = A − B/A with A = Σ p̂_i w_i, B = Σ p̂_i w_i²,
// w_i = 1/(t + d_i), is evaluated as −Σ p̂_i (w_i − A)² / A (no cancellation either).
#include "aags/planners/kl_ball.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <limits>

#include "aags/error.hpp"

namespace aags {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void validate(std::span<const double> p_hat, std::span<const double> values, double radius) {
  if (p_hat.empty()) throw_invalid("kl_ball p_hat size", 0, "expected at least one outcome");
  if (p_hat.size() != values.size()) {
    throw_invalid("kl_ball values size", values.size(), "expected as many values as p_hat entries");
  }
  double total = 0.0;
  for (std::size_t i = 0; i < p_hat.size(); ++i) {
    if (!(p_hat[i] >= 0.0) || !std::isfinite(p_hat[i])) throw_invalid("kl_ball p_hat entry", p_hat[i], "expected >= 0");
    if (!std::isfinite(values[i])) throw_invalid("kl_ball value", values[i], "expected a finite number");
    total += p_hat[i];
  }
  if (std::abs(total - 1.0) > 1e-9) throw_invalid("kl_ball p_hat sum", total, "expected 1 (within 1e-9)");
  // The solver works in units of max − min; a range beyond the double range (values near
  // ±1.8e308) would turn every normalised offset into NaN.
  const auto [lowest, highest] = std::minmax_element(values.begin(), values.end());
  if (!std::isfinite(*highest - *lowest)) {
    throw_invalid("kl_ball values range", *highest - *lowest, "expected max - min to be a finite double");
  }
  if (!(radius >= 0.0)) throw_invalid("kl_ball radius", radius, "expected >= 0 (may be infinite)");
}

// The support-side quantities of the header, in the normalised coordinates of the file
// comment. `sign` = +1 maximises, −1 minimises (values are negated on the fly).
struct Problem {
  std::span<const double> p_hat;
  std::span<const double> values;
  double sign = 1.0;
  double top = 0.0;    // v̄ = max over the support of sign·v
  double range = 0.0;  // v̄ − min over the support of sign·v
  double mean_offset = 0.0;  // d̄

  double v(std::size_t i) const { return sign * values[i]; }
  // Offsets below kTie count as ties with the best value. Without this, offsets far below
  // double precision (reachable with subnormal values, found by fuzz/kl_ball_fuzz) put the
  // root of f below the solver's 1e-300 floor, and its t -> 0 limit then dropped the
  // near-tied mass (KL = ∞). Treating them as ties moves the value by at most kTie · range.
  static constexpr double kTie = 1e-100;
  double d(std::size_t i) const {
    if (offsets != nullptr) return offsets[i];
    return offset(i);
  }
  double offset(std::size_t i) const {
    const double offset = (top - v(i)) / range;
    return offset < kTie ? 0.0 : offset;
  }
  // Every d_i, computed once per solve (solve_ball: for up to kCachedOffsets outcomes) instead
  // of at every evaluation of f and f' (a division each): the same values, so the same result
  // bit for bit; nullptr computes them on the fly.
  static constexpr std::size_t kCachedOffsets = 64;
  const double* offsets = nullptr;

  // f(t) in the cancellation-free form (f_and_weight below).
  double f(double t) const { return f_and_weight(t).f; }

  // f'(t) = −Σ p̂_i (w_i − A)² / A, given A = Σ p̂_i w_i (one pass; A comes with f, below).
  double f_derivative(double t, double a) const {
    double spread = 0.0;
    for (std::size_t i = 0; i < p_hat.size(); ++i) {
      if (p_hat[i] == 0.0) continue;
      const double deviation = 1.0 / (t + d(i)) - a;
      spread += p_hat[i] * deviation * deviation;
    }
    return -spread / a;
  }

  // f(t) in the cancellation-free form of the file comment, and A = Σ p̂_i w_i, in one pass:
  // Newton needs both at every iterate (A for the slope).
  struct ValueAndWeight {
    double f = 0.0;
    double a = 0.0;
  };
  ValueAndWeight f_and_weight(double t) const {
    const double a = t + mean_offset;
    double first = 0.0;
    double second = 0.0;
    double weight = 0.0;
    for (std::size_t i = 0; i < p_hat.size(); ++i) {
      if (p_hat[i] == 0.0) continue;
      const double di = d(i);
      const double x = (di - mean_offset) / a;  // log((t + d_i)/a), via log1p where that is accurate
      first += p_hat[i] * (std::abs(x) < 0.5 ? std::log1p(x) : std::log((t + di) / a));
      second += p_hat[i] * (mean_offset - di) / (t + di);
      weight += p_hat[i] / (t + di);
    }
    return {first + std::log1p(second), weight};
  }

  // Near ν = v̄ (t below DBL_MIN: subnormal, or 0 after underflow) the weights p̂_i/(t + d_i)
  // overflow (p̂_i/t > DBL_MAX on a tie, then ∞ · 0 = NaN in the value: found by
  // fuzz/kl_ball_fuzz, an unseen outcome a subnormal amount above v̄) and t has lost its
  // digits. There the tilt of the header, p_i ∝ p̂_i/(ν − v_i) (Filippi, Cappé & Garivier 2010,
  // App. A), is written in value units with its weights multiplied by g = ν − v̄:
  //     p_i ∝ p̂_i g/(g + δ_i),    f = Σ p̂_i log((g + δ_i)/g) + log Σ p̂_i g/(g + δ_i),
  // δ_i = v̄ − v_i (the log g of the two terms of f cancel exactly since Σ p̂_i = 1). These
  // weights are at most p̂_i, g is exact for ν = v_Z (a difference of two doubles), and at
  // g = 0 they are the t -> 0 limit, p̂ restricted to the ties.
  struct Tilt {
    double t = 0.0;    // (ν − v̄)/range
    double gap = 0.0;  // g = ν − v̄, used when t is below DBL_MIN
  };
  static bool near_top(double t) { return t < std::numeric_limits<double>::min(); }
  double drop(std::size_t i) const { return d(i) == 0.0 ? 0.0 : top - v(i); }  // δ_i, 0 on the ties

  double weight(std::size_t i, const Tilt& tilt) const {
    if (!near_top(tilt.t)) return p_hat[i] / (tilt.t + d(i));
    const double delta = drop(i);
    return delta == 0.0 ? p_hat[i] : p_hat[i] * (tilt.gap / (tilt.gap + delta));
  }

  // f near ν = v̄ in the form above; log((g + δ_i)/g) = log δ_i − log g once δ_i/g overflows.
  double f_near_top(double gap) const {
    double first = 0.0;
    double mass = 0.0;
    for (std::size_t i = 0; i < p_hat.size(); ++i) {
      if (p_hat[i] == 0.0) continue;
      const double delta = drop(i);
      const double ratio = delta / gap;
      if (delta > 0.0) first += p_hat[i] * (std::isfinite(ratio) ? std::log1p(ratio) : std::log(delta) - std::log(gap));
      mass += weight(i, Tilt{0.0, gap});
    }
    return first + std::log(mass);
  }

  double f(const Tilt& tilt) const { return near_top(tilt.t) ? f_near_top(tilt.gap) : f(tilt.t); }

  // Σ q_i v_i for q_i ∝ p̂_i/(t + d_i) on the support; writes s·q into p_out when given.
  double tilted_value(const Tilt& tilt, double scale, double* p_out) const {
    double total = 0.0;
    double weighted_offset = 0.0;
    for (std::size_t i = 0; i < p_hat.size(); ++i) {
      if (p_hat[i] == 0.0) continue;
      const double w = weight(i, tilt);
      total += w;
      weighted_offset += w * d(i);
    }
    if (p_out != nullptr) {
      // The distribution itself, q_i = scale · w_i / Σ w. For t > 1 a weight is taken as
      // p̂_i/(1 + d_i/t), t·w_i (the same distribution): with an unseen outcome far above a
      // support of subnormal range t reaches 1e300 and more, where p̂_i/(t + d_i) falls among
      // the subnormals and keeps too few digits for KL(p̂ ‖ q); and scale·(w/Σw), since
      // scale = e^{f − ε} can be 1e-19 and scale·w would underflow first (found by
      // fuzz/kl_ball_fuzz: the minimiser's KL 1e-7 above the radius). The value above keeps
      // its own form: its error is at most `range`, an absolutely negligible amount there.
      const bool scaled = !near_top(tilt.t) && tilt.t > 1.0;
      const auto q_weight = [&](std::size_t i) { return scaled ? p_hat[i] / (1.0 + d(i) / tilt.t) : weight(i, tilt); };
      double q_total = 0.0;
      for (std::size_t i = 0; i < p_hat.size(); ++i) {
        if (p_hat[i] != 0.0) q_total += q_weight(i);
      }
      for (std::size_t i = 0; i < p_hat.size(); ++i) {
        if (p_hat[i] != 0.0) p_out[i] = scale * (q_weight(i) / q_total);
      }
    }
    return top - range * weighted_offset / total;
  }

  // Root of f(t) = radius on (0, ∞) by Newton's method inside a bisection bracket; returns
  // 0 when the root lies below 1e-300 (the limit p ∝ p̂ on the argmax is then exact to
  // double precision).
  double solve(double radius) const {
    double lo = 1.0;
    double hi = 1.0;
    ValueAndWeight at_lo = f_and_weight(lo);
    if (at_lo.f > radius) {
      for (;;) {  // hi = 4, 16, ... until f(hi) <= radius; lo = the last hi before it (hi / 4, exactly)
        hi *= 4.0;
        const ValueAndWeight at_hi = f_and_weight(hi);
        if (at_hi.f <= radius) break;
        lo = hi;
        at_lo = at_hi;
      }
    } else {
      do {
        lo /= 1e4;
        if (lo < 1e-300) return 0.0;
        at_lo = f_and_weight(lo);
      } while (at_lo.f <= radius);
      hi = lo * 1e4;
    }
    // Invariant: f(lo) > radius >= f(hi). f is convex and decreasing, so Newton steps from
    // lo stay left of the root; the bracket guards against rounding.
    double t = lo;
    double f_t = at_lo.f;
    double weight_t = at_lo.a;
    for (int iteration = 0; iteration < 200; ++iteration) {
      const double slope = f_derivative(t, weight_t);
      double next = slope < 0.0 ? t - (f_t - radius) / slope : lo;
      if (!(next > lo && next < hi)) next = (hi / lo > 4.0) ? std::sqrt(lo * hi) : 0.5 * (lo + hi);
      const ValueAndWeight at_next = f_and_weight(next);
      if (at_next.f > radius) {
        lo = next;
      } else {
        hi = next;
      }
      const bool converged = std::abs(at_next.f - radius) <= 1e-13 * radius || (hi - lo) <= 1e-15 * hi;
      t = next;
      f_t = at_next.f;
      weight_t = at_next.a;
      if (converged) break;
    }
    return t;
  }
};

double solve_ball(std::span<const double> p_hat, std::span<const double> values, double radius, double sign,
                  double* p_out, KlBallInput input = KlBallInput::kChecked) {
#ifdef NDEBUG
  if (input == KlBallInput::kChecked) validate(p_hat, values, radius);
#else
  (void)input;
  validate(p_hat, values, radius);
#endif
  Problem problem{p_hat, values, sign};
  const std::size_t k = p_hat.size();
  if (p_out != nullptr) {
    for (std::size_t i = 0; i < k; ++i) p_out[i] = 0.0;
  }

  double top = -kInf;
  double bottom = kInf;
  double mean = 0.0;
  std::size_t best_unseen = k;  // index of the best outcome of Z, k if Z is empty
  for (std::size_t i = 0; i < k; ++i) {
    const double vi = problem.v(i);
    if (p_hat[i] > 0.0) {
      top = std::max(top, vi);
      bottom = std::min(bottom, vi);
      mean += p_hat[i] * vi;
    } else if (best_unseen == k || vi > problem.v(best_unseen)) {
      best_unseen = i;
    }
  }
  problem.top = top;
  problem.range = top - bottom;
  std::array<double, Problem::kCachedOffsets> offsets;  // d_i (Problem::offsets), once range > 0

  if (radius == 0.0) {  // KL(p̂‖p) = 0 only for p = p̂
    if (p_out != nullptr) {
      for (std::size_t i = 0; i < k; ++i) p_out[i] = p_hat[i];
    }
    return sign * mean;
  }

  const bool unseen_is_better = best_unseen < k && problem.v(best_unseen) > top;
  const double unseen_value = unseen_is_better ? problem.v(best_unseen) : 0.0;

  if (problem.range == 0.0) {  // all support values equal: f ≡ 0
    if (!unseen_is_better) {
      if (p_out != nullptr) {
        for (std::size_t i = 0; i < k; ++i) p_out[i] = p_hat[i];
      }
      return sign * top;
    }
    const double support_mass = std::exp(-radius);  // KL = −log(support mass) = radius
    if (p_out != nullptr) {
      for (std::size_t i = 0; i < k; ++i) p_out[i] = support_mass * p_hat[i];
      p_out[best_unseen] = 1.0 - support_mass;
    }
    return sign * (support_mass * top + (1.0 - support_mass) * unseen_value);
  }

  if (k <= Problem::kCachedOffsets) {
    for (std::size_t i = 0; i < k; ++i) offsets[i] = problem.offset(i);
    problem.offsets = offsets.data();
  }
  // Only the support: an unseen outcome far below it has d_i = ∞ (its offset overflows in
  // units of a tiny range), and 0 · ∞ would make d̄ NaN (found by fuzz/kl_ball_fuzz).
  for (std::size_t i = 0; i < k; ++i) {
    if (p_hat[i] > 0.0) problem.mean_offset += p_hat[i] * problem.d(i);
  }

  if (unseen_is_better) {
    const double t_unseen = (unseen_value - top) / problem.range;
    if (std::isinf(t_unseen)) {
      // The unseen outcome is beyond the double range in units of the support's range: the
      // t -> ∞ limit, where f = 0 and the tilted support distribution is p̂ itself.
      const double support_mass = std::exp(-radius);
      if (p_out != nullptr) {
        for (std::size_t i = 0; i < k; ++i) p_out[i] = support_mass * p_hat[i];
        p_out[best_unseen] = 1.0 - support_mass;
      }
      return sign * (support_mass * mean + (1.0 - support_mass) * unseen_value);
    }
    const Problem::Tilt at_unseen{t_unseen, unseen_value - top};
    const double f_unseen = problem.f(at_unseen);
    if (f_unseen < radius) {  // case Z: ν* = v_Z, the rest of the mass moves to the unseen outcome
      const double support_mass = std::exp(f_unseen - radius);
      const double support_value = problem.tilted_value(at_unseen, support_mass, p_out);
      if (p_out != nullptr) p_out[best_unseen] = 1.0 - support_mass;
      return sign * (support_mass * support_value + (1.0 - support_mass) * unseen_value);
    }
  }

  const double t = radius == kInf ? 0.0 : problem.solve(radius);  // t >= 1e-300 or the limit 0
  return sign * problem.tilted_value(Problem::Tilt{t, 0.0}, 1.0, p_out);
}

}  // namespace

double kl_ball_max(std::span<const double> p_hat, std::span<const double> values, double radius, KlBallInput input) {
  return solve_ball(p_hat, values, radius, 1.0, nullptr, input);
}

double kl_ball_min(std::span<const double> p_hat, std::span<const double> values, double radius, KlBallInput input) {
  return solve_ball(p_hat, values, radius, -1.0, nullptr, input);
}

KlBallSolution kl_ball_argmax(std::span<const double> p_hat, std::span<const double> values, double radius) {
  KlBallSolution solution;
  solution.p.resize(p_hat.size());
  solution.value = solve_ball(p_hat, values, radius, 1.0, solution.p.data());
  return solution;
}

KlBallSolution kl_ball_argmin(std::span<const double> p_hat, std::span<const double> values, double radius) {
  KlBallSolution solution;
  solution.p.resize(p_hat.size());
  solution.value = solve_ball(p_hat, values, radius, -1.0, solution.p.data());
  return solution;
}

// ---- KlBallMoments (the series of the header) ---------------------------------------------

namespace {

// Binomial coefficients C(j, i), j ≤ KlBallMoments::kOrder, for the shift to central moments.
constexpr auto kBinomial = [] {
  std::array<std::array<double, KlBallMoments::kOrder + 1>, KlBallMoments::kOrder + 1> c{};
  for (int j = 0; j <= KlBallMoments::kOrder; ++j) {
    c[j][0] = 1.0;
    for (int i = 1; i <= j; ++i) c[j][i] = c[j - 1][i - 1] + (i < j ? c[j - 1][i] : 0.0);
  }
  return c;
}();

// The series at A (in units of the scale) given k_j = (−1)^j κ_j, j = 2 … kOrder:
//   u = Σ k_j A^-j, f = −Σ k_j A^-j / j + log1p(u), T = A·u/(1 + u) (the tilted mean above the
//   mean, in units of the scale) and df/dA = (u(2 + u) − Σ (j+1) k_j A^-j) / (A (1 + u)).
struct Series {
  double f = 0.0;
  double slope = 0.0;
  double tilt = 0.0;
};
Series evaluate_series(const std::array<double, KlBallMoments::kOrder + 1>& k, double a) {
  const double inverse = 1.0 / a;
  double power = inverse;  // A^-(j-1)
  double u = 0.0, logs = 0.0, weighted = 0.0, tilt = 0.0;
  for (int j = 2; j <= KlBallMoments::kOrder; ++j) {
    tilt += k[j] * power;  // A^-(j-1)
    power *= inverse;      // A^-j
    const double term = k[j] * power;
    u += term;
    logs += term / j;
    weighted += (j + 1) * term;
  }
  return {std::log1p(u) - logs, inverse * (u * (2.0 + u) - weighted) / (1.0 + u), tilt / (1.0 + u)};
}

}  // namespace

void KlBallMoments::rebuild(std::span<const double> counts, std::span<const double> values) {
  assert(counts.size() == values.size());
  double total = 0.0, weighted = 0.0;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    total += counts[i];
    weighted += counts[i] * values[i];
  }
  centre_ = total > 0.0 ? weighted / total : 0.0;
  double spread = 0.0;
  for (double v : values) spread = std::max(spread, std::abs(v - centre_));
  scale_ = spread > 0.0 ? spread : std::max(std::abs(centre_), 1.0);
  spread_ = 0.0;
  sums_ = {};
  for (std::size_t i = 0; i < counts.size(); ++i) accumulate(counts[i], values[i]);
}

void KlBallMoments::accumulate(double count, double value) {
  const double z = (value - centre_) / scale_;
  spread_ = std::max(spread_, std::abs(z));
  double term = count;
  for (Compensated& sum : sums_) {  // high + term by TwoSum: the rounding error goes to low
    const double high = sum.high + term;
    const double back = high - sum.high;
    sum.low += (sum.high - (high - back)) + (term - back);
    sum.high = high;
    term *= z;
  }
}

std::optional<double> KlBallMoments::solve(double unseen, double radius, double sign) const {
  const double total = this->total();
  if (!(total > 0.0) || !(radius >= 0.0) || radius == kInf || stale()) return std::nullopt;
  // Raw moments of z, then the central ones c_j (binomial shift by the mean z̄) and
  // k_j = (−1)^j κ_j = sign^j c_j of the header's y = sign·(z̄ − z).
  std::array<double, kOrder + 1> raw{};
  for (int j = 0; j <= kOrder; ++j) raw[j] = (sums_[j].high + sums_[j].low) / total;
  const double z_mean = raw[1];
  std::array<double, kOrder + 1> k{};
  double sign_power = 1.0;
  for (int j = 2; j <= kOrder; ++j) {
    double central = 0.0;
    double shift = 1.0;  // (−z̄)^(j−i), i from j down
    for (int i = j; i >= 0; --i) {
      central += kBinomial[j][i] * raw[i] * shift;
      shift *= -z_mean;
    }
    sign_power = j == 2 ? 1.0 : sign_power * sign;
    k[j] = sign_power * central;
    if (!std::isfinite(k[j])) return std::nullopt;
  }
  const double mean = sign * (centre_ + scale_ * z_mean);  // x̄, x = sign·v
  if (radius == 0.0) return sign * mean;
  const double bound = spread_ + std::abs(z_mean);  // ≥ max |y_i|
  const double a_min = bound / kMaxRatio;            // the series holds for A ≥ a_min

  double lo = a_min;
  const double a_unseen = (sign * unseen - mean) / scale_;
  if (a_unseen > 0.0 && a_unseen >= a_min) {  // then unseen > every value: case Z is decided here
    const Series at_unseen = evaluate_series(k, a_unseen);
    if (at_unseen.f < radius) {
      const double support_mass = std::exp(at_unseen.f - radius);
      return sign * (support_mass * (mean + scale_ * at_unseen.tilt) + (1.0 - support_mass) * sign * unseen);
    }
    lo = a_unseen;  // f(unseen) ≥ radius: the root lies beyond
  } else if (bound == 0.0) {
    return sign * mean;  // all values equal, the unseen one no better: f ≡ 0
  }
  // Root of f(A) = radius on [lo, ∞) by Newton's method from the left inside a bracket, as
  // kl_ball.cpp's solve(); f is convex and decreasing.
  Series at_lo = evaluate_series(k, lo);
  if (!(at_lo.f > radius)) return std::nullopt;  // the root lies where the series is not used
  double hi = 2.0 * lo;
  for (int grow = 0;; ++grow) {
    const Series at_hi = evaluate_series(k, hi);
    if (at_hi.f <= radius) break;
    if (grow == 2000) return std::nullopt;
    lo = hi;
    at_lo = at_hi;
    hi *= 4.0;
  }
  double a = lo;
  Series at = at_lo;
  for (int iteration = 0; iteration < 200; ++iteration) {
    double next = at.slope < 0.0 ? a - (at.f - radius) / at.slope : lo;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const Series at_next = evaluate_series(k, next);
    if (at_next.f > radius) {
      lo = next;
    } else {
      hi = next;
    }
    const bool converged = std::abs(at_next.f - radius) <= 1e-13 * radius || (hi - lo) <= 1e-15 * hi;
    a = next;
    at = at_next;
    if (converged) break;
  }
  if (!std::isfinite(at.tilt)) return std::nullopt;
  return sign * (mean + scale_ * at.tilt);
}

double kl_divergence(std::span<const double> p_hat, std::span<const double> p) {
  assert(p_hat.size() == p.size());
  double total = 0.0;
  for (std::size_t i = 0; i < p_hat.size(); ++i) {
    if (p_hat[i] == 0.0) continue;
    if (p[i] <= 0.0) return kInf;
    // p̂_i/p_i overflows for a p_i that is subnormal next to a normal p̂_i (the weights far
    // from a ν* just above v̄); the logarithm of each is finite.
    const double ratio = p_hat[i] / p[i];
    total += p_hat[i] * (std::isfinite(ratio) ? std::log(ratio) : std::log(p_hat[i]) - std::log(p[i]));
  }
  return total;
}

}  // namespace aags
