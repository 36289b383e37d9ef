// The experiment runner: job pool, trials.jsonl, resume, shards, merge, progress (issue 5).
#include "aags/experiment/runner.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "aags/env/factory.hpp"
#include "aags/error.hpp"
#include "aags/experiment/episode_runner.hpp"
#include "aags/experiment/files.hpp"

namespace aags::experiment {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Creates `dir` (and its parents) or throws naming `field`: the output directory of a study
// (run_study) or of a merge.
void create_output_directory(std::string_view field, const fs::path& dir) {
  if (dir.empty()) throw_invalid(field, "\"\"", "expected a directory path");
  std::error_code error;
  fs::create_directories(dir, error);
  if (error || !fs::is_directory(dir)) {
    throw_invalid(field, dir.string(),
                  "expected a directory that can be created" + (error ? " (" + error.message() + ")" : std::string()));
  }
}


double median_of(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

// A file of a study directory: a regular file (a device such as /dev/full never ends).
std::string read_study_file(const fs::path& path) {
  std::error_code error;
  if (!fs::is_regular_file(path, error)) {
    throw_invalid("study file", path.string(), "expected a regular file (written by aags experiment)");
  }
  return read_text_file("study file", path);
}

// Appends whole lines to DIR/trials.jsonl with one write(2) per line (O_APPEND). Every
// failure (no space, file too large, I/O error) throws InvalidArgument naming --out.
class LineAppender {
 public:
  LineAppender(const fs::path& path, const fs::path& dir) : path_(path), dir_(dir) {
    fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fd_ < 0) throw_invalid("--out", dir_.string(), system_error_text("cannot open", path_, errno));
  }
  ~LineAppender() {
    if (fd_ >= 0) ::close(fd_);
  }
  LineAppender(const LineAppender&) = delete;
  LineAppender& operator=(const LineAppender&) = delete;

  void append(const std::string& line) {
    const std::lock_guard lock(mutex_);
    const char* data = line.data();
    std::size_t left = line.size();
    while (left > 0) {  // a regular file takes the whole buffer at once unless it is full
      const ssize_t written = ::write(fd_, data, left);
      if (written < 0) {
        if (errno == EINTR) continue;
        throw_invalid("--out", dir_.string(), system_error_text("cannot append to", path_, errno));
      }
      data += written;
      left -= static_cast<std::size_t>(written);
    }
  }

  // Flushes the records to the disk (fdatasync) and closes the file; throws on failure.
  void close() {
    const std::lock_guard lock(mutex_);
    const int fd = std::exchange(fd_, -1);
    if (::fdatasync(fd) != 0 && errno != EINVAL) {
      const int error_number = errno;
      ::close(fd);
      throw_invalid("--out", dir_.string(), system_error_text("cannot write", path_, error_number));
    }
    if (::close(fd) != 0) throw_invalid("--out", dir_.string(), system_error_text("cannot write", path_, errno));
  }

 private:
  fs::path path_;
  fs::path dir_;
  int fd_ = -1;
  std::mutex mutex_;
};

// An exclusive lock on the output directory for the lifetime of a run: two runs appending
// to one trials.jsonl would duplicate records. The kernel drops the lock when the process
// dies, however it dies.
class DirectoryLock {
 public:
  explicit DirectoryLock(const fs::path& dir) {
    fd_ = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd_ < 0) throw_invalid("--out", dir.string(), system_error_text("cannot open", dir, errno));
    // A file system without flock (ENOLCK, ENOSYS, EOPNOTSUPP on some cluster file systems)
    // runs unguarded rather than not at all; only a lock held by another run refuses.
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK) {
      ::close(fd_);
      throw_invalid("--out", dir.string(), "another aags experiment is running in this directory");
    }
  }
  ~DirectoryLock() { ::close(fd_); }
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  int fd_ = -1;
};

// Cuts a trailing partial line (a crash mid-write) off trials.jsonl.
void drop_partial_last_line(const fs::path& path) {
  if (!fs::exists(path)) return;
  const std::string text = read_study_file(path);
  if (text.empty() || text.back() == '\n') return;
  const std::size_t last_newline = text.rfind('\n');
  fs::resize_file(path, last_newline == std::string::npos ? 0 : last_newline + 1);
}

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const auto total = static_cast<long long>(seconds + 0.5);
  char buffer[32];
  if (total >= 3600) {
    std::snprintf(buffer, sizeof buffer, "%lldh%02lldm%02llds", total / 3600, total / 60 % 60, total % 60);
  } else if (total >= 60) {
    std::snprintf(buffer, sizeof buffer, "%lldm%02llds", total / 60, total % 60);
  } else {
    std::snprintf(buffer, sizeof buffer, "%llds", total);
  }
  return buffer;
}

// Progress on stderr: "done/total (pct) rate/s ETA". On a terminal one line rewritten in
// place (at most 5 times a second); otherwise a new line at most every 5 seconds.
class Progress {
 public:
  Progress(std::size_t total, bool enabled) : total_(total), enabled_(enabled), tty_(::isatty(STDERR_FILENO) == 1) {}

  void update(std::size_t done, bool final = false) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    const double since_print = std::chrono::duration<double>(now - last_print_).count();
    if (!final && since_print < (tty_ ? 0.2 : 5.0)) return;
    last_print_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
    const double eta = rate > 0 ? static_cast<double>(total_ - done) / rate : NAN;
    char line[160];
    std::snprintf(line, sizeof line, "aags experiment: %zu/%zu jobs (%.1f%%), %.2f jobs/s, elapsed %s, ETA %s", done,
                  total_, total_ ? 100.0 * static_cast<double>(done) / static_cast<double>(total_) : 100.0, rate,
                  format_duration(elapsed).c_str(), done == total_ ? "0s" : format_duration(eta).c_str());
    if (tty_) {
      std::fprintf(stderr, "\r%s\033[K%s", line, final ? "\n" : "");
    } else {
      std::fprintf(stderr, "%s\n", line);
    }
    std::fflush(stderr);
  }

 private:
  std::size_t total_;
  bool enabled_;
  bool tty_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_print_ = start_;
};

std::pair<int, std::string> record_key(const json& record) {
  return {record.at("trial").get<int>(), record.at("label").get<std::string>()};
}

}  // namespace

std::string label_slug(const std::string& label) {
  std::string slug;
  for (unsigned char c : label) {
    if (std::isalnum(c) || c == '.' || c == '-') {
      slug += static_cast<char>(c);
    } else if (!slug.empty() && slug.back() != '_') {
      slug += '_';
    }
  }
  while (!slug.empty() && slug.back() == '_') slug.pop_back();
  return slug.empty() ? "entry" : slug;
}

std::pair<int, int> parse_shard(const std::string& text) {
  constexpr std::string_view what = "expected I/N with integers 0 <= I < N (e.g. 0/4)";
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) throw_invalid("--shard", text, what);
  try {
    std::size_t used_i = 0, used_n = 0;
    const std::string i_text = text.substr(0, slash), n_text = text.substr(slash + 1);
    const int i = std::stoi(i_text, &used_i), n = std::stoi(n_text, &used_n);
    if (used_i != i_text.size() || used_n != n_text.size() || n < 1 || i < 0 || i >= n) throw_invalid("--shard", text, what);
    return {i, n};
  } catch (const std::logic_error&) {
    throw_invalid("--shard", text, what);
  }
}

json read_config_file(const fs::path& dir) {
  const fs::path path = dir / "config.json";
  std::error_code error;
  if (!fs::exists(path, error)) throw_invalid("directory", dir.string(), "expected a study directory holding config.json");
  const json config = parse_json_text("config.json", path.string(), read_study_file(path));
  if (!config.is_object()) throw_invalid("config.json", path.string(), "expected a JSON object (a study config)");
  return config;
}

std::vector<json> read_trials(const fs::path& dir) {
  const fs::path path = dir / "trials.jsonl";
  std::vector<json> records;
  std::error_code error;
  if (!fs::exists(path, error)) return records;
  const std::string text = read_study_file(path);
  std::size_t begin = 0;
  int line_number = 0;
  while (begin < text.size()) {
    const std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) break;  // a partial last line: the job was in flight
    ++line_number;
    const std::string line = text.substr(begin, end - begin);
    begin = end + 1;
    if (line.empty()) continue;
    try {
      json record = json::parse(line);
      record_key(record);  // must have trial and label
      records.push_back(std::move(record));
    } catch (const json::exception& error) {
      throw_invalid(path.string() + " line " + std::to_string(line_number), line.substr(0, 60),
                    std::string("expected a trial record: ") + error.what());
    }
  }
  return records;
}

json run_job(const StudyConfig& config, int trial, std::size_t entry_index, bool record_trace, json* trace_out) {
  const PlannerEntry& entry = config.entries.at(entry_index);
  const TrialSeeds seeds = trial_seeds(config.master_seed, trial, entry.label);
  json env_config = config.env_config;
  env_config["seed"] = seeds.trial;
  const AnyEnvironment env = make_env(config.env, env_config);
  json params = entry.params;
  params["seed"] = seeds.planner;
  const json resolved = resolve_planner_params(entry.planner, params);
  EpisodeOutcome outcome = run_planner_episode(env, entry.planner, resolved, config.steps, seeds.env_steps, record_trace);

  json record = {{"label", entry.label},
                 {"planner", entry.planner},
                 {"params", resolved},
                 {"trial", trial},
                 {"seeds", {{"trial", seeds.trial}, {"env_steps", seeds.env_steps}, {"planner", seeds.planner}}},
                 {"start", outcome.start},
                 {"goal", outcome.goal}};
  const json metrics = to_json(outcome.metrics);
  for (const auto& [key, value] : metrics.items()) record[key] = value;
  const auto& times = outcome.decision_seconds;
  double sum = 0.0, max_time = 0.0;
  for (double t : times) sum += t, max_time = std::max(max_time, t);
  record["decisions"] = times.size();
  record["decision_seconds"] = {{"median", median_of(times)},
                                {"mean", times.empty() ? 0.0 : sum / static_cast<double>(times.size())},
                                {"max", max_time}};
  std::uint64_t total_samples = 0, max_samples = 0;
  for (std::uint64_t s : outcome.decision_samples) total_samples += s, max_samples = std::max(max_samples, s);
  record["samples"] = {{"total", total_samples},
                       {"per_decision_mean", outcome.decision_samples.empty() ? 0.0
                                                 : static_cast<double>(total_samples) / static_cast<double>(outcome.decision_samples.size())},
                       {"per_decision_max", max_samples}};
  if (record_trace && trace_out) {
    outcome.trace["env"] = config.env;
    outcome.trace["label"] = entry.label;
    outcome.trace["trial"] = trial;
    outcome.trace["start"] = outcome.start;
    *trace_out = std::move(outcome.trace);
  }
  return record;
}

RunSummary run_study(const StudyConfig& config, const RunOptions& options) {
  if (options.shard_count < 1 || options.shard_index < 0 || options.shard_index >= options.shard_count) {
    throw_invalid("--shard", std::to_string(options.shard_index) + "/" + std::to_string(options.shard_count),
                  "expected I/N with 0 <= I < N");
  }
  if (options.threads < 0 || options.threads > kMaxThreads) {
    throw_invalid("--threads", options.threads, "expected a number of threads in 1.." + std::to_string(kMaxThreads) + " (0 = all cores)");
  }
  const auto start_time = std::chrono::steady_clock::now();
  const fs::path dir = options.out_dir;
  const json resolved = config.to_json();
  const fs::path config_path = dir / "config.json";
  const fs::path trials_path = dir / "trials.jsonl";

  // Nothing is written until the directory, its lock and any existing study in it check out.
  create_output_directory("--out", dir);
  std::error_code error;
  const DirectoryLock lock(dir);
  const bool have_config = fs::exists(fs::symlink_status(config_path, error));
  const bool have_trials = fs::exists(fs::symlink_status(trials_path, error));
  if (have_config || have_trials) {
    if (!options.resume) {
      throw_invalid("--out", dir.string(), "already holds a study (config.json / trials.jsonl): use --resume or another directory");
    }
    if (have_config && read_config_file(dir) != resolved) {
      throw_invalid("--resume", dir.string(),
                    "config.json in this directory differs from the given config (and --trials); refusing to mix studies");
    }
  }
  std::set<std::pair<int, std::string>> done;
  for (const json& record : read_trials(dir)) done.insert(record_key(record));  // checks every complete line
  if (!have_config) write_file_atomically("--out", config_path, resolved.dump(2) + "\n");
  drop_partial_last_line(trials_path);

  std::vector<std::pair<int, std::size_t>> jobs;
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
  if (options.record_episodes) {
    fs::create_directories(dir / "episodes", error);
    if (error) throw_invalid("--out", dir.string(), system_error_text("cannot create", dir / "episodes", error.value()));
  }

  LineAppender appender(trials_path, dir);
  Progress progress(jobs.size(), options.progress);
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> finished{0};
  std::atomic<bool> failed{false};
  std::exception_ptr first_error;
  std::mutex error_mutex, progress_mutex;

  auto worker = [&] {
    while (!failed.load()) {
      const std::size_t index = next.fetch_add(1);
      if (index >= jobs.size()) return;
      const auto [trial, entry] = jobs[index];
      try {
        json trace;
        const json record = run_job(config, trial, entry, options.record_episodes, &trace);
        if (options.record_episodes) {
          const std::string name = "trial-" + std::to_string(trial) + "_" + label_slug(config.entries[entry].label) + ".json";
          write_file_atomically("--out", dir / "episodes" / name, trace.dump() + "\n");
        }
        appender.append(record.dump() + "\n");
        const std::size_t count = finished.fetch_add(1) + 1;
        const std::lock_guard lock(progress_mutex);
        progress.update(count);
      } catch (...) {
        const std::lock_guard lock(error_mutex);
        if (!first_error) first_error = std::current_exception();
        failed = true;
      }
    }
  };

  int threads = options.threads > 0 ? options.threads : static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
  threads = static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(threads), std::max<std::size_t>(1, jobs.size())));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& thread : pool) thread.join();
  if (first_error) std::rethrow_exception(first_error);
  appender.close();
  progress.update(finished.load(), true);

  summary.jobs_run = finished.load();
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  return summary;
}

std::size_t merge_studies(const fs::path& out_dir, const std::vector<fs::path>& dirs) {
  if (dirs.empty()) throw_invalid("DIR", "(none)", "expected at least one study directory to merge");
  const json config = read_config_file(dirs.front());
  std::map<std::string, std::size_t> entry_order;
  const auto planners = config.find("planners");
  if (planners == config.end() || !planners->is_array()) {
    throw_invalid("config.json", (dirs.front() / "config.json").string(), "expected a study config with a \"planners\" list");
  }
  for (const json& entry : *planners) {
    if (!entry.is_object() || !entry.contains("label") || !entry["label"].is_string()) {
      throw_invalid("config.json", (dirs.front() / "config.json").string(), "expected planner entries with a \"label\"");
    }
    entry_order.emplace(entry["label"].get<std::string>(), entry_order.size());
  }

  std::map<std::pair<int, std::size_t>, json> merged;
  for (const fs::path& dir : dirs) {
    if (read_config_file(dir) != config) {
      throw_invalid("DIR", dir.string(), "its config.json differs from that of " + dirs.front().string() + ": not shards of one study");
    }
    for (json& record : read_trials(dir)) {
      const auto [trial, label] = record_key(record);
      const auto order = entry_order.find(label);
      if (order == entry_order.end()) throw_invalid("label", label, "a record whose label is not in config.json (in " + dir.string() + ")");
      if (!merged.emplace(std::pair{trial, order->second}, std::move(record)).second) {
        throw_invalid("record", "trial " + std::to_string(trial) + " label \"" + label + "\"",
                      "appears twice among the merged directories (overlapping shards?)");
      }
    }
  }

  create_output_directory("OUT", out_dir);
  std::error_code error;
  if (fs::exists(fs::symlink_status(out_dir / "trials.jsonl", error)) ||
      fs::exists(fs::symlink_status(out_dir / "config.json", error))) {
    throw_invalid("OUT", out_dir.string(), "already holds a study; merge into a new directory");
  }
  // config.json comes last: until it exists, OUT is not a study (a failure leaves none).
  try {
    for (const fs::path& dir : dirs) {
      if (!fs::is_directory(dir / "episodes")) continue;
      fs::create_directories(out_dir / "episodes");
      for (const auto& file : fs::directory_iterator(dir / "episodes")) {
        if (!file.is_regular_file()) continue;
        write_file_atomically("OUT", out_dir / "episodes" / file.path().filename(), read_text_file("DIR", file.path()));
      }
    }
    std::string lines;
    for (const auto& [key, record] : merged) lines += record.dump() + "\n";
    write_file_atomically("OUT", out_dir / "trials.jsonl", lines);
    write_file_atomically("OUT", out_dir / "config.json", config.dump(2) + "\n");
  } catch (const fs::filesystem_error& failure) {
    fs::remove(out_dir / "trials.jsonl", error);
    throw_invalid("OUT", out_dir.string(), failure.what());
  } catch (const InvalidArgument&) {
    fs::remove(out_dir / "trials.jsonl", error);
    throw;
  }
  return merged.size();
}

}  // namespace aags::experiment
