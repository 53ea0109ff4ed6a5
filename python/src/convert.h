// Checked conversions between numpy arrays and the Eigen types of the library.
//
// Every input array is validated here, before any library code sees it: the
// library's Release build has no bounds checks, so a face index out of range or
// an array of the wrong shape would otherwise read out of bounds. A bad array
// throws pcofm::Error(name, problem), which the module turns into pcofm.Error
// (a ValueError) with the message "name: problem", like the library's own.
// Accepted: anything numpy.asarray accepts (lists too); real arrays of any
// float or integer dtype (converted to float64); index arrays of any integer
// dtype (bool, float, complex, object and string dtypes are refused).
// Outputs are new C-contiguous numpy arrays (float64, int32 for indices).
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>

#include "pcofm/mesh/mesh.h"

namespace pcofm::python {

namespace py = pybind11;

// `rows` / `cols` < 0: any size (at least one row and column unless allow_empty).
// NaN and infinite entries are refused.
Eigen::MatrixXd ToRealMatrix(py::handle obj, const std::string& name, Eigen::Index rows = -1,
                             Eigen::Index cols = -1, bool allow_empty = false);
// A 1-D array (a column or row vector of shape (n, 1) / (1, n) is accepted too).
Eigen::VectorXd ToRealVector(py::handle obj, const std::string& name, Eigen::Index size = -1);
// Integer indices in [0, bound), 1-D (a scalar counts as one index).
std::vector<int> ToIndices(py::handle obj, const std::string& name, Eigen::Index bound,
                           bool allow_empty = false, Eigen::Index size = -1);
// V: #V x 3 (#V >= 3), F: #F x 3 (#F >= 1) with indices in [0, #V).
Mesh ToMesh(py::handle V, py::handle F);

py::array_t<double> ToNumpy(const Eigen::MatrixXd& M);
py::array_t<double> ToNumpy(const Eigen::VectorXd& v);
py::array_t<float> ToNumpy(const Eigen::MatrixXf& M);
py::array_t<std::int32_t> ToNumpy(const Eigen::MatrixXi& M);
py::array_t<std::int32_t> ToNumpy(const std::vector<int>& v);
// #pairs x 2.
py::array_t<std::int32_t> ToNumpy(const std::vector<std::pair<int, int>>& pairs);

}  // namespace pcofm::python
