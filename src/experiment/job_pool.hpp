#pragma once
// The thread pool of a study run: every job index once, on a fixed number of threads.

#include <atomic>
#include <cstddef>
#include <functional>

namespace aags::experiment {

// Runs job(i) for every i in [0, count), taken in index order by `threads` threads (0: one
// per core; never more than count), the calling thread among them. The first exception a
// job throws stops the taking of further jobs and is rethrown once every thread has
// stopped; the jobs already running finish. So does `stop` (when given) becoming true,
// without an error.
void run_jobs(std::size_t count, int threads, const std::function<void(std::size_t)>& job,
              const std::atomic<bool>* stop = nullptr);

}  // namespace aags::experiment
