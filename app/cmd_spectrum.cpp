// pcofm spectrum MESH [--k N] [--normalization mass|none] [--solver S] [--method M] [--json]:
// the first Laplace-Beltrami eigenvalues of a mesh and the time they took.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "args.h"
#include "command.h"
#include "pcofm/error.h"
#include "pcofm/geometry/eigenbasis.h"
#include "pcofm/geometry/laplacian.h"
#include "pcofm/mesh/mesh_io.h"
#include "pcofm/mesh/mesh_validation.h"

namespace pcofm::cli {
namespace {

const char kUsage[] =
    R"(usage: pcofm spectrum MESH [--k N] [--normalization mass|none]
                      [--solver cholmod|ldlt|sparselu] [--method M]
                      [--no-clean] [--json] [--quiet]

Loads MESH, cleans it (as the pipeline does: degenerate and duplicate faces,
isolated vertices and all but the largest component removed, non-manifold
vertices split, faces oriented; each repair is reported on stderr), builds the
cotangent Laplacian and prints its first N eigenvalues, ascending, with the time
the Laplacian and the eigensolve took.

options:
  --k N                 number of eigenpairs (default 100; fewer than the vertices)
  --normalization MODE  mass: W phi = lambda M phi, lumped mass M (default)
                        none: W phi = lambda phi (the paper's variant)
  --solver S            shift-invert factorisation: cholmod (default, CHOLMOD
                        supernodal), ldlt (Eigen SimplicialLDLT) or sparselu
                        (Spectra's own SymShiftInvert, the reference)
  --method M            exact (default: shift-invert Lanczos), coarse-to-fine
                        (approximate: a coarse eigenbasis refined on the mesh,
                        docs/geometry.md), or auto (the pipeline's rule, by size)
  --no-clean            use the mesh as loaded
  --json                print one JSON object instead of the table
  --quiet               no progress on stderr

Exit status: 0 on success, 1 if the mesh cannot be read or used (one line
"pcofm: SUBJECT: problem" on stderr, nothing on stdout).
)";

int RunSpectrum(const std::vector<std::string>& args) {
  ArgParser parser("spectrum", args);
  const int k = parser.Int("--k", 100);
  const std::string norm = parser.Value("--normalization", "mass");
  const std::string solver = parser.Value("--solver", "cholmod");
  const std::string method = parser.Value("--method", "exact");
  const bool no_clean = parser.Flag("--no-clean");
  const bool json = parser.Flag("--json");
  const bool quiet = parser.Flag("--quiet");
  const std::string path = parser.Positional(1, 1, "MESH")[0];
  parser.Finish();

  EigenbasisOptions options;
  if (norm == "mass") {
    options.normalization = LaplacianNormalization::kLumpedMass;
  } else if (norm == "none") {
    options.normalization = LaplacianNormalization::kNone;
  } else {
    throw Error("--normalization", "expected mass or none, got '" + norm + "'");
  }
  if (solver == "cholmod") {
    options.solver = ShiftInvertSolver::kCholmod;
  } else if (solver == "ldlt") {
    options.solver = ShiftInvertSolver::kSimplicialLDLT;
  } else if (solver == "sparselu") {
    options.solver = ShiftInvertSolver::kSparseLU;
  } else {
    throw Error("--solver", "expected cholmod, ldlt or sparselu, got '" + solver + "'");
  }
  if (method == "exact") {
    options.method = EigenbasisMethod::kExact;
  } else if (method == "coarse-to-fine") {
    options.method = EigenbasisMethod::kCoarseToFine;
  } else if (method == "auto") {
    options.method = EigenbasisMethod::kAuto;
  } else {
    throw Error("--method", "expected exact, coarse-to-fine or auto, got '" + method + "'");
  }
  if (k < 1) throw Error("--k", "must be at least 1");

  Mesh mesh = LoadMesh(path);
  if (!no_clean) {
    CleanedMesh cleaned = CleanMesh(mesh, path);
    if (!quiet)
      for (const auto& r : cleaned.repairs) std::cerr << "pcofm: " << path << ": " << r << "\n";
    mesh = std::move(cleaned.mesh);
  }
  if (k >= mesh.num_vertices())
    throw Error("--k", "must be smaller than the number of vertices (" +
                           std::to_string(mesh.num_vertices()) + ")");
  options.k = k;
  if (!quiet)
    std::cerr << "pcofm: " << mesh.num_vertices() << " vertices, computing " << k
              << " eigenpairs\n";

  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const Eigen::SparseMatrix<double> W = CotangentStiffness(mesh.V, mesh.F);
  const Eigen::VectorXd M = LumpedMass(mesh.V, mesh.F);
  const auto t1 = Clock::now();
  const Eigenbasis basis = ComputeEigenbasis(W, M, options);
  const auto t2 = Clock::now();
  const double laplacian_s = std::chrono::duration<double>(t1 - t0).count();
  const double eigen_s = std::chrono::duration<double>(t2 - t1).count();

  if (json) {
    nlohmann::ordered_json j;
    j["file"] = path;
    j["vertices"] = mesh.num_vertices();
    j["faces"] = mesh.num_faces();
    j["k"] = k;
    j["normalization"] = norm;
    j["solver"] = solver;
    j["sigma"] = basis.sigma;
    j["ncv"] = basis.ncv;
    j["restarts"] = basis.iterations;
    j["operations"] = basis.operations;
    j["method"] = basis.coarse_size > 0 ? "coarse-to-fine" : "exact";
    j["coarse_size"] = basis.coarse_size;
    j["max_residual"] = basis.max_residual;
    j["laplacian_seconds"] = laplacian_s;
    j["eigensolve_seconds"] = eigen_s;
    j["eigenvalues"] = std::vector<double>(basis.eigenvalues.data(),
                                           basis.eigenvalues.data() + basis.eigenvalues.size());
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }
  std::printf("file           %s\n", path.c_str());
  std::printf("vertices       %d\n", mesh.num_vertices());
  std::printf("normalization  %s\n", norm.c_str());
  if (basis.coarse_size > 0)
    std::printf(
        "method         coarse-to-fine (%d coarse unknowns, %d iterations, %d solves, "
        "largest relative residual %.2g)\n",
        basis.coarse_size, basis.iterations, basis.operations, basis.max_residual);
  else
    std::printf("solver         %s (ncv %d, %d restarts, %d solves)\n", solver.c_str(), basis.ncv,
                basis.iterations, basis.operations);
  std::printf("time           %.3f s (Laplacian %.3f s, eigensolve %.3f s)\n",
              laplacian_s + eigen_s, laplacian_s, eigen_s);
  std::printf("%5s  %s\n", "i", "eigenvalue");
  for (int i = 0; i < basis.k(); ++i) std::printf("%5d  %.10g\n", i, basis.eigenvalues(i));
  std::fflush(stdout);
  return kExitOk;
}

PCOFM_REGISTER_COMMAND("spectrum", "first Laplace-Beltrami eigenvalues of a mesh and their time",
                       kUsage, RunSpectrum);

}  // namespace
}  // namespace pcofm::cli
