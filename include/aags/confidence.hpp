#pragma once
// Confidence models (paper Appendix; docs/ALGORITHMS.md §4, R4).
//
// The confidence c(ε, N, k) is the probability that every estimated outcome probability
// p̂_i of a k-outcome multinomial sampled N times is within ε/2 of the true p_i. It is the
// discount factor of dist2belief (the frame receives 1 - c), and its inverse N(ε, c_req)
// is AAGS's "known" threshold. Models:
//
//   paper       c = 1 - (exp(-k_p(ε) N) + 1/6) / 1.25,  k_p(ε) = ε · ln(1.5(1-ε) + 1/3)²   (Eq. 7)
//   logistic    c = 1.5 σ(k_l(ε) N) - 0.5,             k_l(ε) = ε · ln(1/((2/3)(1-ε)) + 1/2)
//   hoeffding   c = max(0, 1 - 2k exp(-N ε² / 2))       (union bound over k outcomes)
//   calibrated  Monte-Carlo table of P(max_i |p̂_i - p_i| < ε/2), p ~ Dirichlet(1_k)
//
// The inverses are exact (bracketed monotone root finding: doubling, then bisection to
// double precision), not the paper's fitted sample-count formula. Notes (docs/CONFIDENCE.md):
//   * paper and logistic do not depend on k. paper spans only [1/15, 13/15): c(ε, 0) = 1/15
//     and c → 13/15 as N → ∞, so a required confidence >= 13/15 is never reached. Its k_p is
//     zero at ε = 5/9 (c = 1/15 for every N there): c rises in ε on (0, ε*], ε* ≈ 0.211 (the
//     peak of k_p), falls on [ε*, 5/9] and rises again on [5/9, 1]; epsilon_for returns the
//     smallest ε, searching the first rising branch, then the second.
//   * logistic: c(ε, 0) = 1/4 for every ε; at ε = 1, k_l = ∞, so c = 1 for every N > 0.
//   * hoeffding and calibrated use k_eff = max(k, 2): one observed outcome must not mean
//     certainty (the next sample may show a new one). calibrated covers k_eff <= 16 (the
//     table's range; InvalidArgument beyond) and throws std::runtime_error on use when the
//     library was built with the placeholder table.
//   * samples_for returns the infimum of {N >= 0 : c >= C}; it is the smallest such N where
//     c is continuous in N, i.e. everywhere except logistic at ε = 1 (infimum 0, c(0) = 1/4).
//     epsilon_for returns the smallest positive normal double when every ε qualifies. samples_needed is exact: the
//     whole N with c(N) >= C > c(N-1); beyond 2^63 it reports nullopt (never).
//   * Arguments are validated (ε ∈ (0, 1], N finite >= 0, c ∈ [0, 1], k >= 1): InvalidArgument.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace aags {

class ConfidenceModel {
 public:
  enum class Kind { kPaper, kLogistic, kHoeffding, kCalibrated };

  constexpr ConfidenceModel(Kind kind = Kind::kLogistic) noexcept : kind_(kind) {}
  // "paper", "logistic", "hoeffding" or "calibrated"; throws InvalidArgument otherwise,
  // naming `field` (the flag or config key the name came from) and the nearest name.
  static ConfidenceModel from_name(std::string_view name, std::string_view field = "model");
  static const std::vector<std::string>& names();

  Kind kind() const noexcept { return kind_; }
  std::string_view name() const noexcept;

  // c(ε, N, k) for ε ∈ (0, 1], N >= 0 (real N allowed), k >= 1 outcomes.
  double confidence(double epsilon, double samples, int outcomes = 2) const;
  // Smallest real N with c(ε, N, k) >= c; nullopt when the model never reaches c.
  std::optional<double> samples_for(double epsilon, double confidence, int outcomes = 2) const;
  // Smallest whole N with c(ε, N, k) >= c; nullopt when the model never reaches c.
  std::optional<std::uint64_t> samples_needed(double epsilon, double confidence, int outcomes = 2) const;
  // Smallest ε with c(ε, N, k) >= c; nullopt when no ε ∈ (0, 1] reaches c.
  std::optional<double> epsilon_for(double confidence, double samples, int outcomes = 2) const;

  friend bool operator==(ConfidenceModel, ConfidenceModel) = default;

 private:
  Kind kind_;
};

}  // namespace aags
