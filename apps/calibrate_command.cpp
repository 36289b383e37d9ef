// `aags calibrate`: generates the calibrated confidence table (data/calibrated_confidence.csv)
// by Monte-Carlo, or reports every confidence model's calibration error against a fresh
// Monte-Carlo estimate (docs/ALGORITHMS.md §4, docs/CONFIDENCE.md).
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "aags/calibration.hpp"
#include "aags/confidence.hpp"
#include "aags/dist2belief.hpp"
#include "aags/error.hpp"
#include "aags/experiment/files.hpp"
#include "cli_util.hpp"
#include "commands.hpp"

namespace aags::detail {
std::string_view calibrated_confidence_csv();  // the embedded table (cmake/EmbedText.cmake)
}

namespace aags::cli {
namespace {

struct CalibrateArguments {
  std::string out;
  bool report = false;
  bool json = false;
  std::string seed;
  std::string trials;
};

std::uint64_t parse_whole(std::string_view field, const std::string& text, std::uint64_t minimum) {
  const std::vector<std::uint64_t> values = parse_count_list(field, text);
  if (values.size() != 1 || values[0] < minimum) {
    throw_invalid(field, text, "expected one whole number >= " + std::to_string(minimum));
  }
  return values[0];
}

std::string format(double value, const char* pattern = "%.4f") {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, pattern, value);
  return buffer;
}

void run_generate(const CalibrateArguments& args) {
  calibration::TableSpec spec = calibration::default_table_spec();
  if (!args.seed.empty()) spec.seed = parse_whole("--seed", args.seed, 0);
  if (!args.trials.empty()) spec.trials = parse_whole("--trials", args.trials, 1);
  // The output's directory is checked before the long computation; the table is written
  // whole at the end (a failed or interrupted run leaves the previous file, if any).
  {
    const std::filesystem::path out = args.out;
    const std::filesystem::path parent = out.has_parent_path() ? out.parent_path() : std::filesystem::path(".");
    std::error_code error;
    if (std::filesystem::is_directory(out, error)) throw_invalid("--out", args.out, "expected a file path, not a directory");
    if (!std::filesystem::is_directory(parent, error)) {
      throw_invalid("--out", args.out, "expected a file in an existing directory (" + parent.string() + " is none)");
    }
  }
  const auto start = std::chrono::steady_clock::now();
  const calibration::ConfidenceTable table = calibration::generate_table(spec);
  const std::string csv = calibration::table_to_csv(table);
  experiment::write_file_atomically("--out", args.out, csv);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "wrote " << args.out << ": k " << spec.outcomes.front() << ".." << spec.outcomes.back() << ", "
            << spec.samples.size() << " values of N (1.." << spec.samples.back() << "), " << spec.epsilons.size()
            << " values of eps; seed " << spec.seed << ", " << spec.trials << " trials per (k, N); max standard error "
            << format(table.max_standard_error) << "; " << csv.size() << " bytes; " << format(seconds, "%.1f")
            << " s\n";
}

struct ErrorSummary {
  double sum_abs = 0.0;
  double sum_signed = 0.0;
  double max_abs = -1.0;
  int max_k = 0;
  double max_epsilon = 0.0;
  std::uint64_t max_samples = 0;
  std::uint64_t points = 0;

  void add(double error, int k, double epsilon, std::uint64_t samples) {
    sum_abs += std::abs(error);
    sum_signed += error;
    ++points;
    if (std::abs(error) > max_abs) {
      max_abs = std::abs(error);
      max_k = k;
      max_epsilon = epsilon;
      max_samples = samples;
    }
  }
  nlohmann::json to_json() const {
    return {{"mean_abs_error", sum_abs / static_cast<double>(points)},
            {"max_abs_error", max_abs},
            {"max_at", {{"outcomes", max_k}, {"epsilon", max_epsilon}, {"samples", max_samples}}},
            {"mean_signed_error", sum_signed / static_cast<double>(points)},
            {"points", points}};
  }
};

// The report's grid and results: every model's error against a fresh estimate.
struct CalibrationReport {
  std::uint64_t seed = 0;
  std::uint64_t trials = 0;
  std::vector<int> ks{2, 3, 4, 8};
  std::vector<double> epsilons{0.1, 0.2, 0.3, 0.5};
  static constexpr std::uint64_t kMaxSamples = 200;
  std::optional<calibration::ConfidenceTable> table;  // the one the library was built with
  std::vector<ConfidenceModel> models;
  std::string calibrated_note;  // why the calibrated model was skipped, if it was
  // Overall and per-k summaries, [model][0] overall, [model][1 + ki] per k.
  std::vector<std::vector<ErrorSummary>> summaries;
  // The confidence_outcomes rules (dist2belief.hpp), the model evaluated at k_rule(k_obs) with
  // k_obs the outcomes the samples showed (K_max = 12), [model][rule]:
  //   large:       E[c(k_rule(k_obs))] minus P(D < ε/2), per (k, ε, N) point;
  //   conditional: Σ_{k_obs} P(k_obs)·|c(k_rule(k_obs)) - P(D < ε/2 | k_obs)| (the error an edge
  //                with k_obs observed outcomes sees; includes the estimate's noise, the same
  //                for every rule).
  static constexpr int kRuleKMax = 12;
  std::vector<std::vector<ErrorSummary>> rule_large;
  std::vector<std::vector<ErrorSummary>> rule_conditional;
  double max_standard_error = 0.0;
  double seconds = 0.0;
};

// Every confidence model, the calibrated one only if its table loads.
void add_models(CalibrationReport& report) {
  for (const std::string& name : ConfidenceModel::names()) {
    const ConfidenceModel model = ConfidenceModel::from_name(name);
    if (model.kind() == ConfidenceModel::Kind::kCalibrated) {
      try {
        model.confidence(0.5, 1.0, 2);
      } catch (const std::runtime_error& error) {
        report.calibrated_note = error.what();
        continue;
      }
    }
    report.models.push_back(model);
  }
}

void compute_errors(CalibrationReport& report) {
  const auto& ks = report.ks;
  const auto& epsilons = report.epsilons;
  report.summaries.assign(report.models.size(), std::vector<ErrorSummary>(ks.size() + 1));
  report.rule_large.assign(report.models.size(), std::vector<ErrorSummary>(confidence_outcomes_names().size()));
  report.rule_conditional.assign(report.models.size(), std::vector<ErrorSummary>(confidence_outcomes_names().size()));
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t ki = 0; ki < ks.size(); ++ki) {
    for (std::uint64_t n = 1; n <= CalibrationReport::kMaxSamples; ++n) {
      // The same draws as estimate_confidence, split by the outcomes observed.
      const calibration::ObservedOutcomeEstimate split =
          calibration::estimate_confidence_by_observed_outcomes(ks[ki], n, epsilons, report.trials, report.seed);
      std::vector<double> fresh(epsilons.size(), 0.0);
      for (std::size_t seen = 0; seen < split.trials.size(); ++seen) {
        for (std::size_t ei = 0; ei < epsilons.size(); ++ei) fresh[ei] += static_cast<double>(split.successes[seen][ei]);
      }
      for (double& f : fresh) f /= static_cast<double>(report.trials);
      for (std::size_t m = 0; m < report.models.size(); ++m) {
        for (std::size_t r = 0; r < confidence_outcomes_names().size(); ++r) {
          const auto rule = static_cast<ConfidenceOutcomes>(r);
          for (std::size_t ei = 0; ei < epsilons.size(); ++ei) {
            double mean_c = 0.0;
            double conditional = 0.0;
            for (std::size_t seen = 1; seen < split.trials.size(); ++seen) {
              if (split.trials[seen] == 0) continue;
              const double weight = static_cast<double>(split.trials[seen]) / static_cast<double>(report.trials);
              const int k_rule = confidence_outcomes_for(rule, static_cast<int>(seen), CalibrationReport::kRuleKMax);
              const double c = report.models[m].confidence(epsilons[ei], static_cast<double>(n), k_rule);
              const double hit = static_cast<double>(split.successes[seen][ei]) / static_cast<double>(split.trials[seen]);
              mean_c += weight * c;
              conditional += weight * std::abs(c - hit);
            }
            report.rule_large[m][r].add(mean_c - fresh[ei], ks[ki], epsilons[ei], n);
            report.rule_conditional[m][r].add(conditional, ks[ki], epsilons[ei], n);
          }
        }
      }
      for (std::size_t ei = 0; ei < epsilons.size(); ++ei) {
        report.max_standard_error = std::max(report.max_standard_error,
                                             std::sqrt(fresh[ei] * (1.0 - fresh[ei]) / static_cast<double>(report.trials)));
        for (std::size_t m = 0; m < report.models.size(); ++m) {
          const double error = report.models[m].confidence(epsilons[ei], static_cast<double>(n), ks[ki]) - fresh[ei];
          report.summaries[m][0].add(error, ks[ki], epsilons[ei], n);
          report.summaries[m][1 + ki].add(error, ks[ki], epsilons[ei], n);
        }
      }
    }
  }
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void print_report_json(const CalibrationReport& report) {
  nlohmann::json out;
  out["reference"] = {{"seed", report.seed},
                      {"trials", report.trials},
                      {"max_standard_error", report.max_standard_error},
                      {"outcomes", report.ks},
                      {"epsilons", report.epsilons},
                      {"samples", {{"min", 1}, {"max", CalibrationReport::kMaxSamples}}}};
  out["error"] = "model confidence minus Monte-Carlo estimate";
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t m = 0; m < report.models.size(); ++m) {
    nlohmann::json entry = report.summaries[m][0].to_json();
    entry["model"] = std::string(report.models[m].name());
    nlohmann::json by_k = nlohmann::json::array();
    for (std::size_t ki = 0; ki < report.ks.size(); ++ki) {
      nlohmann::json row = report.summaries[m][1 + ki].to_json();
      row["outcomes"] = report.ks[ki];
      by_k.push_back(row);
    }
    entry["by_outcomes"] = by_k;
    nlohmann::json rules = nlohmann::json::object();
    for (std::size_t r = 0; r < confidence_outcomes_names().size(); ++r) {
      rules[confidence_outcomes_names()[r]] = {{"in_the_large", report.rule_large[m][r].to_json()},
                                               {"conditional_on_observed", report.rule_conditional[m][r].to_json()}};
    }
    entry["confidence_outcomes"] = rules;
    list.push_back(entry);
  }
  out["models"] = list;
  if (report.table) out["table"] = {{"seed", report.table->seed}, {"trials", report.table->trials}};
  if (!report.calibrated_note.empty()) out["skipped"] = {{"calibrated", report.calibrated_note}};
  print_json_line(out);
}

void print_report_table(const CalibrationReport& report) {
  std::cout << "Calibration error = model c minus a fresh Monte-Carlo estimate (seed " << report.seed << ", "
            << report.trials << " trials per (k, N), standard error <= " << format(report.max_standard_error) << ")\n"
            << "grid: k in {2, 3, 4, 8}, eps in {0.1, 0.2, 0.3, 0.5}, every N in 1.." << CalibrationReport::kMaxSamples
            << " (" << report.ks.size() * report.epsilons.size() * CalibrationReport::kMaxSamples << " points); "
            << format(report.seconds, "%.1f") << " s\n";
  if (report.table) {
    std::cout << "calibrated table: seed " << report.table->seed << ", " << report.table->trials << " trials per (k, N)\n";
  }
  std::cout << '\n';
  std::printf("%-11s %-4s %10s %10s %10s   %s\n", "model", "k", "mean|err|", "max|err|", "mean err", "max at (k, eps, N)");
  for (std::size_t m = 0; m < report.models.size(); ++m) {
    for (std::size_t row = 0; row <= report.ks.size(); ++row) {
      const ErrorSummary& s = report.summaries[m][row];
      const std::string k_label = row == 0 ? "all" : std::to_string(report.ks[row - 1]);
      std::printf("%-11s %-4s %10.4f %10.4f %+10.4f   (%d, %.1f, %llu)\n",
                  row == 0 ? std::string(report.models[m].name()).c_str() : "", k_label.c_str(),
                  s.sum_abs / static_cast<double>(s.points), s.max_abs, s.sum_signed / static_cast<double>(s.points),
                  s.max_k, s.max_epsilon, static_cast<unsigned long long>(s.max_samples));
    }
  }
  std::cout << "\nconfidence_outcomes rules: k is not known, the model is taken at k_rule(k_obs), k_obs = the outcomes\n"
               "the N samples showed (K_max " << CalibrationReport::kRuleKMax << "); same points and draws as above.\n"
               "large = E[c] - P(hit) per point; cond = sum over k_obs of P(k_obs)|c - P(hit | k_obs)|\n";
  std::printf("%-11s %-9s %11s %11s %11s %11s\n", "model", "rule", "large|err|", "large err", "cond|err|", "cond max");
  for (std::size_t m = 0; m < report.models.size(); ++m) {
    for (std::size_t r = 0; r < confidence_outcomes_names().size(); ++r) {
      const ErrorSummary& large = report.rule_large[m][r];
      const ErrorSummary& cond = report.rule_conditional[m][r];
      std::printf("%-11s %-9s %11.4f %+11.4f %11.4f %11.4f\n", r == 0 ? std::string(report.models[m].name()).c_str() : "",
                  confidence_outcomes_names()[r].c_str(), large.sum_abs / static_cast<double>(large.points),
                  large.sum_signed / static_cast<double>(large.points), cond.sum_abs / static_cast<double>(cond.points),
                  cond.max_abs);
    }
  }
  std::fflush(stdout);
  if (!report.calibrated_note.empty()) std::cout << "\ncalibrated skipped: " << report.calibrated_note << '\n';
}

void run_report(const CalibrateArguments& args) {
  CalibrationReport report;
  report.seed = args.seed.empty() ? calibration::kDefaultReportSeed : parse_whole("--seed", args.seed, 0);
  report.trials = args.trials.empty() ? calibration::kDefaultReportTrials : parse_whole("--trials", args.trials, 1);
  try {
    report.table = calibration::parse_table_csv(detail::calibrated_confidence_csv());
  } catch (const std::runtime_error&) {
    // absent: the calibrated model is skipped (add_models)
  }
  if (report.seed == (report.table ? report.table->seed : calibration::kDefaultTableSeed)) {
    throw_invalid("--seed", report.seed, "the report needs a fresh estimate: any seed but the table's");
  }
  add_models(report);
  compute_errors(report);
  if (args.json) {
    print_report_json(report);
  } else {
    print_report_table(report);
  }
}

}  // namespace

void add_calibrate_command(CLI::App& app) {
  auto args = std::make_shared<CalibrateArguments>();
  CLI::App* command = app.add_subcommand(
      "calibrate", "Generate the calibrated confidence table (--out FILE) or report every confidence model's "
                   "calibration error against a fresh Monte-Carlo estimate (--report)");
  CLI::Option* out = command->add_option("--out", args->out, "write the table to this CSV file");
  CLI::Option* report = command->add_flag("--report", args->report, "print each model's calibration error");
  out->excludes(report);
  command->add_flag("--json", args->json, "with --report: print one JSON object");
  command->add_option("--seed", args->seed,
                      "master seed (default " + std::to_string(calibration::kDefaultTableSeed) + " for the table, " +
                          std::to_string(calibration::kDefaultReportSeed) + " for the report)");
  command->add_option("--trials", args->trials,
                      "Monte-Carlo trials per (k, N) (default " + std::to_string(calibration::kDefaultTableTrials) +
                          " for the table, " + std::to_string(calibration::kDefaultReportTrials) + " for the report)");
  command->callback([args] {
    if (args->out.empty() == !args->report) {
      throw_invalid("--out/--report", args->report ? "both given" : "neither given", "give exactly one of them");
    }
    if (args->report) {
      run_report(*args);
    } else {
      if (args->json) throw_invalid("--json", "given with --out", "--json goes with --report only");
      run_generate(*args);
    }
  });
}

}  // namespace aags::cli
