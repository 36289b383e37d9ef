#pragma once
// Ctrl-C (SIGINT) in the commands that run searches:
//   aags plan, aags run   the handler sets the search interrupt (aags/interrupt.hpp): the
//                         running search stops after its current trajectory; `plan` prints
//                         that decision (stop_reason "interrupted"), `run` drops the episode
//                         it was in (its lines so far are complete episodes), exit 130.
//   aags experiment       the handler sets the study's stop flag: no further job starts, the
//                         jobs in flight finish at their full budgets and are written, exit
//                         130; `--resume` runs the rest.
// The handler is one-shot (SA_RESETHAND): a second Ctrl-C ends the process at once (a study's
// trials.jsonl then may end in a partial line, which --resume drops).

#include <signal.h>

#include <atomic>

#include "aags/interrupt.hpp"

namespace aags::cli {

// Thrown by a command that was interrupted, after it wrote what is consistent; main()
// flushes the output and exits 130 (128 + SIGINT, the shell's code for an interrupted job).
struct Interrupted {};
inline constexpr int kInterruptedExitCode = 130;

namespace detail {
inline std::atomic<bool>* sigint_target = &aags::detail::interrupt_flag;
inline void on_sigint(int) { sigint_target->store(true, std::memory_order_relaxed); }
}  // namespace detail

// SIGINT sets `*flag` (default: the search interrupt), once.
inline void install_sigint_handler(std::atomic<bool>* flag = &aags::detail::interrupt_flag) {
  detail::sigint_target = flag;
  struct sigaction action {};
  action.sa_handler = &detail::on_sigint;
  action.sa_flags = SA_RESETHAND | SA_RESTART;  // writes in progress are restarted, not failed
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
}

}  // namespace aags::cli
