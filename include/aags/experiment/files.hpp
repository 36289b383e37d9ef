#pragma once
// Reading the user's input files and writing results so that a failure is reported, never
// ignored, and never leaves something that could be mistaken for a result:
//
// * read_text_file: a file named by the user (a config, a study directory's files). A
//   missing file, a directory, an unreadable file, a read error or a file larger than
//   `max_bytes` (a device such as /dev/zero never ends) is an InvalidArgument naming the
//   field, the path and the reason (strerror); a read that fails once the file is open
//   (EIO) is an IoError.
// * parse_json_text: JSON text -> value; malformed JSON is an InvalidArgument with the line
//   and column of the error (1-based; nlohmann's parse_error gives the byte offset).
// * write_file_atomically: the whole text goes to "<path>.tmp", is flushed and fsync'ed,
//   then renamed over `path`, so `path` holds either its old content or all of the new one.
//   A target that exists and is not a regular file (a device such as /dev/full) is written
//   in place instead, never replaced. Any failure (no space, permission, a parent that is
//   not a directory) removes the temporary file and throws IoError (aags/error.hpp) naming
//   the field.

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace aags::experiment {

inline constexpr std::size_t kMaxInputBytes = std::size_t{1} << 30;  // 1 GiB

std::string read_text_file(std::string_view field, const std::filesystem::path& path,
                           std::size_t max_bytes = kMaxInputBytes);

// `source` says where the text came from ("file x.json", "inline JSON") in the message.
nlohmann::json parse_json_text(std::string_view field, std::string_view source, const std::string& text);

// "line L, column C" of the 1-based byte offset `byte` (as in json::parse_error::byte) in `text`.
std::string line_column(std::string_view text, std::size_t byte);

void write_file_atomically(std::string_view field, const std::filesystem::path& path, const std::string& text);

// The message of a failed system call on `path`: "<what> <path>: <strerror(errno)>".
std::string system_error_text(std::string_view what, const std::filesystem::path& path, int error_number);

}  // namespace aags::experiment
