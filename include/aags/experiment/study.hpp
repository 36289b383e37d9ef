#pragma once
// A study: one environment, many trials, several planner entries (docs/ALGORITHMS.md §9).
//
// Config file (JSON):
//   {
//     "env": "sailing",                    // a make_env name (aags/env/factory.hpp), or
//                                          // "python:MODULE:FACTORY" (external_model.hpp)
//     "env_config": {...},                 // make_env keys, except "seed" (set per trial);
//                                          // a Python model: its factory's keywords
//     "start": ...,                        // a Python model only: the start of every trial
//                                          // (default: the model's initial_state(rng))
//     "trials": 500,                       // >= 1
//     "steps": 100,                        // steps per episode, >= 1 (default: the env's time_limit)
//     "mode": "episodes",                  // or "decisions": only the first decision per trial
//     "master_seed": 2023,                 // non-negative integer
//     "gamma": 0.95,                       // the truth's discount (explicit models only, below)
//     "planners": [                        // >= 1 entries
//       {"label": "UCT", "planner": "uct", "params": {"c": 8, "rollout": 25}},
//       {"label": "AAGS α={alpha}", "planner": "aags", "params": {"horizon": 50},
//        "sweep": {"alpha": [0, 0.5, 1]}}  // one entry per value (Cartesian product over keys)
//     ]
//   }
// A sweep entry expands into one entry per combination of values; its label gets every
// "{key}" replaced by the value (a string as is, any other value as JSON text, e.g. 0.05),
// or " key=value" appended for keys
// the label does not mention. Labels of the expanded list must be distinct, also in their
// file-name form (label_slug, runner.hpp: the episode trace files), and at most kMaxEntries. Planner params
// are checked by the planner's own from_json at load time, "seed" excluded (set per trial).
//
// Mode: "episodes" (the default) runs each job's whole episode. "decisions" runs only its
// first decision, d_0 = plan(s_0), and one environment step (so the record keeps every
// episode field, of that one step); steps resolves to 1 (a "steps" other than 1 is
// refused) and each record carries "decision": to_json(d_0) (aags/planners/decision_json.hpp:
// the action, the root actions' bounds and counts, the diagnostics). That is the shape the
// agreement report needs (report.hpp): the start state is the problem, the first action the
// answer. A key rather than "steps": 1 because the two differ in what the record holds and a
// resumed or merged study must not mix them (config.json carries "mode"; it is written only
// when not "episodes", so the config.json of an episodes study is unchanged).
//
// Truth (docs/EXPERIMENTS.md "Planning quality: the truth suite"): on an environment with
// exact transitions (aags::ExplicitModel, aags/model.hpp) each record also carries the first
// decision's simple regret and, in mode "episodes", the episode's normalised score, against
// aags::solve's exact solution at the discount `gamma` (default kDefaultTruthGamma, in
// (0, 1)), whatever discount the planners themselves use. `gamma` is written to config.json
// only when it is not the default, so the config.json of a study written before the key
// existed is unchanged (and still resumes and merges).
//
// Seeds (the paired design of §9: every planner meets the same problem):
//   trial seed    t_i    = derive_seed(master, {i})            -> env_config "seed": start,
//                                                                 goal, initial wind
//   env step seed e_i    = derive_seed(t_i, {kEnvironmentStepStream})  wind evolution
//   planner seed  p_{ij} = derive_seed(master, {i, h_j})       h_j = FNV-1a hash of the label
// All three depend only on (master, i, label): never on the thread count, the shard split,
// the order of the entries or a resumed run.

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace aags::experiment {

inline constexpr std::size_t kMaxEntries = 10000;  // planner entries after sweep expansion
inline constexpr double kDefaultTruthGamma = 0.95;  // "gamma": the discount of regret and score

enum class StudyMode { episodes, decisions };

struct PlannerEntry {
  std::string label;
  std::string planner;     // "uct", "gbop" or "aags"
  nlohmann::json params;   // without "seed"
};

struct StudyConfig {
  std::string env;
  nlohmann::json env_config = nlohmann::json::object();
  int trials = 1;
  int steps = 0;  // 0 in a config means "the environment's time_limit"; resolved by from_json
  StudyMode mode = StudyMode::episodes;
  std::uint64_t master_seed = 0;
  double gamma = kDefaultTruthGamma;  // the truth's discount (regret and score; header comment)
  nlohmann::json start;  // an external model's start state (null: its own initial_state)
  std::vector<PlannerEntry> entries;  // expanded: no sweeps left

  // Parses, expands sweeps, resolves `steps`, and validates everything (env config and
  // planner params included). Throws InvalidArgument naming the field (e.g.
  // "planners[2].params.alpha"), the value and what is allowed; an unknown key gets the
  // list of allowed keys and a "did you mean" for a near miss.
  static StudyConfig from_json(const nlohmann::json& json);
  // The resolved config (expanded entries, resolved steps): what DIR/config.json holds.
  // from_json(to_json()) == *this.
  nlohmann::json to_json() const;
};

// 64-bit FNV-1a of a label: the stable planner-entry id of the seed derivation.
std::uint64_t label_id(const std::string& label) noexcept;

inline constexpr std::uint64_t kEnvironmentStepStream = 0x5354455053ULL;  // "STEPS"

struct TrialSeeds {
  std::uint64_t trial = 0;
  std::uint64_t env_steps = 0;
  std::uint64_t planner = 0;
};
TrialSeeds trial_seeds(std::uint64_t master_seed, int trial, const std::string& label) noexcept;

}  // namespace aags::experiment
