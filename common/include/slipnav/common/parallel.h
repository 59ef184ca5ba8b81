#pragma once
/// @file
/// Work spread over threads whose results do not depend on how many there are: every index is done
/// by exactly one thread, and callers write each index's result to a place of its own (and sum
/// per-thread counts of integers), so that one thread and twenty give the same bits.

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

namespace slipnav {

/// `requested` threads, or one per core for 0; at least 1.
inline int ThreadCount(int requested) {
  if (requested > 0) return requested;
  const unsigned cores = std::thread::hardware_concurrency();
  return cores > 0 ? static_cast<int>(cores) : 1;
}

/// Calls fn(i, worker) for every i in [0, n), on up to `threads` threads (the calling thread is
/// worker 0; worker < threads names the thread, for per-thread accumulators). Indices are taken in
/// increasing order from a shared counter, so that uneven items balance. After an exception in fn
/// no new index is started; the first one is rethrown once every thread has stopped.
template <class Fn>
void ParallelFor(std::int64_t n, int threads, Fn&& fn) {
  threads = static_cast<int>(std::clamp<std::int64_t>(threads, 1, std::max<std::int64_t>(n, 1)));
  if (threads == 1) {
    for (std::int64_t i = 0; i < n; ++i) fn(i, 0);
    return;
  }
  std::atomic<std::int64_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&](int worker) {
    for (;;) {
      if (failed.load(std::memory_order_relaxed)) return;
      const std::int64_t i = next.fetch_add(1, std::memory_order_relaxed);
      if (i >= n) return;
      try {
        fn(i, worker);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        failed = true;
      }
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(threads - 1));
  try {
    for (int w = 1; w < threads; ++w) pool.emplace_back(work, w);
  } catch (const std::system_error&) {
    // no more threads to be had: those started and this one share the work
  }
  work(0);
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace slipnav
