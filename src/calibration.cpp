#include "aags/calibration.hpp"

#include <algorithm>
#include <cassert>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "aags/error.hpp"

namespace aags::calibration {

std::uint64_t sample_binomial(Rng& rng, std::uint64_t n, double p) {
  if (n == 0 || !(p > 0.0)) return 0;
  if (p >= 1.0) return n;
  if (p > 0.5) return n - sample_binomial(rng, n, 1.0 - p);
  const double nd = static_cast<double>(n);
  const double odds = p / (1.0 - p);
  if (nd * p < 30.0) {
    // Inversion upward from 0; P(0) = (1-p)^n >= e^{-60} here, so it never underflows.
    const double p_zero = std::exp(nd * std::log1p(-p));
    while (true) {
      double u = rng.uniform();
      double mass = p_zero;
      for (std::uint64_t x = 0; x <= n; ++x) {
        if (u < mass) return x;
        u -= mass;
        mass *= odds * static_cast<double>(n - x) / static_cast<double>(x + 1);
        if (mass == 0.0) break;  // the rest of the support is below double precision
      }
    }
  }
  // Inversion outward from the mode, in the order m, m+1, m-1, m+2, m-2, ...
  const auto mode = std::min<std::uint64_t>(n, static_cast<std::uint64_t>(std::floor((nd + 1.0) * p)));
  const double md = static_cast<double>(mode);
  const double p_mode = std::exp(std::lgamma(nd + 1.0) - std::lgamma(md + 1.0) - std::lgamma(nd - md + 1.0) +
                                 md * std::log(p) + (nd - md) * std::log1p(-p));
  while (true) {
    double u = rng.uniform();
    if (u < p_mode) return mode;
    u -= p_mode;
    double mass_up = p_mode;
    double mass_down = p_mode;
    std::uint64_t up = mode;
    std::uint64_t down = mode;
    while ((up < n && mass_up > 0.0) || (down > 0 && mass_down > 0.0)) {
      if (up < n && mass_up > 0.0) {
        mass_up *= odds * static_cast<double>(n - up) / static_cast<double>(up + 1);
        ++up;
        if (u < mass_up) return up;
        u -= mass_up;
      }
      if (down > 0 && mass_down > 0.0) {
        mass_down *= static_cast<double>(down) / (static_cast<double>(n - down + 1) * odds);
        --down;
        if (u < mass_down) return down;
        u -= mass_down;
      }
    }
  }
}

void sample_multinomial(Rng& rng, std::uint64_t n, std::span<const double> p, std::span<std::uint64_t> counts) {
  assert(!p.empty() && counts.size() == p.size());
  std::uint64_t remaining = n;
  double remaining_mass = 1.0;
  const std::size_t last = p.size() - 1;
  for (std::size_t i = 0; i < last; ++i) {
    const double conditional = remaining_mass > 0.0 ? std::min(1.0, p[i] / remaining_mass) : 1.0;
    counts[i] = sample_binomial(rng, remaining, conditional);
    remaining -= counts[i];
    remaining_mass -= p[i];
  }
  counts[last] = remaining;
}

void sample_flat_dirichlet(Rng& rng, std::span<double> p) {
  double total = 0.0;
  for (double& value : p) total += (value = rng.exponential());
  if (!(total > 0.0)) {  // every exponential exactly 0: probability 2^-53k, but stay a distribution
    std::fill(p.begin(), p.end(), 1.0 / static_cast<double>(p.size()));
    return;
  }
  for (double& value : p) value /= total;
}

namespace {

constexpr int kMaxSampledOutcomes = 64;

double max_deviation(Rng& rng, int outcomes, std::uint64_t samples, std::span<double> p,
                     std::span<std::uint64_t> counts) {
  sample_flat_dirichlet(rng, p);
  sample_multinomial(rng, samples, p, counts);
  const double inverse = 1.0 / static_cast<double>(samples);
  double deviation = 0.0;
  for (int i = 0; i < outcomes; ++i) {
    deviation = std::max(deviation, std::abs(static_cast<double>(counts[i]) * inverse - p[i]));
  }
  return deviation;
}

void check_outcomes_samples(int outcomes, std::uint64_t samples) {
  if (outcomes < 1 || outcomes > kMaxSampledOutcomes) {
    throw_invalid("outcomes", outcomes, "expected a whole number in 1..64");
  }
  if (samples < 1) throw_invalid("samples", samples, "expected a whole number >= 1");
}

}  // namespace

double sample_max_deviation(Rng& rng, int outcomes, std::uint64_t samples) {
  check_outcomes_samples(outcomes, samples);
  std::vector<double> p(static_cast<std::size_t>(outcomes));
  std::vector<std::uint64_t> counts(static_cast<std::size_t>(outcomes));
  return max_deviation(rng, outcomes, samples, p, counts);
}

std::vector<double> estimate_confidence(int outcomes, std::uint64_t samples, std::span<const double> epsilons,
                                        std::uint64_t trials, std::uint64_t seed) {
  check_outcomes_samples(outcomes, samples);
  if (trials < 1) throw_invalid("trials", trials, "expected a whole number >= 1");
  if (!std::is_sorted(epsilons.begin(), epsilons.end())) {
    throw_invalid("epsilons", "(unsorted list)", "expected ascending accuracies");
  }
  Rng rng(derive_seed(seed, {static_cast<std::uint64_t>(outcomes), samples}));
  std::vector<double> p(static_cast<std::size_t>(outcomes));
  std::vector<std::uint64_t> counts(static_cast<std::size_t>(outcomes));
  // first_success[j]: trials whose smallest ε with D < ε/2 (i.e. 2D < ε, exact in binary) is ε_j.
  std::vector<std::uint64_t> first_success(epsilons.size() + 1, 0);
  for (std::uint64_t trial = 0; trial < trials; ++trial) {
    const double twice_deviation = 2.0 * max_deviation(rng, outcomes, samples, p, counts);
    const auto first = std::upper_bound(epsilons.begin(), epsilons.end(), twice_deviation) - epsilons.begin();
    ++first_success[static_cast<std::size_t>(first)];
  }
  std::vector<double> confidence(epsilons.size());
  std::uint64_t successes = 0;
  for (std::size_t j = 0; j < epsilons.size(); ++j) {
    successes += first_success[j];
    confidence[j] = static_cast<double>(successes) / static_cast<double>(trials);
  }
  return confidence;
}

ObservedOutcomeEstimate estimate_confidence_by_observed_outcomes(int outcomes, std::uint64_t samples,
                                                                 std::span<const double> epsilons,
                                                                 std::uint64_t trials, std::uint64_t seed) {
  check_outcomes_samples(outcomes, samples);
  if (trials < 1) throw_invalid("trials", trials, "expected a whole number >= 1");
  if (!std::is_sorted(epsilons.begin(), epsilons.end())) {
    throw_invalid("epsilons", "(unsorted list)", "expected ascending accuracies");
  }
  Rng rng(derive_seed(seed, {static_cast<std::uint64_t>(outcomes), samples}));  // estimate_confidence's stream
  std::vector<double> p(static_cast<std::size_t>(outcomes));
  std::vector<std::uint64_t> counts(static_cast<std::size_t>(outcomes));
  const std::size_t max_seen = static_cast<std::size_t>(std::min<std::uint64_t>(static_cast<std::uint64_t>(outcomes), samples));
  // first_success[k_obs][j] as in estimate_confidence, per k_obs.
  std::vector<std::vector<std::uint64_t>> first_success(max_seen + 1,
                                                        std::vector<std::uint64_t>(epsilons.size() + 1, 0));
  ObservedOutcomeEstimate result;
  result.trials.assign(max_seen + 1, 0);
  for (std::uint64_t trial = 0; trial < trials; ++trial) {
    const double twice_deviation = 2.0 * max_deviation(rng, outcomes, samples, p, counts);
    const auto seen = static_cast<std::size_t>(std::count_if(counts.begin(), counts.end(), [](std::uint64_t n) { return n > 0; }));
    const auto first = std::upper_bound(epsilons.begin(), epsilons.end(), twice_deviation) - epsilons.begin();
    ++first_success[seen][static_cast<std::size_t>(first)];
    ++result.trials[seen];
  }
  result.successes.assign(max_seen + 1, std::vector<std::uint64_t>(epsilons.size(), 0));
  for (std::size_t seen = 0; seen <= max_seen; ++seen) {
    std::uint64_t successes = 0;
    for (std::size_t j = 0; j < epsilons.size(); ++j) {
      successes += first_success[seen][j];
      result.successes[seen][j] = successes;
    }
  }
  return result;
}

TableSpec default_table_spec() {
  TableSpec spec;
  for (int k = 2; k <= 16; ++k) spec.outcomes.push_back(k);
  for (std::uint64_t n = 1; n <= 20; ++n) spec.samples.push_back(n);
  // Then steps of about 10% (the E24 series of preferred numbers) up to 1000.
  constexpr std::uint64_t kSteps[] = {10, 11, 12, 13, 15, 16, 18, 20, 22, 24, 27, 30,
                                      33, 36, 39, 43, 47, 51, 56, 62, 68, 75, 82, 91};
  for (std::uint64_t decade : {1, 10}) {
    for (std::uint64_t step : kSteps) {
      if (step * decade > 20) spec.samples.push_back(step * decade);
    }
  }
  spec.samples.push_back(1000);
  for (int j = 1; j <= 100; ++j) spec.epsilons.push_back(j / 100.0);
  return spec;
}

namespace {

// Least-squares non-decreasing fit with equal weights (pool adjacent violators). Order
// preserving: if y <= y' elementwise then fit(y) <= fit(y'), so monotonicity in ε survives.
std::vector<double> isotonic_fit(const std::vector<double>& y) {
  std::vector<double> block_mean;
  std::vector<std::size_t> block_size;
  for (double value : y) {
    block_mean.push_back(value);
    block_size.push_back(1);
    while (block_mean.size() > 1 && block_mean[block_mean.size() - 2] > block_mean.back()) {
      const std::size_t b = block_mean.size() - 1;
      const double total = block_mean[b - 1] * static_cast<double>(block_size[b - 1]) +
                           block_mean[b] * static_cast<double>(block_size[b]);
      block_size[b - 1] += block_size[b];
      block_mean[b - 1] = total / static_cast<double>(block_size[b - 1]);
      block_mean.pop_back();
      block_size.pop_back();
    }
  }
  std::vector<double> fit;
  fit.reserve(y.size());
  for (std::size_t b = 0; b < block_mean.size(); ++b) fit.insert(fit.end(), block_size[b], block_mean[b]);
  return fit;
}

}  // namespace

ConfidenceTable generate_table(const TableSpec& spec) {
  if (spec.outcomes.empty() || spec.samples.empty() || spec.epsilons.empty()) {
    throw_invalid("table spec", "(empty grid)", "expected at least one k, one N and one ε");
  }
  for (std::size_t i = 1; i < spec.outcomes.size(); ++i) {
    if (spec.outcomes[i] != spec.outcomes[i - 1] + 1) {
      throw_invalid("outcomes", spec.outcomes[i], "expected contiguous ascending k");
    }
  }
  if (spec.outcomes.front() < 2) throw_invalid("outcomes", spec.outcomes.front(), "expected k >= 2");
  if (!std::is_sorted(spec.samples.begin(), spec.samples.end()) || spec.samples.front() < 1) {
    throw_invalid("samples", "(grid)", "expected ascending N >= 1");
  }
  if (!(spec.epsilons.front() > 0.0) || spec.epsilons.back() > 1.0) {
    throw_invalid("epsilons", "(grid)", "expected ε in (0, 1]");
  }
  ConfidenceTable table;
  table.outcomes = spec.outcomes;
  table.samples.assign(spec.samples.begin(), spec.samples.end());
  table.epsilons = spec.epsilons;
  table.seed = spec.seed;
  table.trials = spec.trials;
  const std::size_t n_count = spec.samples.size();
  const std::size_t e_count = spec.epsilons.size();
  table.values.resize(spec.outcomes.size() * n_count * e_count);
  const double trials = static_cast<double>(spec.trials);
  for (std::size_t ki = 0; ki < spec.outcomes.size(); ++ki) {
    for (std::size_t ni = 0; ni < n_count; ++ni) {
      const std::vector<double> curve =
          estimate_confidence(spec.outcomes[ki], spec.samples[ni], spec.epsilons, spec.trials, spec.seed);
      for (std::size_t ei = 0; ei < e_count; ++ei) {
        table.values[(ki * n_count + ni) * e_count + ei] = curve[ei];
        table.max_standard_error = std::max(table.max_standard_error, std::sqrt(curve[ei] * (1.0 - curve[ei]) / trials));
      }
    }
    // Monotone in N: isotonic fit of every ε column of this k.
    for (std::size_t ei = 0; ei < e_count; ++ei) {
      std::vector<double> column(n_count);
      for (std::size_t ni = 0; ni < n_count; ++ni) column[ni] = table.values[(ki * n_count + ni) * e_count + ei];
      column = isotonic_fit(column);
      for (std::size_t ni = 0; ni < n_count; ++ni) table.values[(ki * n_count + ni) * e_count + ei] = column[ni];
    }
    // Monotone in ε (already true of the raw curves and kept by the fit; rounding safety).
    for (std::size_t ni = 0; ni < n_count; ++ni) {
      double* row = &table.values[(ki * n_count + ni) * e_count];
      for (std::size_t ei = 1; ei < e_count; ++ei) row[ei] = std::max(row[ei], row[ei - 1]);
    }
  }
  return table;
}

double ConfidenceTable::lookup(double epsilon, double n, int k) const {
  assert(k >= outcomes.front() && k <= outcomes.back());
  assert(epsilon > 0.0 && epsilon <= 1.0 && n >= 0.0);
  const auto ki = static_cast<std::size_t>(k - outcomes.front());
  if (n > samples.back()) {
    epsilon = std::min(epsilons.back(), epsilon * std::sqrt(n / samples.back()));
    n = samples.back();
  }
  epsilon = std::min(epsilon, epsilons.back());
  // Bracket [lower, upper] of each coordinate; index -1 is the virtual zero line.
  auto bracket = [](const std::vector<double>& grid, double x, std::ptrdiff_t& upper, double& weight) {
    upper = std::lower_bound(grid.begin(), grid.end(), x) - grid.begin();  // first node >= x
    const double right = grid[static_cast<std::size_t>(upper)];
    const double left = upper == 0 ? 0.0 : grid[static_cast<std::size_t>(upper - 1)];
    weight = right > left ? (x - left) / (right - left) : 1.0;  // weight of the upper node
  };
  std::ptrdiff_t ni = 0;
  std::ptrdiff_t ei = 0;
  double wn = 0.0;
  double we = 0.0;
  bracket(samples, n, ni, wn);
  bracket(epsilons, epsilon, ei, we);
  auto value = [&](std::ptrdiff_t i, std::ptrdiff_t j) {
    return i < 0 || j < 0 ? 0.0 : at(ki, static_cast<std::size_t>(i), static_cast<std::size_t>(j));
  };
  // std::lerp is exact at the ends and monotone in the weight, so on a flat stretch of the
  // table the value stays exactly flat and along N (at fixed ε) it never falls by rounding:
  // the column value at a node is the same expression in the two brackets that share it.
  const double low_n = std::lerp(value(ni - 1, ei - 1), value(ni - 1, ei), we);
  const double high_n = std::lerp(value(ni, ei - 1), value(ni, ei), we);
  return std::lerp(low_n, high_n, wn);
}

namespace {

void append_value(std::string& out, double value) {
  char buffer[32];
  const int length = std::snprintf(buffer, sizeof buffer, "%.4f", value);
  std::string_view text(buffer, static_cast<std::size_t>(length));
  if (text == "0.0000") text = "0";
  if (text == "1.0000") text = "1";
  out += text;
}

std::string format_number(double value, const char* format) {
  char buffer[64];
  const int length = std::snprintf(buffer, sizeof buffer, format, value);
  return std::string(buffer, static_cast<std::size_t>(length));
}

}  // namespace

std::string table_to_csv(const ConfidenceTable& table) {
  std::string out;
  out += "# aags calibrated confidence table (docs/ALGORITHMS.md §4, docs/CONFIDENCE.md)\n";
  out += "# c(eps, N, k) = P(max_i |phat_i - p_i| < eps/2), p ~ Dirichlet(1_k), N phat ~ Multinomial(N, p)\n";
  out += "# command: aags calibrate --out data/calibrated_confidence.csv --seed " + std::to_string(table.seed) +
         " --trials " + std::to_string(table.trials) + "\n";
  out += "# seed: " + std::to_string(table.seed) + "\n";
  out += "# trials: " + std::to_string(table.trials) + "\n";
  out += "# max_standard_error: " + format_number(table.max_standard_error, "%.6f") +
         "  (max over cells of sqrt(c(1-c)/trials) of the raw estimates; 0.5/sqrt(trials) = " +
         format_number(0.5 / std::sqrt(static_cast<double>(table.trials)), "%.6f") + ")\n";
  out += "# streams: cell (k, N) draws from Rng(derive_seed(seed, {k, N}))\n";
  out += "# monotone: isotonic regression in N for each (k, eps), then running max in eps; 4 decimals\n";
  out += "# layout: one row per (k, N); columns k, N, then c at each eps of the header\n";
  out += "k,N";
  for (double epsilon : table.epsilons) out += "," + format_number(epsilon, "%.2f");
  out += '\n';
  for (std::size_t ki = 0; ki < table.outcomes.size(); ++ki) {
    for (std::size_t ni = 0; ni < table.samples.size(); ++ni) {
      out += std::to_string(table.outcomes[ki]) + "," + format_number(table.samples[ni], "%.0f");
      for (std::size_t ei = 0; ei < table.epsilons.size(); ++ei) {
        out += ',';
        append_value(out, table.at(ki, ni, ei));
      }
      out += '\n';
    }
  }
  return out;
}

namespace {

[[noreturn]] void bad_table(std::size_t line, const std::string& what) {
  throw std::runtime_error("calibrated confidence table, line " + std::to_string(line) + ": " + what);
}

std::vector<double> parse_fields(std::string_view line, std::size_t line_number) {
  std::vector<double> fields;
  std::size_t start = 0;
  while (start <= line.size()) {
    std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) comma = line.size();
    const std::string_view field = line.substr(start, comma - start);
    double value = 0.0;
    const auto [end, error] = std::from_chars(field.data(), field.data() + field.size(), value);
    if (field.empty() || error != std::errc() || end != field.data() + field.size() || !std::isfinite(value)) {
      bad_table(line_number, "bad number \"" + std::string(field) + "\"");
    }
    fields.push_back(value);
    start = comma + 1;
  }
  return fields;
}

}  // namespace

ConfidenceTable parse_table_csv(std::string_view text) {
  ConfidenceTable table;
  bool have_header = false;
  std::size_t line_number = 0;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t newline = text.find('\n', start);
    if (newline == std::string_view::npos) newline = text.size();
    std::string_view line = text.substr(start, newline - start);
    start = newline + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty()) continue;
    if (line.front() == '#') {
      auto read_key = [&](std::string_view key, auto& target) {
        if (line.starts_with(key)) {
          std::string_view rest = line.substr(key.size());
          while (!rest.empty() && rest.front() == ' ') rest.remove_prefix(1);
          std::from_chars(rest.data(), rest.data() + rest.size(), target);
        }
      };
      read_key("# seed:", table.seed);
      read_key("# trials:", table.trials);
      read_key("# max_standard_error:", table.max_standard_error);
      continue;
    }
    if (!have_header) {
      if (!line.starts_with("k,N,")) bad_table(line_number, "expected the header \"k,N,<eps>...\"");
      table.epsilons = parse_fields(line.substr(4), line_number);
      if (table.epsilons.empty() || !std::is_sorted(table.epsilons.begin(), table.epsilons.end()) ||
          !(table.epsilons.front() > 0.0) || table.epsilons.back() != 1.0) {
        bad_table(line_number, "expected ascending eps in (0, 1] ending at 1");
      }
      have_header = true;
      continue;
    }
    const std::vector<double> fields = parse_fields(line, line_number);
    if (fields.size() != table.epsilons.size() + 2) bad_table(line_number, "wrong number of columns");
    const int k = static_cast<int>(fields[0]);
    const double n = fields[1];
    if (table.outcomes.empty() || table.outcomes.back() != k) {
      if (!table.outcomes.empty() && (k != table.outcomes.back() + 1 ||
                                      table.values.size() != table.outcomes.size() * table.samples.size() * table.epsilons.size())) {
        bad_table(line_number, "expected contiguous k, each with the same N grid");
      }
      if (table.outcomes.empty() && k < 2) bad_table(line_number, "expected k >= 2");
      table.outcomes.push_back(k);
    }
    if (table.outcomes.size() == 1) {
      if (n < 1.0 || (!table.samples.empty() && !(n > table.samples.back()))) bad_table(line_number, "expected ascending N >= 1");
      table.samples.push_back(n);
    } else {
      const std::size_t ni = (table.values.size() / table.epsilons.size()) % table.samples.size();
      if (n != table.samples[ni]) bad_table(line_number, "expected the same N grid for every k");
    }
    for (std::size_t j = 2; j < fields.size(); ++j) {
      if (fields[j] < 0.0 || fields[j] > 1.0) bad_table(line_number, "confidence outside [0, 1]");
      table.values.push_back(fields[j]);
    }
  }
  if (!have_header || table.values.empty()) {
    throw std::runtime_error("calibrated confidence table has no data rows");
  }
  if (table.values.size() != table.outcomes.size() * table.samples.size() * table.epsilons.size()) {
    throw std::runtime_error("calibrated confidence table is incomplete: the last k lacks rows");
  }
  return table;
}

}  // namespace aags::calibration
