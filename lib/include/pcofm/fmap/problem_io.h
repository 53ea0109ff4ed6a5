// pcofm/fmap/problem_io.h - save and load an Eq. 6 instance (a FunctionalMapProblem).
//
// A problem is a directory: problem.json names the terms in order, with their kind,
// weight and matrices, each matrix a .npy file beside it (npy.h), so the instance
// can be re-solved by another solver (`pcofm compare-solvers --problem DIR`), shared,
// or read in Python (json + numpy.load). Optionally it holds the start point the
// pipeline used (start.npy).
//
//   {"format": "pcofm-problem", "version": 1, "k": 100,
//    "terms": [{"name": "descriptors", "type": "linear", "kind": "descriptor",
//               "weight": 1, "columns": 110, "A": "descriptors.A.npy", "B": ...},
//              {"name": "laplacian", "type": "laplacian", "weight": 0.1,
//               "eigenvalues": "laplacian.eigenvalues.npy"},
//              {"name": "orientation_0", "type": "operator", "weight": 10,
//               "X": ..., "Y": ...}],
//    "start": "start.npy"}
//
// Linear terms are saved as stored (compressed to 2k columns when they had more,
// functional_map.h): the loaded term has the same value and derivatives. User terms
// cannot be saved (SaveProblem throws naming the term).
#pragma once

#include <string>

#include <Eigen/Core>

#include "pcofm/fmap/functional_map.h"

namespace pcofm {

// Writes DIR/problem.json and DIR/<term>.<matrix>.npy (DIR is created if missing);
// problem.json is written last, so a directory with one holds a whole problem.
// \throw pcofm::Error(term name, problem) for a term of a type that cannot be saved,
//        pcofm::Error(path, problem) if a file cannot be written.
void SaveProblem(const FunctionalMapProblem& problem, const std::string& dir,
                 const Eigen::MatrixXd* start = nullptr);

struct LoadedProblem {
  FunctionalMapProblem problem{1};
  Eigen::MatrixXd start;  // empty when the directory has none
};

// \throw pcofm::Error(path, problem) for a missing or malformed problem.json, a
//        missing or malformed matrix, or matrices of the wrong shape.
LoadedProblem LoadProblem(const std::string& dir);

}  // namespace pcofm
