#pragma once
// Dempster–Shafer mass functions (paper §II; docs/ALGORITHMS.md §2).
//
// The frame is the observed outcomes {ω_0 .. ω_{n-1}} (n <= 64) of one (s, a) pair plus
// two phantom outcomes L and U whose values are the global bounds V_min and V_max. A focal
// set is a bit mask over the outcomes plus a bit mask over the phantoms.
//
//   Bel(B) = Σ_{C ⊆ B} m(C)                 Pl(B) = Σ_{C ∩ B ≠ ∅} m(C)
//   E_lower = Σ_C m(C) · min_{ω ∈ C} q(ω)   E_upper = Σ_C m(C) · max_{ω ∈ C} q(ω)
//
// where q(L) = V_min and q(U) = V_max (paper, Lemma 1: adding any outcome with a value in
// [V_min, V_max] to a set that already holds L and U changes neither expectation). So a
// focal set holding L contributes V_min to the lower and one holding U contributes V_max to
// the upper expectation, provided outcome values lie in [V_min, V_max].
//
// Masses are normally non-negative; the literal pseudo-inverse option of dist2belief
// (docs/ALGORITHMS.md §3 step 4) produces negative ones on purpose, so they are stored as given.
// Expectations are one pass over the focal sets, with no allocation (the two-value form,
// AAGS's innermost loop, is inline below).

#include <algorithm>
#include <bit>
#include <cassert>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace aags {

inline constexpr int kMaxOutcomes = 64;
using OutcomeMask = std::uint64_t;

// Bits of FocalSet::phantoms.
inline constexpr std::uint8_t kPhantomLower = 1;  // L, value V_min
inline constexpr std::uint8_t kPhantomUpper = 2;  // U, value V_max
inline constexpr std::uint8_t kPhantomBoth = kPhantomLower | kPhantomUpper;

struct FocalSet {
  OutcomeMask outcomes = 0;
  std::uint8_t phantoms = 0;

  static constexpr FocalSet singleton(int outcome) noexcept { return {OutcomeMask{1} << outcome, 0}; }
  constexpr bool empty() const noexcept { return outcomes == 0 && phantoms == 0; }
  constexpr bool subset_of(FocalSet other) const noexcept {
    return (outcomes & ~other.outcomes) == 0 && (phantoms & ~other.phantoms) == 0;
  }
  constexpr bool intersects(FocalSet other) const noexcept {
    return (outcomes & other.outcomes) != 0 || (phantoms & other.phantoms) != 0;
  }
  friend constexpr bool operator==(FocalSet, FocalSet) = default;
};

// Mask of the first n outcomes.
constexpr OutcomeMask all_outcomes(int n) noexcept { return n >= 64 ? ~OutcomeMask{0} : (OutcomeMask{1} << n) - 1; }

struct Interval {
  double lower = 0.0;
  double upper = 0.0;
};

class MassFunction {
 public:
  MassFunction() = default;
  // An empty mass function (no focal sets yet) over `num_outcomes` outcomes, 0..64.
  explicit MassFunction(int num_outcomes);

  int num_outcomes() const noexcept { return num_outcomes_; }
  // Θ ∪ {L, U}: the set that receives the discounted mass.
  FocalSet frame() const noexcept { return {all_outcomes(num_outcomes_), kPhantomBoth}; }

  // Adds `mass` to focal set `set` (accumulating if the set is already focal; a focal set
  // whose accumulated mass becomes exactly zero is removed). Masses of zero are not stored.
  // `set` must be non-empty and within the frame. O(number of focal sets).
  void add(FocalSet set, double mass);
  // Like add() for a set the caller knows is not focal yet: O(1). Used to build large mass
  // functions (2^k focal sets) without the duplicate search.
  void append_new(FocalSet set, double mass);
  void reserve(std::size_t focal_sets);
  std::size_t size() const noexcept { return sets_.size(); }

  std::span<const FocalSet> focal_sets() const noexcept { return sets_; }
  std::span<const double> masses() const noexcept { return masses_; }
  double mass_of(FocalSet set) const noexcept;
  double total_mass() const noexcept;

  double belief(FocalSet b) const noexcept;
  double plausibility(FocalSet b) const noexcept;

  // Lower and upper expectation of outcome values (values.size() == num_outcomes()).
  // The lower treats U as no lower than any outcome (a focal set must not be {U} alone),
  // the upper treats L as no higher than any outcome (a focal set must not be {L} alone);
  // these two-bound forms are what dist2belief's mass functions need (every focal set there
  // holds an outcome). The three-argument forms are defined for every mass function: a
  // focal set of phantoms only has the value of its phantoms, {U} alone V_max, {L} alone
  // V_min, {L, U} V_min in the lower and V_max in the upper.
  double lower_expectation(std::span<const double> values, double v_min) const noexcept;
  double upper_expectation(std::span<const double> values, double v_max) const noexcept;
  double lower_expectation(std::span<const double> values, double v_min, double v_max) const noexcept;
  double upper_expectation(std::span<const double> values, double v_min, double v_max) const noexcept;
  // Both in one pass: {lower, upper}.
  Interval expectation(std::span<const double> values, double v_min, double v_max) const noexcept;
  // Both in one pass with separate values for the lower and the upper (used for merged
  // cells, whose value is the min of their members in the lower, the max in the upper).
  Interval expectation(std::span<const double> lower_values, std::span<const double> upper_values, double v_min,
                       double v_max) const noexcept;

  // Shafer's discounting with confidence c ∈ [0, 1]: m'(C) = c·m(C), m'(frame) += 1 - c.
  void discount(double confidence);

 private:
  int num_outcomes_ = 0;
  std::vector<FocalSet> sets_;   // structure of arrays: sets_[i] has mass masses_[i]
  std::vector<double> masses_;
};

// Inline: the innermost loop of AAGS's backup (every recomputed edge), called across a
// translation unit it paid a call and the loop set-up per edge.
inline Interval MassFunction::expectation(std::span<const double> lower_values, std::span<const double> upper_values,
                                          double v_min, double v_max) const noexcept {
  assert(lower_values.size() >= static_cast<std::size_t>(num_outcomes_));
  assert(upper_values.size() >= static_cast<std::size_t>(num_outcomes_));
  // The value of a focal set's phantoms, indexed by its phantom bits (none, L, U, both): where
  // its min (lower) and its max (upper) start. A table rather than branches: the phantom bits
  // vary from set to set unpredictably.
  static_assert(kPhantomLower == 1 && kPhantomUpper == 2);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double low_start[4] = {kInf, v_min, v_max, v_min};
  const double high_start[4] = {-kInf, v_min, v_max, v_max};
  double lower = 0.0;
  double upper = 0.0;
  for (std::size_t i = 0; i < sets_.size(); ++i) {
    const unsigned phantoms = sets_[i].phantoms & kPhantomBoth;
    double low = low_start[phantoms];
    double high = high_start[phantoms];
    for (OutcomeMask bits = sets_[i].outcomes; bits != 0; bits &= bits - 1) {
      const auto outcome = static_cast<std::size_t>(std::countr_zero(bits));
      low = std::min(low, lower_values[outcome]);
      high = std::max(high, upper_values[outcome]);
    }
    lower += masses_[i] * low;
    upper += masses_[i] * high;
  }
  return {lower, upper};
}

}  // namespace aags
