#pragma once
// The process's interrupt request (Ctrl-C): one flag, set from a signal handler, read by
// every search (AAGS, GBOP, UCT) at its clock check after each trajectory. A search that
// sees it set stops there and returns its decision so far with StopReason::interrupted
// (decision.hpp): so an interrupt stops a search within one trajectory.
//
// The flag is sticky: it stays set, and every later search stops after its first trajectory,
// until clear_interrupt(). Who installs the handler clears it: the command-line tool never
// does (it exits 130 once the interrupted work is written, apps/interrupt.hpp); the Python
// module clears it before each planning call it makes interruptible
// (python/src/interrupt.hpp). Studies (aags experiment) do not use this flag: the jobs in
// flight run to their end, see experiment::RunOptions::stop.
//
// request_interrupt() is async-signal-safe (a store to a lock-free atomic).

#include <atomic>

namespace aags {

namespace detail {
inline std::atomic<bool> interrupt_flag{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the interrupt flag is set from a signal handler");
}  // namespace detail

inline void request_interrupt() noexcept { detail::interrupt_flag.store(true, std::memory_order_relaxed); }
inline void clear_interrupt() noexcept { detail::interrupt_flag.store(false, std::memory_order_relaxed); }
inline bool interrupt_requested() noexcept { return detail::interrupt_flag.load(std::memory_order_relaxed); }

}  // namespace aags
