#pragma once
// The progress display of a study run, on stderr: "done/total (pct) rate/s ETA". On a
// terminal one line rewritten in place (at most 5 times a second); otherwise a new line at
// most every 5 seconds. The terminal's line is always ended: by the final update, else
// (a run ended by an exception) by the destructor, so neither an error message nor the
// JSON summary on stdout lands on the progress line.

#include <chrono>
#include <cstddef>

namespace aags::experiment {

class Progress {
 public:
  Progress(std::size_t total, bool enabled);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  // `done` jobs finished; `final` prints regardless of the rate limit and ends the line.
  void update(std::size_t done, bool final = false);

 private:
  std::size_t total_;
  bool enabled_;
  bool tty_;
  bool line_open_ = false;  // a progress line on the terminal not yet ended by a newline
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_print_ = start_;
};

}  // namespace aags::experiment
