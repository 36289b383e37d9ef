#pragma once
// The experiment runner: runs the (trial, entry) jobs of a StudyConfig on a pool of threads
// (of worker processes for an external model that needs them: a Python model,
// external_model.hpp) and appends one JSON line per finished job to DIR/trials.jsonl.
//
// Files in DIR:
//   config.json    the resolved StudyConfig (StudyConfig::to_json), written before any job;
//   trials.jsonl   one record per finished (trial, entry), in completion order; each line is
//                  written whole by one write(2) on an O_APPEND descriptor, so a killed run
//                  leaves complete lines and at most one partial last line, which a resumed
//                  run drops; the file is fdatasync'ed before a run reports success;
//   episodes/      with record_episodes: one per-step trace per job,
//                  trial-<i>_<label slug>.json (written to a temporary name, then renamed):
//                  the episode's trace (episode_runner.hpp; with record_decisions its
//                  "decisions") and env, env_config (make_env's input, seed included),
//                  label, planner, planner_config (resolved), trial, seeds, start.
// A record: label, planner, params (the resolved planner config, seed included), trial,
// seeds {trial, env_steps, planner}, start, goal, every EpisodeMetrics field (to_json),
// and the decision statistics of decision_statistics_json (episode_runner.hpp): decisions,
// decision_seconds {median, mean, max}, samples {total, per_decision_mean,
// per_decision_max}; in a study of mode "decisions" (study.hpp) also "decision": the first
// decision, to_json(Decision); on an environment with exact transitions (ExplicitModel) also
// the truth of truth.hpp: regret, v_star, q_star, random_value and, in mode "episodes",
// discounted_return and score. Everything but decision_seconds (and decision.seconds) is a
// function of the config alone.
//
// Resume: the jobs whose key (trial, label) is already in trials.jsonl are skipped; a
// config.json that differs from the given config is refused. A run holds an exclusive
// flock on DIR, so a second run into the same directory is refused instead of duplicating
// records. Nothing is written before the directory and any study already in it check out;
// every write is checked (a full disk or an unwritable DIR is an IoError naming out_dir).
// Shard I/N: only trials i with i mod N = I. Any thread count and any shard split give the
// same records (seeds: study.hpp).
//
// Messages name the inputs by RunOptionNames / MergeNames: the library's field names by
// default (Python's keyword arguments), the command line's flags when it passes them.

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "aags/experiment/study.hpp"

namespace aags::experiment {

inline constexpr int kMaxThreads = 1024;

// The names of RunOptions' inputs in user-facing messages.
struct RunOptionNames {
  std::string out_dir = "out_dir";
  std::string resume = "resume";
  std::string shard = "shard";
  std::string threads = "threads";
};

struct RunOptions {
  std::filesystem::path out_dir;
  int threads = 0;  // 0: std::thread::hardware_concurrency(); at most kMaxThreads; for an
                    // external model that needs processes, that many worker processes
                    // (external_model.hpp)
  bool resume = false;
  int shard_index = 0;
  int shard_count = 1;
  bool record_episodes = false;
  bool record_decisions = false;  // with record_episodes: every step's decision in the trace
  bool progress = true;  // progress lines on stderr
  RunOptionNames names;
  // When set (e.g. by a SIGINT handler), no further job starts; the jobs in flight finish and
  // are written (RunSummary::interrupted). Not the search interrupt (aags/interrupt.hpp):
  // a record is only ever written from a search run to its end.
  const std::atomic<bool>* stop = nullptr;
};

struct RunSummary {
  std::size_t jobs_total = 0;    // jobs of this shard
  std::size_t jobs_skipped = 0;  // already in trials.jsonl (resume)
  std::size_t jobs_run = 0;
  double seconds = 0.0;
  bool interrupted = false;  // RunOptions::stop ended the run before every job was run
};

RunSummary run_study(const StudyConfig& config, const RunOptions& options);

// The record of one finished job (the line written to trials.jsonl).
nlohmann::json run_job(const StudyConfig& config, int trial, std::size_t entry, bool record_trace,
                       nlohmann::json* trace_out, bool record_decisions = false);

// The planner config of one job, as its record's "params" holds it: the entry's params with
// the trial's planner seed and every default of this build resolved.
nlohmann::json job_params(const StudyConfig& config, int trial, std::size_t entry);

struct EpisodeResult;  // episode_runner.hpp

// The record of a finished job from its episode, the one schema of trials.jsonl (header
// comment), for every kind of model: the entry, `resolved` (its planner config, seed
// included), the trial and its seeds, start and goal, the episode metrics and decision
// statistics, `first_decision` in mode "decisions" and every field of `extra` (the truth of
// an explicit model, a Python model's own metrics). With trace_out, the episode's trace gets
// what `aags plan --from-trace` needs (env, env_config = `env_config`, label, planner,
// planner_config, trial, seeds, start) and is moved there.
nlohmann::json job_record(const StudyConfig& config, int trial, std::size_t entry, const nlohmann::json& resolved,
                          const nlohmann::json& env_config, EpisodeResult& episode, const nlohmann::json& first_decision,
                          const nlohmann::json& extra, nlohmann::json* trace_out);

// "I/N" -> {I, N} with 0 <= I < N; throws InvalidArgument naming `field`.
std::pair<int, int> parse_shard(const std::string& text, std::string_view field = "shard");

// Reads DIR/config.json (InvalidArgument if missing or not JSON).
nlohmann::json read_config_file(const std::filesystem::path& dir);
// Reads the complete lines of DIR/trials.jsonl (none if the file does not exist); a
// trailing partial line (no final newline) is ignored; a malformed complete line throws.
std::vector<nlohmann::json> read_trials(const std::filesystem::path& dir);

// The names of merge_studies' inputs in user-facing messages.
struct MergeNames {
  std::string out_dir = "out_dir";
  std::string dirs = "dirs";
};

// Merges the shard directories into out_dir: same config.json in all (InvalidArgument
// otherwise), no (trial, label) twice; writes out_dir/config.json and out_dir/trials.jsonl
// sorted by (trial, entry order), and copies episodes/. config.json is written last, so a
// failed merge leaves no study in out_dir. Returns the number of records.
std::size_t merge_studies(const std::filesystem::path& out_dir, const std::vector<std::filesystem::path>& dirs,
                          const MergeNames& names = {});

// File-name-safe form of a label ("AAGS alpha=0.5" -> "AAGS_alpha_0.5").
std::string label_slug(const std::string& label);

}  // namespace aags::experiment
