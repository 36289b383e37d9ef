#pragma once
// The value range of a discounted model, shared by AAGS, GBOP and UCT (docs/ALGORITHMS.md §6):
//   V_min = R_min / (1-γ),   V_max = R_max / (1-γ),
// the bounds of every discounted return Σ_t γ^t r_t with r_t ∈ [R_min, R_max].
//
// value_range: the range the planners use. A model may declare the range of its values
// directly (`value_bounds()`, aags/model.hpp), and a planner config may too (the key
// "value_bounds", which overrides the model's). Both R/(1-γ) and a declaration are claims
// that every return lies in a range, so when both hold every return lies in their overlap,
// and that is the range used: [max(V_min, R_min/(1-γ)), min(V_max, R_max/(1-γ))]. A
// declaration that does not overlap R/(1-γ) contradicts the reward bounds and is refused
// (InvalidArgument naming value_bounds). A declaration narrower than the true values is not
// detectable here: the planners then start from bounds that are wrong, as with wrong reward
// bounds.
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
#include <optional>
#include <sstream>
#include <string>
#include <type_traits>

#include <nlohmann/json.hpp>

#include "aags/error.hpp"
#include "aags/mass_function.hpp"  // Interval
#include "aags/model.hpp"
#include "aags/params.hpp"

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

// The model's own declaration (aags/model.hpp): value_bounds() returning ValueBounds or
// std::optional<ValueBounds>; nullopt for a model without the member.
template <class M>
std::optional<ValueBounds> declared_value_bounds(const M& model) {
  if constexpr (requires { { model.value_bounds() } -> std::convertible_to<std::optional<ValueBounds>>; }) {
    return std::optional<ValueBounds>(model.value_bounds());
  } else {
    return std::nullopt;
  }
}

inline std::string value_bounds_text(ValueBounds v) {
  std::ostringstream text;
  text.precision(17);
  text << "[" << v.min << ", " << v.max << "]";
  return text.str();
}

// A declared range on its own: finite, V_min < V_max.
inline void check_value_bounds(ValueBounds v) {
  if (!(std::isfinite(v.min) && std::isfinite(v.max) && v.min < v.max))
    throw_invalid("value_bounds", value_bounds_text(v), "must be finite numbers [V_min, V_max] with V_min < V_max");
}

// The range the planners use (see the top of this file): R/(1-γ), overlapped with the
// declaration when there is one.
inline Interval value_range(RewardBounds rewards, double gamma, std::optional<ValueBounds> declared) {
  const Interval from_rewards = value_bounds(rewards, gamma);
  if (!declared) return from_rewards;
  check_value_bounds(*declared);
  const Interval overlap{std::max(declared->min, from_rewards.lower), std::min(declared->max, from_rewards.upper)};
  if (!(overlap.lower <= overlap.upper)) {
    std::ostringstream allowed;
    allowed.precision(10);  // derived numbers, readable; the declared ones are printed exactly
    allowed << "must overlap R/(1-gamma) = [" << from_rewards.lower << ", " << from_rewards.upper
            << "] of reward_bounds (" << rewards.min << ", " << rewards.max << ") at gamma " << gamma;
    throw_invalid("value_bounds", value_bounds_text(*declared), allowed.str());
  }
  return overlap;
}

// The planner's config, if it sets "value_bounds", else the model's declaration.
template <class M>
Interval value_range(const M& model, double gamma, const std::optional<ValueBounds>& configured) {
  return value_range(model.reward_bounds(), gamma, configured ? configured : declared_value_bounds(model));
}

// The "value_bounds" row of a planner's parameter table: null (the default: R/(1-γ), or the
// model's declaration) or [V_min, V_max].
template <class C>
params::Entry<C> value_bounds_entry(std::optional<ValueBounds> C::*m) {
  return params::custom<C>(
      "value_bounds", "Optional[Tuple[float, float]]", "null or `[V_min, V_max]`, V_min < V_max",
      "range of the discounted values; null = R/(1-γ) from the model's reward bounds (or the model's own "
      "value_bounds); else overlapped with R/(1-γ)",
      [m](C& c, const nlohmann::json& v) {
        if (v.is_null()) {
          c.*m = std::nullopt;
          return;
        }
        if (!(v.is_array() && v.size() == 2 && v[0].is_number() && v[1].is_number()))
          throw_invalid("value_bounds", v.dump(), "expected null or [V_min, V_max], two numbers");
        c.*m = ValueBounds{v[0].get<double>(), v[1].get<double>()};
      },
      [m](const C& c) {
        return (c.*m) ? nlohmann::json::array({(c.*m)->min, (c.*m)->max}) : nlohmann::json();
      },
      [m](const C& c) {
        if (c.*m) check_value_bounds(*(c.*m));
      });
}

inline double propagation_tolerance(double tolerance, Interval values) {
  constexpr double kRelative = 1e-14;
  return std::max({tolerance, kRelative * std::abs(values.lower), kRelative * std::abs(values.upper)});
}

}  // namespace aags
