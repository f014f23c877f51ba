#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace graspmap {

/// Runs body(task, thread) for task in [0, tasks) on `threads` threads, handing out tasks in
/// order from a shared counter. Results must depend only on the task, never on the thread, so
/// callers stay deterministic. The first exception is rethrown after all threads have stopped.
template <class Body>
void parallel_for(std::size_t tasks, int threads, Body&& body) {
  const std::size_t workers = std::clamp<std::size_t>(
      static_cast<std::size_t>(std::max(threads, 1)), 1, std::max<std::size_t>(tasks, 1));
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto run = [&](std::size_t thread) {
    try {
      for (std::size_t task; !failed.load(std::memory_order_relaxed) && (task = next++) < tasks;)
        body(task, thread);
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      failed = true;
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < workers; ++t) pool.emplace_back(run, t);
  run(0);
  for (auto& thread : pool) thread.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace graspmap
