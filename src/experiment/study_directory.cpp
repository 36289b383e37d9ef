// The files of a study directory (src/experiment/study_directory.hpp).
#include "study_directory.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <set>
#include <system_error>
#include <vector>

#include "aags/error.hpp"
#include "aags/experiment/files.hpp"
#include "aags/experiment/runner.hpp"

namespace aags::experiment {
namespace fs = std::filesystem;
using nlohmann::json;

void create_output_directory(std::string_view field, const fs::path& dir) {
  if (dir.empty()) throw_invalid(field, "\"\"", "expected a directory path");
  std::error_code error;
  fs::create_directories(dir, error);
  if (error || !fs::is_directory(dir)) {
    throw_io_error(field, dir.string(),
                   "expected a directory that can be created" + (error ? " (" + error.message() + ")" : std::string()));
  }
}

std::string read_study_file(const fs::path& path) {
  std::error_code error;
  if (!fs::is_regular_file(path, error)) {
    throw_invalid("study file", path.string(), "expected a regular file (written by aags experiment)");
  }
  return read_text_file("study file", path);
}

std::pair<int, std::string> record_key(const json& record) {
  return {record.at("trial").get<int>(), record.at("label").get<std::string>()};
}

json params_but_seed(const json& record) {
  const auto found = record.find("params");
  json params = found != record.end() && found->is_object() ? *found : json::object();
  params.erase("seed");
  return params;
}

std::string first_params_difference(const json& left, const json& right,
                                    std::pair<std::string_view, std::string_view> names) {
  std::set<std::string> keys;
  for (const auto& [key, value] : left.items()) keys.insert(key);
  for (const auto& [key, value] : right.items()) keys.insert(key);
  const auto shown = [](const json& object, const std::string& key) {
    return object.contains(key) ? object.at(key).dump() : std::string("(absent)");
  };
  for (const std::string& key : keys) {
    if (shown(left, key) != shown(right, key)) {
      return key + ": " + std::string(names.first) + " " + shown(left, key) + ", " + std::string(names.second) + " " +
             shown(right, key);
    }
  }
  return "(none)";
}

void drop_partial_last_line(const fs::path& path) {
  if (!fs::exists(path)) return;
  const std::string text = read_study_file(path);
  if (text.empty() || text.back() == '\n') return;
  const std::size_t last_newline = text.rfind('\n');
  fs::resize_file(path, last_newline == std::string::npos ? 0 : last_newline + 1);
}

DirectoryLock::DirectoryLock(const fs::path& dir, std::string_view field) {
  fd_ = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd_ < 0) throw_io_error(field, dir.string(), system_error_text("cannot open", dir, errno));
  // A file system without flock (ENOLCK, ENOSYS, EOPNOTSUPP on some cluster file systems)
  // runs unguarded rather than not at all; only a lock held by another run refuses.
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK) {
    ::close(fd_);
    throw_invalid(field, dir.string(), "another aags experiment is running in this directory");
  }
}

DirectoryLock::~DirectoryLock() { ::close(fd_); }

RecordAppender::RecordAppender(const fs::path& path, std::string_view field, const fs::path& dir)
    : path_(path), field_(field), dir_(dir) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) fail("cannot open", errno);
}

RecordAppender::~RecordAppender() {
  if (fd_ >= 0) ::close(fd_);
}

void RecordAppender::fail(std::string_view what, int error_number) const {
  throw_io_error(field_, dir_.string(), system_error_text(what, path_, error_number));
}

void RecordAppender::append(const std::string& line) {
  const std::lock_guard lock(mutex_);
  const char* data = line.data();
  std::size_t left = line.size();
  while (left > 0) {  // a regular file takes the whole buffer at once unless it is full
    const ssize_t written = ::write(fd_, data, left);
    if (written < 0) {
      if (errno == EINTR) continue;
      fail("cannot append to", errno);
    }
    data += written;
    left -= static_cast<std::size_t>(written);
  }
}

void RecordAppender::close() {
  const std::lock_guard lock(mutex_);
  const int fd = std::exchange(fd_, -1);
  if (::fdatasync(fd) != 0 && errno != EINVAL) {
    const int error_number = errno;
    ::close(fd);
    fail("cannot write", error_number);
  }
  if (::close(fd) != 0) fail("cannot write", errno);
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

}  // namespace aags::experiment
