#pragma once
// OpenMP loops whose body may throw. An exception that leaves an OpenMP region calls
// std::terminate, so the body's exceptions are caught inside the loop, the remaining
// iterations are skipped, and the first one caught is rethrown after the loop, on the
// calling thread, where the program's error handling (exit codes) sees it.
#include <atomic>
#include <exception>
#include <mutex>

namespace swingup {

/// body(i) for i in [0, n) on `threads` OpenMP threads (dynamic schedule, chunks of 1).
template <class Body>
void parallel_for(long n, int threads, Body&& body) {
  std::exception_ptr first;
  std::mutex mu;
  std::atomic<bool> failed{false};
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (long i = 0; i < n; ++i) {
    if (failed.load(std::memory_order_relaxed)) continue;
    try {
      body(i);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mu);
      if (!first) first = std::current_exception();
      failed.store(true, std::memory_order_relaxed);
    }
  }
  if (first) std::rethrow_exception(first);
}

}  // namespace swingup
