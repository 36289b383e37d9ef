#pragma once
// User-facing errors. Anything a user can cause (a bad argument, a bad config value, an
// impossible parameter) is reported by throwing InvalidArgument with a message that names
// the field, the value given and what is allowed; the command line turns it into one line
// on stderr and exit code 2. Internal invariants are assertions, not exceptions.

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

// Formats "<field> = <value> is invalid: <allowed>" and throws it.
template <class Value>
[[noreturn]] void throw_invalid(std::string_view field, const Value& value, std::string_view allowed) {
  std::ostringstream message;
  message.precision(17);
  message << field << " = " << value << " is invalid: " << allowed;
  throw InvalidArgument(message.str());
}

// " (did you mean \"x\"?)" for the allowed word nearest to `word` when it is a near miss
// (few edits, or one word starting with the other), else "": the suggestion every
// unknown-key and unknown-name message carries.
std::string did_you_mean(std::string_view word, const std::vector<std::string_view>& allowed);

}  // namespace aags
