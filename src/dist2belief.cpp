#include "aags/dist2belief.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cassert>
#include <cmath>
#include <limits>
#include <numeric>

#include <Eigen/Dense>

#include "aags/error.hpp"
#include "aags/rng.hpp"

namespace aags {

namespace {

constexpr int kMaxSolveOutcomes = 16;  // Dist2BeliefOptions::k_max <= 16
constexpr int kMaxDual = kMaxSolveOutcomes + 1;
// The Newton iteration stops once every row of A x = B is met to this (absolute; masses are
// at most 1). Rounding of the sums over the masks is a few ulp, far below.
constexpr double kNewtonTarget = 1e-13;
constexpr int kMaxNewtonIterations = 100;
constexpr int kMaxLineSearchHalvings = 60;

using DualMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDual, kMaxDual>;
using DualVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDual, 1>;

// Per-thread buffers over the 2^k subset masks: allocated once per thread (they only grow),
// so a solve does not allocate.
struct Workspace {
  std::vector<double> t;  // t_θ = λ_0 + Σ_{i∈θ} λ_i
  std::vector<double> x;  // x_θ (zero for |θ| < 2)
  std::vector<double> fold;  // scratch of cover_residual, 2^(k-1) entries
  // A x: cover[0] = Σ_θ x_θ, cover[i] = Σ_{θ ∋ i} x_θ.
  std::array<double, kMaxDual> cover{};
  void ensure(std::size_t masks) {
    if (t.size() >= masks) return;
    t.resize(masks);
    x.resize(masks);
    fold.resize(masks / 2 + 1);
  }
};
thread_local Workspace workspace;

bool has_two_bits(std::size_t mask) noexcept { return (mask & (mask - 1)) != 0; }

// t_θ = λ_0 + Σ_{i∈θ} λ_i for all 2^k masks: the masks in [2^b, 2^{b+1}) add λ_{b+1} to the
// mask without bit b.
void fill_dual_sums(const double* lambda, int k, double* t) noexcept {
  t[0] = lambda[0];
  for (int b = 0; b < k; ++b) {
    const std::size_t half = std::size_t{1} << b;
    const double add = lambda[b + 1];
    for (std::size_t j = 0; j < half; ++j) t[half + j] = t[j] + add;
  }
}

// From t: x = max(0, t) on |θ| >= 2. Returns ½||x||², the quadratic part of the dual
// g(λ) = Bᵀλ - ½||x(λ)||². The loop is branch-free with four partial sums so that it
// pipelines (a single running sum would serialise the 2^k additions).
double fill_primal(int k, const double* lambda, Workspace& w) noexcept {
  const std::size_t masks = std::size_t{1} << k;
  const int n = k + 1;
  // A t_θ within the rounding error of its sum λ_0 + Σ λ_i is indistinguishable from 0 and
  // is treated as 0, so that rounding does not create focal sets of mass ~1e-20 (e.g. the
  // triples of the unclipped solution, whose t is exactly 0).
  double magnitude = 0.0;
  for (int i = 0; i < n; ++i) magnitude += std::abs(lambda[i]);
  const double zero = 4.0 * std::numeric_limits<double>::epsilon() * magnitude;
  const double* t = w.t.data();
  double* x = w.x.data();
  std::array<double, 4> sum{};
  for (std::size_t m = 0; m < masks; m += 4) {  // masks >= 16 (k >= 4)
    for (std::size_t j = 0; j < 4; ++j) {
      const double v = t[m + j] > zero ? t[m + j] : 0.0;
      x[m + j] = v;
      sum[j] += v * v;
    }
  }
  // The empty set and the singletons are not unknowns of Eq. 6.
  double removed = x[0] * x[0];
  x[0] = 0.0;
  for (int i = 0; i < k; ++i) {
    double& v = x[std::size_t{1} << i];
    removed += v * v;
    v = 0.0;
  }
  return 0.5 * (((sum[0] + sum[1]) + (sum[2] + sum[3])) - removed);
}

// A x and the residual max_i |(A x - B)_i|; writes the gradient of the dual, B - A x.
// cover[b+1] = Σ_{θ ∋ b} x_θ by folding the top bit: the masks with bit b are the upper
// half of the current array, whose sum is cover[b+1], and adding the upper half onto the
// lower half leaves the same problem for bits 0..b-1 (2·2^k additions in all, contiguous).
// After the last fold one entry is left: Σ_θ x_θ = cover[0].
double cover_residual(int k, const double* rhs, Workspace& w, double* gradient) noexcept {
  const int n = k + 1;
  const double* source = w.x.data();
  double* folded = w.fold.data();
  for (int b = k - 1; b >= 0; --b) {
    const std::size_t half = std::size_t{1} << b;
    std::array<double, 4> sum{};
    if (half >= 4) {
      for (std::size_t j = 0; j < half; j += 4) {
        for (std::size_t l = 0; l < 4; ++l) {
          const double upper = source[half + j + l];
          sum[l] += upper;
          folded[j + l] = source[j + l] + upper;
        }
      }
    } else {
      for (std::size_t j = 0; j < half; ++j) {
        sum[0] += source[half + j];
        folded[j] = source[j] + source[half + j];
      }
    }
    w.cover[static_cast<std::size_t>(b) + 1] = (sum[0] + sum[1]) + (sum[2] + sum[3]);
    source = folded;
  }
  w.cover[0] = source[0];
  double residual = 0.0;
  for (int i = 0; i < n; ++i) {
    gradient[i] = rhs[i] - w.cover[static_cast<std::size_t>(i)];
    residual = std::max(residual, std::abs(gradient[i]));
  }
  return residual;
}

// Bit count without relying on a popcnt instruction (the build does not assume one).
inline std::uint32_t popcount64(std::uint64_t v) noexcept {
  v = v - ((v >> 1) & 0x5555555555555555ULL);
  v = (v & 0x3333333333333333ULL) + ((v >> 2) & 0x3333333333333333ULL);
  v = (v + (v >> 4)) & 0x0F0F0F0F0F0F0F0FULL;
  return static_cast<std::uint32_t>((v * 0x0101010101010101ULL) >> 56);
}

// The generalised Hessian of -g, A_S A_Sᵀ over the active sets S: entry (i, j) counts the
// active sets holding i and j (index 0 standing for the row of ones). Counted with popcounts
// over a bitset of S instead of per set and pair: within a 64-mask word the elements 1..6 are
// bits 0..5 of the position, so the sets of a word holding element a are those under the
// fixed pattern kPosition[a]; the elements 7..k are bits of the word index, shared by all
// sets of the word. Per word that is at most 1 + 6 + 15 popcounts, O(2^k / 64 · k²) in all.
void build_hessian(int k, const Workspace& w, DualMatrix& hessian) noexcept {
  constexpr std::array<std::uint64_t, 6> kPosition{0xAAAAAAAAAAAAAAAAULL, 0xCCCCCCCCCCCCCCCCULL,
                                                  0xF0F0F0F0F0F0F0F0ULL, 0xFF00FF00FF00FF00ULL,
                                                  0xFFFF0000FFFF0000ULL, 0xFFFFFFFF00000000ULL};
  const int n = k + 1;
  const int low = std::min(k, 6);
  std::array<std::array<std::uint32_t, kMaxDual>, kMaxDual> count;  // upper triangle i <= j < n
  for (int i = 0; i < n; ++i) std::fill_n(count[static_cast<std::size_t>(i)].begin(), n, 0u);
  const std::size_t masks = std::size_t{1} << k;
  for (std::size_t base = 0; base < masks; base += 64) {
    // The active sets S = {θ : x_θ > 0} of this word as a bitset.
    const std::size_t size = std::min<std::size_t>(64, masks);
    std::uint64_t s = 0;
    for (std::size_t j = 0; j < size; ++j) s |= std::uint64_t{w.x[base + j] > 0.0} << j;
    if (s == 0) continue;
    const std::size_t word = base / 64;
    const auto all = popcount64(s);
    std::array<std::uint32_t, 6> with{};  // with[a]: sets of the word holding element a + 1
    count[0][0] += all;
    for (int a = 0; a < low; ++a) {
      const std::uint64_t sa = s & kPosition[static_cast<std::size_t>(a)];
      with[static_cast<std::size_t>(a)] = popcount64(sa);
      count[0][static_cast<std::size_t>(a) + 1] += with[static_cast<std::size_t>(a)];
      count[static_cast<std::size_t>(a) + 1][static_cast<std::size_t>(a) + 1] += with[static_cast<std::size_t>(a)];
      for (int b = a + 1; b < low; ++b) {
        count[static_cast<std::size_t>(a) + 1][static_cast<std::size_t>(b) + 1] +=
            popcount64(sa & kPosition[static_cast<std::size_t>(b)]);
      }
    }
    // Elements from the word index: every set of the word holds them.
    for (std::size_t high = word; high != 0; high &= high - 1) {
      const std::size_t e = static_cast<std::size_t>(std::countr_zero(high)) + 7;  // dual index
      count[0][e] += all;
      for (int a = 0; a < low; ++a) count[static_cast<std::size_t>(a) + 1][e] += with[static_cast<std::size_t>(a)];
      for (std::size_t other = high; other != 0; other &= other - 1) {
        count[e][static_cast<std::size_t>(std::countr_zero(other)) + 7] += all;
      }
    }
  }
  for (int i = 0; i < n; ++i) {
    for (int j = i; j < n; ++j) {
      hessian(i, j) = hessian(j, i) = static_cast<double>(count[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)]);
    }
  }
}

// max_i |(A x - B)_i| for any x (signs allowed), also filling w.cover with A x.
double eq6_residual(int k, const double* rhs, Workspace& w) noexcept {
  const std::size_t masks = std::size_t{1} << k;
  std::fill_n(w.cover.begin(), k + 1, 0.0);
  for (std::size_t m = 3; m < masks; ++m) {
    const double v = w.x[m];
    if (v == 0.0) continue;
    w.cover[0] += v;
    for (std::size_t bits = m; bits != 0; bits &= bits - 1) w.cover[static_cast<std::size_t>(std::countr_zero(bits)) + 1] += v;
  }
  double residual = 0.0;
  for (int i = 0; i <= k; ++i) residual = std::max(residual, std::abs(rhs[i] - w.cover[static_cast<std::size_t>(i)]));
  return residual;
}

struct SolveStats {
  double residual = 0.0;
  double frame_mass = 0.0;
  int iterations = 0;
};

// H s = g for the regularised (positive definite) Hessian, n = k + 1 <= 17: a hand-written
// Cholesky H = L Lᵀ with the two triangular solves (for these tiny systems the generic
// library kernels cost more than the arithmetic); LDLT as a fallback should rounding make
// H numerically indefinite (tiny μ on a singular active-set Hessian).
DualVector solve_positive_definite(const DualMatrix& hessian, const DualVector& gradient) {
  const int n = static_cast<int>(hessian.rows());
  std::array<std::array<double, kMaxDual>, kMaxDual> lower;  // lower[i][j] = L_ij, j <= i (only these are set)
  for (int j = 0; j < n; ++j) {
    auto& row_j = lower[static_cast<std::size_t>(j)];
    double diagonal = hessian(j, j);
    for (int p = 0; p < j; ++p) diagonal -= row_j[static_cast<std::size_t>(p)] * row_j[static_cast<std::size_t>(p)];
    if (!(diagonal > 0.0)) return hessian.ldlt().solve(gradient);
    const double pivot = std::sqrt(diagonal);
    row_j[static_cast<std::size_t>(j)] = pivot;
    for (int i = j + 1; i < n; ++i) {
      auto& row_i = lower[static_cast<std::size_t>(i)];
      double v = hessian(i, j);
      for (int p = 0; p < j; ++p) v -= row_i[static_cast<std::size_t>(p)] * row_j[static_cast<std::size_t>(p)];
      row_i[static_cast<std::size_t>(j)] = v / pivot;
    }
  }
  DualVector step(n);
  for (int i = 0; i < n; ++i) {  // L y = g
    const auto& row_i = lower[static_cast<std::size_t>(i)];
    double v = gradient(i);
    for (int p = 0; p < i; ++p) v -= row_i[static_cast<std::size_t>(p)] * step(p);
    step(i) = v / row_i[static_cast<std::size_t>(i)];
  }
  for (int i = n - 1; i >= 0; --i) {  // Lᵀ s = y
    double v = step(i);
    for (int p = i + 1; p < n; ++p) v -= lower[static_cast<std::size_t>(p)][static_cast<std::size_t>(i)] * step(p);
    step(i) = v / lower[static_cast<std::size_t>(i)][static_cast<std::size_t>(i)];
  }
  return step;
}

// Semismooth Newton on the dual of min ½||x||² s.t. A x = B, x >= 0 (see the header).
// Leaves x in w.x and λ in lambda[0..k].
SolveStats solve_nonnegative(int k, const double* rhs, Workspace& w, double* lambda) {
  const int n = k + 1;
  // Start from the dual of the unclipped solution, x_pair = c, x_|θ|>2 = 0 (DESIGN §3):
  // λ_0 = 3c, λ_i = -c gives t_pair = c, t_triple = 0, t_larger < 0. With no clipping this
  // is the exact solution for c = 2 r / (k (k-1)).
  const double pairs = 0.5 * k * (k - 1);
  const double c = rhs[0] / pairs;
  lambda[0] = 3.0 * c;
  for (int i = 1; i <= k; ++i) lambda[i] = -c;

  std::array<double, kMaxDual> gradient{};
  std::array<double, kMaxDual> trial{};
  std::array<double, kMaxDual> trial_gradient{};
  fill_dual_sums(lambda, k, w.t.data());
  double dual_value = -fill_primal(k, lambda, w);
  double residual = cover_residual(k, rhs, w, gradient.data());
  for (int i = 0; i < n; ++i) dual_value += rhs[i] * lambda[i];

  SolveStats stats;
  DualMatrix hessian(n, n);
  DualVector step(n);
  DualVector grad(n);
  for (; stats.iterations < kMaxNewtonIterations && residual > kNewtonTarget; ++stats.iterations) {
    // Generalised Hessian of -g, A_S A_Sᵀ, from the active sets of the current λ.
    build_hessian(k, w, hessian);
    // Levenberg regularisation: singular active sets (e.g. only pairs, rank k) stay
    // solvable, and it vanishes with the residual so the local convergence stays fast.
    const double mu = 1e-12 * (1.0 + hessian(0, 0)) + residual;
    for (int i = 0; i < n; ++i) {
      hessian(i, i) += mu;
      grad(i) = gradient[i];
    }
    step = solve_positive_definite(hessian, grad);
    const double slope = grad.dot(step);  // > 0: ascent direction of g

    bool accepted = false;
    double s = 1.0;
    for (int halving = 0; halving < kMaxLineSearchHalvings && !accepted; ++halving, s *= 0.5) {
      for (int i = 0; i < n; ++i) trial[i] = lambda[i] + s * step(i);
      fill_dual_sums(trial.data(), k, w.t.data());
      double trial_value = -fill_primal(k, trial.data(), w);
      for (int i = 0; i < n; ++i) trial_value += rhs[i] * trial[i];
      const bool armijo = trial_value >= dual_value + 1e-4 * s * slope;
      if (armijo || s == 1.0) {
        // The full step is also taken when it halves the residual: near the solution the
        // increase of g is below its rounding, while the residual still shows progress.
        const double trial_residual = cover_residual(k, rhs, w, trial_gradient.data());
        if (armijo || trial_residual <= 0.5 * residual) {
          accepted = true;
          residual = trial_residual;
          dual_value = trial_value;
          std::copy_n(trial.begin(), n, lambda);
          std::copy_n(trial_gradient.begin(), n, gradient.begin());
        }
      }
    }
    if (!accepted) {
      // No progress possible at this precision: restore x, cover of the current λ.
      fill_dual_sums(lambda, k, w.t.data());
      fill_primal(k, lambda, w);
      residual = cover_residual(k, rhs, w, gradient.data());
      break;
    }
  }
  stats.residual = residual;
  return stats;
}

// (A Aᵀ)⁺ for k = 2..16, computed once (thread-safe static initialisation). A Aᵀ has a
// closed form: (0,0) = #unknowns = 2^k - k - 1, (0,i) = (i,i) = #sets ∋ i = 2^{k-1} - 1,
// (i,j) = #sets ∋ i, j = 2^{k-2}. Then A⁺B = Aᵀ (A Aᵀ)⁺ B, so A⁺ itself is never stored.
const DualMatrix& gram_pseudo_inverse(int k) {
  static const std::array<DualMatrix, kMaxSolveOutcomes + 1> table = [] {
    std::array<DualMatrix, kMaxSolveOutcomes + 1> result;
    for (int kk = 2; kk <= kMaxSolveOutcomes; ++kk) {
      const int n = kk + 1;
      Eigen::MatrixXd gram(n, n);
      gram(0, 0) = std::ldexp(1.0, kk) - kk - 1;
      for (int i = 1; i <= kk; ++i) {
        gram(0, i) = gram(i, 0) = gram(i, i) = std::ldexp(1.0, kk - 1) - 1;
        for (int j = i + 1; j <= kk; ++j) gram(i, j) = gram(j, i) = std::ldexp(1.0, kk - 2);
      }
      result[static_cast<std::size_t>(kk)] = gram.completeOrthogonalDecomposition().pseudoInverse();
    }
    return result;
  }();
  return table[static_cast<std::size_t>(k)];
}

SolveStats solve_pseudo_inverse(int k, const double* rhs, Workspace& w) {
  const int n = k + 1;
  const DualMatrix& inverse = gram_pseudo_inverse(k);
  std::array<double, kMaxDual> dual{};
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) dual[i] += inverse(i, j) * rhs[j];
  }
  fill_dual_sums(dual.data(), k, w.t.data());
  // x = Aᵀ w: the raw t, negative entries kept (that is the point of this option).
  const std::size_t masks = std::size_t{1} << k;
  for (std::size_t m = 0; m < masks; ++m) w.x[m] = has_two_bits(m) ? w.t[m] : 0.0;
  SolveStats stats;
  stats.residual = eq6_residual(k, rhs, w);
  return stats;
}

// Solves Eq. 6 into w.x (size 2^k) for intervals [bel_i, pl_i]. lambda receives the dual
// of the non-negative method.
SolveStats solve_eq6(std::span<const double> bel, std::span<const double> pl, Dist2BeliefMethod method,
                     Workspace& w, double* lambda) {
  const int k = static_cast<int>(bel.size());
  const std::size_t masks = std::size_t{1} << k;
  w.ensure(masks);
  std::array<double, kMaxDual> rhs{};  // B: row 0 is 1 - Σ Bel, row i is Pl_i - Bel_i
  rhs[0] = 1.0;
  for (int i = 0; i < k; ++i) {
    rhs[0] -= bel[static_cast<std::size_t>(i)];
    rhs[i + 1] = pl[static_cast<std::size_t>(i)] - bel[static_cast<std::size_t>(i)];
  }
  if (k == 1) {
    // No unknowns: the mass Eq. 6 cannot place goes to the frame (DESIGN §3 step 5).
    std::fill_n(w.x.begin(), masks, 0.0);
    SolveStats stats;
    stats.residual = std::max(std::abs(rhs[0]), std::abs(rhs[1]));
    stats.frame_mass = std::max(0.0, rhs[0]);
    return stats;
  }
  if (method == Dist2BeliefMethod::kPseudoInverse) return solve_pseudo_inverse(k, rhs.data(), w);
  if (k <= 3) {
    // A has full column rank for k = 2 (3×1) and k = 3 (4×4, invertible), so Eq. 6 has at
    // most one solution, which is then also the minimum-norm non-negative one:
    //   k = 2: x_12 = r = d_1 = d_2 (taken as their mean, the least-squares value);
    //   k = 3: x_{jl} = r - d_i ({i, j, l} = {1, 2, 3}), x_123 = d_1 + d_2 + d_3 - 2r,
    // all >= 0 for intervals of step 1 (d_i <= r and Σd >= 2r); clamping at 0 only
    // removes rounding.
    std::fill_n(w.x.begin(), masks, 0.0);
    if (k == 2) {
      w.x[3] = std::max(0.0, (rhs[0] + rhs[1] + rhs[2]) / 3.0);
    } else {
      w.x[0b110] = std::max(0.0, rhs[0] - rhs[1]);
      w.x[0b101] = std::max(0.0, rhs[0] - rhs[2]);
      w.x[0b011] = std::max(0.0, rhs[0] - rhs[3]);
      w.x[0b111] = std::max(0.0, rhs[1] + rhs[2] + rhs[3] - 2.0 * rhs[0]);
    }
  }
  SolveStats stats;
  if (k <= 3) {
    stats.residual = eq6_residual(k, rhs.data(), w);
  } else {
    stats = solve_nonnegative(k, rhs.data(), w, lambda);
  }

  if (stats.residual > kEq6Tolerance) {
    // Guard (never reached for intervals built as in DESIGN §3 step 1, see the tests):
    // scale x down until no row exceeds its right-hand side, and give the mass that is
    // then missing from the total to the frame, so masses stay >= 0 and sum to 1.
    double scale = 1.0;
    for (std::size_t i = 0; i <= static_cast<std::size_t>(k); ++i) {
      const double bound = std::max(0.0, rhs[i]);
      if (w.cover[i] > bound) scale = std::min(scale, bound / w.cover[i]);
    }
    for (std::size_t m = 0; m < masks; ++m) w.x[m] *= scale;
    stats.frame_mass = std::max(0.0, rhs[0] - scale * w.cover[0]);
  }
  return stats;
}

void check_intervals(std::span<const double> bel, std::span<const double> pl) {
  if (bel.empty() || bel.size() > static_cast<std::size_t>(kMaxSolveOutcomes)) {
    throw_invalid("bel.size()", bel.size(), "must be in 1..16");
  }
  if (pl.size() != bel.size()) throw_invalid("pl.size()", pl.size(), "must equal bel.size()");
  for (std::size_t i = 0; i < bel.size(); ++i) {
    if (!(bel[i] >= 0.0 && bel[i] <= pl[i] && pl[i] <= 1.0)) {
      throw_invalid("bel/pl", i, "each interval must satisfy 0 <= Bel_i <= Pl_i <= 1");
    }
  }
}

}  // namespace

// ---- Eq. 6 ------------------------------------------------------------------------------

AmbiguousMassSolution solve_ambiguous_masses_report(std::span<const double> bel, std::span<const double> pl,
                                                    Dist2BeliefMethod method) {
  check_intervals(bel, pl);
  const int k = static_cast<int>(bel.size());
  std::array<double, kMaxDual> lambda{};
  const SolveStats stats = solve_eq6(bel, pl, method, workspace, lambda.data());
  AmbiguousMassSolution solution;
  solution.masses.assign(workspace.x.begin(), workspace.x.begin() + (std::ptrdiff_t{1} << k));
  if (method == Dist2BeliefMethod::kNonNegative && k >= 4) solution.dual.assign(lambda.begin(), lambda.begin() + k + 1);
  solution.residual = stats.residual;
  solution.frame_mass = stats.frame_mass;
  solution.iterations = stats.iterations;
  return solution;
}

std::vector<double> solve_ambiguous_masses(std::span<const double> bel, std::span<const double> pl,
                                           Dist2BeliefMethod method) {
  return solve_ambiguous_masses_report(bel, pl, method).masses;
}

// ---- dist2belief ------------------------------------------------------------------------

void Dist2BeliefOptions::validate() const {
  if (!(epsilon > 0.0 && epsilon <= 1.0)) throw_invalid("epsilon", epsilon, "must be in (0, 1]");
  if (k_max < 2 || k_max > kMaxSolveOutcomes) throw_invalid("k_max", k_max, "must be in 2..16");
  if (method != Dist2BeliefMethod::kNonNegative && method != Dist2BeliefMethod::kPseudoInverse) {
    throw_invalid("method", static_cast<int>(method), "must be nonneg or pinv");
  }
}

BeliefFunction dist2belief(std::span<const std::uint64_t> counts, const Dist2BeliefOptions& options,
                           double confidence) {
  options.validate();
  if (!(confidence >= 0.0 && confidence <= 1.0)) throw_invalid("confidence", confidence, "must be in [0, 1]");
  if (counts.empty()) throw_invalid("counts.size()", 0, "at least one outcome count is needed");
  std::uint64_t total = 0;
  for (std::uint64_t n : counts) {
    if (n > std::numeric_limits<std::uint64_t>::max() - total) {
      throw_invalid("counts total", "overflow", "the sum of the counts must fit in 64 bits");
    }
    total += n;
  }
  if (total == 0) throw_invalid("counts total", 0, "at least one sample is needed");

  // Cells (DESIGN §3 step 6): the outcomes themselves, or for k > K_max the K_max - 1 most
  // frequent outcomes (ties: lower index first) in index order and one cell of the rest.
  const std::size_t k = counts.size();
  std::array<std::uint64_t, kMaxSolveOutcomes> cell_counts{};
  std::vector<std::uint16_t> cell_of;
  int cells = 0;
  if (k <= static_cast<std::size_t>(options.k_max)) {
    cells = static_cast<int>(k);
    std::copy(counts.begin(), counts.end(), cell_counts.begin());
  } else {
    cells = options.k_max;
    std::vector<std::size_t> order(k);
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return counts[a] > counts[b]; });
    std::vector<bool> kept(k, false);
    for (int rank = 0; rank < cells - 1; ++rank) kept[order[static_cast<std::size_t>(rank)]] = true;
    const auto merged_cell = static_cast<std::uint16_t>(cells - 1);
    cell_of.resize(k);
    std::uint16_t next = 0;
    for (std::size_t i = 0; i < k; ++i) {
      cell_of[i] = kept[i] ? next++ : merged_cell;
      cell_counts[cell_of[i]] += counts[i];
    }
  }

  // Step 1: p_i = n_i / N, Bel_i = max(0, p_i - ε/2), Pl_i = min(1, p_i + ε/2).
  const double half_epsilon = 0.5 * options.epsilon;
  std::array<double, kMaxSolveOutcomes> bel{};
  std::array<double, kMaxSolveOutcomes> pl{};
  for (int i = 0; i < cells; ++i) {
    const double p = static_cast<double>(cell_counts[static_cast<std::size_t>(i)]) / static_cast<double>(total);
    bel[static_cast<std::size_t>(i)] = std::max(0.0, p - half_epsilon);
    pl[static_cast<std::size_t>(i)] = std::min(1.0, p + half_epsilon);
  }

  // Steps 2-5: singletons get Bel_i, the sets |θ| >= 2 the solution of Eq. 6.
  std::array<double, kMaxDual> lambda{};
  const auto cell_span = static_cast<std::size_t>(cells);
  const SolveStats stats = solve_eq6(std::span<const double>(bel.data(), cell_span),
                                     std::span<const double>(pl.data(), cell_span), options.method, workspace,
                                     lambda.data());
  const std::size_t masks = std::size_t{1} << cells;
  std::size_t focal = static_cast<std::size_t>(cells) + 1;  // singletons and the frame
  for (std::size_t m = 0; m < masks; ++m) focal += workspace.x[m] != 0.0;
  MassFunction mass(cells);
  mass.reserve(focal);
  for (int i = 0; i < cells; ++i) mass.append_new(FocalSet::singleton(i), bel[static_cast<std::size_t>(i)]);
  for (std::size_t m = 0; m < masks; ++m) {
    if (has_two_bits(m)) mass.append_new(FocalSet{m, 0}, workspace.x[m]);
  }
  if (stats.frame_mass > 0.0) mass.add(mass.frame(), stats.frame_mass);

  // Step 7: Shafer discounting by the confidence.
  mass.discount(confidence);
  return BeliefFunction(std::move(mass), std::move(cell_of), confidence);
}

// ---- BeliefFunction -----------------------------------------------------------------------

BeliefFunction::BeliefFunction(MassFunction mass, std::vector<std::uint16_t> cell_of_outcome, double confidence)
    : mass_(std::move(mass)), cell_of_(std::move(cell_of_outcome)), confidence_(confidence) {
  assert(std::all_of(cell_of_.begin(), cell_of_.end(), [&](std::uint16_t c) { return c < mass_.num_outcomes(); }));
}

std::size_t BeliefFunction::num_outcomes() const noexcept {
  return cell_of_.empty() ? static_cast<std::size_t>(mass_.num_outcomes()) : cell_of_.size();
}

int BeliefFunction::cell_of(std::size_t outcome) const noexcept {
  assert(outcome < num_outcomes());
  return cell_of_.empty() ? static_cast<int>(outcome) : cell_of_[outcome];
}

double BeliefFunction::belief_of(std::size_t outcome) const noexcept {
  const int cell = cell_of(outcome);
  if (!cell_of_.empty() && std::count(cell_of_.begin(), cell_of_.end(), cell_of_[outcome]) >= 2) {
    return 0.0;  // a member of a merged cell is not known to get any of the cell's mass
  }
  return mass_.belief(FocalSet::singleton(cell));
}

double BeliefFunction::plausibility_of(std::size_t outcome) const noexcept {
  return mass_.plausibility(FocalSet::singleton(cell_of(outcome)));
}

namespace {

// Per-cell min and max of the member values (merged belief functions).
void cell_extremes(std::span<const std::uint16_t> cell_of, std::span<const double> values, int cells,
                   std::array<double, kMaxSolveOutcomes>& low, std::array<double, kMaxSolveOutcomes>& high) noexcept {
  std::fill_n(low.begin(), cells, std::numeric_limits<double>::infinity());
  std::fill_n(high.begin(), cells, -std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < cell_of.size(); ++i) {
    low[cell_of[i]] = std::min(low[cell_of[i]], values[i]);
    high[cell_of[i]] = std::max(high[cell_of[i]], values[i]);
  }
}

}  // namespace

Interval BeliefFunction::expectation(std::span<const double> values, double v_min, double v_max) const noexcept {
  assert(values.size() == num_outcomes());
  if (cell_of_.empty()) return mass_.expectation(values, v_min, v_max);
  std::array<double, kMaxSolveOutcomes> low;
  std::array<double, kMaxSolveOutcomes> high;
  cell_extremes(cell_of_, values, num_cells(), low, high);
  const auto cells = static_cast<std::size_t>(num_cells());
  return mass_.expectation(std::span<const double>(low.data(), cells), std::span<const double>(high.data(), cells),
                           v_min, v_max);
}

double BeliefFunction::lower_expectation(std::span<const double> values, double v_min) const noexcept {
  assert(values.size() == num_outcomes());
  if (cell_of_.empty()) return mass_.lower_expectation(values, v_min);
  std::array<double, kMaxSolveOutcomes> low;
  std::array<double, kMaxSolveOutcomes> high;
  cell_extremes(cell_of_, values, num_cells(), low, high);
  return mass_.lower_expectation(std::span<const double>(low.data(), static_cast<std::size_t>(num_cells())), v_min);
}

double BeliefFunction::upper_expectation(std::span<const double> values, double v_max) const noexcept {
  assert(values.size() == num_outcomes());
  if (cell_of_.empty()) return mass_.upper_expectation(values, v_max);
  std::array<double, kMaxSolveOutcomes> low;
  std::array<double, kMaxSolveOutcomes> high;
  cell_extremes(cell_of_, values, num_cells(), low, high);
  return mass_.upper_expectation(std::span<const double>(high.data(), static_cast<std::size_t>(num_cells())), v_max);
}

// ---- Dist2Belief (memo) -------------------------------------------------------------------

Dist2Belief::Dist2Belief(Dist2BeliefOptions options, ConfidenceModel model, std::optional<double> fixed_confidence)
    : options_(options), model_(model), fixed_confidence_(fixed_confidence) {
  options_.validate();
  if (fixed_confidence_ && !(*fixed_confidence_ >= 0.0 && *fixed_confidence_ <= 1.0)) {
    throw_invalid("confidence", *fixed_confidence_, "must be in [0, 1]");
  }
}

double Dist2Belief::confidence_for(std::span<const std::uint64_t> counts) const {
  if (fixed_confidence_) return *fixed_confidence_;
  double samples = 0.0;
  for (std::uint64_t n : counts) samples += static_cast<double>(n);
  // One interval per cell, so a model that depends on k (Hoeffding's union bound) gets the
  // number of cells.
  const int cells = static_cast<int>(std::min<std::size_t>(counts.size(), static_cast<std::size_t>(options_.k_max)));
  return model_.confidence(options_.epsilon, samples, std::max(cells, 1));
}

const BeliefFunction& Dist2Belief::operator()(std::span<const std::uint64_t> counts) {
  key_.assign(counts.begin(), counts.end());
  if (auto found = cache_.find(key_); found != cache_.end()) return found->second;
  BeliefFunction belief = dist2belief(counts, options_, confidence_for(counts));
  return cache_.emplace(key_, std::move(belief)).first->second;
}

std::size_t Dist2Belief::CountsHash::operator()(const std::vector<std::uint64_t>& counts) const noexcept {
  std::uint64_t state = counts.size();
  std::uint64_t hash = splitmix64(state);
  for (std::uint64_t n : counts) {
    state ^= n + 0x9e3779b97f4a7c15ULL + (hash << 6) + (hash >> 2);
    hash ^= splitmix64(state);
  }
  return static_cast<std::size_t>(hash);
}

}  // namespace aags
