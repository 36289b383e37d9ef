#include "aags/confidence.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "aags/calibration.hpp"
#include "aags/error.hpp"

namespace aags {
namespace detail {
// Defined by the source that cmake/EmbedText.cmake generates from data/calibrated_confidence.csv.
std::string_view calibrated_confidence_csv();
}  // namespace detail

namespace {

constexpr double kPaperFloor = 1.0 / 15.0;     // c(ε, 0) = 1 - (1 + 1/6)/1.25
constexpr double kPaperCeiling = 13.0 / 15.0;  // lim_{N→∞} c = 1 - (1/6)/1.25, never reached
constexpr double kPaperRateZero = 5.0 / 9.0;   // 1.5(1-ε) + 1/3 = 1: k_p(5/9) = 0
constexpr double kLargestSamples = 1e300;       // doubling the bracket stops here: "never"

void check_epsilon(double epsilon) {
  if (!(epsilon > 0.0 && epsilon <= 1.0)) throw_invalid("epsilon", epsilon, "expected a number in (0, 1]");
}
void check_samples(double samples) {
  if (!(samples >= 0.0) || !std::isfinite(samples)) {
    throw_invalid("samples", samples, "expected a finite number >= 0");
  }
}
void check_outcomes(int outcomes) {
  if (outcomes < 1) throw_invalid("outcomes", outcomes, "expected a whole number >= 1");
}
void check_confidence(double confidence) {
  if (!(confidence >= 0.0 && confidence <= 1.0)) {
    throw_invalid("confidence", confidence, "expected a number in [0, 1]");
  }
}

// k_eff = max(k, 2) for hoeffding and calibrated: one observed outcome says nothing about
// outcomes not yet seen, so it must not yield certainty (k = 1 would give c = 1 at once).
int effective_outcomes(int outcomes) { return std::max(outcomes, 2); }

double paper_rate(double epsilon) {
  const double log_term = std::log(1.5 * (1.0 - epsilon) + 1.0 / 3.0);
  return epsilon * log_term * log_term;
}

double logistic_rate(double epsilon) {
  if (epsilon >= 1.0) return std::numeric_limits<double>::infinity();
  return epsilon * std::log(1.0 / ((2.0 / 3.0) * (1.0 - epsilon)) + 0.5);
}

// The ε in (0, 5/9) where k_p, hence the paper's c, peaks: d/dε[ε L²] = 0 with
// L = ln(11/6 - 1.5ε) > 0 means L = 3ε/(11/6 - 1.5ε); the difference decreases in ε.
double paper_peak_epsilon() {
  static const double peak = [] {
    double low = 0.0;
    double high = kPaperRateZero;
    for (int i = 0; i < 200 && high - low > 1e-16; ++i) {
      const double mid = 0.5 * (low + high);
      const double base = 11.0 / 6.0 - 1.5 * mid;
      (std::log(base) - 3.0 * mid / base > 0.0 ? low : high) = mid;
    }
    return 0.5 * (low + high);
  }();
  return peak;
}

struct LoadedTable {
  std::unique_ptr<calibration::ConfidenceTable> table;
  std::string error;
};

// Parsed once, on first use; C++ guarantees thread-safe initialisation of a local static.
const calibration::ConfidenceTable& calibrated_table() {
  static const LoadedTable loaded = [] {
    LoadedTable result;
    try {
      result.table = std::make_unique<calibration::ConfidenceTable>(
          calibration::parse_table_csv(detail::calibrated_confidence_csv()));
    } catch (const std::exception& error) {
      result.error = std::string("the calibrated confidence model is unavailable (") + error.what() +
                     "): data/calibrated_confidence.csv holds no table; generate it with `aags calibrate --out "
                     "data/calibrated_confidence.csv` and rebuild (docs/CONFIDENCE.md)";
    }
    return result;
  }();
  if (!loaded.table) throw std::runtime_error(loaded.error);
  return *loaded.table;
}

const calibration::ConfidenceTable& calibrated_table_for(int outcomes) {
  const calibration::ConfidenceTable& table = calibrated_table();
  if (effective_outcomes(outcomes) > table.max_outcomes()) {
    throw_invalid("outcomes", outcomes,
                  "the calibrated confidence table covers 1.." + std::to_string(table.max_outcomes()) + " outcomes");
  }
  return table;
}

// Smallest x in (low, high] with reaches(x), given !reaches(low) and reaches(high), for a
// monotone predicate: plain bisection (robust to the flat stretches of the interpolated
// table), until the bracket is one ulp wide or relatively 1e-15.
template <class Predicate>
double bisect(double low, double high, Predicate reaches) {
  for (int i = 0; i < 2000; ++i) {
    const double mid = 0.5 * (low + high);
    if (mid <= low || mid >= high || high - low <= 1e-15 * high) break;
    (reaches(mid) ? high : low) = mid;
  }
  return high;
}

}  // namespace

ConfidenceModel ConfidenceModel::from_name(std::string_view name, std::string_view field) {
  const auto& all = names();
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (all[i] == name) return ConfidenceModel(static_cast<Kind>(i));
  }
  const std::vector<std::string_view> allowed(all.begin(), all.end());
  throw_invalid(field, std::string(name),
                "expected one of paper, logistic, hoeffding, calibrated" + did_you_mean(name, allowed));
}

const std::vector<std::string>& ConfidenceModel::names() {
  static const std::vector<std::string> all{"paper", "logistic", "hoeffding", "calibrated"};  // Kind order
  return all;
}

std::string_view ConfidenceModel::name() const noexcept {
  switch (kind_) {
    case Kind::kPaper: return "paper";
    case Kind::kLogistic: return "logistic";
    case Kind::kHoeffding: return "hoeffding";
    case Kind::kCalibrated: return "calibrated";
  }
  return "?";
}

double ConfidenceModel::confidence(double epsilon, double samples, int outcomes) const {
  check_epsilon(epsilon);
  check_samples(samples);
  check_outcomes(outcomes);
  switch (kind_) {
    case Kind::kPaper:
      return 1.0 - (std::exp(-paper_rate(epsilon) * samples) + 1.0 / 6.0) / 1.25;
    case Kind::kLogistic: {
      const double rate = logistic_rate(epsilon);
      if (std::isinf(rate)) return samples > 0.0 ? 1.0 : 0.25;  // ε = 1: k_l = ∞
      return 1.5 / (1.0 + std::exp(-rate * samples)) - 0.5;
    }
    case Kind::kHoeffding: {
      const double k = effective_outcomes(outcomes);
      return std::max(0.0, 1.0 - 2.0 * k * std::exp(-samples * epsilon * epsilon / 2.0));
    }
    case Kind::kCalibrated:
      return calibrated_table_for(outcomes).lookup(epsilon, samples, effective_outcomes(outcomes));
  }
  return 0.0;
}

std::optional<double> ConfidenceModel::samples_for(double epsilon, double confidence, int outcomes) const {
  check_epsilon(epsilon);
  check_confidence(confidence);
  check_outcomes(outcomes);
  auto reaches = [&](double n) { return this->confidence(epsilon, n, outcomes) >= confidence; };
  if (reaches(0.0)) return 0.0;
  // Is the supremum over N reached? (Analytic, so that rounding near it cannot decide.)
  switch (kind_) {
    case Kind::kPaper:
      if (paper_rate(epsilon) == 0.0 || confidence >= kPaperCeiling) return std::nullopt;
      break;
    case Kind::kLogistic:
      if (epsilon >= 1.0) return 0.0;  // c = 1 for every N > 0: the infimum is 0
      if (confidence >= 1.0) return std::nullopt;
      break;
    case Kind::kHoeffding:
      if (confidence >= 1.0) return std::nullopt;
      break;
    case Kind::kCalibrated:
      if (!reaches(kLargestSamples)) return std::nullopt;  // the table's limit c(1, N_max)
      break;
  }
  double low = 0.0;
  double high = 1.0;
  while (!reaches(high)) {
    low = high;
    high *= 2.0;
    if (high > kLargestSamples) return std::nullopt;  // below the supremum only by rounding
  }
  return bisect(low, high, reaches);
}

std::optional<std::uint64_t> ConfidenceModel::samples_needed(double epsilon, double confidence, int outcomes) const {
  const std::optional<double> real = samples_for(epsilon, confidence, outcomes);
  // Beyond 2^63 samples no budget can pay: reported as never.
  if (!real || *real > 0x1.0p63) return std::nullopt;
  auto reaches = [&](std::uint64_t n) { return this->confidence(epsilon, static_cast<double>(n), outcomes) >= confidence; };
  auto whole = static_cast<std::uint64_t>(std::ceil(*real));
  while (whole > 0 && reaches(whole - 1)) --whole;  // the real root may be rounded up
  while (!reaches(whole)) ++whole;
  return whole;
}

std::optional<double> ConfidenceModel::epsilon_for(double confidence, double samples, int outcomes) const {
  check_confidence(confidence);
  check_samples(samples);
  check_outcomes(outcomes);
  auto reaches = [&](double epsilon) { return this->confidence(epsilon, samples, outcomes) >= confidence; };
  // c is non-decreasing in ε for logistic, hoeffding and calibrated. The paper's c rises on
  // (0, ε*], falls to 1/15 at ε = 5/9 (k_p = 0) and rises again on [5/9, 1]: search the first
  // rising branch, then the second.
  double low = 0.0;
  double high = 1.0;
  if (kind_ == Kind::kPaper) {
    const double peak = paper_peak_epsilon();
    if (reaches(peak)) {
      high = peak;
    } else {
      low = kPaperRateZero;
    }
  }
  if (!reaches(high)) return std::nullopt;
  // Every ε qualifies (e.g. logistic, whose c(0+, N) = σ(0)·1.5 - 0.5 = 1/4 > 0): the
  // infimum 0 is outside the domain; give the smallest positive normal double instead.
  if (low == 0.0 && reaches(std::numeric_limits<double>::min())) return std::numeric_limits<double>::min();
  if (low > 0.0 && reaches(low)) return low;
  return bisect(low, high, reaches);
}

}  // namespace aags
