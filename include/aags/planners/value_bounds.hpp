#pragma once
// The value range of a discounted model, shared by AAGS, GBOP and UCT (docs/ALGORITHMS.md §6):
//   V_min = R_min / (1-γ),   V_max = R_max / (1-γ),
// the bounds of every discounted return Σ_t γ^t r_t with r_t ∈ [R_min, R_max].
//
// Checked here, once per planner: the reward bounds must be finite with R_min <= R_max, and
// both values must be finite doubles. For γ close to 1 and huge rewards, R/(1-γ) overflows
// (e.g. R = 1e300, γ = 1 - 1e-10); every bound of the search would then be ±inf and every
// H = (1-α)·(-inf) + α·(+inf) NaN, so the planner refuses the combination instead
// (InvalidArgument naming gamma and the reward bounds).
//
// propagation_tolerance: the change below which the graph planners (AAGS, GBOP) treat a
// node's bounds as unchanged, tol = max(tolerance, 1e-14·max(|V_min|, |V_max|)). The
// relative floor (~90 ulps of the largest bound) sits above the rounding of one
// recomputation, which is a handful of operations of a few ulps each: for bounds of huge
// magnitude an absolute 1e-9 would be below one ulp, every recomputation would count as a
// change, and a pass on a cyclic graph could only end at its cap. For the built-in
// environments the floor is below the default 1e-9 (sailing: 1e-14·22 000 = 2.2e-10), so it
// changes nothing there. Since the
// bounds form a γ-contraction's fixed point, leaving changes below tol unpropagated moves
// no bound by more than γ/(1-γ)·tol (docs/ALGORITHMS.md §6 "a small absolute tolerance").

#include <algorithm>
#include <cmath>
#include <sstream>

#include "aags/error.hpp"
#include "aags/mass_function.hpp"  // Interval
#include "aags/model.hpp"

namespace aags {

inline Interval value_bounds(RewardBounds rewards, double gamma) {
  if (!(std::isfinite(rewards.min) && std::isfinite(rewards.max) && rewards.min <= rewards.max)) {
    std::ostringstream value;
    value.precision(17);
    value << "(" << rewards.min << ", " << rewards.max << ")";
    throw_invalid("reward_bounds", value.str(), "must be finite numbers (R_min, R_max) with R_min <= R_max");
  }
  const Interval v{rewards.min / (1.0 - gamma), rewards.max / (1.0 - gamma)};
  if (!(std::isfinite(v.lower) && std::isfinite(v.upper))) {
    std::ostringstream allowed;
    allowed.precision(17);
    allowed << "R/(1-gamma) overflows for reward_bounds (" << rewards.min << ", " << rewards.max
            << "): use a gamma further from 1 or smaller rewards";
    throw_invalid("gamma", gamma, allowed.str());
  }
  return v;
}

inline double propagation_tolerance(double tolerance, Interval values) {
  constexpr double kRelative = 1e-14;
  return std::max({tolerance, kRelative * std::abs(values.lower), kRelative * std::abs(values.upper)});
}

}  // namespace aags
