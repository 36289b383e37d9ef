#pragma once
// The α-Hurwicz criterion (paper Eq. 3; docs/ALGORITHMS.md §5):
//   H(s, a) = (1 - α) · Q⁻(s, a) + α · Q⁺(s, a),   α ∈ [0, 1],
// α = 0 is robust (the lower bound decides), α = 1 optimistic (the upper bound decides).
// [R] Alg. 2's last line swaps α and 1 - α; Eq. 3 and the text win.

#include <algorithm>
#include <cstddef>
#include <span>

#include "aags/mass_function.hpp"

namespace aags {

// The two rounded products can leave [lower, upper] by an ulp (lower = upper = c giving
// c ± ulp) or overflow near ±DBL_MAX: the result is clamped into [lower, upper].
constexpr double hurwicz(double lower, double upper, double alpha) noexcept {
  const double h = (1.0 - alpha) * lower + alpha * upper;
  return lower <= upper ? std::clamp(h, lower, upper) : h;
}
constexpr double hurwicz(Interval bounds, double alpha) noexcept { return hurwicz(bounds.lower, bounds.upper, alpha); }

// Index of the action with the greatest H (the first one on ties); bounds must not be empty.
std::size_t hurwicz_argmax(std::span<const Interval> bounds, double alpha) noexcept;

}  // namespace aags
