// pcofm/mesh/npy.h - NumPy .npy files for matrices (numpy.load / numpy.save read and write them).
//
// Format 1.0 (magic "\x93NUMPY", a little-endian header length, a Python dict
// literal {'descr': ..., 'fortran_order': ..., 'shape': (...)}, then the data).
// SaveNpy writes float64 ('<f8') or int32 ('<i4') 2-D arrays in Fortran (column-major)
// order, Eigen's own, so the data is written as it is in memory; numpy reads them
// with the right shape. LoadNpy reads '<f8', '<f4', '<i4' and '<i8' arrays of one or
// two dimensions in either order (a 1-D array of n becomes n x 1), converting to
// double; files are written atomically (atomic_file.h).
#pragma once

#include <string>

#include <Eigen/Core>

namespace pcofm {

// \throw pcofm::Error(path, problem) if the file cannot be written.
void SaveNpy(const std::string& path, const Eigen::MatrixXd& M);
void SaveNpy(const std::string& path, const Eigen::MatrixXi& M);

// \throw pcofm::Error(path, problem) for a missing file, a file that is not .npy, an
// unsupported dtype or rank, or truncated data.
Eigen::MatrixXd LoadNpy(const std::string& path);

}  // namespace pcofm
