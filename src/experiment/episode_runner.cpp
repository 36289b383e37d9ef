// The episode runner's non-template parts (include/aags/experiment/episode_runner.hpp): the
// per-decision statistics and the by-name entry point.
#include "aags/experiment/episode_runner.hpp"

#include <algorithm>
#include <cmath>

#include "aags/planners/planner_registry.hpp"

namespace aags::experiment {
namespace {

double median_of(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

// Mean of the non-NaN values of one DiagnosticsRow member; null when there is none.
nlohmann::json mean_of_present(const std::vector<DiagnosticsRow>& rows, double DiagnosticsRow::*member) {
  double sum = 0.0;
  std::size_t n = 0;
  for (const DiagnosticsRow& row : rows) {
    const double x = row.*member;
    if (!std::isnan(x)) sum += x, ++n;
  }
  return n == 0 ? nlohmann::json(nullptr) : nlohmann::json(sum / static_cast<double>(n));
}

nlohmann::json diagnostics_json(const std::vector<DiagnosticsRow>& rows) {
  return {{"max_depth", mean_of_present(rows, &DiagnosticsRow::max_depth)},
          {"vacuous_fraction", mean_of_present(rows, &DiagnosticsRow::vacuous_fraction)},
          {"interval_width", mean_of_present(rows, &DiagnosticsRow::interval_width)},
          {"known_edges", mean_of_present(rows, &DiagnosticsRow::known_edges)},
          {"h_margin", mean_of_present(rows, &DiagnosticsRow::h_margin)},
          {"chosen_root_count", mean_of_present(rows, &DiagnosticsRow::chosen_root_count)},
          {"chosen_frame_mass", mean_of_present(rows, &DiagnosticsRow::chosen_frame_mass)}};
}

}  // namespace

DiagnosticsRow diagnostics_row(const Decision& decision) {
  const DecisionDiagnostics& d = decision.diagnostics;
  DiagnosticsRow row;
  row.max_depth = d.max_depth;
  row.vacuous_fraction = d.vacuous_fraction;
  row.interval_width = d.interval_width;
  row.known_edges = static_cast<double>(d.known_edges);
  row.h_margin = d.h_margin;
  for (std::size_t a = 0; a < decision.actions.size(); ++a) {
    if (decision.actions[a].action != decision.action) continue;
    row.chosen_root_count = static_cast<double>(decision.actions[a].count);
    if (a < d.frame_mass_root.size()) row.chosen_frame_mass = d.frame_mass_root[a];
    break;
  }
  return row;
}

nlohmann::json decision_statistics_json(const EpisodeResult& result) {
  const std::vector<double>& times = result.decision_seconds;
  double sum = 0.0, max_time = 0.0;
  for (double t : times) sum += t, max_time = std::max(max_time, t);
  std::uint64_t total_samples = 0, max_samples = 0;
  for (std::uint64_t s : result.decision_samples) total_samples += s, max_samples = std::max(max_samples, s);
  const std::size_t n = result.decision_samples.size();
  return {{"decisions", times.size()},
          {"decision_seconds",
           {{"median", median_of(times)},
            {"mean", times.empty() ? 0.0 : sum / static_cast<double>(times.size())},
            {"max", max_time}}},
          {"samples",
           {{"total", total_samples},
            {"per_decision_mean", n == 0 ? 0.0 : static_cast<double>(total_samples) / static_cast<double>(n)},
            {"per_decision_max", max_samples}}},
          {"diagnostics", diagnostics_json(result.decision_diagnostics)}};
}

EpisodeResult run_episode_by_name(const AnyEnvironment& env, std::string_view planner, const nlohmann::json& config,
                                  std::uint64_t env_step_seed, const EpisodeOptions& options) {
  return with_env_and_named_planner(env, planner, config, [&](const auto& concrete, auto& instance) {
    Rng env_rng(env_step_seed);
    return run_episode(concrete, instance, env_rng, options);
  });
}

}  // namespace aags::experiment
