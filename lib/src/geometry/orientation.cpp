#include "pcofm/geometry/orientation.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <string>
#include <vector>

#include "pcofm/error.h"
#include "pcofm/parallel.h"

namespace pcofm {

std::vector<Eigen::MatrixXd> OrientationOperators(const Eigen::MatrixXd& V,
                                                  const Eigen::MatrixXi& F,
                                                  const std::vector<Eigen::VectorXd>& fs,
                                                  const Eigenbasis& basis, int k, bool normalize,
                                                  int threads) {
  const Eigen::Index n = V.rows(), nf = F.rows();
  for (size_t i = 0; i < fs.size(); ++i)
    if (fs[i].size() != n)
      throw Error("f", "function " + std::to_string(i) + " must have one value per vertex");
  if (k < 1 || k > basis.k()) throw Error("k", "must be between 1 and the basis size");
  if (basis.eigenvectors.rows() != n) throw Error("basis", "has another vertex count than V");
  // O_f = sum over faces of U(t, :)^T W_f(t, :), accumulated in blocks of faces: per
  // block of kBlock faces (one task), sub-chunks of kChunk faces whose k x kChunk
  // matrices stay in cache: U's rows and the face gradients of the basis (GT[d](:, t):
  // the d-th component of grad_t phi, from the hat gradients grad lambda_c =
  // n x e_c / (2A), e_c the edge opposite corner c, counter-clockwise), then for each f
  // W_f's rows (w_t = n_t x grad_t f: <n, grad f x grad g> = <w, grad g>). The blocks'
  // sums are added in block order: the result does not depend on the thread count.
  // Degenerate faces contribute nothing.
  constexpr Eigen::Index kBlock = 4096, kChunk = 256;
  const Eigen::MatrixXd phiT = basis.eigenvectors.leftCols(k).transpose();  // k x #V
  const int nfun = static_cast<int>(fs.size());
  const int nblocks = static_cast<int>((nf + kBlock - 1) / kBlock);
  std::vector<Eigen::MatrixXd> partial(static_cast<size_t>(nblocks) * fs.size(),
                                       Eigen::MatrixXd::Zero(k, k));
  ParallelFor(
      nblocks,
      [&](int b) {
        Eigen::MatrixXd UT(k, kChunk), GT[3] = {UT, UT, UT}, WT(k, kChunk);
        Eigen::Matrix3d hat[kChunk];  // column c: grad lambda_c
        Eigen::Vector3d normal[kChunk];
        const Eigen::Index block_end = std::min<Eigen::Index>(nf, (b + 1) * kBlock);
        for (Eigen::Index c0 = b * kBlock; c0 < block_end; c0 += kChunk) {
          const Eigen::Index len = std::min(kChunk, block_end - c0);
          for (Eigen::Index j = 0; j < len; ++j) {
            const Eigen::Index t = c0 + j;
            const int a[3] = {F(t, 0), F(t, 1), F(t, 2)};
            const Eigen::Vector3d p0 = V.row(a[0]), p1 = V.row(a[1]), p2 = V.row(a[2]);
            const Eigen::Vector3d N = (p1 - p0).cross(p2 - p0);
            const double twice_area = N.norm();
            if (!(twice_area > 0)) {
              hat[j].setZero();
              normal[j].setZero();
              UT.col(j).setZero();
              for (auto& G : GT) G.col(j).setZero();
              continue;
            }
            normal[j] = N / twice_area;
            const Eigen::Vector3d e[3] = {p2 - p1, p0 - p2, p1 - p0};
            for (int c = 0; c < 3; ++c) hat[j].col(c) = normal[j].cross(e[c]) / twice_area;
            const auto r0 = phiT.col(a[0]), r1 = phiT.col(a[1]), r2 = phiT.col(a[2]);
            UT.col(j) = (0.5 * twice_area / 3.0) * (r0 + r1 + r2);
            for (int d = 0; d < 3; ++d)
              GT[d].col(j) = hat[j](d, 0) * r0 + hat[j](d, 1) * r1 + hat[j](d, 2) * r2;
          }
          for (int i = 0; i < nfun; ++i) {
            const Eigen::VectorXd& f = fs[static_cast<size_t>(i)];
            for (Eigen::Index j = 0; j < len; ++j) {
              const Eigen::Index t = c0 + j;
              const Eigen::Vector3d w =
                  normal[j].cross(hat[j] * Eigen::Vector3d(f(F(t, 0)), f(F(t, 1)), f(F(t, 2))));
              WT.col(j) = w(0) * GT[0].col(j) + w(1) * GT[1].col(j) + w(2) * GT[2].col(j);
            }
            partial[static_cast<size_t>(b) * fs.size() + static_cast<size_t>(i)].noalias() +=
                UT.leftCols(len) * WT.leftCols(len).transpose();
          }
        }
      },
      threads);
  std::vector<Eigen::MatrixXd> out(fs.size(), Eigen::MatrixXd::Zero(k, k));
  for (int b = 0; b < nblocks; ++b)
    for (size_t i = 0; i < fs.size(); ++i)
      out[i] += partial[static_cast<size_t>(b) * fs.size() + i];
  for (Eigen::MatrixXd& O : out) {
    const double s = O.norm();
    if (normalize && s > 0) O /= s;
  }
  return out;
}

Eigen::MatrixXd OrientationOperator(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                    const Eigen::VectorXd& f, const Eigenbasis& basis, int k,
                                    bool normalize) {
  if (f.size() != V.rows()) throw Error("f", "must have one value per vertex");
  return OrientationOperators(V, F, {f}, basis, k, normalize, 1).front();
}

}  // namespace pcofm
