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
  std::vector<double> t;  // t_θ = λ_0 + Σ_{i∈θ} λ_i (pseudo-inverse option)
  std::vector<double> x;  // x_θ (zero for |θ| < 2)
  std::vector<double> x_trial;  // x of the line search's trial point
  // A x: cover[0] = Σ_θ x_θ, cover[i] = Σ_{θ ∋ i} x_θ.
  std::array<double, kMaxDual> cover{};
  void ensure(std::size_t masks) {
    if (t.size() >= masks) return;
    t.resize(masks);
    x.resize(masks);
    x_trial.resize(masks);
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

// ---- the dual of the non-negative minimum-norm problem ------------------------------------
//
// g(λ) = Bᵀλ - ½ Σ_θ max(0, t_θ)², t_θ = λ_0 + Σ_{i∈θ} λ_i over |θ| >= 2. Its gradient is
// B - A x(λ) with x = max(0, t), its generalised Hessian -A_S A_Sᵀ over the active sets
// S = {θ : t_θ >= 0}. evaluate_dual gets all three without visiting the 2^k sets one by one:
//
// Split θ into its L = clamp(k/2, 2, 6) low elements (position j < 2^L) and the rest (block h):
// t_θ = t_high[h] + t_low[j] with t_high[h] = λ_0 + Σ_{e ∈ h} λ_e. With t_low sorted
// decreasingly (once per λ, by merging), the active positions of a block are a prefix of
// the sorted order, found by a binary search: its length m_h (t >= -zero, for the Hessian)
// and m_x <= m_h (t > zero, x > 0). Then
//   * the block's high elements collect the block's Σ x = m_x·t_high + Σ_{i<m_x} t_low(i) and
//     its counts (prefix counts of the positions holding each low element);
//   * the low elements see, at sorted index i, the sum of x over the blocks whose prefix
//     covers i (from histograms of m_x, m_h: suffix sums of the count, Σ t_high and
//     Σ t_high² of those blocks), stored by position; sums over the positions holding a
//     (and b) are then one superset-sum transform over the 2^L positions.
// Cost O(2^(k-L)·k² + 2^L·L) per evaluation instead of O(2^k·k) (plus 2^k stores when x is
// wanted). The empty set and the
// singletons, which are not unknowns of Eq. 6, are counted like the rest and then taken out.
//
// A t_θ within the rounding error of its sum λ_0 + Σ λ_i is indistinguishable from 0: x_θ
// is then 0 (so that rounding does not create focal sets of mass ~1e-20, e.g. the triples of
// the unclipped solution, whose t is exactly 0), while θ still counts in the Hessian (a
// valid element of the generalised Hessian at the kink, and it keeps the Hessian of the
// unclipped start, pairs and the triples at 0, non-singular).
constexpr int kMaxLow = 6;  // L <= 6: prefix counts up to 64 fit a byte

struct DualPoint {
  double value = 0.0;     // g(λ)
  double residual = 0.0;  // max_i |(B - A x)_i|
  std::array<double, kMaxDual> gradient{};  // B - A x(λ)
  std::array<double, kMaxDual> cover{};     // A x(λ)
  std::array<std::array<std::uint32_t, kMaxDual>, kMaxDual> counts;  // A_S A_Sᵀ, upper triangle
};

// kByteOfBit[j]: bit a of j moved to byte a (j < 64).
constexpr std::array<std::uint64_t, 64> kByteOfBit = [] {
  std::array<std::uint64_t, 64> table{};
  for (std::size_t j = 0; j < 64; ++j) {
    for (std::size_t a = 0; a < 6; ++a) table[j] |= static_cast<std::uint64_t>((j >> a) & 1u) << (8 * a);
  }
  return table;
}();

// t_low sorted decreasingly, with prefix sums and prefix counts of the positions holding
// each low element (entry m: over the first m).
template <int L>
struct SortedLow {
  static constexpr int kSize = 1 << L;
  std::array<double, kSize> value;
  std::array<std::uint8_t, kSize> position;
  std::array<double, kSize + 1> sum;
  // Prefix counts of the positions holding low element a, in byte a (at most 64 each).
  std::array<std::uint64_t, kSize + 1> with;

  explicit SortedLow(const double* lambda) noexcept {
    // Sorted subset sums by merging: those of elements 0..b-1, and the same plus λ_b.
    std::array<double, kSize> merged_value;
    std::array<std::uint8_t, kSize> merged_position;
    value[0] = 0.0;
    position[0] = 0;
    for (int b = 0; b < L; ++b) {
      const int half = 1 << b;
      const double add = lambda[b + 1];
      int left = 0;
      int right = 0;
      for (int out = 0; out < 2 * half; ++out) {
        const bool take_left =
            right == half || (left < half && value[static_cast<std::size_t>(left)] >= value[static_cast<std::size_t>(right)] + add);
        const int from = take_left ? left++ : right++;
        merged_value[static_cast<std::size_t>(out)] = value[static_cast<std::size_t>(from)] + (take_left ? 0.0 : add);
        merged_position[static_cast<std::size_t>(out)] =
            static_cast<std::uint8_t>(position[static_cast<std::size_t>(from)] | (take_left ? 0 : half));
      }
      std::copy_n(merged_value.begin(), 2 * half, value.begin());
      std::copy_n(merged_position.begin(), 2 * half, position.begin());
    }
    sum[0] = 0.0;
    with[0] = 0;
    for (std::size_t m = 0; m < static_cast<std::size_t>(kSize); ++m) {
      sum[m + 1] = sum[m] + value[m];
      with[m + 1] = with[m] + kByteOfBit[position[m]];
    }
  }
  // The number of sorted values >= threshold.
  int count_at_least(double threshold) const noexcept {
    int m = 0;
    for (int step = kSize; step >= 1; step >>= 1) {
      if (m + step <= kSize && value[static_cast<std::size_t>(m + step - 1)] >= threshold) m += step;
    }
    return m;
  }
};

// F[s] <- Σ_{j ⊇ s} F[j] over the 2^L positions (bit b: add each upper half onto its lower).
template <int L, class T>
void superset_sums(std::array<T, std::size_t{1} << L>& f) noexcept {
  for (std::size_t half = 1; half < f.size(); half <<= 1) {
    for (std::size_t base = 0; base < f.size(); base += 2 * half) {
      for (std::size_t j = 0; j < half; ++j) f[base + j] += f[base + half + j];
    }
  }
}

// The steps of evaluate_dual below are separate functions for reading only: each is
// forced inline, so the evaluation compiles to the one loop nest it was written as (it is
// the hot path of every AAGS backup; bench/belief_bench.cpp).
#define AAGS_DUAL_STEP [[gnu::always_inline]] inline

// |t| below this is 0 (rounding of λ_0 + Σ λ_i; the comment above).
AAGS_DUAL_STEP double dual_zero(int k, const double* lambda) noexcept {
  double magnitude = 0.0;
  for (int i = 0; i < k + 1; ++i) magnitude += std::abs(lambda[i]);
  return 4.0 * std::numeric_limits<double>::epsilon() * magnitude;
}

using HighSums = std::array<double, (std::size_t{1} << (kMaxSolveOutcomes - 4))>;  // blocks <= 2^(16-L)

// t_high[h] = λ_0 + Σ_{e ∈ h} λ_e over the high elements (block h), subset sums by doubling.
template <int L>
AAGS_DUAL_STEP void high_sums(int k, const double* lambda, HighSums& t_high) noexcept {
  t_high[0] = lambda[0];
  for (int b = 0; b < k - L; ++b) {
    const std::size_t half = std::size_t{1} << b;
    for (std::size_t j = 0; j < half; ++j) t_high[half + j] = t_high[j] + lambda[L + b + 1];
  }
}

// Histograms over the prefix lengths: blocks with m_h = m; blocks with m_x = m, their
// Σ t_high and Σ t_high².
template <int L>
struct BlockHistograms {
  std::array<std::uint32_t, (1 << L) + 1> hessian_blocks{};
  std::array<double, (1 << L) + 1> x_blocks{};
  std::array<double, (1 << L) + 1> x_offset{};
  std::array<double, (1 << L) + 1> x_offset_square{};
};

// One block's share of the high elements' rows: Σ x (`total`) into cover, and its
// `sets` = m_h active sets into the Hessian counts of each high element e (with λ_0, with
// itself, with the low elements through the prefix counts, with the other high elements).
template <int L>
AAGS_DUAL_STEP void add_block_to_high_rows(std::size_t block, const SortedLow<L>& low, std::size_t mh, double total,
                                           std::array<double, kMaxDual>& cover, DualPoint& point) noexcept {
  auto& c = point.counts;
  const auto sets = static_cast<std::uint32_t>(mh);
  for (std::size_t high = block; high != 0; high &= high - 1) {
    const auto e = static_cast<std::size_t>(std::countr_zero(high)) + L + 1;  // dual index
    cover[e] += total;
    c[0][e] += sets;
    c[e][e] += sets;
    const std::uint64_t with = low.with[mh];
    for (std::size_t a = 0; a < static_cast<std::size_t>(L); ++a) c[a + 1][e] += (with >> (8 * a)) & 0xFFu;
    for (std::size_t other = high & (high - 1); other != 0; other &= other - 1) {
      c[e][static_cast<std::size_t>(std::countr_zero(other)) + L + 1] += sets;
    }
  }
}

// The pass over the blocks: each block's active prefix (m_h for the Hessian, m_x <= m_h for
// x > 0) by binary search, its rows of the high elements, the histograms the low elements
// need, and x(λ) of the block when asked for.
template <int L>
AAGS_DUAL_STEP void accumulate_blocks(int k, const SortedLow<L>& low, const HighSums& t_high, double zero,
                                      std::array<double, kMaxDual>& cover, BlockHistograms<L>& histograms,
                                      DualPoint& point, double* x_out) noexcept {
  constexpr int kSize = 1 << L;
  const std::size_t blocks = std::size_t{1} << (k - L);
  for (std::size_t block = 0; block < blocks; ++block) {
    const double offset = t_high[block];
    double* x_block = x_out != nullptr ? x_out + (block << L) : nullptr;
    const int in_hessian = low.count_at_least(-zero - offset);
    if (in_hessian == 0) {
      if (x_block != nullptr) std::fill_n(x_block, kSize, 0.0);
      continue;
    }
    int positive = in_hessian;
    while (positive > 0 && !(low.value[static_cast<std::size_t>(positive) - 1] > zero - offset)) --positive;
    const auto mh = static_cast<std::size_t>(in_hessian);
    const auto mx = static_cast<std::size_t>(positive);
    ++histograms.hessian_blocks[mh];
    histograms.x_blocks[mx] += 1.0;
    histograms.x_offset[mx] += offset;
    histograms.x_offset_square[mx] += offset * offset;
    const double total = static_cast<double>(positive) * offset + low.sum[mx];
    add_block_to_high_rows<L>(block, low, mh, total, cover, point);
    if (x_block != nullptr) {
      for (std::size_t m = 0; m < static_cast<std::size_t>(kSize); ++m) {
        x_block[low.position[m]] = m < mx ? offset + low.value[m] : 0.0;
      }
    }
  }
}

// The low elements' rows: per sorted index, the blocks whose prefix covers it (suffix sums
// of the histograms), stored by position, then one superset-sum transform; returns Σ x².
template <int L>
AAGS_DUAL_STEP double add_low_rows(const SortedLow<L>& low, const BlockHistograms<L>& histograms,
                                   std::array<double, kMaxDual>& cover, DualPoint& point) noexcept {
  constexpr int kSize = 1 << L;
  auto& c = point.counts;
  std::array<std::uint32_t, kSize> hessian_at{};  // by position
  std::array<double, kSize> x_at{};               // Σ x over blocks, by position
  double square = 0.0;
  std::uint32_t hessian_running = 0;
  double count_running = 0.0;
  double offset_running = 0.0;
  double offset_square_running = 0.0;
  for (int i = kSize - 1; i >= 0; --i) {
    const auto index = static_cast<std::size_t>(i);
    hessian_running += histograms.hessian_blocks[index + 1];
    count_running += histograms.x_blocks[index + 1];
    offset_running += histograms.x_offset[index + 1];
    offset_square_running += histograms.x_offset_square[index + 1];
    const double v = low.value[index];
    hessian_at[low.position[index]] = hessian_running;
    x_at[low.position[index]] = count_running * v + offset_running;
    square += count_running * v * v + 2.0 * v * offset_running + offset_square_running;
  }
  superset_sums<L>(hessian_at);
  superset_sums<L>(x_at);
  cover[0] = x_at[0];
  c[0][0] = hessian_at[0];
  for (std::size_t a = 0; a < static_cast<std::size_t>(L); ++a) {
    cover[a + 1] = x_at[std::size_t{1} << a];
    c[0][a + 1] = c[a + 1][a + 1] = hessian_at[std::size_t{1} << a];
    for (std::size_t b = a + 1; b < static_cast<std::size_t>(L); ++b) {
      c[a + 1][b + 1] = hessian_at[(std::size_t{1} << a) | (std::size_t{1} << b)];
    }
  }
  // (x_at[0] and hessian_at[0] sum over every block and position: Σ x and |S|.)
  return square;
}

// Takes out the empty set and the singletons (dual index i, 0 for the empty set), which
// are not unknowns of Eq. 6, deciding their activity by the same comparisons as the blocks.
template <int L>
AAGS_DUAL_STEP void remove_empty_and_singletons(int k, const double* lambda, const HighSums& t_high, double zero,
                                                double& square, std::array<double, kMaxDual>& cover, DualPoint& point,
                                                double* x_out) noexcept {
  auto& c = point.counts;
  for (int i = 0; i <= k; ++i) {
    const std::size_t mask = i == 0 ? 0 : std::size_t{1} << (i - 1);
    const double offset = t_high[mask >> L];
    const double t_low = i >= 1 && i <= L ? lambda[i] : 0.0;
    if (!(t_low >= -zero - offset)) continue;
    const double x = t_low > zero - offset ? offset + t_low : 0.0;
    square -= x * x;
    cover[0] -= x;
    c[0][0] -= 1;
    if (i > 0) {
      cover[static_cast<std::size_t>(i)] -= x;
      c[0][static_cast<std::size_t>(i)] -= 1;
      c[static_cast<std::size_t>(i)][static_cast<std::size_t>(i)] -= 1;
    }
    if (x_out != nullptr) x_out[mask] = 0.0;
  }
}

template <int L>
void evaluate_dual(int k, const double* lambda, const double* rhs, DualPoint& point, double* x_out) noexcept {
  const int n = k + 1;
  const double zero = dual_zero(k, lambda);
  const SortedLow<L> low(lambda);
  HighSums t_high;
  high_sums<L>(k, lambda, t_high);
  for (int i = 0; i < n; ++i) std::fill_n(point.counts[static_cast<std::size_t>(i)].begin() + i, n - i, 0u);
  std::array<double, kMaxDual> cover{};
  BlockHistograms<L> histograms;
  accumulate_blocks<L>(k, low, t_high, zero, cover, histograms, point, x_out);
  double square = add_low_rows<L>(low, histograms, cover, point);
  remove_empty_and_singletons<L>(k, lambda, t_high, zero, square, cover, point, x_out);

  // g(λ) = Bᵀλ - ½ Σ x², its gradient B - A x and the residual max |B - A x|.
  double value = -0.5 * square;
  double residual = 0.0;
  for (int i = 0; i < n; ++i) {
    value += rhs[i] * lambda[i];
    point.gradient[static_cast<std::size_t>(i)] = rhs[i] - cover[static_cast<std::size_t>(i)];
    residual = std::max(residual, std::abs(point.gradient[static_cast<std::size_t>(i)]));
  }
  point.cover = cover;
  point.value = value;
  point.residual = residual;
}
#undef AAGS_DUAL_STEP

// Evaluates the dual at λ (k >= 4); with x_out, also writes x(λ) by mask (2^k entries).
void evaluate_dual(int k, const double* lambda, const double* rhs, DualPoint& point, double* x_out) noexcept {
  switch (std::clamp(k / 2, 2, kMaxLow)) {  // L ≈ k/2 balances the 2^L table and the 2^(k-L) blocks
    case 2: evaluate_dual<2>(k, lambda, rhs, point, x_out); break;
    case 3: evaluate_dual<3>(k, lambda, rhs, point, x_out); break;
    case 4: evaluate_dual<4>(k, lambda, rhs, point, x_out); break;
    case 5: evaluate_dual<5>(k, lambda, rhs, point, x_out); break;
    default: evaluate_dual<6>(k, lambda, rhs, point, x_out); break;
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

using SmallMatrix = std::array<std::array<double, kMaxDual>, kMaxDual>;

// H s = g for the symmetric n × n H (n = k + 1 <= 17) by a hand-written Cholesky H = L Lᵀ
// and the two triangular solves (for these tiny systems the generic library kernels cost
// more than the arithmetic). Returns false, leaving `step` undefined, when a pivot falls to
// 1e-9 of its diagonal entry or below: H is then singular to working precision (an active
// set whose rows A_S are dependent, e.g. pairs only) and needs regularising.
bool solve_cholesky(int n, const SmallMatrix& h, const double* g, double* step) noexcept {
  SmallMatrix lower;  // lower[i][j] = L_ij, j <= i (only these are set)
  for (int j = 0; j < n; ++j) {
    auto& row_j = lower[static_cast<std::size_t>(j)];
    double diagonal = h[static_cast<std::size_t>(j)][static_cast<std::size_t>(j)];
    for (int p = 0; p < j; ++p) diagonal -= row_j[static_cast<std::size_t>(p)] * row_j[static_cast<std::size_t>(p)];
    if (!(diagonal > 1e-9 * h[static_cast<std::size_t>(j)][static_cast<std::size_t>(j)])) return false;
    const double pivot = std::sqrt(diagonal);
    row_j[static_cast<std::size_t>(j)] = pivot;
    for (int i = j + 1; i < n; ++i) {
      auto& row_i = lower[static_cast<std::size_t>(i)];
      double v = h[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
      for (int p = 0; p < j; ++p) v -= row_i[static_cast<std::size_t>(p)] * row_j[static_cast<std::size_t>(p)];
      row_i[static_cast<std::size_t>(j)] = v / pivot;
    }
  }
  for (int i = 0; i < n; ++i) {  // L y = g
    const auto& row_i = lower[static_cast<std::size_t>(i)];
    double v = g[i];
    for (int p = 0; p < i; ++p) v -= row_i[static_cast<std::size_t>(p)] * step[p];
    step[i] = v / row_i[static_cast<std::size_t>(i)];
  }
  for (int i = n - 1; i >= 0; --i) {  // Lᵀ s = y
    double v = step[i];
    for (int p = i + 1; p < n; ++p) v -= lower[static_cast<std::size_t>(p)][static_cast<std::size_t>(i)] * step[p];
    step[i] = v / lower[static_cast<std::size_t>(i)][static_cast<std::size_t>(i)];
  }
  return true;
}

// The Newton direction at `point`: H s = ∇g with H = A_S A_Sᵀ. A singular H (dependent
// active rows) is regularised, Levenberg style, by μ = 1e-12 (1 + H_00) + residual, which
// vanishes with the residual; Eigen's LDLT is the last resort should rounding leave even
// that numerically indefinite.
void newton_direction(int n, const DualPoint& point, double* step) {
  SmallMatrix h;
  for (int i = 0; i < n; ++i) {
    for (int j = i; j < n; ++j) {
      h[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] = h[static_cast<std::size_t>(j)][static_cast<std::size_t>(i)] =
          static_cast<double>(point.counts[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)]);
    }
  }
  if (solve_cholesky(n, h, point.gradient.data(), step)) return;
  const double mu = 1e-12 * (1.0 + h[0][0]) + point.residual;
  for (int i = 0; i < n; ++i) h[static_cast<std::size_t>(i)][static_cast<std::size_t>(i)] += mu;
  if (solve_cholesky(n, h, point.gradient.data(), step)) return;
  DualMatrix matrix(n, n);
  DualVector gradient(n);
  for (int i = 0; i < n; ++i) {
    gradient(i) = point.gradient[static_cast<std::size_t>(i)];
    for (int j = 0; j < n; ++j) matrix(i, j) = h[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
  }
  const DualVector solution = matrix.ldlt().solve(gradient);
  for (int i = 0; i < n; ++i) step[i] = solution(i);
}

const DualMatrix& gram_pseudo_inverse(int k);

// Semismooth Newton on the dual of min ½||x||² s.t. A x = B, x >= 0 (see the header), with
// the full Newton step whenever it is an Armijo ascent step or halves the residual, else
// backtracking. On a fixed active set the dual is quadratic, so once the active set of the
// solution is reached one step lands on it (the Hessian is not regularised unless
// singular). Leaves x in w.x, A x in w.cover and λ in lambda[0..k].
SolveStats solve_nonnegative(int k, const double* rhs, Workspace& w, double* lambda) {
  const int n = k + 1;
  // Start. Without clipping (Σ_i d_i = 2r for the intervals of docs/ALGORITHMS.md §3 step 1, k >= 3:
  // every feasible x lives on pairs) the solution is x_pair = c = 2r / (k (k-1)), whose dual
  // λ_0 = 3c, λ_i = -c gives t_pair = c, t_triple = 0, t_larger < 0: exact at once. Otherwise
  // the dual of the minimum-norm solution without the sign constraint, (A Aᵀ)⁺ B, which is
  // exact whenever that solution has no negative mass (often so for small k when clipped).
  double demand = 0.0;
  for (int i = 1; i <= k; ++i) demand += rhs[i];
  if (std::abs(demand - 2.0 * rhs[0]) <= 1e-14) {
    const double c = rhs[0] / (0.5 * k * (k - 1));
    lambda[0] = 3.0 * c;
    for (int i = 1; i <= k; ++i) lambda[i] = -c;
  } else {
    const DualMatrix& inverse = gram_pseudo_inverse(k);
    for (int i = 0; i < n; ++i) {
      lambda[i] = 0.0;
      for (int j = 0; j < n; ++j) lambda[i] += inverse(i, j) * rhs[j];
    }
  }

  // Two points, the current and the trial, whose x live in w.x and w.x_trial.
  std::array<DualPoint, 2> points;
  DualPoint* current = &points[0];
  DualPoint* trial_point = &points[1];
  // x is written at every evaluation for small k (2^k stores cost less than one more
  // evaluation), else once at the end.
  const bool track_x = k <= 7;
  evaluate_dual(k, lambda, rhs, *current, track_x ? w.x.data() : nullptr);
  SolveStats stats;
  std::array<double, kMaxDual> step{};
  std::array<double, kMaxDual> trial{};
  for (; stats.iterations < kMaxNewtonIterations && current->residual > kNewtonTarget; ++stats.iterations) {
    newton_direction(n, *current, step.data());
    double slope = 0.0;  // > 0: ascent direction of g
    for (int i = 0; i < n; ++i) slope += current->gradient[static_cast<std::size_t>(i)] * step[static_cast<std::size_t>(i)];
    bool accepted = false;
    double s = 1.0;
    for (int halving = 0; halving < kMaxLineSearchHalvings && !accepted; ++halving, s *= 0.5) {
      for (int i = 0; i < n; ++i) trial[static_cast<std::size_t>(i)] = lambda[i] + s * step[static_cast<std::size_t>(i)];
      evaluate_dual(k, trial.data(), rhs, *trial_point, track_x ? w.x_trial.data() : nullptr);
      // The full step is also taken when it halves the residual: near the solution the
      // increase of g is below its rounding, while the residual still shows progress.
      accepted = trial_point->value >= current->value + 1e-4 * s * slope ||
                 (s == 1.0 && trial_point->residual <= 0.5 * current->residual);
    }
    if (!accepted) break;  // no progress possible at this precision
    std::copy_n(trial.begin(), n, lambda);
    std::swap(current, trial_point);
    w.x.swap(w.x_trial);
  }
  if (!track_x) evaluate_dual(k, lambda, rhs, *current, w.x.data());
  std::copy_n(current->cover.begin(), n, w.cover.begin());
  stats.residual = current->residual;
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
    // No unknowns: the mass Eq. 6 cannot place goes to the frame (docs/ALGORITHMS.md §3 step 5).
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
    // Guard (never reached for intervals built as in docs/ALGORITHMS.md §3 step 1, see the tests):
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

const std::vector<std::string>& dist2belief_method_names() {
  static const std::vector<std::string> names{"nonneg", "pinv"};  // Dist2BeliefMethod order
  return names;
}

std::string_view dist2belief_method_name(Dist2BeliefMethod method) noexcept {
  return dist2belief_method_names()[method == Dist2BeliefMethod::kPseudoInverse ? 1 : 0];
}

Dist2BeliefMethod dist2belief_method_from_name(std::string_view name, std::string_view field) {
  const auto& names = dist2belief_method_names();
  if (name == names[0]) return Dist2BeliefMethod::kNonNegative;
  if (name == names[1]) return Dist2BeliefMethod::kPseudoInverse;
  const std::vector<std::string_view> allowed(names.begin(), names.end());
  throw_invalid(field, std::string(name), "expected one of nonneg, pinv" + did_you_mean(name, allowed));
}

void Dist2BeliefOptions::validate() const {
  if (!(epsilon > 0.0 && epsilon <= 1.0)) throw_invalid("epsilon", epsilon, "must be in (0, 1]");
  if (k_max < 2 || k_max > kMaxSolveOutcomes) throw_invalid("k_max", k_max, "must be in 2..16");
  if (method != Dist2BeliefMethod::kNonNegative && method != Dist2BeliefMethod::kPseudoInverse) {
    throw_invalid("method", static_cast<int>(method), "must be nonneg or pinv");
  }
}

BeliefFunction dist2belief(std::span<const std::uint64_t> counts, const Dist2BeliefOptions& options,
                           double confidence) {
  if (!(confidence >= 0.0 && confidence <= 1.0)) throw_invalid("confidence", confidence, "must be in [0, 1]");
  return dist2belief(counts, options, BeliefParameters{.half_width = 0.5 * options.epsilon, .confidence = confidence});
}

BeliefFunction dist2belief(std::span<const std::uint64_t> counts, const Dist2BeliefOptions& options,
                           const BeliefParameters& parameters) {
  options.validate();
  const double confidence = parameters.confidence;
  if (!(confidence >= 0.0 && confidence <= 1.0)) throw_invalid("confidence", confidence, "must be in [0, 1]");
  if (!(parameters.half_width >= 0.0 && parameters.half_width <= 1.0)) {
    throw_invalid("half_width", parameters.half_width, "must be in [0, 1]");
  }
  if (!(parameters.idm_strength >= 0.0) || !std::isfinite(parameters.idm_strength)) {
    throw_invalid("idm_strength", parameters.idm_strength, "must be a finite number >= 0");
  }
  if (parameters.released_frame &&
      !(parameters.released_frame_mass >= 0.0 && parameters.released_frame_mass <= 1.0)) {
    throw_invalid("released_frame_mass", parameters.released_frame_mass, "must be in [0, 1]");
  }
  if (counts.empty()) throw_invalid("counts.size()", 0, "at least one outcome count is needed");
  std::uint64_t total = 0;
  for (std::uint64_t n : counts) {
    if (n > std::numeric_limits<std::uint64_t>::max() - total) {
      throw_invalid("counts total", "overflow", "the sum of the counts must fit in 64 bits");
    }
    total += n;
  }
  if (total == 0) throw_invalid("counts total", 0, "at least one sample is needed");

  // Cells (docs/ALGORITHMS.md §3 step 6): the outcomes themselves, or for k > K_max the K_max - 1 most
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

  // Imprecise Dirichlet model (BeliefMode::kImpreciseDirichlet): cell c gets n_c/(N + s),
  // the frame s/(N + s); no interval, no discount.
  if (parameters.idm_strength > 0.0) {
    const double denominator = static_cast<double>(total) + parameters.idm_strength;
    MassFunction mass(cells);
    mass.reserve(static_cast<std::size_t>(cells) + 1);
    for (int c = 0; c < cells; ++c) {
      const auto n = cell_counts[static_cast<std::size_t>(c)];
      if (n > 0) mass.append_new(FocalSet::singleton(c), static_cast<double>(n) / denominator);
    }
    mass.add(mass.frame(), parameters.idm_strength / denominator);
    return BeliefFunction(std::move(mass), std::move(cell_of), 1.0);
  }

  // released_frame, one cell: the singleton gets c and the frame 1 - c, no interval
  // (ambiguity_toolbox.py, generate_bf_conf, its len(_dist) == 1 branch).
  if (parameters.released_frame && cells == 1) {
    MassFunction mass(1);
    if (confidence > 0.0) mass.append_new(FocalSet::singleton(0), confidence);
    if (confidence < 1.0) mass.add(mass.frame(), 1.0 - confidence);
    return BeliefFunction(std::move(mass), std::move(cell_of), confidence);
  }

  // Step 1: p_i = n_i / N, Bel_i = max(0, p_i - h), Pl_i = min(1, p_i + h); h = ε/2 in the
  // paper (the variants choose h: BeliefParameters).
  const double half_epsilon = parameters.half_width;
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
  if (parameters.released_frame) {
    // released_frame, k >= 2 (generate_bf_conf): singletons Bel_i, sets (1 - c_req)·x_θ,
    // frame c_req, all divided by their total S when S > 1. Mass steps 3-5 could not place
    // counts with the sets.
    const double frame = parameters.released_frame_mass;
    const double set_scale = 1.0 - frame;
    double total = frame + set_scale * stats.frame_mass;
    for (int i = 0; i < cells; ++i) total += bel[static_cast<std::size_t>(i)];
    for (std::size_t m = 0; m < masks; ++m) {
      if (has_two_bits(m)) total += set_scale * workspace.x[m];
    }
    const double scale = total > 1.0 ? 1.0 / total : 1.0;
    for (int i = 0; i < cells; ++i) {
      const double b = bel[static_cast<std::size_t>(i)] * scale;
      if (b != 0.0) mass.append_new(FocalSet::singleton(i), b);
    }
    for (std::size_t m = 0; m < masks; ++m) {
      const double x = workspace.x[m] * set_scale * scale;
      if (x != 0.0 && has_two_bits(m)) mass.append_new(FocalSet{m, 0}, x);
    }
    const double frame_mass = (frame + set_scale * stats.frame_mass) * scale;
    if (frame_mass != 0.0) mass.add(mass.frame(), frame_mass);
    return BeliefFunction(std::move(mass), std::move(cell_of), confidence);
  }
  for (int i = 0; i < cells; ++i) mass.append_new(FocalSet::singleton(i), bel[static_cast<std::size_t>(i)]);
  for (std::size_t m = 0; m < masks; ++m) {
    if (workspace.x[m] != 0.0 && has_two_bits(m)) mass.append_new(FocalSet{m, 0}, workspace.x[m]);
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

// A merged cell's value: the min of its members' lower values (low) and the max of their
// upper values (high).
void cell_extremes(std::span<const std::uint16_t> cell_of, std::span<const double> lower_values,
                   std::span<const double> upper_values, int cells, std::array<double, kMaxSolveOutcomes>& low,
                   std::array<double, kMaxSolveOutcomes>& high) noexcept {
  std::fill_n(low.begin(), cells, std::numeric_limits<double>::infinity());
  std::fill_n(high.begin(), cells, -std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < cell_of.size(); ++i) {
    low[cell_of[i]] = std::min(low[cell_of[i]], lower_values[i]);
    high[cell_of[i]] = std::max(high[cell_of[i]], upper_values[i]);
  }
}

}  // namespace

Interval BeliefFunction::expectation(std::span<const double> values, double v_min, double v_max) const noexcept {
  return expectation(values, values, v_min, v_max);
}

Interval BeliefFunction::expectation(std::span<const double> lower_values, std::span<const double> upper_values,
                                     double v_min, double v_max) const noexcept {
  assert(lower_values.size() == num_outcomes() && upper_values.size() == num_outcomes());
  if (cell_of_.empty()) return mass_.expectation(lower_values, upper_values, v_min, v_max);
  std::array<double, kMaxSolveOutcomes> low;
  std::array<double, kMaxSolveOutcomes> high;
  cell_extremes(cell_of_, lower_values, upper_values, num_cells(), low, high);
  const auto cells = static_cast<std::size_t>(num_cells());
  return mass_.expectation(std::span<const double>(low.data(), cells), std::span<const double>(high.data(), cells),
                           v_min, v_max);
}

double BeliefFunction::lower_expectation(std::span<const double> values, double v_min) const noexcept {
  assert(values.size() == num_outcomes());
  if (cell_of_.empty()) return mass_.lower_expectation(values, v_min);
  std::array<double, kMaxSolveOutcomes> low;
  std::array<double, kMaxSolveOutcomes> high;
  cell_extremes(cell_of_, values, values, num_cells(), low, high);
  return mass_.lower_expectation(std::span<const double>(low.data(), static_cast<std::size_t>(num_cells())), v_min);
}

double BeliefFunction::upper_expectation(std::span<const double> values, double v_max) const noexcept {
  assert(values.size() == num_outcomes());
  if (cell_of_.empty()) return mass_.upper_expectation(values, v_max);
  std::array<double, kMaxSolveOutcomes> low;
  std::array<double, kMaxSolveOutcomes> high;
  cell_extremes(cell_of_, values, values, num_cells(), low, high);
  return mass_.upper_expectation(std::span<const double>(high.data(), static_cast<std::size_t>(num_cells())), v_max);
}

// ---- Variants ------------------------------------------------------------------------------

const std::vector<std::string>& confidence_outcomes_names() {
  static const std::vector<std::string> names{"two", "k_max", "observed"};  // ConfidenceOutcomes order
  return names;
}

ConfidenceOutcomes confidence_outcomes_from_name(std::string_view name, std::string_view field) {
  const auto& names = confidence_outcomes_names();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return static_cast<ConfidenceOutcomes>(i);
  }
  const std::vector<std::string_view> allowed(names.begin(), names.end());
  throw_invalid(field, std::string(name), "expected one of two, k_max, observed" + did_you_mean(name, allowed));
}

int confidence_outcomes_for(ConfidenceOutcomes rule, int cells, int k_max) noexcept {
  switch (rule) {
    case ConfidenceOutcomes::kTwo: return 2;
    case ConfidenceOutcomes::kKMax: return k_max;
    case ConfidenceOutcomes::kObserved: return std::clamp(cells, 1, k_max);
  }
  return 2;
}

const std::vector<std::string>& belief_mode_names() {
  static const std::vector<std::string> names{"fixed_epsilon", "fixed_confidence", "imprecise_dirichlet"};  // BeliefMode order
  return names;
}

BeliefMode belief_mode_from_name(std::string_view name, std::string_view field) {
  const auto& names = belief_mode_names();
  if (name == names[0]) return BeliefMode::kFixedEpsilon;
  if (name == names[1]) return BeliefMode::kFixedConfidence;
  if (name == names[2]) return BeliefMode::kImpreciseDirichlet;
  const std::vector<std::string_view> allowed(names.begin(), names.end());
  throw_invalid(field, std::string(name),
                "expected one of fixed_epsilon, fixed_confidence, imprecise_dirichlet" + did_you_mean(name, allowed));
}

void BeliefRules::validate() const {
  if (!(required_confidence > 0.0 && required_confidence < 1.0)) {
    throw_invalid("confidence", required_confidence, "must be in (0, 1)");
  }
  if (!(idm_strength > 0.0) || !std::isfinite(idm_strength)) {
    throw_invalid("idm_strength", idm_strength, "must be a finite number > 0");
  }
  if (mode != BeliefMode::kFixedEpsilon && (released_frame || released_intervals)) {
    throw_invalid("belief", belief_mode_names()[static_cast<std::size_t>(mode)],
                  std::string("cannot be combined with ") + (released_frame ? "released_frame" : "released_intervals") +
                      " = true (both decide the interval width and the frame); use fixed_epsilon");
  }
}

double released_accuracy(double required_confidence, double samples) {
  if (!(samples > 0.0) || !std::isfinite(samples)) throw_invalid("samples", samples, "expected a finite number > 0");
  if (!(required_confidence > 0.0 && required_confidence < 1.0)) {
    throw_invalid("confidence", required_confidence, "must be in (0, 1)");
  }
  // get_accuracy(_delta = c_req, _t = N, a = 0.05), step by step (ambiguity_toolbox.py).
  const double numerator = -std::log(1.0 / ((2.0 / 3.0) * (1.0 - required_confidence + 0.5)) - 1.0);
  double epsilon = 0.0;
  double change = std::numeric_limits<double>::infinity();
  for (int step = 0; step < 1'000'000 && std::abs(change) > 0.05; ++step) {
    const double base = (2.0 / 3.0) * (1.0 - epsilon);
    if (!(base > 0.0)) return 1.0;  // the released code would divide by zero or take a log of < 0
    const double log_term = std::log(1.0 / base + 0.5);
    const double e = numerator / (samples * log_term * log_term);
    if (!std::isfinite(e)) return e > 0.0 ? 1.0 : 0.0;
    change = e - epsilon;
    epsilon += 0.05 * change;
  }
  return std::clamp(epsilon, 0.0, 1.0);
}

// ---- Dist2Belief (memo) -------------------------------------------------------------------

Dist2Belief::Dist2Belief(Dist2BeliefOptions options, ConfidenceModel model, std::optional<double> fixed_confidence,
                         BeliefRules rules)
    : options_(options), model_(model), fixed_confidence_(fixed_confidence), rules_(rules) {
  options_.validate();
  rules_.validate();
  if (fixed_confidence_ && !(*fixed_confidence_ >= 0.0 && *fixed_confidence_ <= 1.0)) {
    throw_invalid("confidence", *fixed_confidence_, "must be in [0, 1]");
  }
}

int Dist2Belief::model_outcomes_for(std::span<const std::uint64_t> counts) const noexcept {
  // One interval per cell, so the observed rule gives a k-dependent model (Hoeffding's
  // union bound, the calibrated table) the number of cells.
  const int cells = static_cast<int>(std::min<std::size_t>(counts.size(), static_cast<std::size_t>(options_.k_max)));
  return confidence_outcomes_for(rules_.outcomes, std::max(cells, 1), options_.k_max);
}

BeliefParameters Dist2Belief::parameters_for(std::span<const std::uint64_t> counts) const {
  double samples = 0.0;
  for (std::uint64_t n : counts) samples += static_cast<double>(n);
  const int k = model_outcomes_for(counts);
  BeliefParameters parameters;
  parameters.half_width = 0.5 * options_.epsilon;
  parameters.released_frame = rules_.released_frame;
  parameters.released_frame_mass = rules_.required_confidence;
  if (rules_.released_intervals && samples > 0.0) {
    parameters.half_width = released_accuracy(rules_.required_confidence, samples);
  }
  if (rules_.mode == BeliefMode::kImpreciseDirichlet) {
    parameters.idm_strength = rules_.idm_strength;
    parameters.confidence = 1.0;
  } else if (fixed_confidence_) {
    parameters.confidence = *fixed_confidence_;
  } else if (rules_.mode == BeliefMode::kFixedConfidence) {
    // ε(c_req, N, k) from the model's exact inverse; while none <= 1 exists, ε = 1 and the
    // discount c(1, N, k)/c_req < 1 (continuous at the N where ε = 1 first reaches c_req).
    const double c_req = rules_.required_confidence;
    const std::optional<double> epsilon = samples > 0.0 ? model_.epsilon_for(c_req, samples, k) : std::nullopt;
    if (epsilon && *epsilon <= 1.0) {
      parameters.half_width = 0.5 * *epsilon;
      parameters.confidence = 1.0;
    } else {
      parameters.half_width = 0.5;
      parameters.confidence = std::min(1.0, model_.confidence(1.0, samples, k) / c_req);
    }
  } else {
    parameters.confidence = model_.confidence(options_.epsilon, samples, k);
  }
  return parameters;
}

double Dist2Belief::confidence_for(std::span<const std::uint64_t> counts) const {
  return parameters_for(counts).confidence;
}

const BeliefFunction& Dist2Belief::operator()(std::span<const std::uint64_t> counts) {
  key_.assign(counts.begin(), counts.end());
  if (auto found = cache_.find(key_); found != cache_.end()) return found->second;
  BeliefFunction belief = dist2belief(counts, options_, parameters_for(counts));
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
