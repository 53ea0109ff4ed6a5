#include "convert.h"

#include <cmath>
#include <limits>

#include "pcofm/error.h"

namespace pcofm::python {
namespace {

std::string ShapeString(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) {
    if (i) s += ", ";
    s += std::to_string(a.shape(i));
  }
  if (a.ndim() == 1) s += ",";
  return s + ")";
}

std::string DtypeString(const py::array& a) { return py::str(a.dtype()).cast<std::string>(); }

// numpy.asarray(obj), or an error naming the argument.
py::array AsArray(py::handle obj, const std::string& name) {
  if (obj.is_none()) throw Error(name, "expected an array, got None");
  py::array a = py::array::ensure(obj);
  if (!a)
    throw Error(name, "expected an array, got " +
                          py::str(py::type::handle_of(obj).attr("__name__")).cast<std::string>());
  return a;
}

void CheckReal(const py::array& a, const std::string& name) {
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw Error(name, "expected a real-valued array, got dtype " + DtypeString(a));
}

void CheckInteger(const py::array& a, const std::string& name) {
  const char kind = a.dtype().kind();
  if (kind != 'i' && kind != 'u')
    throw Error(name, "expected an integer array, got dtype " + DtypeString(a));
}

// a as a C-contiguous int64 array (values beyond int64 do not occur for
// integer dtypes other than uint64, whose large values wrap negative and are
// then refused as out of range).
py::array_t<std::int64_t, py::array::c_style | py::array::forcecast> AsInt64(const py::array& a) {
  return py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(a);
}

}  // namespace

Eigen::MatrixXd ToRealMatrix(py::handle obj, const std::string& name, Eigen::Index rows,
                             Eigen::Index cols, bool allow_empty) {
  py::array a = AsArray(obj, name);
  CheckReal(a, name);
  const std::string want = "(" + (rows < 0 ? std::string("n") : std::to_string(rows)) + ", " +
                           (cols < 0 ? std::string(rows < 0 ? "m" : "n") : std::to_string(cols)) +
                           ")";
  if (a.ndim() != 2)
    throw Error(name, "expected a 2-D array of shape " + want + ", got shape " + ShapeString(a));
  if ((rows >= 0 && a.shape(0) != rows) || (cols >= 0 && a.shape(1) != cols))
    throw Error(name, "expected shape " + want + ", got shape " + ShapeString(a));
  if (!allow_empty && (a.shape(0) == 0 || a.shape(1) == 0))
    throw Error(name, "is empty (shape " + ShapeString(a) + ")");
  auto d = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
  if (!d) throw Error(name, "cannot be converted to float64");
  const Eigen::Index r = a.shape(0), c = a.shape(1);
  Eigen::MatrixXd M =
      Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          d.data(), r, c);
  if (!M.allFinite()) {
    for (Eigen::Index i = 0; i < r; ++i)
      for (Eigen::Index j = 0; j < c; ++j)
        if (!std::isfinite(M(i, j)))
          throw Error(name, "has a non-finite value at [" + std::to_string(i) + ", " +
                                std::to_string(j) + "]");
  }
  return M;
}

Eigen::VectorXd ToRealVector(py::handle obj, const std::string& name, Eigen::Index size) {
  py::array a = AsArray(obj, name);
  CheckReal(a, name);
  const bool column = a.ndim() == 2 && (a.shape(1) == 1 || a.shape(0) == 1);
  if (a.ndim() != 1 && !column)
    throw Error(name, "expected a 1-D array, got shape " + ShapeString(a));
  if (a.size() == 0) throw Error(name, "is empty");
  if (size >= 0 && a.size() != size)
    throw Error(name,
                "expected " + std::to_string(size) + " values, got " + std::to_string(a.size()));
  auto d = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
  if (!d) throw Error(name, "cannot be converted to float64");
  Eigen::VectorXd v = Eigen::Map<const Eigen::VectorXd>(d.data(), a.size());
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (!std::isfinite(v(i)))
      throw Error(name, "has a non-finite value at [" + std::to_string(i) + "]");
  return v;
}

std::vector<int> ToIndices(py::handle obj, const std::string& name, Eigen::Index bound,
                           bool allow_empty, Eigen::Index size) {
  py::array a = AsArray(obj, name);
  if (a.ndim() > 1) throw Error(name, "expected a 1-D array, got shape " + ShapeString(a));
  if (a.size() == 0 && !allow_empty) throw Error(name, "is empty");
  if (a.size() == 0) return {};  // [] is float64 to numpy: no dtype to check
  CheckInteger(a, name);
  if (size >= 0 && a.size() != size)
    throw Error(name,
                "expected " + std::to_string(size) + " indices, got " + std::to_string(a.size()));
  const auto d = AsInt64(a);
  std::vector<int> out(static_cast<size_t>(a.size()));
  for (py::ssize_t i = 0; i < a.size(); ++i) {
    const std::int64_t x = d.data()[i];
    if (x < 0 || x >= bound)
      throw Error(name, "index " + std::to_string(x) + " at [" + std::to_string(i) +
                            "] is out of range [0, " + std::to_string(bound) + ")");
    out[static_cast<size_t>(i)] = static_cast<int>(x);
  }
  return out;
}

Mesh ToMesh(py::handle V, py::handle F) {
  Mesh mesh;
  mesh.V = ToRealMatrix(V, "V", -1, 3);
  if (mesh.V.rows() < 3)
    throw Error("V", "a mesh needs at least 3 vertices, got " + std::to_string(mesh.V.rows()));
  if (mesh.V.rows() > std::numeric_limits<int>::max() / 2) throw Error("V", "too many vertices");
  py::array f = AsArray(F, "F");
  CheckInteger(f, "F");
  if (f.ndim() != 2 || f.shape(1) != 3)
    throw Error("F", "expected a 2-D array of shape (n, 3), got shape " + ShapeString(f));
  if (f.shape(0) == 0) throw Error("F", "has no faces");
  const auto d = AsInt64(f);
  const Eigen::Index nf = f.shape(0), nv = mesh.V.rows();
  mesh.F.resize(nf, 3);
  for (Eigen::Index i = 0; i < nf; ++i)
    for (int j = 0; j < 3; ++j) {
      const std::int64_t x = d.data()[3 * i + j];
      if (x < 0 || x >= nv)
        throw Error("F", "face " + std::to_string(i) + " has vertex index " + std::to_string(x) +
                             ", out of range [0, " + std::to_string(nv) + ")");
      mesh.F(i, j) = static_cast<int>(x);
    }
  return mesh;
}

py::array_t<double> ToNumpy(const Eigen::MatrixXd& M) {
  py::array_t<double> out({static_cast<py::ssize_t>(M.rows()), static_cast<py::ssize_t>(M.cols())});
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      out.mutable_data(), M.rows(), M.cols()) = M;
  return out;
}

py::array_t<double> ToNumpy(const Eigen::VectorXd& v) {
  py::array_t<double> out(static_cast<py::ssize_t>(v.size()));
  Eigen::Map<Eigen::VectorXd>(out.mutable_data(), v.size()) = v;
  return out;
}

py::array_t<float> ToNumpy(const Eigen::MatrixXf& M) {
  py::array_t<float> out({static_cast<py::ssize_t>(M.rows()), static_cast<py::ssize_t>(M.cols())});
  Eigen::Map<Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      out.mutable_data(), M.rows(), M.cols()) = M;
  return out;
}

py::array_t<std::int32_t> ToNumpy(const Eigen::MatrixXi& M) {
  py::array_t<std::int32_t> out(
      {static_cast<py::ssize_t>(M.rows()), static_cast<py::ssize_t>(M.cols())});
  Eigen::Map<Eigen::Matrix<std::int32_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      out.mutable_data(), M.rows(), M.cols()) = M.cast<std::int32_t>();
  return out;
}

py::array_t<std::int32_t> ToNumpy(const std::vector<int>& v) {
  py::array_t<std::int32_t> out(static_cast<py::ssize_t>(v.size()));
  for (size_t i = 0; i < v.size(); ++i) out.mutable_data()[i] = v[i];
  return out;
}

py::array_t<std::int32_t> ToNumpy(const std::vector<std::pair<int, int>>& pairs) {
  py::array_t<std::int32_t> out({static_cast<py::ssize_t>(pairs.size()), py::ssize_t{2}});
  for (size_t i = 0; i < pairs.size(); ++i) {
    out.mutable_data()[2 * i] = pairs[i].first;
    out.mutable_data()[2 * i + 1] = pairs[i].second;
  }
  return out;
}

}  // namespace pcofm::python
