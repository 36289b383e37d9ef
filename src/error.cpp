#include "aags/error.hpp"

#include <algorithm>
#include <cstddef>
#include <limits>

namespace aags {
namespace {

// Levenshtein distance, one row at a time.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string did_you_mean(std::string_view word, const std::vector<std::string_view>& allowed) {
  std::string_view best;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (std::string_view candidate : allowed) {
    const std::size_t d = edit_distance(word, candidate);
    if (d < best_distance) best_distance = d, best = candidate;
  }
  const bool near = best_distance <= std::max<std::size_t>(2, best.size() / 3);
  if (!near) {
    for (std::string_view candidate : allowed) {
      const std::string_view shorter = word.size() < candidate.size() ? word : candidate;
      const std::string_view longer = word.size() < candidate.size() ? candidate : word;
      if (shorter.size() >= 3 && longer.starts_with(shorter)) {
        best = candidate;
        return " (did you mean \"" + std::string(best) + "\"?)";
      }
    }
    return "";
  }
  return " (did you mean \"" + std::string(best) + "\"?)";
}

}  // namespace aags
