// Internal: argument checks shared by the geometry stages (not a public header).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace pcofm::internal {

// \throw pcofm::Error("V"/"F", problem) unless V is #V x 3 finite, F is #F x 3
// with #F >= 1 and every index in [0, #V).
void CheckTriangleMesh(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F);

// \throw pcofm::Error(name, problem) unless every index is in [0, num_vertices)
// and, if require_nonempty, there is at least one.
void CheckVertexIndices(const std::vector<int>& indices, int num_vertices, const std::string& name,
                        bool require_nonempty = true);

// \throw pcofm::Error(subject, problem) if a rows x cols array of `bytes` per
// entry would exceed 8 GiB: requests that large are mistakes, not work.
void CheckAllocation(long long rows, long long cols, int bytes, const std::string& subject);

}  // namespace pcofm::internal
