#pragma once
// User-facing errors. Anything a user can cause (a bad argument, a bad config value, an
// impossible parameter) is reported by throwing InvalidArgument with a message that names
// the field, the value given and what is allowed; an output that cannot be written (a full
// disk, a file size limit, a directory that cannot be created, permissions) is an IoError
// with a message of the same form, naming the field, the path and the reason (strerror).
// Fields are the library's own names (e.g. "out_dir", the RunOptions member); a front end
// maps them to its own (the command line's flags) and turns either error into one line on
// stderr and exit code 2; Python raises ValueError for InvalidArgument and OSError for
// IoError. Internal invariants are assertions, not exceptions.

#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace aags {

class InvalidArgument : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A user's own model failed while a study ran it (a Python exception in its step, say):
// the message names the trial and the entry and carries the model's own report (a Python
// traceback), so it may span several lines. The CLI prints it and exits 2; Python raises
// aags.ModelError (a RuntimeError). Nothing is written for that job.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "<field> = <value> is invalid: <allowed>", the one form of every user-facing message.
template <class Value>
std::string error_message(std::string_view field, const Value& value, std::string_view allowed) {
  std::ostringstream message;
  message.precision(17);
  message << field << " = " << value << " is invalid: " << allowed;
  return message.str();
}

// Throws InvalidArgument(error_message(field, value, allowed)).
template <class Value>
[[noreturn]] void throw_invalid(std::string_view field, const Value& value, std::string_view allowed) {
  throw InvalidArgument(error_message(field, value, allowed));
}

// Throws IoError(error_message(field, path, reason)): `reason` says what failed and why,
// e.g. system_error_text("cannot write", path, errno) (aags/experiment/files.hpp).
[[noreturn]] inline void throw_io_error(std::string_view field, std::string_view path, std::string_view reason) {
  throw IoError(error_message(field, path, reason));
}

// " (did you mean \"x\"?)" for the allowed word nearest to `word` when it is a near miss
// (few edits, or one word starting with the other), else "": the suggestion every
// unknown-key and unknown-name message carries.
std::string did_you_mean(std::string_view word, const std::vector<std::string_view>& allowed);

}  // namespace aags
