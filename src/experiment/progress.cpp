// The progress display of a study run (src/experiment/progress.hpp).
#include "progress.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <string>

namespace aags::experiment {
namespace {

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const auto total = static_cast<long long>(seconds + 0.5);
  char buffer[32];
  if (total >= 3600) {
    std::snprintf(buffer, sizeof buffer, "%lldh%02lldm%02llds", total / 3600, total / 60 % 60, total % 60);
  } else if (total >= 60) {
    std::snprintf(buffer, sizeof buffer, "%lldm%02llds", total / 60, total % 60);
  } else {
    std::snprintf(buffer, sizeof buffer, "%llds", total);
  }
  return buffer;
}

}  // namespace

Progress::Progress(std::size_t total, bool enabled)
    : total_(total), enabled_(enabled), tty_(::isatty(STDERR_FILENO) == 1) {}

Progress::~Progress() {
  if (line_open_) {
    std::fputc('\n', stderr);
    std::fflush(stderr);
  }
}

void Progress::update(std::size_t done, bool final) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  const double since_print = std::chrono::duration<double>(now - last_print_).count();
  if (!final && since_print < (tty_ ? 0.2 : 5.0)) return;
  last_print_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
  const double eta = rate > 0 ? static_cast<double>(total_ - done) / rate : NAN;
  char line[160];
  std::snprintf(line, sizeof line, "aags experiment: %zu/%zu jobs (%.1f%%), %.2f jobs/s, elapsed %s, ETA %s", done,
                total_, total_ ? 100.0 * static_cast<double>(done) / static_cast<double>(total_) : 100.0, rate,
                format_duration(elapsed).c_str(), done == total_ ? "0s" : format_duration(eta).c_str());
  if (tty_) {
    std::fprintf(stderr, "\r%s\033[K%s", line, final ? "\n" : "");
    line_open_ = !final;
  } else {
    std::fprintf(stderr, "%s\n", line);
  }
  std::fflush(stderr);
}

}  // namespace aags::experiment
