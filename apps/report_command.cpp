// `aags report DIR [--baseline LABEL [--pair-by KEY]] [--reference LABEL] [--csv] [--json]`:
// the summary table of a study per entry: mean and 95% bootstrap CI of total reward and of
// the environment's episode metrics (report.hpp, metric_columns), the paired differences to the baseline (the first UCT entry by default; with
// --pair-by, the baseline entry with the entry's value of KEY), the mean h_margin and
// vacuous_fraction of the decisions, and with --reference (a study of mode "decisions")
// the agreement of the first decisions with the reference entry's (report.hpp).
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>

#include "aags/error.hpp"
#include "aags/experiment/files.hpp"
#include "aags/experiment/report.hpp"
#include "aags/experiment/runner.hpp"
#include "cli_util.hpp"
#include "commands.hpp"

namespace aags::cli {
namespace {

nlohmann::json interval_json(const experiment::Interval& i) { return {{"mean", i.mean}, {"low", i.low}, {"high", i.high}}; }

}  // namespace

void add_report_command(CLI::App& app) {
  struct Arguments {
    std::string dir;
    std::optional<std::string> baseline;
    std::optional<std::string> pair_by;
    std::optional<std::string> reference;
    bool csv = false;
    bool json = false;
  };
  auto args = std::make_shared<Arguments>();
  CLI::App* command = app.add_subcommand("report", "Summary of a study: means, 95% bootstrap CIs, paired differences");
  command->add_option("DIR", args->dir, "Study directory written by `aags experiment`")->required();
  command->add_option("--baseline", args->baseline, "Label of the baseline entry (default: the first UCT entry)");
  command->add_option("--pair-by", args->pair_by,
                      "Compare each entry with the baseline entry of its value of this params key (e.g. budget: AAGS at "
                      "budget b with UCT at budget b); --baseline then names the sweep's label, e.g. UCT for \"UCT "
                      "budget=500\"");
  command->add_option("--reference", args->reference,
                      "Label of the reference entry: per entry, the share of trials whose first action equals the "
                      "reference's, with the chance level and a 95% Wilson CI (studies of \"mode\": \"decisions\")");
  command->add_flag("--csv", args->csv, "Also write DIR/summary.csv");
  command->add_flag("--json", args->json, "Print the summary as one JSON line instead of a table");
  command->callback([args] {
    const std::filesystem::path dir = args->dir;
    const nlohmann::json config = experiment::read_config_file(dir);
    const auto records = experiment::read_trials(dir);
    experiment::ReportOptions options;
    options.baseline = args->baseline;
    options.pair_by = args->pair_by;
    options.reference = args->reference;
    options.baseline_field = "--baseline";
    options.pair_by_field = "--pair-by";
    options.reference_field = "--reference";
    const experiment::StudyReport report = experiment::summarize(config, records, options);
    if (args->csv) {
      experiment::write_file_atomically("--csv", dir / "summary.csv", experiment::format_csv(report));
    }
    if (args->json) {
      nlohmann::json entries = nlohmann::json::array();
      for (const auto& e : report.entries) {
        nlohmann::json item = {{"label", e.label}, {"planner", e.planner}, {"trials", e.trials}, {"paired", e.paired},
                               {"median_decision_seconds", e.median_decision_seconds},
                               {"samples_per_decision", e.samples_per_decision}};
        if (e.trials > 0) item["reward"] = interval_json(e.reward);
        if (e.reward_difference) item["reward_difference"] = interval_json(*e.reward_difference);
        // The environment's metrics (report.hpp, metric_columns), each where some trial has it.
        for (std::size_t m = 0; m < e.metrics.size(); ++m) {
          if (e.metrics[m].value) item[report.metrics[m].json] = interval_json(*e.metrics[m].value);
          if (e.metrics[m].difference) item[report.metrics[m].json_difference] = interval_json(*e.metrics[m].difference);
        }
        item["h_margin"] = e.h_margin ? nlohmann::json(*e.h_margin) : nlohmann::json();
        item["vacuous_fraction"] = e.vacuous_fraction ? nlohmann::json(*e.vacuous_fraction) : nlohmann::json();
        item["interval_width"] = e.interval_width ? nlohmann::json(*e.interval_width) : nlohmann::json();
        item["baseline"] = e.baseline ? nlohmann::json(*e.baseline) : nlohmann::json();
        // Planning quality (truth.hpp): only in studies whose records have it.
        const auto optional_interval = [](const std::optional<experiment::Interval>& i) {
          return i ? interval_json(*i) : nlohmann::json();
        };
        if (report.has_score) {
          item["score"] = optional_interval(e.score);
          item["score_difference"] = optional_interval(e.score_difference);
        }
        if (report.has_regret) {
          item["regret"] = optional_interval(e.regret);
          item["regret_difference"] = optional_interval(e.regret_difference);
        }
        if (report.reference) {
          if (e.agreement) {
            const experiment::Agreement& a = *e.agreement;
            item["agreement"] = {{"compared", a.compared}, {"agreed", a.agreed}, {"rate", interval_json(a.rate)},
                                 {"chance", a.chance},
                                 {"kappa", std::isfinite(a.kappa) ? nlohmann::json(a.kappa) : nlohmann::json()}};
          } else {
            item["agreement"] = nullptr;
          }
        }
        entries.push_back(item);
      }
      nlohmann::json summary = {{"baseline", report.baseline ? nlohmann::json(*report.baseline) : nlohmann::json()},
                                {"expected_trials", report.expected_trials},
                                {"entries", entries}};
      if (report.pair_by) summary["pair_by"] = *report.pair_by;
      if (report.reference) summary["reference"] = *report.reference;
      print_json_line(summary);
    } else {
      std::cout << experiment::format_table(report);
    }
  });
}

}  // namespace aags::cli
