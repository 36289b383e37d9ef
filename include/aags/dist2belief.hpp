#pragma once
// dist2belief: sampled outcome counts -> belief function (paper Alg. 1, Eq. 6;
// docs/ALGORITHMS.md §3, whose step numbers these are, as in src/dist2belief.cpp).
//
//   1. p_i = n_i / N,  Bel_i = max(0, p_i - ε/2),  Pl_i = min(1, p_i + ε/2).
//   2. m({ω_i}) = Bel_i.
//   3. Masses x_θ of the sets |θ| >= 2 solve Eq. 6:  Σ_{θ ∋ ω_i} x_θ = Pl_i - Bel_i  for
//      every i, and Σ_θ x_θ = 1 - Σ_i Bel_i.
//   4. [R] Default: the non-negative minimum-norm solution, min ||x||² s.t. Ax = B, x >= 0
//      (the paper's A^{-1}B / the released code's pseudo-inverse has negative masses for
//      every k >= 4). Option kPseudoInverse keeps the literal pseudo-inverse to show it.
//   5. k = 1: the mass 1 - Bel_1 goes to the frame Θ ∪ {L, U}.
//   6. [R] k > K_max: the K_max - 1 most frequent outcomes (ties: lower index first) are
//      kept, in index order, and the rest merged into one cell whose count is the sum of
//      its members'; its value is the min (lower) / max (upper) of its members. That is
//      outer with respect to which member holds the cell's mass, but NOT with respect to
//      the unmerged belief function: the merged cell gets one interval p_M ± ε/2, narrower
//      than its members' intervals together, so the bounds can be tighter than unmerged
//      (tests/dist2belief_test.cpp shows a case).
//   7. Shafer discounting by the confidence c: masses times c, the frame gets 1 - c.
//   8. The structure depends on the counts alone: Dist2Belief (below) memoises it.

#include <cstdint>
#include <optional>
#include <span>
#include <unordered_map>
#include <string>
#include <string_view>
#include <vector>

#include "aags/confidence.hpp"
#include "aags/mass_function.hpp"

namespace aags {

enum class Dist2BeliefMethod { kNonNegative, kPseudoInverse };

// The methods' names wherever a user names one (configs, the command line, Python):
// "nonneg" (the non-negative minimum-norm solve, the default) and "pinv" (the paper's
// literal pseudo-inverse), in enum order.
const std::vector<std::string>& dist2belief_method_names();
std::string_view dist2belief_method_name(Dist2BeliefMethod method) noexcept;
// Throws InvalidArgument "<field> = <name> is invalid: expected one of nonneg, pinv ...".
Dist2BeliefMethod dist2belief_method_from_name(std::string_view name, std::string_view field);

// Counts -> belief function. The mass function is over *cells*: cell c holds the observed
// outcomes i with cell_of(i) == c. Without merging (k <= K_max) cell i is outcome i.
class BeliefFunction {
 public:
  BeliefFunction() = default;
  BeliefFunction(MassFunction mass, std::vector<std::uint16_t> cell_of_outcome, double confidence);

  const MassFunction& mass() const noexcept { return mass_; }
  double confidence() const noexcept { return confidence_; }
  std::size_t num_outcomes() const noexcept;  // observed outcomes (before merging)
  int num_cells() const noexcept { return mass_.num_outcomes(); }
  int cell_of(std::size_t outcome) const noexcept;
  bool merged() const noexcept { return !cell_of_.empty(); }

  // Bel and Pl of the singleton {ω_i} of an observed outcome.
  double belief_of(std::size_t outcome) const noexcept;
  double plausibility_of(std::size_t outcome) const noexcept;

  // Expectations of per-outcome values (values.size() == num_outcomes()). The lower uses
  // V_min for L, the upper V_max for U; merged cells take the min / max of their members.
  double lower_expectation(std::span<const double> values, double v_min) const noexcept;
  double upper_expectation(std::span<const double> values, double v_max) const noexcept;
  Interval expectation(std::span<const double> values, double v_min, double v_max) const noexcept;
  // Both in one pass, the lower of `lower_values` and the upper of `upper_values` (AAGS's
  // backup: Q⁻ over r̄ + γ·L(s'), Q⁺ over r̄ + γ·U(s')).
  Interval expectation(std::span<const double> lower_values, std::span<const double> upper_values, double v_min,
                       double v_max) const noexcept;

 private:
  MassFunction mass_;
  std::vector<std::uint16_t> cell_of_;  // empty: the identity
  double confidence_ = 1.0;
};

struct Dist2BeliefOptions {
  double epsilon = 0.2;  // accuracy ε ∈ (0, 1]
  int k_max = 12;        // the paper's limit on |Θ|, 2..16
  Dist2BeliefMethod method = Dist2BeliefMethod::kNonNegative;
  void validate() const;  // throws InvalidArgument naming the field
};

// One dist2belief with an explicit confidence c ∈ [0, 1]. counts: one entry per observed
// outcome (zeros allowed), total > 0. Throws InvalidArgument on bad input.
BeliefFunction dist2belief(std::span<const std::uint64_t> counts, const Dist2BeliefOptions& options,
                           double confidence);

// Solves Eq. 6 for k = bel.size() outcomes (1..16) given the singleton intervals: returns
// x_θ indexed by the subset mask θ (entries of |θ| < 2 are zero). Exposed for tests.
std::vector<double> solve_ambiguous_masses(std::span<const double> bel, std::span<const double> pl,
                                           Dist2BeliefMethod method);

// The same solve with its diagnostics.
//
// kNonNegative: min ||x||² s.t. A x = B, x >= 0, through its dual in k+1 variables λ:
//   x_θ = max(0, λ_0 + Σ_{i∈θ} λ_i), maximise g(λ) = Bᵀλ - ½||x(λ)||² (concave), i.e. solve
//   A·max(0, Aᵀλ) = B, by semismooth Newton (full steps, Armijo backtracking on g as the
//   safeguard) with the generalised Hessian A_S A_Sᵀ over the active sets S = {θ : t_θ >= 0},
//   regularised only when singular. Start: the exact dual of the unclipped solution when
//   no interval is clipped, else that of the unconstrained minimum-norm solution (A Aᵀ)⁺B.
//   g, its gradient and Hessian come from sorted subset-sum tables in O(2^(k/2)·k²), not
//   O(2^k) (src/dist2belief.cpp). x, λ satisfying x = max(0, Aᵀλ) and A x = B are the KKT
//   conditions, so they certify optimality. For k <= 3 A has full column rank, Eq. 6 has
//   one solution, and it is computed in closed form (dual left empty).
//   If the constraints are not met within kEq6Tolerance after the solve (never for
//   intervals built as in docs/ALGORITHMS.md §3 step 1; a guard for other input), the masses are scaled
//   down so that Σ x <= 1 - Σ Bel and the deficit is reported in frame_mass.
// kPseudoInverse: x = A⁺B = Aᵀ (A Aᵀ)⁺ B with (A Aᵀ)⁺, (k+1)×(k+1), computed once per k.
// k = 1: there are no unknowns; frame_mass = 1 - Bel_1 (docs/ALGORITHMS.md §3 step 5).
struct AmbiguousMassSolution {
  std::vector<double> masses;  // x_θ by subset mask θ, size 2^k
  std::vector<double> dual;    // λ_0, λ_1..λ_k (kNonNegative with k >= 4; else empty)
  double residual = 0.0;       // max over the k+1 rows of |A x - B| before any repair
  double frame_mass = 0.0;     // mass Eq. 6 could not place, for the frame (0 for k >= 2 normally)
  int iterations = 0;          // Newton iterations
};
inline constexpr double kEq6Tolerance = 1e-10;
AmbiguousMassSolution solve_ambiguous_masses_report(std::span<const double> bel, std::span<const double> pl,
                                                    Dist2BeliefMethod method);

// ---- Variants (docs/ALGORITHMS.md §3-4 variant notes, docs/CONFIDENCE.md, docs/PLANNERS.md) ----
//
// Which outcome count k a k-dependent confidence model (hoeffding, calibrated) is evaluated
// at; paper and logistic ignore k, so for them every rule gives the same c.
//   kTwo      k = 2 for every edge (default): c(ε, N, 2) rises with N whatever the samples
//             show, so an edge's confidence never falls when it gets one more sample.
//   kKMax     k = K_max, the worst case over the true outcome count (>= the observed one,
//             at most K_max cells): also monotone, and conservative.
//   kObserved k = the observed cells, min(#outcomes, K_max) (the rule before the variants).
//             NOT monotone: a new outcome raises k and c(ε, N+1, k+1) < c(ε, N, k) is common
//             (calibrated, ε = 0.2, k = N: 0.189, 0.284, 0.107, 0.064 for N = 1..4).
enum class ConfidenceOutcomes { kTwo, kKMax, kObserved };
const std::vector<std::string>& confidence_outcomes_names();  // "two", "k_max", "observed" (enum order)
ConfidenceOutcomes confidence_outcomes_from_name(std::string_view name, std::string_view field);
// The k that the rule gives for `cells` observed cells (>= 1) and K_max.
int confidence_outcomes_for(ConfidenceOutcomes rule, int cells, int k_max) noexcept;

// What ε and c an edge's belief function uses.
//   kFixedEpsilon     the paper: ε fixed (the config's epsilon), c = c(ε, N, k), Shafer
//                     discount by c (the frame gets 1 - c).
//   kFixedConfidence  c_req fixed: ε(N) = the model's exact inverse ε(c_req, N, k), intervals
//                     p_i ± ε(N)/2, and no discount, so the belief function tends to the
//                     empirical distribution as N grows (a one-outcome edge's frame mass is
//                     ε(N)/2 -> 0). While no ε <= 1 reaches c_req (small N; the paper model
//                     with c_req >= 13/15 never), ε = 1 and the discount is c(1, N, k)/c_req < 1,
//                     which rises to 1 where ε(N) = 1 is reached: the belief function is
//                     continuous in the confidence the samples carry.
//   kImpreciseDirichlet  Walley's imprecise Dirichlet model (Walley 1996, "Inferences from
//                     multinomial data: learning about a bag of marbles", JRSS B 58(1)) with
//                     strength s: m({ω_i}) = n_i/(N + s), m(Θ ∪ {L, U}) = s/(N + s). Its
//                     lower and upper probabilities are the IDM's, n_A/(N + s) and
//                     (n_A + s)/(N + s) for every event A, and its lower expectation is the
//                     IDM's, (Σ n_i v_i + s·V_min)/(N + s). ε and the confidence model are not
//                     used; the frame mass s/(N + s) -> 0 for every k, so the belief
//                     function tends to the empirical distribution (consistency,
//                     docs/ALGORITHMS.md §10), and an edge of one outcome is no more ambiguous
//                     than one of many with the same N (no k = 1 frame artefact).
enum class BeliefMode { kFixedEpsilon, kFixedConfidence, kImpreciseDirichlet };
// "fixed_epsilon", "fixed_confidence", "imprecise_dirichlet" (enum order).
const std::vector<std::string>& belief_mode_names();
BeliefMode belief_mode_from_name(std::string_view name, std::string_view field);

// Rules beyond Dist2BeliefOptions that turn a count vector into a belief function.
// released_frame and released_intervals are the released code's rules (wvu-irl/decision-making,
// decision_making/select_action/ambiguity_toolbox.py, generate_bf_conf and get_accuracy;
// docs/ALGORITHMS.md §3 variant notes):
//   released_frame      k = 1 cell: the singleton gets c, the frame 1 - c (no interval);
//                       k >= 2: singletons Bel_i, sets (1 - c_req)·x_θ, frame c_req (δ = 0.1
//                       used as 1 - δ), all divided by their total when it exceeds 1; c is
//                       not used for k >= 2.
//   released_intervals  Bel_i = max(0, p_i - ε_r), Pl_i = min(1, p_i + ε_r) with ε_r the
//                       released fixed-point fit released_accuracy(c_req, N) (0 for c_req >= 0.75).
// Neither combines with kFixedConfidence (InvalidArgument naming `belief`).
struct BeliefRules {
  ConfidenceOutcomes outcomes = ConfidenceOutcomes::kTwo;
  BeliefMode mode = BeliefMode::kFixedEpsilon;
  double required_confidence = 0.9;  // c_req ∈ (0, 1): fixed_confidence's c, released rules' 1 - δ
  double idm_strength = 2.0;         // s > 0 of kImpreciseDirichlet (Walley's s; he suggests 1 or 2)
  bool released_frame = false;
  bool released_intervals = false;
  void validate() const;  // throws InvalidArgument naming the field
};

// The released code's accuracy fit (ambiguity_toolbox.py, get_accuracy(_delta, _t, a = 0.05),
// with _delta = c_req = 1 - δ): ε_0 = 0, ε_{j+1} = ε_j + 0.05·(e(ε_j) - ε_j) with
// e(ε) = -ln(1/((2/3)(1.5 - c_req)) - 1) / (N·ln(1/((2/3)(1 - ε)) + 1/2)²), stopped after the
// first step whose |e - ε| <= 0.05, clamped to [0, 1]. The numerator is negative for
// c_req > 0.75, so then ε_r = 0. Where the released code would fail (ε reaching 1: a log of
// a non-positive number or a division by zero), 1 is returned. samples > 0.
double released_accuracy(double required_confidence, double samples);

// What one count vector's belief function is built with (Dist2Belief::parameters_for).
struct BeliefParameters {
  double half_width = 0.1;  // Bel_i = max(0, p_i - h), Pl_i = min(1, p_i + h)
  double confidence = 1.0;  // Shafer discount c (the frame gets 1 - c); released_frame: k = 1's c
  bool released_frame = false;
  double released_frame_mass = 0.9;  // released_frame, k >= 2: the frame's mass c_req
  double idm_strength = 0.0;         // > 0: imprecise Dirichlet model (BeliefMode), interval rules unused
};

// dist2belief with explicit parameters (half_width >= 0, confidence ∈ [0, 1]); the
// three-argument form is this with half_width = ε/2 and the standard frame rule.
BeliefFunction dist2belief(std::span<const std::uint64_t> counts, const Dist2BeliefOptions& options,
                           const BeliefParameters& parameters);

// dist2belief with the confidence from a confidence model, c = model.confidence(ε, N, k)
// with k from the rules' ConfidenceOutcomes (cells = min(#outcomes, K_max), one interval
// per cell), optionally overridden by a fixed confidence, memoised by the count vector: the
// belief structure depends only on the counts, so a planner recomputes it only when a count
// changes, and equal count vectors share one solve.
class Dist2Belief {
 public:
  Dist2Belief(Dist2BeliefOptions options, ConfidenceModel model, std::optional<double> fixed_confidence = {},
              BeliefRules rules = {});

  const Dist2BeliefOptions& options() const noexcept { return options_; }
  const BeliefRules& rules() const noexcept { return rules_; }
  ConfidenceModel model() const noexcept { return model_; }
  // The k the model is evaluated at for these counts (the ConfidenceOutcomes rule).
  int model_outcomes_for(std::span<const std::uint64_t> counts) const noexcept;
  // The confidence the belief function of these counts uses: the Shafer discount (fixed
  // epsilon: c(ε, N, k); fixed confidence: 1 once ε(c_req, N, k) <= 1 exists, else
  // c(1, N, k)/c_req); the fixed confidence when one was given.
  double confidence_for(std::span<const std::uint64_t> counts) const;
  BeliefParameters parameters_for(std::span<const std::uint64_t> counts) const;

  // The reference stays valid until clear() (the memo never evicts on its own).
  const BeliefFunction& operator()(std::span<const std::uint64_t> counts);
  std::size_t cache_size() const noexcept { return cache_.size(); }
  void clear() noexcept { cache_.clear(); }

 private:
  struct CountsHash {
    std::size_t operator()(const std::vector<std::uint64_t>& counts) const noexcept;
  };
  Dist2BeliefOptions options_;
  ConfidenceModel model_;
  std::optional<double> fixed_confidence_;
  BeliefRules rules_;
  std::unordered_map<std::vector<std::uint64_t>, BeliefFunction, CountsHash> cache_;
  std::vector<std::uint64_t> key_;  // scratch, avoids an allocation per lookup hit
};

}  // namespace aags
