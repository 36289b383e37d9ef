#pragma once
// User-facing errors. Anything a user can cause (a bad argument, a bad config value, an
// impossible parameter) is reported by throwing InvalidArgument with a message that names
// the field, the value given and what is allowed; the command line turns it into one line
// on stderr and exit code 2. Internal invariants are assertions, not exceptions.

#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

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

}  // namespace aags
