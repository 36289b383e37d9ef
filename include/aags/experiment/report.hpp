#pragma once
// The summary of a study (docs/ALGORITHMS.md §9 "each with 95% confidence intervals").
//
// Per planner entry: the mean of total reward and of reef steps over its trials, each with
// a 95% percentile-bootstrap confidence interval (Efron & Tibshirani 1993, §13.3): B
// resamples of the n values with replacement, the interval [q_{2.5%}, q_{97.5%}] of the
// resampled means, quantiles by linear interpolation between order statistics (Hyndman &
// Fan type 7). Paired difference to a baseline entry: over the trials both entries ran,
// d_i = x_i(entry) - x_i(baseline) (the same problem, docs/ALGORITHMS.md §9 common random numbers), its
// mean and bootstrap CI. The resampling RNG is seeded from a fixed constant and the labels,
// so a report is a function of trials.jsonl alone.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace aags::experiment {

struct Interval {
  double mean = 0.0;
  double low = 0.0;
  double high = 0.0;
};

inline constexpr int kBootstrapResamples = 10000;
inline constexpr std::uint64_t kBootstrapSeed = 20230301;

// Type-7 quantile of sorted values, q in [0, 1]: h = (n-1)q, x_⌊h⌋ + (h-⌊h⌋)(x_⌊h⌋+1 - x_⌊h⌋).
double quantile_sorted(std::span<const double> sorted, double q);

// Mean of `values` and its percentile-bootstrap interval at `level` (needs n >= 1).
Interval bootstrap_mean(std::span<const double> values, std::uint64_t seed, int resamples = kBootstrapResamples,
                        double level = 0.95);

struct EntrySummary {
  std::string label;
  std::string planner;
  std::size_t trials = 0;
  Interval reward;
  Interval reef_steps;
  std::size_t paired = 0;  // trials shared with the baseline
  std::optional<Interval> reward_difference;  // entry - baseline
  std::optional<Interval> reef_difference;
  double median_decision_seconds = 0.0;  // median over trials of the per-episode median
  double samples_per_decision = 0.0;     // mean over trials
  // Decision diagnostics (docs/PLANNERS.md): the mean over trials of each episode's mean
  // h_margin and vacuous_fraction (trials.jsonl "diagnostics"), over the trials that have
  // it; none when no trial has (records written before the diagnostics existed, or UCT's
  // vacuous_fraction).
  std::optional<double> h_margin;
  std::optional<double> vacuous_fraction;
};

struct StudyReport {
  std::optional<std::string> baseline;
  std::size_t expected_trials = 0;  // trials of config.json
  std::vector<EntrySummary> entries;  // in config order
};

// `config` is DIR/config.json; `baseline` a label, or none for the first "uct" entry (no
// differences if there is none). Throws InvalidArgument for an unknown baseline label, a
// (trial, label) recorded twice, or files that lack a field aags experiment writes; an
// unknown baseline's message names `baseline_field` (the command line passes its flag).
StudyReport summarize(const nlohmann::json& config, const std::vector<nlohmann::json>& records,
                      const std::optional<std::string>& baseline, std::string_view baseline_field = "baseline");

std::string format_table(const StudyReport& report);
std::string format_csv(const StudyReport& report);

}  // namespace aags::experiment
