#pragma once
// Small helpers shared by the subcommands: parsing list arguments with messages that name
// the argument, and JSON input that may be given inline or as a file.

#include <functional>
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace aags::cli {

// "4,3,2,1" -> {4, 3, 2, 1}; throws InvalidArgument naming `field` on a bad element.
std::vector<std::uint64_t> parse_count_list(std::string_view field, std::string_view text);
std::vector<double> parse_number_list(std::string_view field, std::string_view text);
std::vector<int> parse_int_list(std::string_view field, std::string_view text);

// A JSON object given inline ('{"size": 20}') or as the path of a file holding one. A
// missing or unreadable file and malformed JSON (with its line and column) are
// InvalidArgument naming `field` (aags/experiment/files.hpp).
nlohmann::json parse_json_argument(std::string_view field, const std::string& text_or_path);

// Prints one JSON value on one line of stdout.
void print_json_line(const nlohmann::json& value);

// The library names its own fields in messages ("epsilon = 0 is invalid: ..."); the command
// line's messages name its flags. Runs `body`; an InvalidArgument whose message starts
// with "<field> = " for one of the `flags` pairs {field, flag} is rethrown as
// "<flag> = ..." (the rest of the message unchanged); anything else passes through.
using FlagNames = std::initializer_list<std::pair<std::string_view, std::string_view>>;
void with_flag_names(FlagNames flags, const std::function<void()>& body);

}  // namespace aags::cli
