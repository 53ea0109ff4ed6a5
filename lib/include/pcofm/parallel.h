// pcofm/parallel.h - the library's one way to run work on several threads.
//
// Thread count: a call that asks for `threads` <= 0 gets DefaultThreads(): the count set
// by a ScopedThreads on this thread (DetectSymmetry and PrepareShape set
// DetectOptions::num_threads), else the environment variable PCOFM_THREADS (>= 1), else
// the hardware threads; at most 64. Results never depend on the count: the work is
// split into items (or fixed ranges) whose results do not depend on which thread runs
// them. Thread pools are not kept: threads are started per call (the work items are
// coarse: mesh batches, geodesic sources, queries by the thousand). The first
// exception a task throws is rethrown on the calling thread once every
// thread has stopped (the remaining items are skipped); nothing ends the process.
#pragma once

#include <functional>

namespace pcofm {

int DefaultThreads();

// Sets DefaultThreads() on this thread for its lifetime (n <= 0: no change).
class ScopedThreads {
 public:
  explicit ScopedThreads(int n);
  ~ScopedThreads();
  ScopedThreads(const ScopedThreads&) = delete;
  ScopedThreads& operator=(const ScopedThreads&) = delete;

 private:
  int saved_;
};

// body(i) for i in [0, count), items taken one at a time by up to `threads` threads
// (the caller's thread is one of them).
void ParallelFor(int count, const std::function<void(int)>& body, int threads = 0);

// body(begin, end) over [0, count) split into `threads` contiguous ranges of equal size
// (the last shorter), one per thread; for loops whose items are too cheap to take one by one.
void ParallelRanges(long long count, int threads,
                    const std::function<void(long long begin, long long end)>& body);

}  // namespace pcofm
