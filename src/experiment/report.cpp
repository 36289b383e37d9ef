// Study summaries: bootstrap confidence intervals and paired differences.
#include "aags/experiment/report.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "aags/env/factory.hpp"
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

StudyReport summarize_checked(const json& config, const std::vector<json>& records, const ReportOptions& options);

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

// record[key] where it is a number (truth.hpp: records on explicit models; a null score is
// a problem where the random policy is optimal).
std::optional<double> optional_metric(const json& record, const char* key) {
  const auto it = record.find(key);
  if (it == record.end() || !it->is_number()) return std::nullopt;
  return it->get<double>();
}

// Mean and CI of value_of(record) over the trials that have it, and the paired difference to
// the baseline's records over the trials both have.
template <class ValueOf>
void metric_summary(const std::map<int, const json*>& trials, const std::map<int, const json*>* base,
                    const ValueOf& value_of, std::uint64_t seed, std::uint64_t difference_seed,
                    std::optional<Interval>& mean, std::optional<Interval>& difference) {
  std::vector<double> values, differences;
  for (const auto& [trial, record] : trials) {
    const std::optional<double> x = value_of(*record);
    if (!x) continue;
    values.push_back(*x);
    if (!base) continue;
    const auto other = base->find(trial);
    if (other == base->end()) continue;
    if (const std::optional<double> y = value_of(*other->second)) differences.push_back(*x - *y);
  }
  if (!values.empty()) mean = bootstrap_mean(values, seed);
  if (!differences.empty()) difference = bootstrap_mean(differences, difference_seed);
}

void truth_summary(const std::map<int, const json*>& trials, const std::map<int, const json*>* base, const char* key,
                   std::uint64_t seed, std::uint64_t difference_seed, std::optional<Interval>& mean,
                   std::optional<Interval>& difference) {
  metric_summary(trials, base, [key](const json& record) { return optional_metric(record, key); }, seed, difference_seed,
                 mean, difference);
}

// The value of a metric in one record (none: the record does not have it).
std::optional<double> metric_value(const json& record, const MetricColumn& column) {
  const json* value = &record;
  for (const std::string& key : column.field) {
    if (!value->is_object()) return std::nullopt;
    const auto it = value->find(key);
    if (it == value->end()) return column.indicator ? std::optional(0.0) : std::nullopt;
    value = &*it;
  }
  if (column.indicator) return value->is_null() ? 0.0 : 1.0;
  if (value->is_boolean()) return value->get<bool>() ? 1.0 : 0.0;
  if (!value->is_number()) return std::nullopt;
  return value->get<double>();
}

// The bootstrap seeds of metric i: the first keeps the streams reef steps always had (1 and
// 3), so sailing's reports are what they were; the others come after the truth's (4..7).
std::pair<std::uint64_t, std::uint64_t> metric_streams(std::size_t i) {
  if (i == 0) return {1, 3};
  return {8 + 2 * i, 9 + 2 * i};
}

struct Entry {
  std::string label;
  std::string planner;
  const json* params = nullptr;  // config.json's params (the sweep values as written)
};

std::string quoted_list(const std::vector<Entry>& entries) {
  std::string list;
  for (const Entry& e : entries) list += (list.empty() ? "\"" : ", \"") + e.label + "\"";
  return list;
}

// An unknown label: the message lists the labels and suggests a near miss.
[[noreturn]] void throw_unknown_label(std::string_view field, const std::string& label, const std::vector<Entry>& entries,
                                      std::string_view what = "expected the label of an entry: ") {
  std::vector<std::string_view> labels;
  for (const Entry& e : entries) labels.push_back(e.label);
  throw_invalid(field, label, std::string(what) + quoted_list(entries) + did_you_mean(label, labels));
}

// A sweep value in a label: a string as is, anything else as JSON text (study.hpp).
std::string value_text(const json& value) { return value.is_string() ? value.get<std::string>() : value.dump(); }

// Is `label` (an entry's, whose value of the key is `text`) in the group `group`?
bool in_group(const std::string& label, const std::string& group, const std::string& key, const std::string& text) {
  if (label == group) return true;
  std::string replaced = group;
  const std::string placeholder = "{" + key + "}";
  for (std::size_t at = replaced.find(placeholder); at != std::string::npos; at = replaced.find(placeholder, at + text.size())) {
    replaced.replace(at, placeholder.size(), text);
  }
  if (replaced == label) return true;
  const std::string token = " " + key + "=" + text;
  const std::size_t at = label.find(token);
  return at != std::string::npos && label.substr(0, at) + label.substr(at + token.size()) == group;
}

}  // namespace

Interval wilson_interval(std::size_t successes, std::size_t n, double z) {
  assert(n >= 1 && successes <= n);
  const double nn = static_cast<double>(n);
  const double p = static_cast<double>(successes) / nn;
  const double z2 = z * z;
  const double denominator = 1.0 + z2 / nn;
  const double centre = (p + z2 / (2.0 * nn)) / denominator;
  const double half = z / denominator * std::sqrt(p * (1.0 - p) / nn + z2 / (4.0 * nn * nn));
  // At k = 0 (k = n) the lower (upper) end is exactly 0 (1); rounding would put it a hair off.
  return {p, successes == 0 ? 0.0 : std::max(0.0, centre - half), successes == n ? 1.0 : std::min(1.0, centre + half)};
}

double chance_agreement(std::span<const std::int64_t> a, std::span<const std::int64_t> b) {
  assert(a.size() == b.size() && !a.empty());
  std::map<std::int64_t, std::pair<double, double>> counts;  // action -> (count in a, count in b)
  for (std::int64_t x : a) counts[x].first += 1.0;
  for (std::int64_t x : b) counts[x].second += 1.0;
  const double n = static_cast<double>(a.size());
  double chance = 0.0;
  for (const auto& [action, c] : counts) chance += (c.first / n) * (c.second / n);
  return chance;
}

std::vector<MetricColumn> metric_columns(const json& config, const std::vector<json>& records) {
  const std::string env = config.is_object() && config.contains("env") && config["env"].is_string()
                              ? config["env"].get<std::string>()
                              : std::string("sailing");
  const MetricColumn terminal{"terminal rate", "terminal", "terminal", "terminal_rate", "terminal_rate_difference",
                              {"terminal"}, false, "%.3f"};
  if (env == "sailing") {
    return {{"reef steps", "reef", "reef", "reef_steps", "reef_difference", {"reef_steps"}, false, "%.2f"}};
  }
  if (env.rfind("python:", 0) == 0) {
    std::vector<MetricColumn> columns{terminal};
    std::set<std::string> names;
    for (const json& record : records) {
      const auto metrics = record.find("model_metrics");
      if (metrics == record.end() || !metrics->is_object()) continue;
      for (const auto& [name, value] : metrics->items()) names.insert(name);
    }
    for (const std::string& name : names) {
      columns.push_back({name, name, "model_" + name, "model_" + name, "model_" + name + "_difference",
                         {"model_metrics", name}, false, "%.3g"});
    }
    return columns;
  }
  const std::vector<std::string_view> built_in = environment_names();
  if (std::find(built_in.begin(), built_in.end(), env) == built_in.end()) return {};
  // The grid worlds and the textbook models: episodes that end at a goal.
  return {{"success rate", "success", "success", "success_rate", "success_rate_difference", {"first_step_at_goal"}, true,
           "%.3f"},
          terminal,
          {"steps to goal", "steps to goal", "steps_to_goal", "steps_to_goal", "steps_to_goal_difference",
           {"first_step_at_goal"}, false, "%.1f"}};
}

StudyReport summarize(const json& config, const std::vector<json>& records, const ReportOptions& options) {
  // config.json and trials.jsonl are written by `aags experiment`; a hand-edited file with a
  // missing field or a wrong type is reported, not an internal error.
  try {
    return summarize_checked(config, records, options);
  } catch (const json::exception& error) {
    throw_invalid("study", "config.json / trials.jsonl",
                  std::string("expected the files written by aags experiment: ") + error.what());
  }
}

StudyReport summarize(const json& config, const std::vector<json>& records, const std::optional<std::string>& baseline,
                      std::string_view baseline_field) {
  ReportOptions options;
  options.baseline = baseline;
  options.baseline_field = baseline_field;
  return summarize(config, records, options);
}

namespace {

StudyReport summarize_checked(const json& config, const std::vector<json>& records, const ReportOptions& options) {
  StudyReport report;
  report.expected_trials = config.at("trials").get<std::size_t>();
  report.metrics = metric_columns(config, records);
  std::vector<Entry> entries;
  static const json kNoParams = json::object();
  for (const json& entry : config.at("planners")) {
    const auto params = entry.find("params");
    entries.push_back({entry.at("label").get<std::string>(), entry.at("planner").get<std::string>(),
                       params != entry.end() && params->is_object() ? &*params : &kNoParams});
  }
  const auto known = [&](const std::string& label) {
    return std::any_of(entries.begin(), entries.end(), [&](const Entry& e) { return e.label == label; });
  };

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

  // The baseline of each entry (index into entries), by label or, with pair_by, by group.
  std::vector<std::optional<std::size_t>> baseline_of(entries.size());
  if (!options.pair_by) {
    if (options.baseline) {
      if (!known(*options.baseline)) throw_unknown_label(options.baseline_field, *options.baseline, entries);
      report.baseline = options.baseline;
    } else {
      for (const Entry& e : entries) {
        if (e.planner == "uct") {
          report.baseline = e.label;
          break;
        }
      }
    }
    if (report.baseline) {
      std::size_t b = 0;
      while (entries[b].label != *report.baseline) ++b;
      baseline_of.assign(entries.size(), b);
    }
  } else {
    const std::string& key = *options.pair_by;
    report.pair_by = key;
    // Each entry's value of the key: as the config gives it, else as its records resolved it.
    std::vector<std::optional<json>> value(entries.size());
    std::set<std::string> keys;
    for (std::size_t j = 0; j < entries.size(); ++j) {
      for (const auto& [k, v] : entries[j].params->items()) keys.insert(k);
      if (const auto it = entries[j].params->find(key); it != entries[j].params->end()) value[j] = *it;
      const auto& trials = by_label[entries[j].label];
      if (trials.empty()) continue;
      const auto found = trials.begin()->second->find("params");
      if (found == trials.begin()->second->end() || !found->is_object()) continue;
      const json& resolved = *found;
      for (const auto& [k, v] : resolved.items()) {
        if (k != "seed") keys.insert(k);
      }
      if (!value[j]) {
        if (const auto it = resolved.find(key); it != resolved.end()) value[j] = *it;
      }
    }
    if (std::none_of(value.begin(), value.end(), [](const auto& v) { return v.has_value(); })) {
      std::string list;
      std::vector<std::string_view> names;
      for (const std::string& k : keys) list += (list.empty() ? "" : ", ") + k, names.push_back(k);
      throw_invalid(options.pair_by_field, key,
                    "no entry has this key in its params; the entries' keys: " + list + did_you_mean(key, names));
    }
    std::string group;
    if (options.baseline) {
      group = *options.baseline;
    } else {
      // The group of the first uct entry: its label without its own " KEY=value".
      for (std::size_t j = 0; j < entries.size() && group.empty(); ++j) {
        if (entries[j].planner != "uct") continue;
        group = entries[j].label;
        if (!value[j]) break;
        const std::string token = " " + key + "=" + value_text(*value[j]);
        if (const std::size_t at = group.find(token); at != std::string::npos) group.erase(at, token.size());
      }
    }
    if (!group.empty()) {
      std::vector<std::size_t> members;
      for (std::size_t j = 0; j < entries.size(); ++j) {
        if (value[j] && in_group(entries[j].label, group, key, value_text(*value[j]))) members.push_back(j);
      }
      if (members.empty()) {
        throw_unknown_label(options.baseline_field, group, entries,
                            "expected the label of an entry with " + key + " in its params, or the label of a sweep over " + key +
                                " (e.g. \"UCT\" for \"UCT " + key + "=500\"): ");
      }
      for (std::size_t a = 0; a < members.size(); ++a) {
        for (std::size_t b = a + 1; b < members.size(); ++b) {
          if (*value[members[a]] == *value[members[b]]) {
            throw_invalid(options.baseline_field, group,
                          "with " + options.pair_by_field + " " + key + " it names entries \"" + entries[members[a]].label +
                              "\" and \"" + entries[members[b]].label + "\", both with " + key + " = " +
                              value[members[a]]->dump() + ": name one of them or a group with one entry per value");
          }
        }
      }
      report.baseline = group;
      for (std::size_t j = 0; j < entries.size(); ++j) {
        if (!value[j]) continue;
        for (std::size_t m : members) {
          if (*value[m] == *value[j]) baseline_of[j] = m;
        }
      }
    }
  }

  // The reference of the agreement and every entry's first actions.
  std::map<std::string, std::map<int, std::int64_t>> first_action;  // label -> trial -> action
  if (options.reference) {
    if (!known(*options.reference)) throw_unknown_label(options.reference_field, *options.reference, entries);
    if (config.value("mode", std::string("episodes")) != "decisions") {
      throw_invalid(options.reference_field, *options.reference,
                    "the agreement of first decisions needs a study run with \"mode\": \"decisions\" (its records "
                    "carry the first decision); this study's mode is \"episodes\"");
    }
    report.reference = options.reference;
    for (const auto& [label, trials] : by_label) {
      for (const auto& [trial, record] : trials) {
        first_action[label][trial] = record->at("decision").at("action").get<std::int64_t>();
      }
    }
  }

  auto metric = [](const json& record, const char* key) { return record.at(key).get<double>(); };
  for (std::size_t j = 0; j < entries.size(); ++j) {
    EntrySummary summary;
    summary.label = entries[j].label;
    summary.planner = entries[j].planner;
    if (baseline_of[j]) summary.baseline = entries[*baseline_of[j]].label;
    const auto& trials = by_label[summary.label];
    summary.trials = trials.size();
    if (trials.empty()) {
      report.entries.push_back(summary);
      continue;
    }
    std::vector<double> reward, medians;
    double samples = 0.0;
    for (const auto& [trial, record] : trials) {
      reward.push_back(metric(*record, "total_reward"));
      medians.push_back(record->at("decision_seconds").at("median").get<double>());
      samples += record->at("samples").at("per_decision_mean").get<double>();
    }
    const std::uint64_t id = label_id(summary.label);
    summary.reward = bootstrap_mean(reward, derive_seed(kBootstrapSeed, {id, 0}));
    std::sort(medians.begin(), medians.end());
    summary.median_decision_seconds = quantile_sorted(medians, 0.5);
    summary.samples_per_decision = samples / static_cast<double>(trials.size());
    summary.h_margin = diagnostics_mean(trials, "h_margin");
    summary.vacuous_fraction = diagnostics_mean(trials, "vacuous_fraction");
    summary.interval_width = diagnostics_mean(trials, "interval_width");
    if (summary.baseline) {
      std::vector<double> reward_diff;
      const auto& base = by_label[*summary.baseline];
      for (const auto& [trial, record] : trials) {
        const auto other = base.find(trial);
        if (other == base.end()) continue;
        reward_diff.push_back(metric(*record, "total_reward") - metric(*other->second, "total_reward"));
      }
      summary.paired = reward_diff.size();
      if (!reward_diff.empty()) {
        summary.reward_difference = bootstrap_mean(reward_diff, derive_seed(kBootstrapSeed, {id, 2}));
      }
    }
    const std::map<int, const json*>* base = summary.baseline ? &by_label[*summary.baseline] : nullptr;
    for (std::size_t m = 0; m < report.metrics.size(); ++m) {
      const MetricColumn& column = report.metrics[m];
      const auto [value_stream, difference_stream] = metric_streams(m);
      MetricSummary& s = summary.metrics.emplace_back();
      metric_summary(trials, base, [&](const json& record) { return metric_value(record, column); },
                     derive_seed(kBootstrapSeed, {id, value_stream}), derive_seed(kBootstrapSeed, {id, difference_stream}),
                     s.value, s.difference);
    }
    truth_summary(trials, base, "score", derive_seed(kBootstrapSeed, {id, 4}), derive_seed(kBootstrapSeed, {id, 5}),
                  summary.score, summary.score_difference);
    truth_summary(trials, base, "regret", derive_seed(kBootstrapSeed, {id, 6}), derive_seed(kBootstrapSeed, {id, 7}),
                  summary.regret, summary.regret_difference);
    report.has_score = report.has_score || summary.score.has_value();
    report.has_regret = report.has_regret || summary.regret.has_value();
    if (report.reference) {
      std::vector<std::int64_t> mine, theirs;
      const auto& reference = first_action[*report.reference];
      for (const auto& [trial, action] : first_action[summary.label]) {
        const auto other = reference.find(trial);
        if (other == reference.end()) continue;
        mine.push_back(action);
        theirs.push_back(other->second);
      }
      if (!mine.empty()) {
        Agreement agreement;
        agreement.compared = mine.size();
        for (std::size_t i = 0; i < mine.size(); ++i) agreement.agreed += mine[i] == theirs[i] ? 1 : 0;
        agreement.rate = wilson_interval(agreement.agreed, agreement.compared);
        agreement.chance = chance_agreement(mine, theirs);
        agreement.kappa = agreement.chance < 1.0 ? (agreement.rate.mean - agreement.chance) / (1.0 - agreement.chance) : NAN;
        summary.agreement = agreement;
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

// `text` left-aligned in `width` columns; with `cut`, cut to them.
std::string padded(std::string text, std::size_t width, bool cut = false) {
  if (cut && text.size() > width) text.resize(width);
  if (text.size() < width) text.resize(width, ' ');
  return text;
}

std::string interval_text(const Interval& i, const char* format) {
  char buffer[128];
  std::snprintf(buffer, sizeof buffer, format, i.mean, i.low, i.high);
  return buffer;
}


// The agreement columns of the table (with a reference): "agreement [CI] (k/n)", chance, kappa.
std::string agreement_text(const std::optional<Agreement>& a, std::size_t width) {
  std::string rate = "-";
  char numbers[64] = "      -       -";
  if (a) {
    char buffer[96];
    std::snprintf(buffer, sizeof buffer, "%.3f [%.3f, %.3f] (%zu/%zu)", a->rate.mean, a->rate.low, a->rate.high, a->agreed,
                  a->compared);
    rate = buffer;
    std::snprintf(numbers, sizeof numbers, "%7.3f %7.3f", a->chance, a->kappa);
  }
  rate.resize(std::max(rate.size(), width), ' ');
  return "  " + rate + " " + numbers;
}

}  // namespace

std::string format_table(const StudyReport& report) {
  std::size_t width = 5;
  for (const auto& e : report.entries) width = std::max(width, e.label.size());
  std::string out;
  char line[512];
  std::string base = report.baseline ? *report.baseline : "(none)";
  if (report.pair_by && report.baseline) base += " (same " + *report.pair_by + ")";
  const std::string agreement_header = report.reference ? "agreement with " + *report.reference + " [95% CI]" : "";
  const std::size_t agreement_width = std::max<std::size_t>(agreement_header.size(), 34);
  std::snprintf(line, sizeof line, "%-*s %6s  %-30s", static_cast<int>(width), "entry", "trials", "total reward [95% CI]");
  out += line;
  for (const MetricColumn& m : report.metrics) out += " " + padded(m.name + " [95% CI]", 24);
  out += " " + padded(("reward - " + base).substr(0, 30), 30);
  for (const MetricColumn& m : report.metrics) out += " " + padded(m.short_name + " - " + base, 24, true);
  std::snprintf(line, sizeof line, " %9s %8s %8s %8s %8s", "ms/dec", "samples", "h_margin", "vacuous", "width");
  out += line;
  if (report.has_score) {
    std::snprintf(line, sizeof line, "  %-24s %-26s", "score [95% CI]", ("score - " + base).substr(0, 26).c_str());
    out += line;
  }
  if (report.has_regret) {
    std::snprintf(line, sizeof line, "  %-24s", "regret [95% CI]");
    out += line;
  }
  if (report.reference) {
    std::string header = agreement_header;
    header.resize(agreement_width, ' ');
    out += "  " + header + "  chance   kappa";
  }
  out += '\n';
  for (const auto& e : report.entries) {
    if (e.trials == 0) {
      std::snprintf(line, sizeof line, "%-*s %6zu  (no records)\n", static_cast<int>(width), e.label.c_str(), e.trials);
      out += line;
      continue;
    }
    const std::string rd = e.reward_difference ? interval_text(*e.reward_difference, "%.1f [%.1f, %.1f]") : "-";
    std::snprintf(line, sizeof line, "%-*s %6zu  %-30s", static_cast<int>(width), e.label.c_str(), e.trials,
                  interval_text(e.reward, "%.1f [%.1f, %.1f]").c_str());
    out += line;
    const auto metric_text = [](const std::optional<Interval>& i, const char* format) {
      const std::string f = std::string(format) + " [" + format + ", " + format + "]";
      return i ? interval_text(*i, f.c_str()) : std::string("-");
    };
    for (std::size_t m = 0; m < report.metrics.size(); ++m) {
      out += " " + padded(metric_text(e.metrics[m].value, report.metrics[m].format), 24);
    }
    out += " " + padded(rd, 30);
    for (std::size_t m = 0; m < report.metrics.size(); ++m) {
      out += " " + padded(metric_text(e.metrics[m].difference, report.metrics[m].format), 24);
    }
    std::snprintf(line, sizeof line, " %9.3f %8.1f %8s %8s %8s", 1000.0 * e.median_decision_seconds,
                  e.samples_per_decision, optional_text(e.h_margin).c_str(), optional_text(e.vacuous_fraction).c_str(),
                  optional_text(e.interval_width).c_str());
    out += line;
    const auto optional_interval = [](const std::optional<Interval>& i) {
      return i ? interval_text(*i, "%.3f [%.3f, %.3f]") : std::string("-");
    };
    if (report.has_score) {
      std::snprintf(line, sizeof line, "  %-24s %-26s", optional_interval(e.score).c_str(),
                    optional_interval(e.score_difference).c_str());
      out += line;
    }
    if (report.has_regret) {
      // Regrets are shares of (R_max - R_min)/(1 - γ): often 1e-4 on the textbook models.
      const std::string regret = e.regret ? interval_text(*e.regret, "%.3g [%.3g, %.3g]") : std::string("-");
      std::snprintf(line, sizeof line, "  %-24s", regret.c_str());
      out += line;
    }
    if (report.reference) out += agreement_text(e.agreement, agreement_width);
    out += '\n';
  }
  return out;
}

std::string format_csv(const StudyReport& report) {
  std::string out = "label,planner,trials,reward_mean,reward_low,reward_high";
  for (const MetricColumn& m : report.metrics) out += "," + m.csv + "_mean," + m.csv + "_low," + m.csv + "_high";
  out += ",baseline,paired,reward_diff_mean,reward_diff_low,reward_diff_high";
  for (const MetricColumn& m : report.metrics) out += "," + m.csv + "_diff_mean," + m.csv + "_diff_low," + m.csv + "_diff_high";
  out += ",median_decision_seconds,samples_per_decision,h_margin,vacuous_fraction,interval_width";
  if (report.has_score) out += ",score_mean,score_low,score_high,score_diff_mean,score_diff_low,score_diff_high";
  if (report.has_regret) out += ",regret_mean,regret_low,regret_high,regret_diff_mean,regret_diff_low,regret_diff_high";
  if (report.reference) out += ",reference,compared,agreed,agreement,agreement_low,agreement_high,chance,kappa";
  out += '\n';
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
           interval(any ? std::optional(e.reward) : std::nullopt);
    for (std::size_t m = 0; m < report.metrics.size(); ++m) {
      out += "," + interval(m < e.metrics.size() ? e.metrics[m].value : std::nullopt);
    }
    out += "," + (e.baseline ? quoted(*e.baseline) : std::string()) + "," + std::to_string(e.paired) + "," +
           interval(e.reward_difference);
    for (std::size_t m = 0; m < report.metrics.size(); ++m) {
      out += "," + interval(m < e.metrics.size() ? e.metrics[m].difference : std::nullopt);
    }
    out += "," + (any ? number(e.median_decision_seconds) : "") + "," + (any ? number(e.samples_per_decision) : "") + "," +
           (e.h_margin ? number(*e.h_margin) : "") + "," + (e.vacuous_fraction ? number(*e.vacuous_fraction) : "") +
           "," + (e.interval_width ? number(*e.interval_width) : "");
    if (report.has_score) out += "," + interval(e.score) + "," + interval(e.score_difference);
    if (report.has_regret) out += "," + interval(e.regret) + "," + interval(e.regret_difference);
    if (report.reference) {
      const auto& a = e.agreement;
      out += "," + quoted(*report.reference) + "," + (a ? std::to_string(a->compared) : "0") + "," +
             (a ? std::to_string(a->agreed) : "0") + "," + interval(a ? std::optional(a->rate) : std::nullopt) + "," +
             (a ? number(a->chance) : "") + "," + (a && std::isfinite(a->kappa) ? number(a->kappa) : "");
    }
    out += "\n";
  }
  return out;
}

}  // namespace aags::experiment
