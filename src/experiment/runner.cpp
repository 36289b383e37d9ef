// The experiment runner (include/aags/experiment/runner.hpp): checks the options and the
// output directory, lists the pending jobs and runs them on the job pool. The files are
// study_directory.cpp's, the records records.cpp's, the merge merge.cpp's.
#include "aags/experiment/runner.hpp"

#include <atomic>
#include <chrono>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>

#include "aags/error.hpp"
#include "aags/experiment/external_model.hpp"
#include "aags/experiment/files.hpp"
#include "job_pool.hpp"
#include "progress.hpp"
#include "study_directory.hpp"

namespace aags::experiment {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

void check_options(const RunOptions& options) {
  const RunOptionNames& names = options.names;
  if (options.shard_count < 1 || options.shard_index < 0 || options.shard_index >= options.shard_count) {
    throw_invalid(names.shard, std::to_string(options.shard_index) + "/" + std::to_string(options.shard_count),
                  "expected I/N with 0 <= I < N");
  }
  if (options.threads < 0 || options.threads > kMaxThreads) {
    throw_invalid(names.threads, options.threads,
                  "expected a number of threads in 1.." + std::to_string(kMaxThreads) + " (0 = all cores)");
  }
}

// A record written by a build whose defaults differ (a key added, a default changed) would be
// mixed silently with this build's: every record's params, the seed aside, must be what this
// build resolves for its entry (label -> those params: `expected`).
void check_record_params(const std::map<std::string, json>& expected, const json& record,
                         const std::pair<int, std::string>& key, const fs::path& dir, const RunOptions& options) {
  const auto& [trial, label] = key;
  const auto entry = expected.find(label);
  if (entry == expected.end()) return;
  const json recorded = params_but_seed(record);
  if (recorded != entry->second) {
    throw_invalid(options.names.resume, dir.string(),
                  "the record of trial " + std::to_string(trial) + ", label \"" + label +
                      "\" holds planner params other than this build's for its entry (" +
                      first_params_difference(recorded, entry->second, {"record", "this build"}) +
                      "): another build wrote it; refusing to mix records, run into another directory");
  }
}

// Checks a study already in `dir` against `config` (refused unless resuming the same study
// with the same resolved planner params), writes config.json if there is none and returns
// the keys of the records done.
std::set<std::pair<int, std::string>> open_study(const fs::path& dir, const StudyConfig& config, const RunOptions& options) {
  const json resolved = config.to_json();
  const RunOptionNames& names = options.names;
  const fs::path config_path = dir / "config.json";
  const fs::path trials_path = dir / "trials.jsonl";
  std::error_code error;
  const bool have_config = fs::exists(fs::symlink_status(config_path, error));
  const bool have_trials = fs::exists(fs::symlink_status(trials_path, error));
  if (have_config || have_trials) {
    if (!options.resume) {
      throw_invalid(names.out_dir, dir.string(),
                    "already holds a study (config.json / trials.jsonl): use " + names.resume + " or another directory");
    }
    if (have_config && read_config_file(dir) != resolved) {
      throw_invalid(names.resume, dir.string(),
                    "config.json in this directory differs from the given config (its trials included); "
                    "refusing to mix studies");
    }
  }
  std::map<std::string, json> expected;  // per label, this build's params (seed aside)
  for (std::size_t j = 0; have_trials && j < config.entries.size(); ++j) {
    json params = job_params(config, 0, j);
    params.erase("seed");
    expected.emplace(config.entries[j].label, std::move(params));
  }
  std::set<std::pair<int, std::string>> done;
  for (const json& record : read_trials(dir)) {  // checks every complete line
    auto key = record_key(record);
    check_record_params(expected, record, key, dir, options);
    done.insert(std::move(key));
  }
  if (!have_config) write_file_atomically(names.out_dir, config_path, resolved.dump(2) + "\n");
  drop_partial_last_line(trials_path);
  if (options.record_episodes) {
    fs::create_directories(dir / "episodes", error);
    if (error) throw_io_error(names.out_dir, dir.string(), system_error_text("cannot create", dir / "episodes", error.value()));
  }
  return done;
}

}  // namespace

std::pair<int, int> parse_shard(const std::string& text, std::string_view field) {
  constexpr std::string_view what = "expected I/N with integers 0 <= I < N (e.g. 0/4)";
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) throw_invalid(field, text, what);
  try {
    std::size_t used_i = 0, used_n = 0;
    const std::string i_text = text.substr(0, slash), n_text = text.substr(slash + 1);
    const int i = std::stoi(i_text, &used_i), n = std::stoi(n_text, &used_n);
    if (used_i != i_text.size() || used_n != n_text.size() || n < 1 || i < 0 || i >= n) throw_invalid(field, text, what);
    return {i, n};
  } catch (const std::logic_error&) {
    throw_invalid(field, text, what);
  }
}

RunSummary run_study(const StudyConfig& config, const RunOptions& options) {
  check_options(options);
  const auto start_time = std::chrono::steady_clock::now();
  const fs::path dir = options.out_dir;

  // Nothing is written until the directory, its lock and any existing study in it check out.
  create_output_directory(options.names.out_dir, dir);
  const DirectoryLock lock(dir, options.names.out_dir);
  const std::set<std::pair<int, std::string>> done = open_study(dir, config, options);

  std::vector<std::pair<int, std::size_t>> jobs;  // (trial, entry) of this shard not yet done
  RunSummary summary;
  for (int trial = options.shard_index; trial < config.trials; trial += options.shard_count) {
    for (std::size_t j = 0; j < config.entries.size(); ++j) {
      ++summary.jobs_total;
      if (done.count({trial, config.entries[j].label})) {
        ++summary.jobs_skipped;
      } else {
        jobs.emplace_back(trial, j);
      }
    }
  }

  RecordAppender appender(dir / "trials.jsonl", options.names.out_dir, dir);
  const ExternalModels* external = external_models_for(config.env);
  // One job: its record (and trace) computed, then written; nothing of it on a failure.
  const auto run_one = [&](std::size_t index) {
    const auto [trial, entry] = jobs[index];
    json trace;
    const json record = external ? external->run_job(config, trial, entry, options.record_episodes, &trace, options.record_decisions)
                                 : run_job(config, trial, entry, options.record_episodes, &trace, options.record_decisions);
    if (options.record_episodes) {
      const std::string name = "trial-" + std::to_string(trial) + "_" + label_slug(config.entries[entry].label) + ".json";
      write_file_atomically(options.names.out_dir, dir / "episodes" / name, trace.dump() + "\n");
    }
    appender.append(record.dump() + "\n");
  };
  Progress progress(jobs.size(), options.progress);
  std::size_t jobs_run = 0;
  const std::size_t workers = worker_count(options.threads, jobs.size());
  if (external && external->needs_processes() && workers > 1) {
    // Worker processes (external_model.hpp); the appender's O_APPEND descriptor is shared
    // with them, each record one write(2).
    const ForkHooks hooks{[external] { external->before_fork(); }, [external] { external->after_fork_in_parent(); },
                          [external] { external->after_fork_in_child(); }, [external] { external->before_child_exit(); }};
    jobs_run = run_jobs_in_processes(jobs.size(), workers, run_one, options.stop, hooks,
                                     [&](std::size_t finished) { progress.update(finished); });
  } else {
    std::atomic<std::size_t> finished{0};
    std::mutex progress_mutex;
    run_jobs(jobs.size(), options.threads, [&](std::size_t index) {
      run_one(index);
      const std::size_t count = finished.fetch_add(1) + 1;
      const std::lock_guard guard(progress_mutex);
      progress.update(count);
    }, options.stop);
    jobs_run = finished.load();
  }
  appender.close();
  progress.update(jobs_run, true);

  summary.jobs_run = jobs_run;
  summary.interrupted = summary.jobs_run < jobs.size();
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return summary;
}

}  // namespace aags::experiment
