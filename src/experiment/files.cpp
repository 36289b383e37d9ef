// Checked file input and output (include/aags/experiment/files.hpp).
#include "aags/experiment/files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>

#include "aags/error.hpp"

namespace aags::experiment {
namespace fs = std::filesystem;

namespace {

// Writes all of `text` to `fd`; 0 or the errno of the failed write.
int write_all(int fd, const std::string& text) {
  const char* data = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t written = ::write(fd, data, left);
    if (written < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    data += written;
    left -= static_cast<std::size_t>(written);
  }
  return 0;
}

// A symbolic link is written through (the link stays), so the file it names is the target.
fs::path resolve_link(const fs::path& path) {
  std::error_code error;
  if (!fs::is_symlink(path, error)) return path;
  const fs::path target = fs::read_symlink(path, error);
  if (error) return path;
  return target.is_absolute() ? target : path.parent_path() / target;
}

[[noreturn]] void fail_write(std::string_view field, const fs::path& path, int error_number) {
  throw_io_error(field, path.string(), system_error_text("cannot write", path, error_number));
}

}  // namespace

std::string system_error_text(std::string_view what, const fs::path& path, int error_number) {
  return std::string(what) + " " + path.string() + ": " + std::strerror(error_number);
}

std::string read_text_file(std::string_view field, const fs::path& path, std::size_t max_bytes) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw_invalid(field, path.string(), system_error_text("cannot read", path, errno));
  std::string text;
  char buffer[1 << 16];
  while (true) {
    const ssize_t got = ::read(fd, buffer, sizeof buffer);
    if (got < 0) {
      if (errno == EINTR) continue;
      const int error_number = errno;  // the file opened: a failing read is the device's, not the user's
      ::close(fd);
      throw_io_error(field, path.string(), system_error_text("cannot read", path, error_number));
    }
    if (got == 0) break;
    if (text.size() + static_cast<std::size_t>(got) > max_bytes) {
      ::close(fd);
      throw_invalid(field, path.string(),
                    "cannot read " + path.string() + ": larger than " + std::to_string(max_bytes) + " bytes");
    }
    text.append(buffer, static_cast<std::size_t>(got));
  }
  ::close(fd);
  return text;
}

std::string line_column(std::string_view text, std::size_t byte) {
  // `byte` is the 1-based offset of the last character read; the error is at that character.
  const std::size_t at = std::min(byte == 0 ? 0 : byte - 1, text.size());
  std::size_t line = 1, line_start = 0;
  for (std::size_t i = 0; i < at; ++i) {
    if (text[i] == '\n') ++line, line_start = i + 1;
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(at - line_start + 1);
}

nlohmann::json parse_json_text(std::string_view field, std::string_view source, const std::string& text) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& error) {
    // what(): "[json.exception.parse_error.101] parse error at line L, column C: <detail>".
    std::string detail = error.what();
    const std::size_t colon = detail.find(": ", detail.find("parse error"));
    if (colon != std::string::npos) detail = detail.substr(colon + 2);
    throw_invalid(field, source, "malformed JSON at " + line_column(text, error.byte) + ": " + detail);
  } catch (const nlohmann::json::out_of_range& error) {
    // A number beyond the double range (e.g. 1e999) is error 406, not a parse_error (found
    // by fuzz/study_config_fuzz; it used to escape as an internal error).
    std::string detail = error.what();
    const std::size_t bracket = detail.find("] ");
    if (bracket != std::string::npos) detail = detail.substr(bracket + 2);
    throw_invalid(field, source, "a JSON number is out of range: " + detail);
  }
}

void write_file_atomically(std::string_view field, const fs::path& path, const std::string& text) {
  const fs::path target = resolve_link(path);
  std::error_code error;
  const fs::file_status status = fs::status(target, error);
  if (fs::exists(status) && !fs::is_regular_file(status)) {
    if (fs::is_directory(status)) fail_write(field, path, EISDIR);
    // A device or a FIFO: written in place (renaming over it would replace a device node).
    const int fd = ::open(target.c_str(), O_WRONLY | O_CLOEXEC);
    if (fd < 0) fail_write(field, path, errno);
    const int write_error = write_all(fd, text);
    const int close_error = ::close(fd) == 0 ? 0 : errno;
    if (write_error != 0 || close_error != 0) fail_write(field, path, write_error != 0 ? write_error : close_error);
    return;
  }
  const fs::path temporary = target.string() + ".tmp";
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail_write(field, path, errno);
  int failure = write_all(fd, text);
  if (failure == 0 && ::fsync(fd) != 0) failure = errno;
  if (::close(fd) != 0 && failure == 0) failure = errno;
  if (failure == 0 && ::rename(temporary.c_str(), target.c_str()) != 0) failure = errno;
  if (failure != 0) {
    ::unlink(temporary.c_str());
    fail_write(field, path, failure);
  }
  // The rename itself is durable once the directory is synced.
  const fs::path parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const int dir = ::open(parent.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

}  // namespace aags::experiment
