#include "pcofm/parallel.h"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace pcofm {
namespace {

thread_local int scoped_threads = 0;

// Runs task(t) for t in [0, threads) with t = 0 on the caller's thread; rethrows the first
// exception. `stop` is set when a task throws, so the others can skip their work.
void RunOnThreads(int threads, const std::function<void(int, std::atomic<bool>&)>& task) {
  std::atomic<bool> stop{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto guarded = [&](int t) {
    try {
      task(t, stop);
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      stop.store(true);
    }
  };
  const int inherited = DefaultThreads();
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t)
    pool.emplace_back([&, t] {
      ScopedThreads same(inherited);  // nested loops see the caller's setting
      guarded(t);
    });
  guarded(0);
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace

int DefaultThreads() {
  if (scoped_threads > 0) return std::min(scoped_threads, 64);
  if (const char* env = std::getenv("PCOFM_THREADS")) {
    const int n = std::atoi(env);
    if (n >= 1) return std::min(n, 64);
  }
  const int hw = static_cast<int>(std::thread::hardware_concurrency());
  return std::clamp(hw, 1, 64);
}

ScopedThreads::ScopedThreads(int n) : saved_(scoped_threads) {
  if (n > 0) scoped_threads = n;
}
ScopedThreads::~ScopedThreads() { scoped_threads = saved_; }

void ParallelFor(int count, const std::function<void(int)>& body, int threads) {
  threads = std::min(threads > 0 ? threads : DefaultThreads(), count);
  if (threads <= 1) {
    for (int i = 0; i < count; ++i) body(i);
    return;
  }
  std::atomic<int> next{0};
  RunOnThreads(threads, [&](int, std::atomic<bool>& stop) {
    for (int i = next.fetch_add(1); i < count && !stop.load(); i = next.fetch_add(1)) body(i);
  });
}

void ParallelRanges(long long count, int threads,
                    const std::function<void(long long, long long)>& body) {
  threads = static_cast<int>(std::min<long long>(threads > 0 ? threads : DefaultThreads(), count));
  if (threads <= 1) {
    body(0, count);
    return;
  }
  const long long chunk = (count + threads - 1) / threads;
  RunOnThreads(threads, [&](int t, std::atomic<bool>&) {
    const long long begin = t * chunk, end = std::min(count, begin + chunk);
    if (begin < end) body(begin, end);
  });
}

}  // namespace pcofm
