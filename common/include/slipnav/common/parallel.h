#pragma once
/// @file
/// Work spread over threads whose results do not depend on how many there are: every index is done
/// by exactly one thread, and callers write each index's result to a place of its own (and sum
/// per-thread counts of integers), so that one thread and twenty give the same bits.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <pthread.h>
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

namespace detail {

/// How deep the calling thread is inside ParallelFor's items (0: outside; InsideParallelItem()).
inline int& ParallelDepth() {
  thread_local int depth = 0;
  return depth;
}

/// Marks the calling thread inside ParallelFor's items while it lives.
struct InsideParallelFor {
  InsideParallelFor() { ++ParallelDepth(); }
  ~InsideParallelFor() { --ParallelDepth(); }
  InsideParallelFor(const InsideParallelFor&) = delete;
  InsideParallelFor& operator=(const InsideParallelFor&) = delete;
};

/// Whether this process is a child of fork() made once the waiting threads below had started: its
/// calls then run on the calling thread alone. The threads are gone in the child, and what one of
/// them held at the fork — the pool's mutex, a condition variable's internals, or a lock of the
/// allocator that a new thread would need (AddressSanitizer's is one) — may stay held for good.
inline std::atomic<bool>& ForkedChild() {
  static std::atomic<bool> forked{false};  // constant-initialised: safe to read in the child
  return forked;
}

/// Threads kept waiting for the next ParallelFor, so that a call costs a wake-up rather than a
/// thread's start and end (about 45 µs on a 2-core VM, against a pipeline stage of a millisecond).
/// One call at a time uses them; a call made while they are busy (from another thread, or from
/// inside a call) starts threads of its own instead. The caller works through the indices too and
/// closes the call when none is left: a helper that has not joined by then stays out, so that a
/// call never waits for a thread that is slow to wake. A child process of fork() runs its calls on
/// the calling thread alone (ForkedChild()). Never destroyed: its threads wait until the process
/// ends.
class WorkerPool {
 public:
  /// The process's pool.
  static WorkerPool& Instance() {
    static WorkerPool* const pool = Create();
    return *pool;
  }

  /// Offers work(context, w) to the pool's threads w = 1 .. helpers; false (nothing offered) where
  /// the pool is busy or cannot have that many threads. The caller then does its own share and
  /// calls Close().
  bool Open(int helpers, void (*work)(void*, int), void* context) {
    bool expected = false;
    if (!busy_.compare_exchange_strong(expected, true, std::memory_order_acquire)) return false;
    std::unique_lock<std::mutex> lock(mutex_);
    try {
      while (static_cast<int>(threads_.size()) < helpers) {
        const int w = static_cast<int>(threads_.size()) + 1;
        threads_.emplace_back([this, w] { Serve(w); });
      }
    } catch (const std::system_error&) {
      lock.unlock();
      busy_.store(false, std::memory_order_release);
      return false;
    }
    helpers_ = helpers;
    work_ = work;
    context_ = context;
    open_ = true;
    joined_ = 0;
    done_.store(0, std::memory_order_relaxed);
    generation_.fetch_add(1, std::memory_order_release);  // under the lock: no sleeper misses it
    lock.unlock();
    wake_.notify_all();
    return true;
  }

  /// Lets no more helpers join the call Open() offered, waits for those that did, and frees the
  /// pool.
  void Close() {
    int joined = 0;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      open_ = false;
      joined = joined_;
    }
    const auto all_done = [&] { return done_.load(std::memory_order_acquire) == joined; };
    if (!SpinUntil(all_done)) {
      std::unique_lock<std::mutex> lock(mutex_);
      finished_.wait(lock, all_done);
    }
    busy_.store(false, std::memory_order_release);
  }

 private:
  WorkerPool() = default;

  // The pool, and from then on a child of fork() knows it is one (ForkedChild()).
  static WorkerPool* Create() {
    WorkerPool* pool = new WorkerPool();
    pthread_atfork(nullptr, nullptr, [] { ForkedChild().store(true, std::memory_order_relaxed); });
    return pool;
  }

  // Polls `ready` for a few tens of microseconds — about what a sleeping thread takes to wake — so
  // that back-to-back calls (a pipeline's stages) hand work over without sleeping; true if it came.
  template <class Ready>
  static bool SpinUntil(Ready ready) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(50);
    for (int i = 0;; ++i) {
      if (ready()) return true;
      if ((i & 63) == 63 && std::chrono::steady_clock::now() > until) return false;
    }
  }

  void Serve(int w) {
    std::uint64_t seen = 0;
    for (;;) {
      if (!SpinUntil([&] { return generation_.load(std::memory_order_acquire) != seen; })) {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [&] { return generation_.load(std::memory_order_acquire) != seen; });
      }
      void (*work)(void*, int) = nullptr;
      void* context = nullptr;
      {  // the call's generation, whether it is still open, and its work, together
        const std::lock_guard<std::mutex> lock(mutex_);
        seen = generation_.load(std::memory_order_relaxed);
        if (!open_ || w > helpers_) continue;  // closed already, or not wanted this time
        ++joined_;
        work = work_;
        context = context_;
      }
      work(context, w);
      {  // under the lock: a Close() between its test and its sleep still hears of it
        const std::lock_guard<std::mutex> lock(mutex_);
        done_.fetch_add(1, std::memory_order_release);
      }
      finished_.notify_one();
    }
  }

  std::atomic<bool> busy_{false};
  std::mutex mutex_;
  std::condition_variable wake_, finished_;
  std::vector<std::thread> threads_;
  std::atomic<std::uint64_t> generation_{0};
  std::atomic<int> done_{0};
  bool open_{false};
  int helpers_{0}, joined_{0};
  void (*work_)(void*, int){nullptr};
  void* context_{nullptr};
};

}  // namespace detail

/// Calls fn(i, worker) for every i in [0, n), on up to `threads` threads (the calling thread is
/// worker 0; worker < threads names the thread, for per-thread accumulators). Indices are taken in
/// increasing order from a shared counter, so that uneven items balance. After an exception in fn
/// no new index is started; the first one is rethrown once every thread has stopped. The other
/// threads are the process's waiting ones (detail::WorkerPool) where they are free.
template <class Fn>
void ParallelFor(std::int64_t n, int threads, Fn&& fn) {
  threads = static_cast<int>(std::clamp<std::int64_t>(threads, 1, std::max<std::int64_t>(n, 1)));
  if (threads == 1 || detail::ForkedChild().load(std::memory_order_relaxed)) {
    const detail::InsideParallelFor inside;
    for (std::int64_t i = 0; i < n; ++i) fn(i, 0);
    return;
  }
  std::atomic<std::int64_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&](int worker) {
    const detail::InsideParallelFor inside;  // on the calling thread and the helpers alike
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
  using Work = decltype(work);
  detail::WorkerPool& pool = detail::WorkerPool::Instance();
  if (pool.Open(threads - 1, [](void* w, int worker) { (*static_cast<Work*>(w))(worker); }, &work)) {
    work(0);
    pool.Close();
  } else {
    std::vector<std::thread> own;
    own.reserve(static_cast<std::size_t>(threads - 1));
    try {
      for (int w = 1; w < threads; ++w) own.emplace_back(work, w);
    } catch (const std::system_error&) {
      // no more threads to be had: those started and this one share the work
    }
    work(0);
    for (std::thread& t : own) t.join();
  }
  if (error) std::rethrow_exception(error);
}

/// Whether the calling thread is inside one of ParallelFor's items, on any of its threads (the
/// calling thread's own included). Which items the calling thread takes varies from call to call:
/// what code does differently there (an allocator that keeps blocks for the calling thread alone)
/// it asks this first, so that a result never depends on it.
inline bool InsideParallelItem() { return detail::ParallelDepth() != 0; }

}  // namespace slipnav
