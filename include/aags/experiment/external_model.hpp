#pragma once
// Models a study names that the library does not build itself: "env": "PREFIX:REST", e.g.
// "python:my_sim:make_model" (a user's Python model, built by the Python package `aags`,
// python/src/study_models.cpp). The front end that can build them registers a provider for
// the prefix; StudyConfig::from_json (study.hpp) checks the config through it, run_study
// (runner.hpp) runs every job through it. Everything else of a study (the seeds, the
// directory, resume, shards, merge, report) is the same code as for the built-in
// environments: a provider only turns (config, trial, entry) into a record.
//
// A provider whose model cannot run on several threads at once (Python's GIL serialises
// them) asks for worker processes (needs_processes): run_study then forks its workers,
// before it starts any thread, and each takes jobs as a thread would; the records are the
// same for any number of workers (each is a function of the config, the trial and the
// entry: study.hpp's seeds).

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace aags::experiment {

struct StudyConfig;

class ExternalModels {
 public:
  virtual ~ExternalModels() = default;
  // Checks config.env, config.env_config and config.start (everything else of the config is
  // parsed already); InvalidArgument naming the key and the value. Returns the model's time
  // limit when it has one (the default of "steps").
  virtual std::optional<int> check(const StudyConfig& config) const = 0;
  // The record of one job (runner.hpp's fields); with record_trace also its episode trace.
  // A failure of the model itself is a ModelError (aags/error.hpp) naming the trial and the
  // entry.
  virtual nlohmann::json run_job(const StudyConfig& config, int trial, std::size_t entry, bool record_trace,
                                 nlohmann::json* trace_out, bool record_decisions) const = 0;
  // True: jobs run in worker processes (fork), never on several threads of one process.
  virtual bool needs_processes() const { return false; }
  // Around fork(2), in the process that forks; then in the child, and in the child just
  // before it exits (e.g. to flush buffered output).
  virtual void before_fork() const {}
  virtual void after_fork_in_parent() const {}
  virtual void after_fork_in_child() const {}
  virtual void before_child_exit() const {}
};

// Registers `provider` for env strings "PREFIX:..." (replacing an earlier one).
void register_external_models(const std::string& prefix, std::shared_ptr<const ExternalModels> provider);
// The provider of `env`'s prefix (the text before its first ':'), or nullptr.
const ExternalModels* external_models_for(std::string_view env);

}  // namespace aags::experiment
