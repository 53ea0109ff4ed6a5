#include "mesh_checks.h"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <thread>

#include "pcofm/error.h"

namespace pcofm::internal {

void CheckTriangleMesh(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  if (V.cols() != 3) throw Error("V", "vertex array must have 3 columns");
  if (F.cols() != 3) throw Error("F", "face array must have 3 columns");
  if (V.rows() < 3) throw Error("V", "mesh must have at least 3 vertices");
  if (F.rows() < 1) throw Error("F", "mesh must have at least one face");
  if (!V.allFinite()) throw Error("V", "vertex coordinates must be finite");
  if (F.minCoeff() < 0 || F.maxCoeff() >= V.rows()) throw Error("F", "face index out of range");
}

void CheckVertexIndices(const std::vector<int>& indices, int num_vertices, const std::string& name,
                        bool require_nonempty) {
  if (require_nonempty && indices.empty()) throw Error(name, "at least one vertex is needed");
  for (int i : indices)
    if (i < 0 || i >= num_vertices) throw Error(name, "vertex index out of range");
}

void CheckAllocation(long long rows, long long cols, int bytes, const std::string& subject) {
  const double gib = static_cast<double>(rows) * static_cast<double>(cols) * bytes / (1 << 30);
  if (gib > 8.0) {
    char buf[96];
    std::snprintf(buf, sizeof(buf), "request needs %.0f GiB (limit 8 GiB)", gib);
    throw Error(subject, buf);
  }
}

int NumThreads() {
  if (const char* env = std::getenv("PCOFM_THREADS")) {
    const int n = std::atoi(env);
    if (n >= 1) return std::min(n, 64);
  }
  const int hw = static_cast<int>(std::thread::hardware_concurrency());
  return std::clamp(hw, 1, 2);
}

void ParallelFor(int count, const std::function<void(int)>& body) {
  const int threads = std::min(NumThreads(), count);
  if (threads <= 1) {
    for (int i = 0; i < count; ++i) body(i);
    return;
  }
  std::atomic<int> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&]() {
    for (;;) {
      const int i = next.fetch_add(1);
      if (i >= count) return;
      try {
        body(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next.store(count);
        return;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace pcofm::internal
