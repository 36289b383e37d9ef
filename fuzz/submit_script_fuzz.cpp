// libFuzzer harness: the values `aags submit` writes into job scripts and submission
// commands (aags/experiment/cluster.hpp). Nothing but quoted text may reach the shell.
//
// Input: byte 0 picks the scheduler (bit 0: PBS) and the number of shards (bits 1-3, plus
// 1); the rest is one value, any bytes. Invariants:
//   * shell_quote(value) throws InvalidArgument exactly when the value holds a NUL byte;
//     otherwise the word, read by the POSIX-shell word reader below (plain characters,
//     '...' and the '\'' idiom; any other unquoted character is a failure), gives back
//     exactly the value and nothing is left over;
//   * shell_command_line({value, "x", value}) reads back as exactly those three words;
//   * with the value as the study config, the output directory or the aags path, each
//     rendered script equals the script rendered with a plain placeholder in its place,
//     with the placeholder replaced by shell_quote(value): the value appears only as its
//     quoted word, and the script around it is the same;
//   * as a scheduler argument, check_submission accepts or throws InvalidArgument, and the
//     value is one unchanged element of both submission commands.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "aags/error.hpp"
#include "aags/experiment/cluster.hpp"
#include "fuzz_input.hpp"

namespace {

using aags::experiment::ClusterSubmission;
using aags::fuzz::require;
constexpr const char* kHarness = "submit_script_fuzz";
constexpr std::string_view kPlaceholder = "/AAGS_FUZZ_PLACEHOLDER";

bool is_plain(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '@' || c == '+' ||
         c == ':' || c == ',' || c == '.' || c == '/' || c == '_' || c == '-';
}

// One shell word from `pos` up to an unquoted space or the end: unquoted plain characters
// stand for themselves, '...' for its contents (no character is special inside), \' for a
// quote. Anything else unquoted (a metacharacter, a backslash before another character)
// or an unterminated quote: nullopt.
std::optional<std::string> read_word(std::string_view text, std::size_t& pos) {
  std::string value;
  bool any = false;
  while (pos < text.size() && text[pos] != ' ') {
    const char c = text[pos];
    any = true;
    if (c == '\'') {
      const std::size_t close = text.find('\'', pos + 1);
      if (close == std::string_view::npos) return std::nullopt;
      value.append(text.substr(pos + 1, close - pos - 1));
      pos = close + 1;
    } else if (c == '\\') {
      if (pos + 1 >= text.size() || text[pos + 1] != '\'') return std::nullopt;
      value += '\'';
      pos += 2;
    } else if (is_plain(c)) {
      value += c;
      ++pos;
    } else {
      return std::nullopt;
    }
  }
  if (!any) return std::nullopt;
  return value;
}

std::vector<std::string> read_words(std::string_view line) {
  std::vector<std::string> words;
  std::size_t pos = 0;
  while (true) {
    const std::optional<std::string> word = read_word(line, pos);
    require(word.has_value(), kHarness, "a command line is single-space separated quoted words");
    words.push_back(*word);
    if (pos == line.size()) return words;
    ++pos;  // the single separating space
  }
}

std::string replace_all(std::string text, std::string_view from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

template <class Set>
void check_placement(const ClusterSubmission& base, const std::string& value, Set set) {
  ClusterSubmission with_value = base, with_placeholder = base;
  set(with_value, value);
  set(with_placeholder, std::string(kPlaceholder));
  const std::string quoted = aags::experiment::shell_quote(value);
  require(aags::experiment::render_array_script(with_value) ==
              replace_all(aags::experiment::render_array_script(with_placeholder), kPlaceholder, quoted),
          kHarness, "the value appears in array.sh only as its quoted word");
  require(aags::experiment::render_merge_script(with_value) ==
              replace_all(aags::experiment::render_merge_script(with_placeholder), kPlaceholder, quoted),
          kHarness, "the value appears in merge.sh only as its quoted word");
}

void check_scheduler_argument(const ClusterSubmission& base, const std::string& value) {
  ClusterSubmission s = base;
  s.scheduler_args = {value};
  try {
    aags::experiment::check_submission(s);
  } catch (const aags::InvalidArgument&) {
  } catch (const std::exception& error) {
    std::fprintf(stderr, "%s: check_submission threw %s\n", kHarness, error.what());
    std::abort();
  }
  for (const auto& argv : {aags::experiment::array_submit_command(s), aags::experiment::merge_submit_command(s, "7")}) {
    std::size_t found = 0;
    for (const std::string& word : argv) found += word == value ? 1 : 0;
    require(found >= 1, kHarness, "a scheduler argument is one unchanged element of the submission");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::uint8_t flags = size > 0 ? data[0] : 0;
  const std::string value(reinterpret_cast<const char*>(data) + (size > 0 ? 1 : 0), size > 0 ? size - 1 : 0);
  const bool has_nul = value.find('\0') != std::string::npos;

  std::string quoted;
  try {
    quoted = aags::experiment::shell_quote(value);
    require(!has_nul, kHarness, "a value holding a NUL byte is refused");
  } catch (const aags::InvalidArgument&) {
    require(has_nul, kHarness, "only a value holding a NUL byte is refused");
    return 0;
  }
  std::size_t pos = 0;
  const std::optional<std::string> read = read_word(quoted, pos);
  require(read.has_value() && pos == quoted.size(), kHarness, "the quoted value is one word of quoted text only");
  require(*read == value, kHarness, "the quoted word reads back as the value", static_cast<double>(read->size()),
          static_cast<double>(value.size()));
  const std::vector<std::string> argv{value, "x", value};
  require(read_words(aags::experiment::shell_command_line(argv)) == argv, kHarness,
          "a command line reads back as its words");

  ClusterSubmission base;
  base.scheduler = (flags & 1) ? aags::experiment::Scheduler::pbs : aags::experiment::Scheduler::slurm;
  base.shards = 1 + ((flags >> 1) & 7);
  base.threads = 2;
  base.trials = (flags & 16) ? std::optional<int>(8) : std::nullopt;
  base.aags = "/usr/bin/aags";
  base.config = "/home/u/study.json";
  base.out_dir = "/home/u/runs/study";
  check_placement(base, value, [](ClusterSubmission& s, const std::string& v) { s.config = v; });
  check_placement(base, value, [](ClusterSubmission& s, const std::string& v) { s.out_dir = v; });
  check_placement(base, value, [](ClusterSubmission& s, const std::string& v) { s.aags = v; });
  check_scheduler_argument(base, value);
  return 0;
}
