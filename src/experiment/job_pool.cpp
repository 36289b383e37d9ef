// The worker pools of a study run (src/experiment/job_pool.hpp).
#include "job_pool.hpp"

#include <signal.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <exception>
#include <mutex>
#include <new>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "aags/error.hpp"

namespace aags::experiment {

std::size_t worker_count(int threads, std::size_t count) {
  const std::size_t workers = threads > 0 ? static_cast<std::size_t>(threads) : std::max(1U, std::thread::hardware_concurrency());
  return std::min(workers, std::max<std::size_t>(1, count));
}

void run_jobs(std::size_t count, int threads, const std::function<void(std::size_t)>& job,
              const std::atomic<bool>* stop) {
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr first_error;
  std::mutex error_mutex;
  auto worker = [&] {
    while (!failed.load() && (stop == nullptr || !stop->load())) {
      const std::size_t index = next.fetch_add(1);
      if (index >= count) return;
      try {
        job(index);
      } catch (...) {
        const std::lock_guard lock(error_mutex);
        if (!first_error) first_error = std::current_exception();
        failed = true;
      }
    }
  };
  const std::size_t workers = worker_count(threads, count);
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < workers; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& thread : pool) thread.join();
  if (first_error) std::rethrow_exception(first_error);
}

namespace {

// The state the workers share (an anonymous shared mapping). Lock-free atomics only: they
// are atomic across processes too.
enum ErrorKind : int { kNone = 0, kInvalidArgument, kIoError, kModelError, kOther };

struct Shared {
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> finished{0};
  std::atomic<int> failed{kNone};  // the kind of the first failure
  std::atomic<bool> stop{false};
  char message[32768] = {};
};
static_assert(std::atomic<std::size_t>::is_always_lock_free && std::atomic<int>::is_always_lock_free &&
              std::atomic<bool>::is_always_lock_free);

Shared* shared_in_child = nullptr;
void on_sigint_in_child(int) { shared_in_child->stop.store(true); }

void record_failure(Shared& shared, ErrorKind kind, const char* what) {
  int expected = kNone;
  if (!shared.failed.compare_exchange_strong(expected, -1)) return;  // -1: being written
  std::strncpy(shared.message, what, sizeof shared.message - 1);
  shared.failed.store(kind);
}

[[noreturn]] void run_worker(Shared& shared, pid_t parent, std::size_t count, const std::function<void(std::size_t)>& job,
                             const ForkHooks& hooks) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(1);  // the parent died before prctl took effect
  if (hooks.in_child) hooks.in_child();
  shared_in_child = &shared;
  struct sigaction action {};
  action.sa_handler = &on_sigint_in_child;
  action.sa_flags = SA_RESTART;
  sigemptyset(&action.sa_mask);
  ::sigaction(SIGINT, &action, nullptr);
  int status = 0;
  while (shared.failed.load() == kNone && !shared.stop.load()) {
    const std::size_t index = shared.next.fetch_add(1);
    if (index >= count) break;
    try {
      job(index);
      shared.finished.fetch_add(1);
    } catch (const InvalidArgument& e) {
      record_failure(shared, kInvalidArgument, e.what());
    } catch (const IoError& e) {
      record_failure(shared, kIoError, e.what());
    } catch (const ModelError& e) {
      record_failure(shared, kModelError, e.what());
    } catch (const std::exception& e) {
      record_failure(shared, kOther, e.what());
    } catch (...) {
      record_failure(shared, kOther, "unknown exception in a worker process");
    }
    if (shared.failed.load() != kNone) status = 1;
  }
  if (hooks.before_child_exit) hooks.before_child_exit();
  ::_exit(status);  // no destructors, no atexit handlers: they belong to the parent
}

[[noreturn]] void rethrow(const Shared& shared) {
  const std::string message = shared.message;
  switch (shared.failed.load()) {
    case kInvalidArgument: throw InvalidArgument(message);
    case kIoError: throw IoError(message);
    case kModelError: throw ModelError(message);
    default: throw std::runtime_error(message);
  }
}

}  // namespace

std::size_t run_jobs_in_processes(std::size_t count, std::size_t workers, const std::function<void(std::size_t)>& job,
                                  const std::atomic<bool>* stop, const ForkHooks& hooks,
                                  const std::function<void(std::size_t)>& on_progress) {
  void* memory = ::mmap(nullptr, sizeof(Shared), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (memory == MAP_FAILED) throw std::runtime_error(std::string("cannot map the workers' shared memory: ") + std::strerror(errno));
  Shared& shared = *new (memory) Shared;
  const pid_t parent = ::getpid();
  std::vector<pid_t> pids;
  int fork_error = 0;
  for (std::size_t w = 0; w < workers; ++w) {
    if (hooks.before_fork) hooks.before_fork();
    const pid_t pid = ::fork();
    if (pid == 0) run_worker(shared, parent, count, job, hooks);
    if (pid < 0) fork_error = errno;
    if (hooks.in_parent) hooks.in_parent();
    if (pid < 0) break;
    pids.push_back(pid);
  }
  if (fork_error != 0) {
    const std::string what = std::string("cannot start a worker process: ") + std::strerror(fork_error);
    record_failure(shared, kOther, what.c_str());  // the workers started stop after their jobs in flight
  }
  std::size_t reported = 0;
  while (!pids.empty()) {
    for (auto it = pids.begin(); it != pids.end();) {
      int status = 0;
      const pid_t done = ::waitpid(*it, &status, WNOHANG);
      if (done == 0 || (done < 0 && errno == EINTR)) {
        ++it;
        continue;
      }
      if (done > 0 && WIFSIGNALED(status) && shared.failed.load() == kNone) {
        const std::string what = "a worker process was killed by signal " + std::to_string(WTERMSIG(status)) +
                                 " (" + strsignal(WTERMSIG(status)) + "); the jobs it finished are written";
        record_failure(shared, kOther, what.c_str());
      }
      it = pids.erase(it);
    }
    if (stop != nullptr && stop->load()) shared.stop = true;
    if (const std::size_t finished = shared.finished.load(); finished != reported && on_progress) {
      on_progress(reported = finished);
    }
    if (!pids.empty()) {
      const timespec pause{0, 20'000'000};  // 20 ms
      ::nanosleep(&pause, nullptr);
    }
  }
  const std::size_t finished = shared.finished.load();
  const bool failed = shared.failed.load() != kNone;
  if (failed) {
    try {
      rethrow(shared);
    } catch (...) {
      ::munmap(memory, sizeof(Shared));
      throw;
    }
  }
  ::munmap(memory, sizeof(Shared));
  return finished;
}

}  // namespace aags::experiment
