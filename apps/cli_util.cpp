#include "cli_util.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <iostream>

#include "aags/error.hpp"
#include "aags/experiment/files.hpp"

namespace aags::cli {
namespace {

std::vector<std::string_view> split_commas(std::string_view field, std::string_view text) {
  if (text.empty()) throw_invalid(field, "\"\"", "expected a comma-separated list such as 4,3,2,1");
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    std::string_view part = text.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    while (!part.empty() && part.front() == ' ') part.remove_prefix(1);
    while (!part.empty() && part.back() == ' ') part.remove_suffix(1);
    parts.push_back(part);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return parts;
}

template <class T>
std::vector<T> parse_list(std::string_view field, std::string_view text, std::string_view allowed) {
  std::vector<T> values;
  for (std::string_view part : split_commas(field, text)) {
    T value{};
    const char* end = part.data() + part.size();
    auto [ptr, ec] = std::from_chars(part.data(), end, value);
    if (part.empty() || ec != std::errc() || ptr != end) {
      throw_invalid(field, std::string(text), std::string(allowed) + " (bad element \"" + std::string(part) + "\")");
    }
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(value)) throw_invalid(field, std::string(text), std::string(allowed) + " (non-finite element)");
    }
    values.push_back(value);
  }
  return values;
}

}  // namespace

std::vector<std::uint64_t> parse_count_list(std::string_view field, std::string_view text) {
  return parse_list<std::uint64_t>(field, text, "expected comma-separated non-negative whole numbers");
}

std::vector<double> parse_number_list(std::string_view field, std::string_view text) {
  return parse_list<double>(field, text, "expected comma-separated finite numbers");
}

std::vector<int> parse_int_list(std::string_view field, std::string_view text) {
  return parse_list<int>(field, text, "expected comma-separated integers");
}

nlohmann::json parse_json_argument(std::string_view field, const std::string& text_or_path) {
  const auto first = text_or_path.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) throw_invalid(field, "\"\"", "expected a JSON object or the path of a file holding one");
  if (text_or_path[first] == '{' || text_or_path[first] == '[') {
    return experiment::parse_json_text(field, "inline JSON", text_or_path);
  }
  const std::string text = experiment::read_text_file(field, text_or_path);
  return experiment::parse_json_text(field, "file " + text_or_path, text);
}

void print_json_line(const nlohmann::json& value) {
  // Invalid UTF-8 in a user's string (e.g. a path) is replaced rather than thrown.
  std::cout << value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
}

void with_flag_names(FlagNames flags, const std::function<void()>& body) {
  try {
    body();
  } catch (const InvalidArgument& error) {
    const std::string_view message = error.what();
    for (const auto& [field, flag] : flags) {
      const std::string prefix = std::string(field) + " = ";
      if (message.starts_with(prefix)) throw InvalidArgument(std::string(flag) + std::string(message.substr(field.size())));
    }
    throw;
  }
}

}  // namespace aags::cli
