// libFuzzer harness: the KL-ball maximiser and minimiser (aags/planners/kl_ball.hpp,
// Filippi, Cappé & Garivier 2010, App. A), the backup of GBOP (docs/ALGORITHMS.md §7).
//
// Input layout (ByteReader, little-endian; fuzz/make_seeds.py writes the seeds):
//   u8  flags   bit 1 p̂ entries are raw doubles (else weights u16, normalised)
//               bit 2 the radius is a raw double (else from a u16, see below)
//               bit 3 values are raw doubles (else i16 mantissas times a shared scale)
//               bit 5 no outcomes at all;  bit 6 one value fewer than p̂ entries
//   u8 k (1 + byte mod 64), u16 or u64 radius code, u8 value exponent,
//   k p̂ entries (u16 or u64), k values (u16 or u64).
// Radius code r: 0 -> 0, 65535 -> +inf, else 10^(20 r / 65535 - 14) (1e-14 .. 1e6).
// Value scale 10^(byte mod 201 - 100): magnitudes from 1e-100 to 1e100 within one vector.
// Checks: valid input never throws, invalid input (no outcomes, sizes differ, p̂ < 0 or not
// finite or not summing to 1 within 1e-9, a value not finite, max − min not finite,
// radius < 0 or NaN) throws
// aags::InvalidArgument and nothing else. On valid input, for the maximiser q*:
//   q* >= 0, Σ q* = 1 (1e-9), KL(p̂ ‖ q*) <= radius (1e-9 absolute + relative; entries
//   that underflow to 0 or a subnormal at a large radius are excused, see check_solution),
//   value = Σ q*_i v_i, E_p̂[v] <= value <= max_i v_i, value >= the value of the feasible
//   q = e^{-r} p̂ + (1 - e^{-r}) e_best (KL(p̂ ‖ q) <= r since q >= e^{-r} p̂), the value is
//   non-decreasing in the radius, kl_ball_max agrees with kl_ball_argmax; and the mirror
//   images for the minimiser; KlBallMoments over the same problem, where its series applies,
//   gives the same optima. No NaN or inf anywhere. Tolerances scale with max |v|
//   (floor 1e-300 for subnormal values).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <limits>
#include <optional>
#include <vector>

#include "aags/error.hpp"
#include "aags/planners/kl_ball.hpp"
#include "fuzz_input.hpp"

namespace {

using aags::fuzz::require;
constexpr const char* kHarness = "kl_ball_fuzz";

struct Case {
  std::vector<double> p_hat;
  std::vector<double> values;
  double radius = 0.0;
};

Case read_case(aags::fuzz::ByteReader& in) {
  Case c;
  const std::uint8_t flags = in.u8();
  const int k = (flags & 32) ? 0 : 1 + in.u8() % 64;
  if (flags & 4) {
    c.radius = in.raw_double();
  } else {
    const std::uint16_t code = in.u16();
    c.radius = code == 0 ? 0.0
               : code == 65535 ? std::numeric_limits<double>::infinity()
                               : std::pow(10.0, 20.0 * code / 65535.0 - 14.0);
  }
  const double scale = std::pow(10.0, static_cast<int>(in.u8() % 201) - 100);
  if (flags & 2) {
    for (int i = 0; i < k; ++i) c.p_hat.push_back(in.raw_double());
  } else {
    std::vector<double> weights;
    double total = 0.0;
    for (int i = 0; i < k; ++i) {
      weights.push_back(in.u16());
      total += weights.back();
    }
    if (total == 0.0 && k > 0) {  // no weight at all: everything on the first outcome
      weights[0] = 1.0;
      total = 1.0;
    }
    for (double w : weights) c.p_hat.push_back(w / total);
  }
  const int value_count = (flags & 64) ? std::max(0, k - 1) : k;
  for (int i = 0; i < value_count; ++i) {
    c.values.push_back((flags & 8) ? in.raw_double() : static_cast<std::int16_t>(in.u16()) / 32767.0 * scale);
  }
  return c;
}

bool is_valid(const Case& c) {
  if (c.p_hat.empty() || c.values.size() != c.p_hat.size()) return false;
  double total = 0.0;
  for (std::size_t i = 0; i < c.p_hat.size(); ++i) {
    if (!(c.p_hat[i] >= 0.0) || !std::isfinite(c.p_hat[i]) || !std::isfinite(c.values[i])) return false;
    total += c.p_hat[i];
  }
  const auto [lowest, highest] = std::minmax_element(c.values.begin(), c.values.end());
  return std::abs(total - 1.0) <= 1e-9 && c.radius >= 0.0 && std::isfinite(*highest - *lowest);
}

// 1e-9 relative to max |v|, with an absolute floor of 1e-300: below it doubles are
// subnormal and carry too few digits for a relative bound.
double value_tolerance(double magnitude) { return 1e-9 * magnitude + 1e-300; }

// Checks the maximiser of sign·v (sign = +1: kl_ball_argmax, -1: kl_ball_argmin).
void check_solution(const Case& c, const aags::KlBallSolution& solution, double sign) {
  const std::size_t k = c.p_hat.size();
  double magnitude = 0.0;
  double best = -std::numeric_limits<double>::infinity();
  double mean = 0.0;
  for (std::size_t i = 0; i < k; ++i) {
    magnitude = std::max(magnitude, std::abs(c.values[i]));
    best = std::max(best, sign * c.values[i]);
    mean += c.p_hat[i] * sign * c.values[i];
  }
  const double tol = value_tolerance(magnitude);
  const double value = sign * solution.value;

  require(std::isfinite(solution.value), kHarness, "finite value", solution.value, 0.0);
  require(solution.p.size() == k, kHarness, "one probability per outcome", static_cast<double>(solution.p.size()),
          static_cast<double>(k));
  double total = 0.0;
  double expectation = 0.0;
  for (std::size_t i = 0; i < k; ++i) {
    require(std::isfinite(solution.p[i]) && solution.p[i] >= 0.0, kHarness, "q_i finite and >= 0", solution.p[i], 0.0);
    total += solution.p[i];
    expectation += solution.p[i] * sign * c.values[i];
  }
  require(std::abs(total - 1.0) <= 1e-9, kHarness, "q sums to 1", total, 1.0);
  require(std::abs(expectation - value) <= tol, kHarness, "value = sum q_i v_i", value, expectation);
  require(value >= mean - tol, kHarness, "value >= mean under p_hat", value, mean);
  require(value <= best + tol, kHarness, "value <= max value", value, best);

  // KL over the entries q keeps. An entry with p̂_i > 0 may come back as 0, or subnormal, only
  // when the radius is large (the solver's t -> 0 limit, or ν* within a subnormal gap of v̄,
  // kl_ball.cpp: the optimal q_i is then below DBL_MIN, where a double carries too few digits
  // for its term p̂_i log(p̂_i/q_i) to be checked: 1e-323 has one); "large" is taken as
  // radius >= 100 · (p̂ mass of such entries), which a small-radius answer with a spurious
  // zero fails.
  double kl = 0.0;
  double zeroed_mass = 0.0;
  for (std::size_t i = 0; i < k; ++i) {
    if (c.p_hat[i] == 0.0) continue;
    if (solution.p[i] < std::numeric_limits<double>::min()) {
      zeroed_mass += c.p_hat[i];
    } else {
      kl += c.p_hat[i] * std::log(c.p_hat[i] / solution.p[i]);
    }
  }
  require(c.radius >= 100.0 * zeroed_mass, kHarness, "q_i = 0 on the support only for a large radius",
          zeroed_mass, c.radius);
  const double kl_tol = 1e-9 * (1.0 + (std::isfinite(c.radius) ? c.radius : 0.0));
  require(kl <= c.radius + kl_tol, kHarness, "KL(p_hat || q) <= radius", kl, c.radius);

  // A feasible point: KL(p̂ ‖ e^{-r} p̂ + (1 - e^{-r}) e_best) <= r.
  const double keep = std::exp(-c.radius);
  const double feasible = keep * mean + (1.0 - keep) * best;
  require(value >= feasible - tol, kHarness, "value >= a feasible mixture's value", value, feasible);
}

// KlBallMoments (the series GBOP uses for edges of many outcomes) over the support as
// counts (p̂_i > 0) and the best unseen outcome (the worst support value if there is none,
// which changes nothing): where it gives an optimum, it is the direct solver's within the
// value tolerance.
void check_moments(const Case& c, double max_value, double min_value, double tol) {
  std::vector<double> counts, support;
  double best_unseen = -std::numeric_limits<double>::infinity(), worst_unseen = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < c.p_hat.size(); ++i) {
    if (c.p_hat[i] > 0.0) {
      counts.push_back(c.p_hat[i]);
      support.push_back(c.values[i]);
    } else {
      best_unseen = std::max(best_unseen, c.values[i]);
      worst_unseen = std::min(worst_unseen, c.values[i]);
    }
  }
  const auto [lowest, highest] = std::minmax_element(support.begin(), support.end());
  aags::KlBallMoments moments;
  moments.rebuild(counts, support);
  const std::optional<double> max = moments.max(std::isfinite(best_unseen) ? best_unseen : *lowest, c.radius);
  if (max) require(std::abs(*max - max_value) <= tol, kHarness, "moments max = kl_ball_max", *max, max_value);
  const std::optional<double> min = moments.min(std::isfinite(worst_unseen) ? worst_unseen : *highest, c.radius);
  if (min) require(std::abs(*min - min_value) <= tol, kHarness, "moments min = kl_ball_min", *min, min_value);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  aags::fuzz::ByteReader in(data, size);
  const Case c = read_case(in);
  const bool valid = is_valid(c);
  try {
    const aags::KlBallSolution upper = aags::kl_ball_argmax(c.p_hat, c.values, c.radius);
    require(valid, kHarness, "invalid input accepted", c.radius, static_cast<double>(c.p_hat.size()));
    check_solution(c, upper, 1.0);
    const aags::KlBallSolution lower = aags::kl_ball_argmin(c.p_hat, c.values, c.radius);
    check_solution(c, lower, -1.0);

    double magnitude = 0.0;
    for (double v : c.values) magnitude = std::max(magnitude, std::abs(v));
    const double tol = value_tolerance(magnitude);
    const double max_value = aags::kl_ball_max(c.p_hat, c.values, c.radius);
    const double min_value = aags::kl_ball_min(c.p_hat, c.values, c.radius);
    require(std::abs(max_value - upper.value) <= tol, kHarness, "kl_ball_max = kl_ball_argmax", max_value, upper.value);
    require(std::abs(min_value - lower.value) <= tol, kHarness, "kl_ball_min = kl_ball_argmin", min_value, lower.value);
    require(min_value <= max_value + tol, kHarness, "min <= max", min_value, max_value);
    const double wider = aags::kl_ball_max(c.p_hat, c.values, 2.0 * c.radius);
    require(wider >= max_value - tol, kHarness, "max non-decreasing in the radius", wider, max_value);
    check_moments(c, max_value, min_value, tol);
  } catch (const aags::InvalidArgument&) {
    require(!valid, kHarness, "valid input rejected", c.radius, static_cast<double>(c.p_hat.size()));
  } catch (const std::exception& error) {
    std::fprintf(stderr, "%s: unexpected exception: %s\n", kHarness, error.what());
    std::abort();
  }
  return 0;
}
