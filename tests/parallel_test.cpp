// ParallelFor / ParallelRanges (parallel.h): every item runs once, an exception reaches
// the caller (the process goes on), and the thread count follows ScopedThreads.
#include "pcofm/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

namespace pcofm {
namespace {

TEST(ParallelFor, RunsEveryItemOnceWhateverTheThreads) {
  for (int threads : {1, 2, 3, 8}) {
    std::vector<std::atomic<int>> hits(1000);
    ParallelFor(
        1000, [&](int i) { hits[static_cast<size_t>(i)]++; }, threads);
    for (const auto& h : hits) ASSERT_EQ(h.load(), 1) << threads;
  }
  int calls = 0;
  ParallelFor(0, [&](int) { ++calls; });
  EXPECT_EQ(calls, 0);
}

TEST(ParallelFor, AnExceptionReachesTheCallerAndStopsTheRest) {
  // On one thread the items after the throw are skipped, deterministically. (On several,
  // how many others run before they see the stop depends on timing: under ASan the
  // other thread finished all 100,000 while the first unwound.)
  std::atomic<int> ran{0};
  EXPECT_THROW(ParallelFor(
                   100,
                   [&](int i) {
                     ++ran;
                     if (i == 10) throw std::runtime_error("item 10");
                   },
                   1),
               std::runtime_error);
  EXPECT_EQ(ran.load(), 11);
  // On several threads the exception still reaches the caller, and so from ParallelRanges.
  EXPECT_THROW(ParallelFor(
                   1000,
                   [](int i) {
                     if (i == 500) throw std::logic_error("500");
                   },
                   2),
               std::logic_error);
  EXPECT_THROW(ParallelRanges(100, 4,
                              [](long long b, long long) {
                                if (b > 0) throw std::runtime_error("range");
                              }),
               std::runtime_error);
}

TEST(ParallelRanges, SplitsIntoContiguousRangesThatCoverAll) {
  std::mutex m;
  std::set<std::pair<long long, long long>> ranges;
  ParallelRanges(10, 3, [&](long long b, long long e) {
    std::lock_guard<std::mutex> lock(m);
    ranges.insert({b, e});
  });
  const std::set<std::pair<long long, long long>> expected = {{0, 4}, {4, 8}, {8, 10}};
  EXPECT_EQ(ranges, expected);
}

TEST(ScopedThreads, SetsTheDefaultAndIsInheritedByTheWorkers) {
  {
    const ScopedThreads three(3);
    EXPECT_EQ(DefaultThreads(), 3);
    std::mutex m;
    std::set<int> seen_default;
    std::set<std::thread::id> ids;
    ParallelFor(64, [&](int) {
      std::lock_guard<std::mutex> lock(m);
      seen_default.insert(DefaultThreads());
      ids.insert(std::this_thread::get_id());
    });
    EXPECT_EQ(seen_default, std::set<int>{3});  // nested loops see the caller's setting
    EXPECT_LE(ids.size(), 3u);
    {
      const ScopedThreads one(1);
      EXPECT_EQ(DefaultThreads(), 1);
    }
    EXPECT_EQ(DefaultThreads(), 3);
  }
  EXPECT_GE(DefaultThreads(), 1);
}

}  // namespace
}  // namespace pcofm
