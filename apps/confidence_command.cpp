// `aags confidence`: the confidence c(ε, N, k) of a confidence model, or the smallest whole
// number of samples at which it reaches a required confidence (docs/ALGORITHMS.md §4, docs/CONFIDENCE.md).
#include <charconv>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "aags/confidence.hpp"
#include "aags/error.hpp"
#include "cli_util.hpp"
#include "commands.hpp"

namespace aags::cli {
namespace {

struct ConfidenceArguments {
  std::string model;
  std::string epsilon;
  std::string samples;
  std::string outcomes = "2";
  std::string confidence;
  bool json = false;
};

double parse_real(std::string_view field, const std::string& text, std::string_view allowed) {
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, error] = std::from_chars(text.data(), end, value);
  if (text.empty() || error != std::errc() || ptr != end || !std::isfinite(value)) throw_invalid(field, text, allowed);
  return value;
}

void run_confidence(const ConfidenceArguments& args, bool have_samples, bool have_confidence) {
  // Validate everything before printing anything.
  if (have_samples == have_confidence) {
    throw_invalid("--samples/--confidence", have_samples ? "both given" : "neither given",
                  "give exactly one: --samples N (confidence at N) or --confidence C (samples needed for C)");
  }
  const ConfidenceModel model = ConfidenceModel::from_name(args.model, "--model");
  const double epsilon = parse_real("--epsilon", args.epsilon, "expected a number in (0, 1]");
  if (!(epsilon > 0.0 && epsilon <= 1.0)) throw_invalid("--epsilon", args.epsilon, "expected a number in (0, 1]");
  int outcomes = 0;
  {
    const char* end = args.outcomes.data() + args.outcomes.size();
    const auto [ptr, error] = std::from_chars(args.outcomes.data(), end, outcomes);
    if (args.outcomes.empty() || error != std::errc() || ptr != end || outcomes < 1) {
      throw_invalid("--outcomes", args.outcomes, "expected a whole number >= 1");
    }
  }

  nlohmann::json out;
  out["model"] = std::string(model.name());
  out["epsilon"] = epsilon;
  if (have_samples) {
    const double samples = parse_real("--samples", args.samples, "expected a finite number >= 0");
    if (!(samples >= 0.0)) throw_invalid("--samples", args.samples, "expected a finite number >= 0");
    const double c = model.confidence(epsilon, samples, outcomes);
    if (samples == std::floor(samples) && samples < 0x1.0p53) {
      out["samples"] = static_cast<std::uint64_t>(samples);
    } else {
      out["samples"] = samples;
    }
    out["outcomes"] = outcomes;
    out["confidence"] = c;
    if (args.json) {
      print_json_line(out);
    } else {
      std::cout << model.name() << ": c(epsilon = " << epsilon << ", N = " << args.samples << ", k = " << outcomes
                << ") = " << c << '\n';
    }
    return;
  }
  const double required = parse_real("--confidence", args.confidence, "expected a number in [0, 1]");
  if (!(required >= 0.0 && required <= 1.0)) throw_invalid("--confidence", args.confidence, "expected a number in [0, 1]");
  const std::optional<std::uint64_t> needed = model.samples_needed(epsilon, required, outcomes);
  out["outcomes"] = outcomes;
  out["confidence"] = required;
  out["samples_needed"] = needed ? nlohmann::json(*needed) : nlohmann::json(nullptr);
  if (args.json) {
    print_json_line(out);
  } else if (needed) {
    std::cout << model.name() << ": smallest N with c(epsilon = " << epsilon << ", N, k = " << outcomes
              << ") >= " << required << " is " << *needed << '\n';
  } else {
    std::cout << model.name() << ": c(epsilon = " << epsilon << ", N, k = " << outcomes << ") never reaches "
              << required << '\n';
  }
}

}  // namespace

void add_confidence_command(CLI::App& app) {
  auto args = std::make_shared<ConfidenceArguments>();
  CLI::App* command = app.add_subcommand(
      "confidence", "Confidence c(eps, N, k) of a confidence model, or the samples needed to reach a confidence");
  command->add_option("--model", args->model, "paper, logistic, hoeffding or calibrated")->required();
  command->add_option("--epsilon", args->epsilon, "accuracy eps in (0, 1]")->required();
  CLI::Option* samples = command->add_option("--samples", args->samples, "number of samples N >= 0");
  command->add_option("--outcomes", args->outcomes, "number of observed outcomes k >= 1 (default 2)");
  CLI::Option* confidence =
      command->add_option("--confidence", args->confidence, "required confidence C in [0, 1]: print the smallest N");
  command->add_flag("--json", args->json, "print one JSON object");
  command->callback([args, samples, confidence] {
    run_confidence(*args, samples->count() > 0, confidence->count() > 0);
  });
}

}  // namespace aags::cli
