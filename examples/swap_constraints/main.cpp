// swap_constraints: replace the pipeline's regional terms by landmarks of your
// own, reweight the terms, re-solve, and see what changed.
//
// The functional map problem of Eq. 6 is a FunctionalMapProblem of named,
// weighted terms (pcofm/fmap/functional_map.h). This program
//   1. prepares a bent mirror-built animal (its true symmetry is known) and runs
//      DetectSymmetry, whose reliable regions give the "regions" term;
//   2. builds the pipeline's C1 problem (descriptors + regions + laplacian) and
//      solves it;
//   3. removes the "regions" term and solves with descriptors and laplacian
//      only: the identity map fits those perfectly, so the reflection is lost
//      (this is why the paper needs regional constraints);
//   4. adds user landmark pairs (here: two paw tips and the nose, paired by
//      hand) as a "landmarks" term of small geodesic disks, and re-solves;
//   5. reweights (landmarks x4, laplacian x0.1) and re-solves from the last C.
// After each solve it prints the per-term breakdown and the fraction of
// vertices mapped within 5% of the diameter of the true mirror vertex.
// Exit status 1 if the landmark solve does not recover the symmetry or the
// descriptor-only solve does (the test of this example).
#include <cstdio>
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

namespace {

// Fraction of sampled vertices whose image is within 5% of the diameter of
// the truth, measured with the prepared shape's heat-method solver.
double Accuracy(const pcofm::PreparedShape& shape, const std::vector<int>& T,
                const std::vector<int>& truth) {
  std::vector<int> sample, target;
  for (int v = 0; v < static_cast<int>(T.size()); v += 7) {
    sample.push_back(v);
    target.push_back(truth[v]);
  }
  const Eigen::MatrixXd d = shape.heat->DistanceMatrix(target);
  int good = 0;
  for (size_t i = 0; i < sample.size(); ++i)
    if (d(T[sample[i]], static_cast<Eigen::Index>(i)) < 0.05 * shape.max_geodesic_distance) ++good;
  return static_cast<double>(good) / static_cast<double>(sample.size());
}

double Solve(const char* title, const pcofm::FunctionalMapProblem& problem,
             const pcofm::PreparedShape& shape, const std::vector<int>& truth, Eigen::MatrixXd* C,
             bool warm_start) {
  pcofm::SolverOptions options;  // ceres-lbfgs
  const pcofm::SolverResult r = warm_start && C->size() > 0
                                    ? pcofm::OptimizeMap(problem, options, *C)
                                    : pcofm::OptimizeMap(problem, options);
  *C = r.C;
  const std::vector<int> T = pcofm::FunctionalToPointwise(r.C, shape.basis.eigenvectors);
  const double accuracy = Accuracy(shape, T, truth);
  std::printf("\n%s\n  %-14s %8s %12s %12s\n", title, "term", "weight", "value", "weighted");
  for (const auto& t : r.breakdown)
    std::printf("  %-14s %8.3g %12.5g %12.5g\n", t.name.c_str(), t.weight, t.value, t.weighted);
  std::printf("  objective %.5g, det %+.0f, %d iterations, %.2f s; accuracy %.1f%%\n", r.objective,
              r.determinant, r.iterations, r.seconds, 100 * accuracy);
  return accuracy;
}

double TermValue(const pcofm::FunctionalMapProblem& problem, const Eigen::MatrixXd& C,
                 const std::string& name) {
  for (const auto& t : problem.Breakdown(C))
    if (t.name == name) return t.value;
  return -1;
}

}  // namespace

int main() {
  // A bent animal: the extrinsic mirror is broken, the intrinsic one is known.
  pcofm::AnimalOptions shape_options;
  shape_options.target_vertices = 2000;
  const pcofm::GeneratedShape shape = pcofm::MakeMirrorAnimal(shape_options);
  const pcofm::Mesh mesh =
      pcofm::BendNearIsometric(shape, {{"front_left_leg", 0.5}, {"tail", 0.6}, {"neck", 0.3}}).mesh;

  pcofm::DetectOptions options;
  options.basis.k = 60;
  options.agd.num_sources = 80;
  options.zoomout_start_k = 20;
  const pcofm::PreparedShape prepared = pcofm::PrepareShape(mesh, options);
  if (prepared.V.rows() != mesh.V.rows()) return 1;  // a clean shape keeps its numbering
  const pcofm::SymmetryResult detected = pcofm::DetectSymmetry(prepared, options);
  const pcofm::Eigenbasis& basis = prepared.basis;
  std::printf("animal: %d vertices, k = %d; the pipeline found %zu reliable region pairs\n",
              static_cast<int>(mesh.V.rows()), basis.k(), detected.regions.size());

  // The pipeline's C1 problem (pipeline.cpp MakeProblem): descriptors, regions
  // and the commutativity term with eigenvalues scaled by the largest one.
  pcofm::ConstraintColumns descriptors = pcofm::DescriptorConstraints(basis, prepared.hks);
  descriptors.Append(pcofm::DescriptorConstraints(basis, prepared.wks));
  const pcofm::ConstraintColumns regions =
      pcofm::RegionalConstraints(basis, detected.regions, options.num_strips);
  pcofm::FunctionalMapProblem problem(basis.k());
  problem.AddDescriptorTerm("descriptors", descriptors.A, descriptors.B, options.descriptor_weight);
  problem.AddRegionTerm("regions", regions.A, regions.B, options.region_weight);
  problem.AddLaplacianCommutativity("laplacian", basis.eigenvalues / basis.eigenvalues.maxCoeff(),
                                    options.lambda);

  Eigen::MatrixXd C;
  const double with_regions =
      Solve("1. the pipeline's terms", problem, prepared, shape.symmetry, &C, false);

  problem.RemoveTerm("regions");
  const double without = Solve("2. regions removed: descriptors + laplacian only", problem,
                               prepared, shape.symmetry, &C, false);

  // User landmarks: the tips of two left legs and the nose, each with its
  // partner (the nose is its own partner: a stationary point). A user would
  // click these; here they come from the generated shape's limbs.
  std::vector<std::pair<int, int>> landmarks;
  for (const char* limb : {"front_left_leg", "hind_left_leg"}) {
    const int l = shape.FindLimb(limb);
    int tip = -1;
    double best = -1;
    for (int v = 0; v < static_cast<int>(mesh.V.rows()); ++v) {
      if (shape.limb_of_vertex[v] != l) continue;
      const double along =
          (shape.mesh.V.row(v).transpose() - shape.limbs[l].root).dot(shape.limbs[l].direction);
      if (along > best) best = along, tip = v;
    }
    landmarks.emplace_back(tip, shape.symmetry[tip]);
  }
  int nose = 0;
  for (int v = 0; v < static_cast<int>(mesh.V.rows()); ++v)
    if (shape.mesh.V(v, 2) > shape.mesh.V(nose, 2)) nose = v;
  landmarks.emplace_back(nose, nose);
  std::vector<pcofm::RegionPair> disks;
  const double radius = 0.08 * prepared.max_geodesic_distance;
  for (const auto& [a, b] : landmarks) {
    const Eigen::VectorXd da = prepared.heat->Distance({a}), db = prepared.heat->Distance({b});
    disks.push_back(pcofm::FixedRegionPair(a, b, da, db, radius));
    std::printf("landmark pair (%d, %d)\n", a, b);
  }
  const pcofm::ConstraintColumns user = pcofm::RegionalConstraints(basis, disks, 2);
  problem.AddRegionTerm("landmarks", user.A, user.B, 1.0);
  const double with_landmarks = Solve("3. user landmarks instead of the pipeline's regions",
                                      problem, prepared, shape.symmetry, &C, false);
  const double landmark_value = TermValue(problem, C, "landmarks");

  problem.SetWeight("landmarks", 4.0);
  problem.SetWeight("laplacian", 0.1 * options.lambda);
  const double reweighted = Solve("4. reweighted (landmarks x4, laplacian x0.1), warm start",
                                  problem, prepared, shape.symmetry, &C, true);
  const double landmark_value_after = TermValue(problem, C, "landmarks");

  std::printf(
      "\naccuracy: pipeline terms %.1f%%, no regions %.1f%%, landmarks %.1f%%, "
      "reweighted %.1f%%\nlandmark term: %.4g -> %.4g after reweighting\n",
      100 * with_regions, 100 * without, 100 * with_landmarks, 100 * reweighted, landmark_value,
      landmark_value_after);
  bool ok = true;
  auto check = [&](bool condition, const char* what) {
    if (!condition) std::printf("FAILED: %s\n", what);
    ok = ok && condition;
  };
  check(with_landmarks > 0.8, "the landmark solve recovers the symmetry");
  check(reweighted > 0.8, "the reweighted solve recovers the symmetry");
  check(without < 0.5, "descriptors alone do not pick the reflection");
  check(landmark_value_after <= landmark_value * (1 + 1e-6),
        "a larger weight does not worsen the landmark term");
  return ok ? 0 : 1;
}
