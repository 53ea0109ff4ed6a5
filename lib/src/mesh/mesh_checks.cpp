#include "mesh/mesh_checks.h"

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

}  // namespace pcofm::internal
