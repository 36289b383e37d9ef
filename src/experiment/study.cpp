// StudyConfig: parsing, sweep expansion, validation (docs/ALGORITHMS.md §9).
#include "aags/experiment/study.hpp"

#include <algorithm>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string_view>
#include <variant>

#include "aags/env/factory.hpp"
#include "aags/experiment/external_model.hpp"
#include "aags/experiment/runner.hpp"
#include "aags/planners/planner_registry.hpp"
#include "aags/error.hpp"
#include "aags/params.hpp"
#include "aags/rng.hpp"

namespace aags::experiment {
namespace {

using nlohmann::json;

const json& require(const json& object, const std::string& where, const std::string& key) {
  const auto it = object.find(key);
  if (it == object.end()) throw_invalid(where + key, "(missing)", "this key is required");
  return *it;
}

int read_positive_int(const json& value, const std::string& field) {
  if (!value.is_number_integer() || value.get<long long>() < 1 || value.get<long long>() > 100'000'000) {
    throw_invalid(field, value.dump(), "expected an integer in 1..100000000");
  }
  return value.get<int>();
}

std::string read_string(const json& value, const std::string& field, std::string_view what = "expected a non-empty string") {
  if (!value.is_string() || value.get<std::string>().empty()) throw_invalid(field, value.dump(), what);
  return value.get<std::string>();
}

void replace_all(std::string& text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
}

// Expands one planner entry of the config into the entries of its sweep.
std::vector<PlannerEntry> expand_entry(const json& item, std::size_t index) {
  const std::string where = "planners[" + std::to_string(index) + "].";
  if (!item.is_object()) throw_invalid("planners[" + std::to_string(index) + "]", item.dump(), "expected a JSON object");
  params::check_keys(item, {"label", "planner", "params", "sweep"}, where);
  PlannerEntry base;
  base.planner = read_string(require(item, where, "planner"), where + "planner");
  check_planner_name(base.planner, where + "planner");
  base.label = item.contains("label") ? read_string(item["label"], where + "label") : base.planner;
  base.params = item.value("params", json::object());
  if (!base.params.is_object()) throw_invalid(where + "params", base.params.dump(), "expected a JSON object");
  if (base.params.contains("seed")) {
    throw_invalid(where + "params.seed", base.params["seed"].dump(),
                  "not allowed: planner seeds are derived from master_seed, the trial and the label");
  }

  std::vector<PlannerEntry> expanded{base};
  if (const auto sweep = item.find("sweep"); sweep != item.end()) {
    if (!sweep->is_object() || sweep->empty()) {
      throw_invalid(where + "sweep", sweep->dump(), "expected a non-empty object {\"key\": [value, ...]}");
    }
    for (const auto& [key, values] : sweep->items()) {
      if (!values.is_array() || values.empty()) {
        throw_invalid(where + "sweep." + key, values.dump(), "expected a non-empty array of values");
      }
      if (key == "seed") throw_invalid(where + "sweep.seed", values.dump(), "not allowed: seeds are derived");
      if (base.params.contains(key)) {
        throw_invalid(where + "sweep." + key, values.dump(), "this key is also given in params; give it in one place");
      }
      if (expanded.size() * values.size() > kMaxEntries) {
        throw_invalid(where + "sweep", sweep->dump().substr(0, 80),
                      "expands into more than " + std::to_string(kMaxEntries) + " entries");
      }
      std::vector<PlannerEntry> next;
      for (const PlannerEntry& partial : expanded) {
        for (const json& value : values) {
          PlannerEntry entry = partial;
          entry.params[key] = value;
          const std::string placeholder = "{" + key + "}";
          const std::string text = value.is_string() ? value.get<std::string>() : value.dump();
          if (base.label.find(placeholder) != std::string::npos) {
            replace_all(entry.label, placeholder, text);
          } else {
            entry.label += " " + key + "=" + text;
          }
          next.push_back(std::move(entry));
        }
      }
      expanded = std::move(next);
    }
  }
  for (const PlannerEntry& entry : expanded) {
    try {
      resolved_planner_config(entry.planner, entry.params);
    } catch (const InvalidArgument& error) {
      throw InvalidArgument(where + "params (entry \"" + entry.label + "\"): " + error.what());
    }
  }
  return expanded;
}

// Checks env, env_config and start; returns the environment's time limit (if it has one).
std::optional<int> check_environment(StudyConfig& config, const json& input, const ExternalModels* external) {
  if (external) {
    config.start = input.value("start", json(nullptr));
    return external->check(config);
  }
  if (const auto start = input.find("start"); start != input.end()) {
    throw_invalid("start", start->dump().substr(0, 80),
                  "only a model named by \"env\": \"python:MODULE:FACTORY\" takes a start here; a built-in "
                  "environment takes it in env_config (docs/ENVIRONMENTS.md)");
  }
  if (config.env.rfind("python:", 0) == 0) {
    throw_invalid("env", config.env,
                  "a Python model runs in the Python package aags: its aags command (pip install .), "
                  "python3 -m aags or aags.run_experiment");
  }
  // The environment config is checked by building trial 0's environment.
  json env_config = config.env_config;
  env_config["seed"] = 0;
  const AnyEnvironment env = make_env(config.env, env_config);
  return std::visit([](const auto& e) { return e.time_limit(); }, env);
}

}  // namespace

std::uint64_t label_id(const std::string& label) noexcept {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (unsigned char c : label) {
    hash ^= c;
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

TrialSeeds trial_seeds(std::uint64_t master_seed, int trial, const std::string& label) noexcept {
  TrialSeeds seeds;
  const auto i = static_cast<std::uint64_t>(trial);
  seeds.trial = derive_seed(master_seed, {i});
  seeds.env_steps = derive_seed(seeds.trial, {kEnvironmentStepStream});
  seeds.planner = derive_seed(master_seed, {i, label_id(label)});
  return seeds;
}

StudyConfig StudyConfig::from_json(const json& input) {
  if (!input.is_object()) throw_invalid("config", input.dump().substr(0, 80), "expected a JSON object");
  params::check_keys(input, {"env", "env_config", "trials", "steps", "mode", "master_seed", "gamma", "planners", "description", "start"});
  StudyConfig config;
  config.env = read_string(require(input, "", "env"), "env");
  config.env_config = input.value("env_config", json::object());
  if (!config.env_config.is_object()) throw_invalid("env_config", config.env_config.dump(), "expected a JSON object");
  const ExternalModels* external = external_models_for(config.env);
  if (!external && config.env_config.contains("seed")) {
    throw_invalid("env_config.seed", config.env_config["seed"].dump(),
                  "not allowed: each trial's problem seed is derived from master_seed and the trial index");
  }
  config.trials = read_positive_int(require(input, "", "trials"), "trials");
  const json& seed = require(input, "", "master_seed");
  if (!seed.is_number_unsigned() && !(seed.is_number_integer() && seed.get<long long>() >= 0)) {
    throw_invalid("master_seed", seed.dump(), "expected a non-negative integer");
  }
  config.master_seed = seed.get<std::uint64_t>();
  if (const auto gamma = input.find("gamma"); gamma != input.end()) {
    // The truth's values R/(1-γ) need γ < 1; γ = 0 would score the first reward alone.
    if (!gamma->is_number() || !(gamma->get<double>() > 0.0 && gamma->get<double>() < 1.0)) {
      throw_invalid("gamma", gamma->dump(),
                    "expected a number in (0, 1): the discount of the exact solution that scores the planners");
    }
    config.gamma = gamma->get<double>();
  }

  const std::optional<int> time_limit = check_environment(config, input, external);
  if (const auto mode = input.find("mode"); mode != input.end()) {
    if (*mode == "decisions") {
      config.mode = StudyMode::decisions;
    } else if (*mode != "episodes") {
      throw_invalid("mode", mode->dump(), "expected \"episodes\" (whole episodes, the default) or \"decisions\" (the first decision of each trial only)");
    }
  }
  if (config.mode == StudyMode::decisions) {
    if (input.contains("steps") && input["steps"] != 1) {
      throw_invalid("steps", input["steps"].dump(),
                    "mode \"decisions\" makes one decision and one step per trial: omit \"steps\" or give 1");
    }
    config.steps = 1;
  } else {
    if (!input.contains("steps") && !time_limit) {
      throw_invalid("steps", "(missing)", "required: the model " + config.env + " has no time_limit");
    }
    config.steps = input.contains("steps") ? read_positive_int(input["steps"], "steps") : *time_limit;
  }
  if (config.steps > 100'000'000 || config.steps < 1) {
    throw_invalid("steps", "(missing: the environment's time_limit " + std::to_string(config.steps) + ")",
                  "expected an integer in 1..100000000: give \"steps\"");
  }

  const json& planners = require(input, "", "planners");
  if (!planners.is_array() || planners.empty()) throw_invalid("planners", planners.dump().substr(0, 80), "expected a non-empty array of planner entries");
  std::set<std::string> labels;
  std::map<std::string, std::string> slugs;  // label_slug -> label: the episode file names
  for (std::size_t i = 0; i < planners.size(); ++i) {
    for (PlannerEntry& entry : expand_entry(planners[i], i)) {
      const std::string field = "planners[" + std::to_string(i) + "].label";
      if (!labels.insert(entry.label).second) {
        throw_invalid(field, '"' + entry.label + '"', "labels must be distinct across all (expanded) entries");
      }
      const auto [other, fresh] = slugs.emplace(label_slug(entry.label), entry.label);
      if (!fresh) {
        throw_invalid(field, '"' + entry.label + '"',
                      "labels must differ in their letters, digits, '.' or '-' (file name " + other->first +
                          " of the episode traces is also that of \"" + other->second + "\")");
      }
      if (config.entries.size() >= kMaxEntries) {
        throw_invalid("planners", "(" + std::to_string(kMaxEntries + 1) + " or more entries)",
                      "expected at most " + std::to_string(kMaxEntries) + " entries after sweep expansion");
      }
      config.entries.push_back(std::move(entry));
    }
  }
  if (input.contains("description") && !input["description"].is_string()) {
    throw_invalid("description", input["description"].dump(), "expected a string");
  }
  return config;
}

json StudyConfig::to_json() const {
  json planners = json::array();
  for (const PlannerEntry& entry : entries) {
    planners.push_back({{"label", entry.label}, {"planner", entry.planner}, {"params", entry.params}});
  }
  json out = {{"env", env},       {"env_config", env_config}, {"trials", trials},
              {"steps", steps},   {"master_seed", master_seed}, {"planners", planners}};
  // Only when not the default: an episodes study's config.json is what it always was, so
  // --resume and aags merge accept directories written before the key existed.
  if (mode == StudyMode::decisions) out["mode"] = "decisions";
  if (gamma != kDefaultTruthGamma) out["gamma"] = gamma;  // likewise (study.hpp)
  if (!start.is_null()) out["start"] = start;
  return out;
}

}  // namespace aags::experiment
