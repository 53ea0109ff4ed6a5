// compare_solvers: every solver of pcofm/fmap/solvers.h on one FunctionalMapProblem.
//
// Builds the problem the pipeline solves for C1 (Eq. 6: HKS/WKS descriptors,
// the regions of the detected symmetric pairs, the Laplacian commutativity) on
// a bent mirror-built humanoid, truncated to the leading k x k block (default
// k = 24: ceres-trust-region forms dense Jacobians that grow like k^4), and
// solves it with each solver from the same start. Prints one row per solver:
// objective, ||C^T C - I||, det C, iterations, seconds, and the accuracy of
// the pointwise map of C (fraction of vertices within 5% of the diameter of
// their true mirror vertex).
//
//   example_compare_solvers [--k K]
//
// Exit status 1 if the table is inconsistent: a constrained solver's C not
// orthogonal (zoomout's only nearly), the unconstrained ls objective above a constrained one (ls is
// the global minimum without the constraint), or the constrained optimisers
// (ceres-lbfgs, ceres-trust-region, wen-yin) disagreeing on the minimum.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "pcofm/fmap/functional_map.h"
#include "pcofm/fmap/pointwise_map.h"
#include "pcofm/fmap/solvers.h"
#include "pcofm/symmetry/constraints.h"
#include "pcofm/symmetry/pipeline.h"
#include "pcofm/tools/bend.h"
#include "pcofm/tools/shapes.h"

int main(int argc, char** argv) {
  int k = 24;
  for (int i = 1; i + 1 < argc; ++i)
    if (std::string(argv[i]) == "--k") k = std::atoi(argv[i + 1]);

  pcofm::ShapeOptions shape_options;
  shape_options.target_vertices = 2000;
  const pcofm::GeneratedShape shape = pcofm::MakeMirrorHumanoid(shape_options);
  pcofm::Bend elbow{"left_arm", 0.6};
  elbow.joint = 1;
  const pcofm::Mesh mesh = pcofm::BendNearIsometric(shape, {elbow, {"right_leg", 0.3}}).mesh;

  pcofm::DetectOptions options;
  options.basis.k = 60;
  options.agd.num_sources = 80;
  options.zoomout_start_k = 20;
  const pcofm::PreparedShape prepared = pcofm::PrepareShape(mesh, options);
  if (prepared.V.rows() != mesh.V.rows()) return 1;  // a clean shape keeps its numbering
  const pcofm::SymmetryResult detected = pcofm::DetectSymmetry(prepared, options);
  const pcofm::Eigenbasis& basis = prepared.basis;
  if (k < 2 || k > basis.k()) {
    std::fprintf(stderr, "--k must be in [2, %d]\n", basis.k());
    return 2;
  }

  pcofm::ConstraintColumns descriptors = pcofm::DescriptorConstraints(basis, prepared.hks);
  descriptors.Append(pcofm::DescriptorConstraints(basis, prepared.wks));
  const pcofm::ConstraintColumns regions =
      pcofm::RegionalConstraints(basis, detected.regions, options.num_strips);
  pcofm::FunctionalMapProblem full(basis.k());
  full.AddDescriptorTerm("descriptors", descriptors.A, descriptors.B);
  if (regions.size() > 0) full.AddRegionTerm("regions", regions.A, regions.B);
  full.AddLaplacianCommutativity("laplacian", basis.eigenvalues / basis.eigenvalues.maxCoeff(),
                                 options.lambda);
  const pcofm::FunctionalMapProblem problem = full.Truncated(k);

  // Accuracy of a map against the known symmetry, on every 7th vertex.
  std::vector<int> sample, truth;
  for (int v = 0; v < static_cast<int>(mesh.V.rows()); v += 7) {
    sample.push_back(v);
    truth.push_back(shape.symmetry[v]);
  }
  const Eigen::MatrixXd dist = prepared.heat->DistanceMatrix(truth);
  auto accuracy = [&](const Eigen::MatrixXd& C) {
    const std::vector<int> T = pcofm::FunctionalToPointwise(C, basis.eigenvectors);
    int good = 0;
    for (size_t i = 0; i < sample.size(); ++i)
      if (dist(T[sample[i]], static_cast<Eigen::Index>(i)) < 0.05 * prepared.max_geodesic_distance)
        ++good;
    return static_cast<double>(good) / static_cast<double>(sample.size());
  };

  std::printf("humanoid: %d vertices, %zu region pairs; Eq. 6 at k = %d, %d terms\n\n",
              static_cast<int>(mesh.V.rows()), detected.regions.size(), k, problem.num_terms());
  std::printf("%-20s %12s %10s %5s %6s %8s %9s  %s\n", "solver", "objective", "orth.err", "det",
              "iter", "seconds", "accuracy", "termination");
  double ls_objective = 0;
  std::vector<double> constrained;
  bool ok = true;
  for (pcofm::SolverType type : pcofm::AllSolverTypes()) {
    pcofm::SolverOptions so;
    so.solver = type;
    so.basis = &basis;           // ir and zoomout alternate with pointwise maps
    so.zoomout.start_k = k / 2;  // zoomout: solve the leading k/2 block, then grow
    const pcofm::SolverResult r = pcofm::OptimizeMap(problem, so);
    std::printf("%-20s %12.6g %10.2e %+5.0f %6d %8.3f %8.1f%%  %s\n", r.solver.c_str(), r.objective,
                r.orthogonality_error, r.determinant, r.iterations, r.seconds, 100 * accuracy(r.C),
                r.termination.c_str());
    if (type == pcofm::SolverType::kLeastSquares) {
      ls_objective = r.objective;
      continue;
    }
    // ZoomOut's C is a pointwise map pushed to functions: only nearly orthogonal.
    const double orthogonality_tolerance = type == pcofm::SolverType::kZoomOut ? 0.1 : 1e-6;
    if (!(r.orthogonality_error < orthogonality_tolerance)) {
      std::printf("FAILED: %s: C is not orthogonal\n", r.solver.c_str());
      ok = false;
    }
    if (type == pcofm::SolverType::kCeresLbfgs || type == pcofm::SolverType::kCeresTrustRegion ||
        type == pcofm::SolverType::kWenYin)
      constrained.push_back(r.objective);
  }
  const double lo = *std::min_element(constrained.begin(), constrained.end());
  const double hi = *std::max_element(constrained.begin(), constrained.end());
  if (!(ls_objective <= lo * (1 + 1e-9))) {
    std::printf("FAILED: ls objective %.6g above a constrained minimum %.6g\n", ls_objective, lo);
    ok = false;
  }
  if (!(hi - lo <= 1e-3 * hi)) {
    std::printf("FAILED: constrained optimisers disagree: %.6g .. %.6g\n", lo, hi);
    ok = false;
  }
  std::printf("\nconstrained minimum %.6g (spread %.2e relative), unconstrained ls %.6g\n", lo,
              (hi - lo) / hi, ls_objective);
  return ok ? 0 : 1;
}
