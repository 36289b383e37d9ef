#pragma once
// The project's random number generator and its samplers.
//
// Every random draw in aags goes through `Rng`, which the caller owns and passes in: no
// global generator, and no generator stored in a model. The samplers below are written
// here rather than taken from <random>, whose distributions differ between standard
// libraries: a seed must give the same numbers on every platform.
//
// Generator: xoshiro256** (Blackman & Vigna, "Scrambled linear pseudorandom number
// generators", 2021), seeded through SplitMix64 so that any 64-bit seed is a good seed.

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <vector>

namespace aags {

// One step of SplitMix64 (Steele, Lea & Flood 2014): a bijective 64-bit mixer.
constexpr std::uint64_t splitmix64(std::uint64_t& state) noexcept {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// Seed of an independent stream: (master seed, index, index, ...) -> seed. Used so that,
// for instance, trial i of a study draws its problem from derive_seed(master, {i}) and the
// planner entry j of that trial from derive_seed(master, {i, j}), whatever the thread count.
constexpr std::uint64_t derive_seed(std::uint64_t master, std::initializer_list<std::uint64_t> path) noexcept {
  std::uint64_t state = master;
  std::uint64_t seed = splitmix64(state);
  for (std::uint64_t index : path) {
    state = seed ^ (index + 0x632be59bd9b4e019ULL);
    seed = splitmix64(state);
    seed = splitmix64(state) ^ (seed << 1);
  }
  return seed;
}

// 128-bit product for the multiply-shift integer sampler (GCC and Clang).
__extension__ using uint128_t = unsigned __int128;

class Rng {
 public:
  using result_type = std::uint64_t;

  explicit constexpr Rng(std::uint64_t seed = 0) noexcept { reseed(seed); }

  constexpr void reseed(std::uint64_t seed) noexcept {
    std::uint64_t sm = seed;
    for (auto& word : state_) word = splitmix64(sm);
  }

  // A generator in the given raw xoshiro256** state (not all zero), bypassing SplitMix64;
  // for checking the generator against the reference implementation's published outputs.
  static constexpr Rng from_state(const std::array<std::uint64_t, 4>& state) noexcept {
    Rng rng;
    rng.state_ = state;
    return rng;
  }

  static constexpr result_type min() noexcept { return 0; }
  static constexpr result_type max() noexcept { return std::numeric_limits<result_type>::max(); }

  // Next 64 random bits (xoshiro256**).
  constexpr result_type operator()() noexcept {
    const std::uint64_t result = rotl(state_[1] * 5, 7) * 9;
    const std::uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = rotl(state_[3], 45);
    return result;
  }

  // Uniform double in [0, 1), 53 random bits.
  constexpr double uniform() noexcept { return static_cast<double>((*this)() >> 11) * 0x1.0p-53; }

  // Uniform integer in [0, n), n >= 1, without modulo bias (Lemire 2019, multiply-shift
  // with rejection).
  constexpr std::uint64_t integer(std::uint64_t n) noexcept {
    assert(n >= 1);
    uint128_t product = static_cast<uint128_t>((*this)()) * n;
    auto low = static_cast<std::uint64_t>(product);
    if (low < n) {
      const std::uint64_t threshold = (0 - n) % n;
      while (low < threshold) {
        product = static_cast<uint128_t>((*this)()) * n;
        low = static_cast<std::uint64_t>(product);
      }
    }
    return static_cast<std::uint64_t>(product >> 64);
  }

  // True with probability p (p <= 0: never, p >= 1: always).
  constexpr bool bernoulli(double p) noexcept { return uniform() < p; }

  // Number of failures before the first success of Bernoulli(p) trials, 0 < p <= 1, by
  // inversion: floor(log(U) / log(1 - p)) with U in (0, 1]. Used to skip over the cells
  // that do not change (the gaps between successes of a Bernoulli sequence).
  // p <= 0 (no success ever) gives the largest std::uint64_t.
  std::uint64_t geometric(double p) noexcept {
    if (p >= 1.0) return 0;
    if (!(p > 0.0)) return std::numeric_limits<std::uint64_t>::max();
    const double u = 1.0 - uniform();  // (0, 1]
    const double gap = std::floor(std::log(u) / std::log1p(-p));
    return gap >= 1.8e19 ? std::numeric_limits<std::uint64_t>::max() : static_cast<std::uint64_t>(gap);
  }

  // Standard exponential variate, by inversion.
  double exponential() noexcept { return -std::log(1.0 - uniform()); }

 private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) noexcept { return (x << k) | (x >> (64 - k)); }
  std::array<std::uint64_t, 4> state_{};
};

// Exact sampler of Binomial(n, p) by inversion of a table of its distribution function,
// built once (O(n)) and then sampled with one uniform and a binary search. Used where n and
// p are fixed for a whole run, such as the number of wind cells that change in one sailing
// step (docs/ALGORITHMS.md §8): given that count, which cells change is a uniform subset.
// The table is built from the mode outwards with the ratio
//   P(k+1)/P(k) = (n-k)/(k+1) · p/(1-p),
// using only +, *, / (no libm), so it is the same on every IEEE-754 platform and never
// underflows at the mode, even for n in the thousands.
class BinomialSampler {
 public:
  BinomialSampler() : BinomialSampler(0, 0.0) {}
  BinomialSampler(std::uint32_t n, double p) : n_(n), p_(p) {
    assert(p >= 0.0 && p <= 1.0);
    if (p <= 0.0 || p >= 1.0 || n == 0) return;  // degenerate: always 0 or always n
    const auto mode = static_cast<std::uint32_t>(std::min<double>(n, std::floor((n + 1) * p)));
    std::vector<double> mass(n + 1, 0.0);
    mass[mode] = 1.0;
    const double odds = p / (1.0 - p);
    for (std::uint32_t k = mode; k < n; ++k) mass[k + 1] = mass[k] * (static_cast<double>(n - k) / (k + 1)) * odds;
    for (std::uint32_t k = mode; k > 0; --k) mass[k - 1] = mass[k] * (static_cast<double>(k) / (n - k + 1)) / odds;
    // Keep only the range that a double-precision uniform can reach.
    double total = 0.0;
    for (double m : mass) total += m;
    const double negligible = total * 0x1.0p-60;
    low_ = 0;
    while (low_ < mode && mass[low_] < negligible) ++low_;
    std::uint32_t high = n;
    while (high > mode && mass[high] < negligible) --high;
    cdf_.reserve(high - low_ + 1);
    double running = 0.0;
    for (std::uint32_t k = low_; k <= high; ++k) cdf_.push_back(running += mass[k]);
    for (double& c : cdf_) c /= running;
    cdf_.back() = 1.0;
  }

  std::uint32_t n() const noexcept { return n_; }
  double p() const noexcept { return p_; }

  std::uint32_t operator()(Rng& rng) const noexcept {
    if (cdf_.empty()) return p_ >= 1.0 ? n_ : 0;
    const double u = rng.uniform();
    const auto it = std::upper_bound(cdf_.begin(), cdf_.end(), u);  // first k with u < F(k)
    return low_ + static_cast<std::uint32_t>(it - cdf_.begin());
  }

 private:
  std::uint32_t n_ = 0;
  double p_ = 0.0;
  std::uint32_t low_ = 0;
  std::vector<double> cdf_;
};

}  // namespace aags
