#pragma once
// The summary of a study (docs/ALGORITHMS.md §9 "each with 95% confidence intervals").
//
// Per planner entry: the mean of total reward and of the environment's episode metrics
// (metric_columns: reef steps on sailing, success rate ... on the grids) over its trials, each with
// a 95% percentile-bootstrap confidence interval (Efron & Tibshirani 1993, §13.3): B
// resamples of the n values with replacement, the interval [q_{2.5%}, q_{97.5%}] of the
// resampled means, quantiles by linear interpolation between order statistics (Hyndman &
// Fan type 7). Paired difference to a baseline entry: over the trials both entries ran,
// d_i = x_i(entry) - x_i(baseline) (the same problem, docs/ALGORITHMS.md §9 common random numbers), its
// mean and bootstrap CI. The resampling RNG is seeded from a fixed constant and the labels,
// so a report is a function of trials.jsonl alone.
//
// Paired by a key (ReportOptions::pair_by = KEY): each entry is compared with the baseline
// entry that has its value of KEY (AAGS at budget b with UCT at budget b). The baseline then
// names a group of entries: those whose label is the baseline label, or is it with "{KEY}"
// replaced by the entry's value, or becomes it once " KEY=value" is taken out (the label a
// sweep over KEY gives: "UCT budget=500" is in the group "UCT"). An entry's value of KEY is
// its config params' (the sweep value as written), else its records' resolved params'.
//
// Agreement of first decisions (ReportOptions::reference, studies of mode "decisions",
// study.hpp): over the n trials both an entry and the reference entry ran, the share
// k/n of trials where the entry's first action equals the reference's; the agreement
// expected by chance, Σ_a p_e(a)·p_r(a) with p_e, p_r the two entries' action frequencies
// over those trials (the agreement of two independent choosers with these marginals: the
// p_e of Cohen's kappa); kappa = (k/n - chance) / (1 - chance); and the 95% Wilson score
// interval of k/n (Wilson 1927): with p = k/n and z = Φ⁻¹(0.975),
//   centre = (p + z²/2n) / (1 + z²/n),  half = z/(1 + z²/n) · sqrt(p(1-p)/n + z²/4n²),
// which, unlike p ± z·sqrt(p(1-p)/n), stays inside [0, 1] and does not collapse at p = 0 or 1.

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

// The 95% (z = 1.959963984540054) Wilson score interval of `successes` out of `n` (n >= 1):
// mean = successes / n, [low, high] as in the header comment.
Interval wilson_interval(std::size_t successes, std::size_t n, double z = 1.959963984540054);

// Σ_a p_a(x)·p_b(x) for the paired lists a, b of actions (same length >= 1): the agreement
// of two independent choosers with the lists' action frequencies.
double chance_agreement(std::span<const std::int64_t> a, std::span<const std::int64_t> b);

struct Agreement {
  std::size_t compared = 0;  // trials both the entry and the reference ran
  std::size_t agreed = 0;    // ... where their first actions are equal
  Interval rate;             // agreed / compared and its Wilson 95% interval
  double chance = 0.0;       // Σ_a p_entry(a)·p_reference(a)
  double kappa = 0.0;        // (rate - chance) / (1 - chance); NaN when chance = 1
};

// An episode metric the study's environment defines (metric_columns), beside the total
// reward: its mean and CI per entry and paired difference to the baseline, over the trials
// whose records have it.
struct MetricColumn {
  std::string name;             // table header: "reef steps", "success rate"
  std::string short_name;       // difference header: "reef" ("reef - UCT")
  std::string csv;              // CSV columns <csv>_mean, ..., <csv>_diff_mean, ...
  std::string json;             // aags report --json: "reef_steps"
  std::string json_difference;  // "reef_difference"
  std::vector<std::string> field;  // the record's field: {"reef_steps"}, {"model_metrics", "reached"}
  bool indicator = false;       // 1 when the field is not null, else 0 (reached the goal at all)
  const char* format = "%.2f";  // of the mean and interval in the table
};

// The metrics of a study by its config's "env": sailing (and a config without "env", as
// written before the key mattered) reef steps; the grid worlds and the textbook models
// success rate (first_step_at_goal not null), terminal rate and steps to the goal (over the
// episodes that reached it); a Python model ("python:...") terminal rate and every metric its
// episode_metrics hook reported (the records' "model_metrics", in name order); any other none.
std::vector<MetricColumn> metric_columns(const nlohmann::json& config, const std::vector<nlohmann::json>& records);

struct MetricSummary {
  std::optional<Interval> value;       // none: no trial of the entry has the metric
  std::optional<Interval> difference;  // entry - baseline over the trials both have it
};

struct EntrySummary {
  std::string label;
  std::string planner;
  std::size_t trials = 0;
  Interval reward;
  std::vector<MetricSummary> metrics;  // one per StudyReport::metrics
  std::optional<std::string> baseline;  // the baseline entry it is compared with (none: none)
  std::size_t paired = 0;  // trials shared with the baseline
  std::optional<Interval> reward_difference;  // entry - baseline
  double median_decision_seconds = 0.0;  // median over trials of the per-episode median
  double samples_per_decision = 0.0;     // mean over trials
  // Decision diagnostics (docs/PLANNERS.md): the mean over trials of each episode's mean
  // h_margin, vacuous_fraction and interval_width (trials.jsonl "diagnostics"), over the
  // trials that have it; none when no trial has (records written before the diagnostic
  // existed, or UCT's vacuous_fraction and interval_width).
  std::optional<double> h_margin;
  std::optional<double> vacuous_fraction;
  std::optional<double> interval_width;
  std::optional<Agreement> agreement;  // with ReportOptions::reference
  // Planning quality (truth.hpp; studies on environments with exact transitions): the mean
  // and bootstrap CI of the records' "score" (mode "episodes"; records with a null score
  // are left out) and "regret" (the first decision's), and their paired differences to the
  // baseline over the trials both have; none when no record has the field.
  std::optional<Interval> score;
  std::optional<Interval> regret;
  std::optional<Interval> score_difference;
  std::optional<Interval> regret_difference;
};

struct StudyReport {
  std::optional<std::string> baseline;  // a label, or with pair_by the group's label
  std::optional<std::string> pair_by;
  std::optional<std::string> reference;
  std::size_t expected_trials = 0;  // trials of config.json
  bool has_score = false;   // some entry has a score (the table's and CSV's score columns)
  bool has_regret = false;  // ... a regret
  std::vector<MetricColumn> metrics;  // the environment's (metric_columns)
  std::vector<EntrySummary> entries;  // in config order
};

struct ReportOptions {
  // A label (with pair_by: a group, header comment), or none for the first "uct" entry (with
  // pair_by: its group); no differences if there is none.
  std::optional<std::string> baseline;
  std::optional<std::string> pair_by;    // a params key
  std::optional<std::string> reference;  // a label; needs a study of mode "decisions"
  // The names of the three in messages (the command line passes its flags).
  std::string baseline_field = "baseline";
  std::string pair_by_field = "pair_by";
  std::string reference_field = "reference";
};

// `config` is DIR/config.json. Throws InvalidArgument for an unknown baseline or reference
// label (the message lists the labels), a pair_by key no entry has (it lists the keys), two
// baseline entries with the same value of pair_by, a reference on a study without first
// decisions, a (trial, label) recorded twice, or files that lack a field aags experiment
// writes.
StudyReport summarize(const nlohmann::json& config, const std::vector<nlohmann::json>& records,
                      const ReportOptions& options);
StudyReport summarize(const nlohmann::json& config, const std::vector<nlohmann::json>& records,
                      const std::optional<std::string>& baseline, std::string_view baseline_field = "baseline");

// The table of `aags report`: per entry the reward and each metric, then their differences
// to the baseline; with scores / regrets (StudyReport::has_score, has_regret) the
// columns score [95% CI], score - baseline, regret [95% CI]; with a reference, the columns
// agreement [95% CI], chance, kappa.
std::string format_table(const StudyReport& report);
// One row per entry; with scores, the columns score_mean, score_low, score_high,
// score_diff_mean, score_diff_low, score_diff_high, and with regrets regret_mean, regret_low,
// regret_high, regret_diff_mean, regret_diff_low, regret_diff_high, after the diagnostics;
// with a reference, the columns reference, compared, agreed, agreement, agreement_low,
// agreement_high, chance, kappa after the others.
std::string format_csv(const StudyReport& report);

}  // namespace aags::experiment
