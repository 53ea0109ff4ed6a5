// pcofm/tools/report.h - the JSON report of a DetectSymmetry run.
//
// One object with: "input" (file, vertex/face counts), "mesh" (what the work
// ran on after clean-up, repairs made), "options" (every option, as
// DetectOptionsToJson), "stages" ([{"name", "seconds"}] in order, plus
// "seconds_total"), "counts" (|V|, |P1|, stationary points, electors, |P2|),
// "thresholds" (the automatic ones of EstablishPairs, eps_SDF), "objective",
// "orthogonality_error", "confidence", "involution_rate", "distortion",
// "reliable", "path" ("pairs" | "fallback"), "fallback_used", "hypothesis",
// "hypothesis_scores", "solves" (SolverResultJson of every Eq. 6 solve, keyed by
// SolveRecord::name: {"c1": {...}, "c2": {...}}), and the point sets themselves
// ("invariant_set", "pairs", "stationary", "voted_pairs"), all in input vertex
// numbering.
// The CLI's --report writes it; the Python module returns it as a dict.
#pragma once

#include <string>

#include "pcofm/symmetry/pipeline.h"

namespace pcofm {

struct ReportInput {
  std::string path;  // the mesh file, if any
  int num_vertices = 0;
  int num_faces = 0;
};

std::string SymmetryReportJson(const SymmetryResult& result, const DetectOptions& options,
                               const ReportInput& input, int indent = 2);

// One solve as JSON: {"solver", "converged", "termination", "gradient_norm" (relative,
// null when not on O(k)), "initial_gradient_norm", "iterations", "inner_iterations",
// "hessian_products", "seconds", "objective", "orthogonality_error", "determinant",
// "terms": [{"name", "kind", "weight", "value"}]} and, with `trace` and a recorded
// trace, "trace": {"seconds": [...], "objective": [...], "gradient_norm": [...]}.
std::string SolverResultJson(const SolverResult& result, bool trace = false, int indent = -1);

}  // namespace pcofm
