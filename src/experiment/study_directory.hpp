#pragma once
// The files of a study directory (layout: include/aags/experiment/runner.hpp), with every
// system call checked: the directory lock, the appender of trials.jsonl, the readers. A
// failing write, an output directory that cannot be created or opened, is an IoError
// naming the caller's field (aags/error.hpp); a file that is not what aags experiment
// writes is an InvalidArgument.

#include <filesystem>
#include <mutex>
#include <string>
#include <string_view>
#include <utility>

#include <nlohmann/json.hpp>

namespace aags::experiment {

// Creates `dir` (and its parents) or throws naming `field`: the output directory of a study
// or of a merge. An empty path is an InvalidArgument, a directory that cannot be created an
// IoError.
void create_output_directory(std::string_view field, const std::filesystem::path& dir);

// A file of a study directory: a regular file (a device such as /dev/full never ends).
std::string read_study_file(const std::filesystem::path& path);

// (trial, label) of a record; throws json::exception when either is missing.
std::pair<int, std::string> record_key(const nlohmann::json& record);

// A record's "params" without its "seed" (an empty object when it has none): what every
// record of one entry shares, whatever its trial (the seed is the trial's, study.hpp).
nlohmann::json params_but_seed(const nlohmann::json& record);

// The first key (in key order) in which two planner configs differ, as
// "KEY: record V, this build W" with `names` = {"record", "this build"} (a missing key shown
// as (absent)); "(none)" when they are equal.
std::string first_params_difference(const nlohmann::json& left, const nlohmann::json& right,
                                    std::pair<std::string_view, std::string_view> names);

// Cuts a trailing partial line (a crash mid-write) off trials.jsonl.
void drop_partial_last_line(const std::filesystem::path& path);

// An exclusive lock on the output directory for the lifetime of a run: two runs appending
// to one trials.jsonl would duplicate records. The kernel drops the lock when the process
// dies, however it dies. A lock held by another run is an InvalidArgument naming `field`.
class DirectoryLock {
 public:
  DirectoryLock(const std::filesystem::path& dir, std::string_view field);
  ~DirectoryLock();
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  int fd_ = -1;
};

// Appends whole lines to a file with one write(2) per line (O_APPEND), from any thread.
// Every failure (no space, file too large, I/O error) throws IoError(field = dir).
class RecordAppender {
 public:
  RecordAppender(const std::filesystem::path& path, std::string_view field, const std::filesystem::path& dir);
  ~RecordAppender();
  RecordAppender(const RecordAppender&) = delete;
  RecordAppender& operator=(const RecordAppender&) = delete;

  void append(const std::string& line);
  // Flushes the records to the disk (fdatasync) and closes the file; throws on failure.
  void close();

 private:
  [[noreturn]] void fail(std::string_view what, int error_number) const;

  std::filesystem::path path_;
  std::string field_;
  std::filesystem::path dir_;
  int fd_ = -1;
  std::mutex mutex_;
};

}  // namespace aags::experiment
