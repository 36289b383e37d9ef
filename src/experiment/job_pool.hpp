#pragma once
// The worker pools of a study run: every job index once, on a fixed number of threads, or
// of worker processes for models that cannot run on several threads at once (a Python
// model: the GIL serialises them; external_model.hpp).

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

// What the caller does around fork(2) (ExternalModels' hooks).
struct ForkHooks {
  std::function<void()> before_fork, in_parent, in_child, before_child_exit;
};

// The number of workers `threads` asks for (0: one per core), at most count, at least 1.
std::size_t worker_count(int threads, std::size_t count);

// Runs job(i) for every i in [0, count) in `workers` (>= 2) forked worker processes, which
// take the indices in order from a counter in shared memory, as threads would. It must be
// called before the process starts any thread of its own. Each worker dies with its parent
// (PR_SET_PDEATHSIG), so a killed run leaves no worker behind. Ctrl-C (SIGINT to the
// process group), or `stop` becoming true in the parent, lets every worker finish its job
// in flight and take no more. The first job that throws stops the others after their jobs
// in flight; its error is rethrown in the parent, of the same type (InvalidArgument,
// IoError, ModelError; anything else a std::runtime_error) with the same message, as is a
// worker's death by a signal. on_progress(finished) is called in the parent as jobs finish.
// Returns the number of jobs finished.
std::size_t run_jobs_in_processes(std::size_t count, std::size_t workers, const std::function<void(std::size_t)>& job,
                                  const std::atomic<bool>* stop, const ForkHooks& hooks,
                                  const std::function<void(std::size_t)>& on_progress);

}  // namespace aags::experiment
