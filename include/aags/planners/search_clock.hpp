#pragma once
// The stop conditions every search (AAGS, GBOP, UCT) checks after each trajectory beside
// its budget: the time budget max_seconds (anytime planning: whichever of budget and
// max_seconds comes first ends the search) and the process's interrupt request
// (aags/interrupt.hpp).
//
// Cost: per trajectory one relaxed atomic load and, only when max_seconds > 0, one
// steady_clock read (clock_gettime through the vDSO on Linux: no system call; a few tens of
// ns beside a trajectory's tens of model steps). No clock is read per sample.
// Guarantee: the search stops at the first check after the deadline (or the interrupt), so
// a decision returns within max_seconds + one trajectory and its backpropagation + the
// end-of-search work (GBOP's final value iteration, the recommendation). At least one
// trajectory is always run, so the decision has seen the model at least once.

#include <chrono>
#include <optional>

#include "aags/interrupt.hpp"
#include "aags/planners/decision.hpp"

namespace aags {

class SearchClock {
 public:
  using Clock = std::chrono::steady_clock;

  // Starts the clock; max_seconds <= 0 means no time limit.
  explicit SearchClock(double max_seconds) : start_(Clock::now()), limited_(max_seconds > 0.0) {
    if (limited_) {
      // A limit beyond the clock's range (e.g. 1e300 s) is no limit.
      const std::chrono::duration<double> limit(max_seconds);
      limited_ = limit < Clock::time_point::max() - start_;
      if (limited_) deadline_ = start_ + std::chrono::duration_cast<Clock::duration>(limit);
    }
  }

  // Why the search must stop now, if it must: interrupted, then max_seconds.
  std::optional<StopReason> check() const {
    if (interrupt_requested()) return StopReason::interrupted;
    if (limited_ && Clock::now() >= deadline_) return StopReason::max_seconds;
    return std::nullopt;
  }

  double elapsed_seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

 private:
  Clock::time_point start_;
  Clock::time_point deadline_{};
  bool limited_ = false;
};

}  // namespace aags
