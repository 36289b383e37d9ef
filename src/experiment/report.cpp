// Study summaries: bootstrap confidence intervals and paired differences.
#include "aags/experiment/report.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <map>

#include "aags/error.hpp"
#include "aags/experiment/study.hpp"
#include "aags/rng.hpp"

namespace aags::experiment {
using nlohmann::json;

double quantile_sorted(std::span<const double> sorted, double q) {
  assert(!sorted.empty());
  const double h = static_cast<double>(sorted.size() - 1) * q;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

Interval bootstrap_mean(std::span<const double> values, std::uint64_t seed, int resamples, double level) {
  assert(!values.empty() && resamples >= 1);
  const std::size_t n = values.size();
  double sum = 0.0;
  for (double v : values) sum += v;
  Interval interval;
  interval.mean = sum / static_cast<double>(n);
  Rng rng(seed);
  std::vector<double> means(static_cast<std::size_t>(resamples));
  for (double& m : means) {
    double s = 0.0;
    for (std::size_t k = 0; k < n; ++k) s += values[rng.integer(n)];
    m = s / static_cast<double>(n);
  }
  std::sort(means.begin(), means.end());
  interval.low = quantile_sorted(means, (1.0 - level) / 2.0);
  interval.high = quantile_sorted(means, 1.0 - (1.0 - level) / 2.0);
  return interval;
}

namespace {

StudyReport summarize_checked(const json& config, const std::vector<json>& records,
                              const std::optional<std::string>& baseline, std::string_view baseline_field);

// Mean over the records of record["diagnostics"][key] where it is a number (older records
// have no "diagnostics"; a planner without the quantity has null).
std::optional<double> diagnostics_mean(const std::map<int, const json*>& trials, const char* key) {
  double sum = 0.0;
  std::size_t n = 0;
  for (const auto& [trial, record] : trials) {
    const auto diagnostics = record->find("diagnostics");
    if (diagnostics == record->end() || !diagnostics->is_object()) continue;
    const auto value = diagnostics->find(key);
    if (value == diagnostics->end() || !value->is_number()) continue;
    sum += value->get<double>();
    ++n;
  }
  if (n == 0) return std::nullopt;
  return sum / static_cast<double>(n);
}

}  // namespace

StudyReport summarize(const json& config, const std::vector<json>& records, const std::optional<std::string>& baseline,
                      std::string_view baseline_field) {
  // config.json and trials.jsonl are written by `aags experiment`; a hand-edited file with a
  // missing field or a wrong type is reported, not an internal error.
  try {
    return summarize_checked(config, records, baseline, baseline_field);
  } catch (const json::exception& error) {
    throw_invalid("study", "config.json / trials.jsonl",
                  std::string("expected the files written by aags experiment: ") + error.what());
  }
}

namespace {

StudyReport summarize_checked(const json& config, const std::vector<json>& records,
                              const std::optional<std::string>& baseline, std::string_view baseline_field) {
  StudyReport report;
  report.expected_trials = config.at("trials").get<std::size_t>();
  std::vector<std::pair<std::string, std::string>> entries;  // label, planner
  for (const json& entry : config.at("planners")) {
    entries.emplace_back(entry.at("label").get<std::string>(), entry.at("planner").get<std::string>());
  }
  if (baseline) {
    const bool known = std::any_of(entries.begin(), entries.end(), [&](const auto& e) { return e.first == *baseline; });
    if (!known) {
      std::string list;
      std::vector<std::string_view> labels;
      for (const auto& e : entries) list += (list.empty() ? "\"" : ", \"") + e.first + "\"", labels.push_back(e.first);
      throw_invalid(baseline_field, *baseline, "expected the label of an entry: " + list + did_you_mean(*baseline, labels));
    }
    report.baseline = baseline;
  } else {
    for (const auto& e : entries) {
      if (e.second == "uct") {
        report.baseline = e.first;
        break;
      }
    }
  }

  // label -> trial -> record
  std::map<std::string, std::map<int, const json*>> by_label;
  for (const json& record : records) {
    const std::string label = record.at("label").get<std::string>();
    const int trial = record.at("trial").get<int>();
    if (!by_label[label].emplace(trial, &record).second) {
      throw_invalid("record", "trial " + std::to_string(trial) + " label \"" + label + "\"",
                    "appears twice in trials.jsonl (a study directory written by two runs at once?)");
    }
  }

  auto metric = [](const json& record, const char* key) { return record.at(key).get<double>(); };
  for (std::size_t j = 0; j < entries.size(); ++j) {
    EntrySummary summary;
    summary.label = entries[j].first;
    summary.planner = entries[j].second;
    const auto& trials = by_label[summary.label];
    summary.trials = trials.size();
    if (trials.empty()) {
      report.entries.push_back(summary);
      continue;
    }
    std::vector<double> reward, reef, medians;
    double samples = 0.0;
    for (const auto& [trial, record] : trials) {
      reward.push_back(metric(*record, "total_reward"));
      reef.push_back(metric(*record, "reef_steps"));
      medians.push_back(record->at("decision_seconds").at("median").get<double>());
      samples += record->at("samples").at("per_decision_mean").get<double>();
    }
    const std::uint64_t id = label_id(summary.label);
    summary.reward = bootstrap_mean(reward, derive_seed(kBootstrapSeed, {id, 0}));
    summary.reef_steps = bootstrap_mean(reef, derive_seed(kBootstrapSeed, {id, 1}));
    std::sort(medians.begin(), medians.end());
    summary.median_decision_seconds = quantile_sorted(medians, 0.5);
    summary.samples_per_decision = samples / static_cast<double>(trials.size());
    summary.h_margin = diagnostics_mean(trials, "h_margin");
    summary.vacuous_fraction = diagnostics_mean(trials, "vacuous_fraction");
    if (report.baseline) {
      std::vector<double> reward_diff, reef_diff;
      const auto& base = by_label[*report.baseline];
      for (const auto& [trial, record] : trials) {
        const auto other = base.find(trial);
        if (other == base.end()) continue;
        reward_diff.push_back(metric(*record, "total_reward") - metric(*other->second, "total_reward"));
        reef_diff.push_back(metric(*record, "reef_steps") - metric(*other->second, "reef_steps"));
      }
      summary.paired = reward_diff.size();
      if (!reward_diff.empty()) {
        summary.reward_difference = bootstrap_mean(reward_diff, derive_seed(kBootstrapSeed, {id, 2}));
        summary.reef_difference = bootstrap_mean(reef_diff, derive_seed(kBootstrapSeed, {id, 3}));
      }
    }
    report.entries.push_back(summary);
  }
  return report;
}

}  // namespace

namespace {

// A diagnostics mean with 4 significant digits (margins reach 1e-4 on sailing), "-" when absent.
std::string optional_text(const std::optional<double>& x) {
  if (!x) return "-";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.4g", *x);
  return buffer;
}

std::string interval_text(const Interval& i, const char* format) {
  char buffer[128];
  std::snprintf(buffer, sizeof buffer, format, i.mean, i.low, i.high);
  return buffer;
}

}  // namespace

std::string format_table(const StudyReport& report) {
  std::size_t width = 5;
  for (const auto& e : report.entries) width = std::max(width, e.label.size());
  std::string out;
  char line[512];
  const std::string base = report.baseline ? *report.baseline : "(none)";
  std::snprintf(line, sizeof line, "%-*s %6s  %-30s %-24s %-30s %-24s %9s %8s %8s %8s\n", static_cast<int>(width),
                "entry", "trials", "total reward [95% CI]", "reef steps [95% CI]",
                ("reward - " + base).substr(0, 30).c_str(), ("reef - " + base).substr(0, 24).c_str(), "ms/dec", "samples",
                "h_margin", "vacuous");
  out += line;
  for (const auto& e : report.entries) {
    if (e.trials == 0) {
      std::snprintf(line, sizeof line, "%-*s %6zu  (no records)\n", static_cast<int>(width), e.label.c_str(), e.trials);
      out += line;
      continue;
    }
    const std::string rd = e.reward_difference ? interval_text(*e.reward_difference, "%.1f [%.1f, %.1f]") : "-";
    const std::string fd = e.reef_difference ? interval_text(*e.reef_difference, "%.2f [%.2f, %.2f]") : "-";
    std::snprintf(line, sizeof line, "%-*s %6zu  %-30s %-24s %-30s %-24s %9.3f %8.1f %8s %8s\n", static_cast<int>(width),
                  e.label.c_str(), e.trials, interval_text(e.reward, "%.1f [%.1f, %.1f]").c_str(),
                  interval_text(e.reef_steps, "%.2f [%.2f, %.2f]").c_str(), rd.c_str(), fd.c_str(),
                  1000.0 * e.median_decision_seconds, e.samples_per_decision, optional_text(e.h_margin).c_str(),
                  optional_text(e.vacuous_fraction).c_str());
    out += line;
  }
  return out;
}

std::string format_csv(const StudyReport& report) {
  std::string out =
      "label,planner,trials,reward_mean,reward_low,reward_high,reef_mean,reef_low,reef_high,baseline,paired,"
      "reward_diff_mean,reward_diff_low,reward_diff_high,reef_diff_mean,reef_diff_low,reef_diff_high,"
      "median_decision_seconds,samples_per_decision,h_margin,vacuous_fraction\n";
  auto number = [](double x) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.17g", x);
    return std::string(buffer);
  };
  auto quoted = [](const std::string& text) {
    std::string q = "\"";
    for (char c : text) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  };
  auto interval = [&](const std::optional<Interval>& i) {
    return i ? number(i->mean) + "," + number(i->low) + "," + number(i->high) : std::string(",,");
  };
  for (const auto& e : report.entries) {
    const bool any = e.trials > 0;
    out += quoted(e.label) + "," + e.planner + "," + std::to_string(e.trials) + "," +
           interval(any ? std::optional(e.reward) : std::nullopt) + "," +
           interval(any ? std::optional(e.reef_steps) : std::nullopt) + "," +
           (report.baseline ? quoted(*report.baseline) : std::string()) + "," + std::to_string(e.paired) + "," +
           interval(e.reward_difference) + "," + interval(e.reef_difference) + "," +
           (any ? number(e.median_decision_seconds) : "") + "," + (any ? number(e.samples_per_decision) : "") + "," +
           (e.h_margin ? number(*e.h_margin) : "") + "," + (e.vacuous_fraction ? number(*e.vacuous_fraction) : "") +
           "\n";
  }
  return out;
}

}  // namespace aags::experiment
