#include "aags/mass_function.hpp"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cmath>
#include <limits>

#include "aags/error.hpp"

namespace aags {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Index of the focal set equal to `set`, or sets.size().
std::size_t find_set(const std::vector<FocalSet>& sets, FocalSet set) noexcept {
  return static_cast<std::size_t>(std::find(sets.begin(), sets.end(), set) - sets.begin());
}

}  // namespace

MassFunction::MassFunction(int num_outcomes) : num_outcomes_(num_outcomes) {
  if (num_outcomes < 0 || num_outcomes > kMaxOutcomes) {
    throw_invalid("num_outcomes", num_outcomes, "must be in 0..64");
  }
}

void MassFunction::add(FocalSet set, double mass) {
  assert(!set.empty() && set.subset_of(frame()) && std::isfinite(mass));
  if (mass == 0.0) return;
  const std::size_t index = find_set(sets_, set);
  if (index == sets_.size()) {
    sets_.push_back(set);
    masses_.push_back(mass);
    return;
  }
  masses_[index] += mass;
  if (masses_[index] == 0.0) {
    sets_.erase(sets_.begin() + static_cast<std::ptrdiff_t>(index));
    masses_.erase(masses_.begin() + static_cast<std::ptrdiff_t>(index));
  }
}

void MassFunction::append_new(FocalSet set, double mass) {
  assert(!set.empty() && set.subset_of(frame()) && std::isfinite(mass));
  // The duplicate check is a linear search: checked for small mass functions only, since
  // over dist2belief's 2^16 sets it made assertion-enabled builds quadratic (a fuzz timeout).
  assert(sets_.size() > 256 || find_set(sets_, set) == sets_.size());
  if (mass == 0.0) return;
  sets_.push_back(set);
  masses_.push_back(mass);
}

void MassFunction::reserve(std::size_t focal_sets) {
  sets_.reserve(focal_sets);
  masses_.reserve(focal_sets);
}

double MassFunction::mass_of(FocalSet set) const noexcept {
  const std::size_t index = find_set(sets_, set);
  return index == sets_.size() ? 0.0 : masses_[index];
}

double MassFunction::total_mass() const noexcept {
  double total = 0.0;
  for (double mass : masses_) total += mass;
  return total;
}

double MassFunction::belief(FocalSet b) const noexcept {
  double sum = 0.0;
  for (std::size_t i = 0; i < sets_.size(); ++i) {
    if (sets_[i].subset_of(b)) sum += masses_[i];
  }
  return sum;
}

double MassFunction::plausibility(FocalSet b) const noexcept {
  double sum = 0.0;
  for (std::size_t i = 0; i < sets_.size(); ++i) {
    if (sets_[i].intersects(b)) sum += masses_[i];
  }
  return sum;
}

// The expectations below are the Choquet integrals of docs/ALGORITHMS.md §2: each focal set contributes
// its mass times the min (lower) or max (upper) value over its members, with q(L) = V_min
// and q(U) = V_max. Members are visited by iterating the set bits of the outcome mask.

double MassFunction::lower_expectation(std::span<const double> values, double v_min) const noexcept {
  assert(values.size() >= static_cast<std::size_t>(num_outcomes_));
  double sum = 0.0;
  for (std::size_t i = 0; i < sets_.size(); ++i) {
    double low = (sets_[i].phantoms & kPhantomLower) ? v_min : kInfinity;
    for (OutcomeMask bits = sets_[i].outcomes; bits != 0; bits &= bits - 1) {
      low = std::min(low, values[static_cast<std::size_t>(std::countr_zero(bits))]);
    }
    assert(low != kInfinity);  // {U} alone: its value V_max is not given (use the three-argument form)
    sum += masses_[i] * low;
  }
  return sum;
}

double MassFunction::upper_expectation(std::span<const double> values, double v_max) const noexcept {
  assert(values.size() >= static_cast<std::size_t>(num_outcomes_));
  double sum = 0.0;
  for (std::size_t i = 0; i < sets_.size(); ++i) {
    double high = (sets_[i].phantoms & kPhantomUpper) ? v_max : -kInfinity;
    for (OutcomeMask bits = sets_[i].outcomes; bits != 0; bits &= bits - 1) {
      high = std::max(high, values[static_cast<std::size_t>(std::countr_zero(bits))]);
    }
    assert(high != -kInfinity);  // {L} alone: its value V_min is not given (use the three-argument form)
    sum += masses_[i] * high;
  }
  return sum;
}

double MassFunction::lower_expectation(std::span<const double> values, double v_min, double v_max) const noexcept {
  return expectation(values, v_min, v_max).lower;
}

double MassFunction::upper_expectation(std::span<const double> values, double v_min, double v_max) const noexcept {
  return expectation(values, v_min, v_max).upper;
}

Interval MassFunction::expectation(std::span<const double> values, double v_min, double v_max) const noexcept {
  return expectation(values, values, v_min, v_max);
}

void MassFunction::discount(double confidence) {
  if (!(confidence >= 0.0 && confidence <= 1.0)) throw_invalid("confidence", confidence, "must be in [0, 1]");
  if (confidence == 1.0) return;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < sets_.size(); ++i) {
    const double mass = masses_[i] * confidence;
    if (mass == 0.0) continue;
    sets_[kept] = sets_[i];
    masses_[kept] = mass;
    ++kept;
  }
  sets_.resize(kept);
  masses_.resize(kept);
  add(frame(), 1.0 - confidence);
}

}  // namespace aags
