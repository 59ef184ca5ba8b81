// ParallelFor (common/include/slipnav/common/parallel.h): every index done once by one thread, for
// any thread count, back to back, nested, from several callers at once, after an exception and in
// a forked child — the waiting threads it reuses must never lose, repeat or hang a call — and each
// item, on whichever thread, known to be inside one (InsideParallelItem).

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

#include "slipnav/common/parallel.h"

namespace slipnav {
namespace {

// Runs ParallelFor(n, threads) and checks that each index came once, from a worker below threads.
void ExpectEachIndexOnce(std::int64_t n, int threads) {
  std::vector<std::atomic<int>> hits(static_cast<std::size_t>(n));
  std::atomic<bool> bad_worker{false};
  ParallelFor(n, threads, [&](std::int64_t i, int worker) {
    hits[static_cast<std::size_t>(i)].fetch_add(1);
    if (worker < 0 || worker >= threads) bad_worker = true;
  });
  for (std::int64_t i = 0; i < n; ++i) ASSERT_EQ(hits[static_cast<std::size_t>(i)].load(), 1) << "index " << i;
  EXPECT_FALSE(bad_worker);
}

TEST(ParallelFor, DoesEveryIndexOnceOnAnyThreadCount) {
  for (const int threads : {1, 2, 3, 5, 8})
    for (const std::int64_t n : {0, 1, 2, 7, 1000}) ExpectEachIndexOnce(n, threads);
  // Fewer threads after more: the pool's spare threads sit the call out.
  ExpectEachIndexOnce(100, 8);
  ExpectEachIndexOnce(100, 2);
}

TEST(ParallelFor, BackToBackCallsAllComplete) {
  std::int64_t total = 0;
  for (int k = 0; k < 3000; ++k) {
    std::atomic<std::int64_t> sum{0};
    ParallelFor(64, 2 + k % 3, [&](std::int64_t i, int) { sum += i; });
    total += sum.load();
  }
  EXPECT_EQ(total, 3000 * (63 * 64 / 2));
}

TEST(ParallelFor, ACallInsideACallRuns) {
  std::atomic<std::int64_t> sum{0};
  ParallelFor(8, 3, [&](std::int64_t i, int) {
    ParallelFor(10, 2, [&](std::int64_t j, int) { sum += i * 10 + j; });
  });
  EXPECT_EQ(sum.load(), 79 * 80 / 2);
}

TEST(ParallelFor, EveryItemAndOnlyTheItemsAreInsideParallelItems) {
  EXPECT_FALSE(InsideParallelItem());
  for (const int threads : {1, 2, 4}) {
    std::atomic<int> inside{0}, nested_inside{0};
    ParallelFor(40, threads, [&](std::int64_t, int) {
      inside += InsideParallelItem();
      ParallelFor(3, 2, [&](std::int64_t, int) { nested_inside += InsideParallelItem(); });
    });
    EXPECT_EQ(inside.load(), 40) << threads << " threads";
    EXPECT_EQ(nested_inside.load(), 120) << threads << " threads";
    EXPECT_FALSE(InsideParallelItem()) << "after " << threads << " threads";
  }
  // After an item threw, too.
  EXPECT_THROW(ParallelFor(4, 2, [](std::int64_t, int) { throw std::runtime_error("item"); }), std::runtime_error);
  EXPECT_FALSE(InsideParallelItem());
}

TEST(ParallelFor, SeveralCallersAtOnceEachGetTheirOwnIndices) {
  std::vector<std::thread> callers;
  std::vector<std::int64_t> sums(4, 0);
  for (int c = 0; c < 4; ++c)
    callers.emplace_back([&, c] {
      for (int k = 0; k < 300; ++k) {
        std::atomic<std::int64_t> sum{0};
        ParallelFor(50, 3, [&](std::int64_t i, int) { sum += i; });
        sums[c] += sum.load();
      }
    });
  for (std::thread& t : callers) t.join();
  for (const std::int64_t s : sums) EXPECT_EQ(s, 300 * (49 * 50 / 2));
}

TEST(ParallelFor, RethrowsTheFirstExceptionAndStaysUsable) {
  EXPECT_THROW(ParallelFor(100, 2, [](std::int64_t i, int) {
                 if (i == 5) throw std::runtime_error("index 5");
               }),
               std::runtime_error);
  ExpectEachIndexOnce(1000, 2);
}

TEST(ParallelFor, AForkedChildDoesEveryIndexOnItsCallingThread) {
  ExpectEachIndexOnce(100, 2);  // the parent's waiting threads exist
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::alarm(20);  // a hang ends the child, and the parent sees it
    std::atomic<std::int64_t> sum{0};
    std::atomic<bool> other_thread{false};
    ParallelFor(100, 2, [&](std::int64_t i, int worker) {
      sum += i;
      if (worker != 0) other_thread = true;
    });
    ::_exit(sum.load() == 99 * 100 / 2 && !other_thread ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status)) << "the child was killed (signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0) << ")";
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

}  // namespace
}  // namespace slipnav
