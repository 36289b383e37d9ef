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

// KL(p̂ ‖ p) = Σ_{p̂_i > 0} p̂_i log(p̂_i / p_i) (+∞ if some p_i = 0 where p̂_i > 0).
double kl_divergence(std::span<const double> p_hat, std::span<const double> p);

}  // namespace aags
