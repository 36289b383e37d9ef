// libFuzzer harness: dist2belief (paper Alg. 1, Eq. 6; docs/ALGORITHMS.md §3) on arbitrary counts.
//
// Input layout (ByteReader, little-endian; fuzz/make_seeds.py writes the seeds):
//   u8  flags   bits 0-1 confidence model (paper, logistic, hoeffding, calibrated)
//               bit 2 method pinv (else nonneg, the default)
//               bit 3 explicit confidence c (else c from the model, through Dist2Belief)
//               bit 4 ε = the next 8 bytes as a raw double (else mapped into (0, 1])
//               bit 5 K_max = the next byte as a signed int8 (else 2 + byte mod 15)
//               bit 6 c = the next 8 bytes as a raw double (else low 16 bits / 65535)
//               bit 7 counts as raw u64 (sums may overflow) (else u32 mod (1e9 + 1))
//   u64 ε, u8 K_max, u64 c, u8 k (mod 65: 0 = no counts), k counts, u8 value scale,
//   k u8 values.
// Checks: valid input never throws and invalid input (ε ∉ (0, 1], K_max ∉ 2..16,
// c ∉ [0, 1], no counts, zero total, overflowing total) throws aags::InvalidArgument and
// nothing else. On valid input: every mass finite, masses >= 0 (nonneg), total mass 1
// within 1e-9, Bel_i = c·max(0, p_i − ε/2) for unmerged outcomes, Bel_i <= Pl_i, lower
// expectation <= upper within [V_min, V_max] (nonneg), no NaN or inf anywhere.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <limits>
#include <optional>
#include <vector>

#include "aags/confidence.hpp"
#include "aags/dist2belief.hpp"
#include "aags/error.hpp"
#include "fuzz_input.hpp"

namespace {

using aags::fuzz::require;
constexpr const char* kHarness = "dist2belief_fuzz";

struct Case {
  aags::Dist2BeliefOptions options;
  aags::ConfidenceModel model;
  std::optional<double> fixed_confidence;
  std::vector<std::uint64_t> counts;
  std::vector<double> values;
  double v_min = 0.0;
  double v_max = 0.0;
};

Case read_case(aags::fuzz::ByteReader& in) {
  Case c;
  const std::uint8_t flags = in.u8();
  constexpr aags::ConfidenceModel::Kind kKinds[] = {
      aags::ConfidenceModel::Kind::kPaper, aags::ConfidenceModel::Kind::kLogistic,
      aags::ConfidenceModel::Kind::kHoeffding, aags::ConfidenceModel::Kind::kCalibrated};
  c.model = aags::ConfidenceModel(kKinds[flags & 3]);
  c.options.method = (flags & 4) ? aags::Dist2BeliefMethod::kPseudoInverse : aags::Dist2BeliefMethod::kNonNegative;
  c.options.epsilon = (flags & 16) ? in.raw_double() : in.unit_open_closed();
  const std::uint8_t k_max = in.u8();
  c.options.k_max = (flags & 32) ? static_cast<std::int8_t>(k_max) : 2 + k_max % 15;
  const std::uint64_t confidence_bits = in.u64();
  if (flags & 8) {
    double raw;
    std::memcpy(&raw, &confidence_bits, sizeof raw);
    c.fixed_confidence = (flags & 64) ? raw : static_cast<double>(confidence_bits & 0xFFFF) / 65535.0;
  }
  const int k = in.u8() % 65;
  for (int i = 0; i < k; ++i) c.counts.push_back((flags & 128) ? in.u64() : in.u32() % 1'000'000'001ULL);
  // Values in [V_min, V_max] = [-s, s], s = 10^(scale mod 25 - 12): tiny to huge magnitudes.
  const double scale = std::pow(10.0, static_cast<int>(in.u8() % 25) - 12);
  c.v_min = -scale;
  c.v_max = scale;
  for (int i = 0; i < k; ++i) c.values.push_back(c.v_min + (c.v_max - c.v_min) * (in.u8() / 255.0));
  return c;
}

bool is_valid(const Case& c) {
  const double eps = c.options.epsilon;
  if (!(eps > 0.0 && eps <= 1.0)) return false;
  if (c.options.k_max < 2 || c.options.k_max > 16) return false;
  if (c.fixed_confidence && !(*c.fixed_confidence >= 0.0 && *c.fixed_confidence <= 1.0)) return false;
  if (c.counts.empty()) return false;
  std::uint64_t total = 0;
  for (std::uint64_t n : c.counts) {
    if (n > std::numeric_limits<std::uint64_t>::max() - total) return false;
    total += n;
  }
  return total > 0;
}

void check_belief(const Case& c, const aags::BeliefFunction& belief) {
  const bool nonneg = c.options.method == aags::Dist2BeliefMethod::kNonNegative;
  const std::size_t k = c.counts.size();
  const double conf = belief.confidence();
  require(conf >= 0.0 && conf <= 1.0, kHarness, "confidence in [0, 1]", conf, 0.0);
  require(belief.num_outcomes() == k, kHarness, "one outcome per count", static_cast<double>(belief.num_outcomes()),
          static_cast<double>(k));
  require(belief.num_cells() == static_cast<int>(std::min<std::size_t>(k, static_cast<std::size_t>(c.options.k_max))),
          kHarness, "cells = min(k, K_max)", belief.num_cells(), c.options.k_max);

  const auto masses = belief.mass().masses();
  require(aags::fuzz::all_finite(masses), kHarness, "finite masses");
  if (nonneg) {
    for (double m : masses) require(m >= 0.0, kHarness, "nonneg mass >= 0", m, 0.0);
  }
  const double total_mass = belief.mass().total_mass();
  require(std::abs(total_mass - 1.0) <= 1e-9, kHarness, "masses sum to 1", total_mass, 1.0);

  double total = 0.0;
  for (std::uint64_t n : c.counts) total += static_cast<double>(n);
  for (std::size_t i = 0; i < k; ++i) {
    const double bel = belief.belief_of(i);
    const double pl = belief.plausibility_of(i);
    require(std::isfinite(bel) && std::isfinite(pl), kHarness, "finite Bel and Pl", bel, pl);
    require(bel <= pl + 1e-12, kHarness, "Bel_i <= Pl_i", bel, pl);
    if (!belief.merged()) {
      const double expected = conf * std::max(0.0, static_cast<double>(c.counts[i]) / total - 0.5 * c.options.epsilon);
      require(std::abs(bel - expected) <= 1e-12, kHarness, "Bel_i = c max(0, p_i - eps/2)", bel, expected);
    }
    if (nonneg) require(bel >= 0.0 && pl <= 1.0 + 1e-9, kHarness, "0 <= Bel_i, Pl_i <= 1", bel, pl);
  }

  const aags::Interval both = belief.expectation(c.values, c.v_min, c.v_max);
  const double lower = belief.lower_expectation(c.values, c.v_min);
  const double upper = belief.upper_expectation(c.values, c.v_max);
  require(std::isfinite(lower) && std::isfinite(upper), kHarness, "finite expectations", lower, upper);
  const double tol = 1e-9 * c.v_max;
  require(std::abs(both.lower - lower) <= tol && std::abs(both.upper - upper) <= tol, kHarness,
          "expectation() agrees with lower/upper_expectation()", both.lower - lower, both.upper - upper);
  if (nonneg) {
    require(lower <= upper + tol, kHarness, "lower <= upper expectation", lower, upper);
    require(lower >= c.v_min - tol && upper <= c.v_max + tol, kHarness, "expectations within [V_min, V_max]", lower,
            upper);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  aags::fuzz::ByteReader in(data, size);
  const Case c = read_case(in);
  const bool valid = is_valid(c);
  try {
    if (c.fixed_confidence) {
      check_belief(c, aags::dist2belief(c.counts, c.options, *c.fixed_confidence));
    } else {
      aags::Dist2Belief memo(c.options, c.model);
      const aags::BeliefFunction& first = memo(c.counts);
      check_belief(c, first);
      require(&memo(c.counts) == &first && memo.cache_size() == 1, kHarness, "equal counts share one memo entry");
    }
    require(valid, kHarness, "invalid input accepted", c.options.epsilon, c.options.k_max);
  } catch (const aags::InvalidArgument&) {
    require(!valid, kHarness, "valid input rejected", c.options.epsilon, c.options.k_max);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "%s: unexpected exception: %s\n", kHarness, error.what());
    std::abort();
  }
  return 0;
}
