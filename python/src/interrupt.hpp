#pragma once
// Ctrl-C while C++ runs with the GIL released (planning on a built-in environment, a whole
// episode, a study). Python's own SIGINT handler only records the signal; KeyboardInterrupt
// is raised when the main thread next runs Python code with the GIL, i.e. after the C++ call
// returns, which for a large budget could be minutes later. So, around such a call on the
// main thread, a C-level handler is chained in front of Python's: it sets a C++ stop flag
// (the search's interrupt request, aags/interrupt.hpp, or a study's stop flag) and then
// calls Python's handler, which records the signal as usual. The search stops at its next
// clock check (after the current trajectory) and returns; finish() restores Python's handler
// and runs the Python-level handlers (PyErr_CheckSignals), which raise KeyboardInterrupt
// (or whatever the user's handler raises) in the caller.
//
// Not chained (the call runs as before) off the main thread (Python delivers signals to the
// main thread only) and when SIGINT is not handled by a function (SIG_IGN: Ctrl-C ignored;
// SIG_DFL: the process ends anyway).

#include <signal.h>

#include <atomic>

#include <pybind11/pybind11.h>

#include "aags/interrupt.hpp"

namespace aags::python {

class InterruptibleCall {
 public:
  // With the GIL held. `flag` (default: the search interrupt) is set by Ctrl-C; it is
  // cleared first.
  explicit InterruptibleCall(std::atomic<bool>* flag = &detail::interrupt_flag) {
    if (active_ != nullptr || !on_main_thread()) return;  // nested or off the main thread: as before
    struct sigaction current{};
    if (sigaction(SIGINT, nullptr, &current) != 0) return;
    const bool is_function = (current.sa_flags & SA_SIGINFO) != 0 ||
                             (current.sa_handler != SIG_DFL && current.sa_handler != SIG_IGN);
    if (!is_function) return;
    previous_ = current;
    flag->store(false);
    target_ = flag;
    struct sigaction chained{};
    chained.sa_sigaction = &on_sigint;
    chained.sa_flags = SA_SIGINFO | SA_ONSTACK;
    sigemptyset(&chained.sa_mask);
    if (sigaction(SIGINT, &chained, nullptr) != 0) return;
    active_ = this;
  }
  InterruptibleCall(const InterruptibleCall&) = delete;
  InterruptibleCall& operator=(const InterruptibleCall&) = delete;
  ~InterruptibleCall() { restore(); }

  // With the GIL held, after the call: Python's handler back, and a Ctrl-C received during
  // the call raised as Python would have (throws py::error_already_set).
  void finish() {
    const bool interrupted = active_ == this && target_->load();
    restore();
    if (interrupted && PyErr_CheckSignals() != 0) throw pybind11::error_already_set();
  }

 private:
  static bool on_main_thread() {
    static const unsigned long main_ident =
        pybind11::module_::import("threading").attr("main_thread")().attr("ident").cast<unsigned long>();
    return PyThread_get_thread_ident() == main_ident;
  }

  static void on_sigint(int signum, siginfo_t* info, void* context) {
    target_->store(true, std::memory_order_relaxed);  // lock-free: async-signal-safe
    if ((previous_.sa_flags & SA_SIGINFO) != 0) {
      previous_.sa_sigaction(signum, info, context);
    } else if (previous_.sa_handler != SIG_DFL && previous_.sa_handler != SIG_IGN) {
      previous_.sa_handler(signum);
    }
  }

  void restore() {
    if (active_ != this) return;
    sigaction(SIGINT, &previous_, nullptr);
    active_ = nullptr;
    target_->store(false);
  }

  // One chained handler at a time, installed and removed with the GIL held.
  static inline InterruptibleCall* active_ = nullptr;
  static inline struct sigaction previous_{};
  static inline std::atomic<bool>* target_ = &detail::interrupt_flag;
};

}  // namespace aags::python
