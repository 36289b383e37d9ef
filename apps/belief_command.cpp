// `aags belief`: counts -> belief function (dist2belief, docs/ALGORITHMS.md §3) and, given outcome
// values, its lower and upper expectation (docs/ALGORITHMS.md §2).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <numeric>
#include <optional>
#include <string>

#include "aags/confidence.hpp"
#include "aags/dist2belief.hpp"
#include "aags/error.hpp"
#include "cli_util.hpp"
#include "commands.hpp"

namespace aags::cli {
namespace {

struct BeliefArguments {
  std::string counts;
  std::string values;
  double epsilon = 0.2;
  std::string model = "logistic";
  std::optional<double> confidence;
  std::optional<double> vmin;
  std::optional<double> vmax;
  std::string method = "nonneg";
  int k_max = 12;
  bool json = false;
};

// The observed outcomes a focal set of the belief function holds (cells expanded).
std::vector<int> members_of(const BeliefFunction& belief, FocalSet set) {
  std::vector<int> members;
  for (std::size_t i = 0; i < belief.num_outcomes(); ++i) {
    if (set.outcomes >> belief.cell_of(i) & 1U) members.push_back(static_cast<int>(i));
  }
  return members;
}

std::string set_label(const std::vector<int>& members) {
  std::string label = "{";
  for (std::size_t i = 0; i < members.size(); ++i) label += (i ? "," : "") + std::to_string(members[i]);
  return label + "}";
}

// The outcome values of --values and the bounds V_min, V_max of the phantom outcomes L, U
// (Lemma 1 needs every value inside [V_min, V_max]); none without --values.
struct OutcomeValues {
  std::vector<double> values;
  double v_min = 0.0;
  double v_max = 0.0;
};

OutcomeValues parse_values(const BeliefArguments& args, std::size_t count) {
  for (const auto& [flag, bound] : {std::pair{"--vmin", args.vmin}, std::pair{"--vmax", args.vmax}}) {
    if (bound && !std::isfinite(*bound)) throw_invalid(flag, *bound, "expected a finite number");
  }
  OutcomeValues out;
  if (args.values.empty()) {
    if (args.vmin || args.vmax) {
      throw_invalid(args.vmin ? "--vmin" : "--vmax", args.vmin ? *args.vmin : *args.vmax, "only allowed together with --values");
    }
    return out;
  }
  out.values = parse_number_list("--values", args.values);
  if (out.values.size() != count) {
    throw_invalid("--values", args.values,
                  "expected one value per count (" + std::to_string(count) + " counts, " +
                      std::to_string(out.values.size()) + " values)");
  }
  const auto [low, high] = std::minmax_element(out.values.begin(), out.values.end());
  out.v_min = args.vmin.value_or(*low);
  out.v_max = args.vmax.value_or(*high);
  if (out.v_min > out.v_max) throw_invalid("--vmin", out.v_min, "expected --vmin <= --vmax (" + std::to_string(out.v_max) + ")");
  if (out.v_min > *low) throw_invalid("--vmin", out.v_min, "expected --vmin <= every value (smallest " + std::to_string(*low) + ")");
  if (out.v_max < *high) throw_invalid("--vmax", out.v_max, "expected --vmax >= every value (largest " + std::to_string(*high) + ")");
  return out;
}

// The counts, checked to add up to 1..2^64-1 (named by the whole --counts text).
std::vector<std::uint64_t> parse_counts(const BeliefArguments& args, std::uint64_t& total) {
  const std::vector<std::uint64_t> counts = parse_count_list("--counts", args.counts);
  total = 0;
  for (std::uint64_t count : counts) {
    if (__builtin_add_overflow(total, count, &total)) {
      throw_invalid("--counts", args.counts, "the counts must add up to at most 2^64 - 1");
    }
  }
  if (total == 0) throw_invalid("--counts", args.counts, "the counts must add up to more than 0");
  return counts;
}

void print_json(const BeliefFunction& belief, std::size_t outcomes, const std::optional<Interval>& bounds) {
  const MassFunction& mass = belief.mass();
  nlohmann::json out;
  out["confidence"] = belief.confidence();
  nlohmann::json focal = nlohmann::json::array();
  for (std::size_t j = 0; j < mass.focal_sets().size(); ++j) {
    const FocalSet set = mass.focal_sets()[j];
    nlohmann::json entry;
    if (set == mass.frame()) {
      entry["outcomes"] = "frame";
    } else {
      entry["outcomes"] = members_of(belief, set);
    }
    entry["mass"] = mass.masses()[j];
    focal.push_back(entry);
  }
  out["focal_sets"] = focal;
  nlohmann::json bel = nlohmann::json::array();
  nlohmann::json pl = nlohmann::json::array();
  for (std::size_t i = 0; i < outcomes; ++i) {
    bel.push_back(belief.belief_of(i));
    pl.push_back(belief.plausibility_of(i));
  }
  out["bel"] = bel;
  out["pl"] = pl;
  if (bounds) {
    out["lower"] = bounds->lower;
    out["upper"] = bounds->upper;
  }
  print_json_line(out);
}

void print_table(const BeliefArguments& args, const BeliefFunction& belief, const std::vector<std::uint64_t>& counts,
                 std::uint64_t total, const OutcomeValues& values, const std::optional<Interval>& bounds) {
  const MassFunction& mass = belief.mass();
  std::printf("dist2belief: k = %zu outcomes, N = %llu samples, epsilon = %g, %s solution\n", counts.size(),
              static_cast<unsigned long long>(total), args.epsilon,
              dist2belief_method_from_name(args.method, "--dist2belief") == Dist2BeliefMethod::kPseudoInverse
                  ? "pseudo-inverse"
                  : "non-negative minimum-norm");
  std::printf("confidence c = %.6f (%s)%s\n\n", belief.confidence(),
              args.confidence ? "given" : args.model.c_str(),
              belief.merged() ? "; outcomes merged beyond k_max" : "");
  std::printf("%-28s %12s\n", "focal set", "mass");
  for (std::size_t j = 0; j < mass.focal_sets().size(); ++j) {
    const FocalSet set = mass.focal_sets()[j];
    const std::string label = set == mass.frame() ? "frame (all outcomes, L, U)" : set_label(members_of(belief, set));
    std::printf("%-28s %12.6f\n", label.c_str(), mass.masses()[j]);
  }
  std::printf("\n%-8s %10s %10s %10s %10s\n", "outcome", "count", "p_hat", "Bel", "Pl");
  for (std::size_t i = 0; i < counts.size(); ++i) {
    std::printf("%-8zu %10llu %10.4f %10.6f %10.6f\n", i, static_cast<unsigned long long>(counts[i]),
                static_cast<double>(counts[i]) / static_cast<double>(total), belief.belief_of(i),
                belief.plausibility_of(i));
  }
  if (bounds) {
    std::printf("\nlower expectation %.6f, upper expectation %.6f (V_min = %g, V_max = %g)\n", bounds->lower,
                bounds->upper, values.v_min, values.v_max);
  }
}

void run_belief(const BeliefArguments& args) {
  // Validate everything before printing anything. The options are checked by the library
  // (Dist2BeliefOptions::validate, the Dist2Belief constructor), its field names mapped to
  // the flags.
  std::uint64_t total = 0;
  const std::vector<std::uint64_t> counts = parse_counts(args, total);
  Dist2BeliefOptions options;
  options.epsilon = args.epsilon;
  options.k_max = args.k_max;
  options.method = dist2belief_method_from_name(args.method, "--dist2belief");
  const ConfidenceModel model = ConfidenceModel::from_name(args.model, "--confidence-model");
  std::optional<Dist2Belief> to_belief;
  with_flag_names({{"epsilon", "--epsilon"}, {"k_max", "--k-max"}, {"confidence", "--confidence"}},
                  [&] { to_belief.emplace(options, model, args.confidence); });
  const OutcomeValues values = parse_values(args, counts.size());

  const BeliefFunction& belief = (*to_belief)(counts);
  std::optional<Interval> bounds;
  if (!values.values.empty()) bounds = belief.expectation(values.values, values.v_min, values.v_max);
  if (args.json) {
    print_json(belief, counts.size(), bounds);
  } else {
    print_table(args, belief, counts, total, values, bounds);
  }
}

}  // namespace

void add_belief_command(CLI::App& app) {
  auto args = std::make_shared<BeliefArguments>();
  CLI::App* sub = app.add_subcommand("belief", "Belief function of sampled outcome counts (dist2belief)");
  sub->add_option("--counts", args->counts, "Comma-separated outcome counts, e.g. 4,3,2,1")->required();
  sub->add_option("--values", args->values, "Comma-separated outcome values, one per count");
  sub->add_option("--epsilon", args->epsilon, "Accuracy epsilon in (0, 1]")->capture_default_str();
  sub->add_option("--confidence-model", args->model, "paper, logistic, hoeffding or calibrated")->capture_default_str();
  sub->add_option("--confidence", args->confidence, "Confidence c in [0, 1], overriding the model");
  sub->add_option("--vmin", args->vmin, "V_min, the value of the phantom outcome L (default: smallest value)");
  sub->add_option("--vmax", args->vmax, "V_max, the value of the phantom outcome U (default: largest value)");
  sub->add_option("--dist2belief", args->method, "nonneg (minimum-norm, non-negative) or pinv (paper's literal pseudo-inverse)")
      ->capture_default_str();
  sub->add_option("--k-max", args->k_max, "Most outcomes kept before merging (2..16)")->capture_default_str();
  sub->add_flag("--json", args->json, "Print one JSON object");
  sub->callback([args] { run_belief(*args); });
}

}  // namespace aags::cli
