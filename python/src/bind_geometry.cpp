// Meshes, generated shapes, the Laplacian and its eigenbasis, descriptors,
// geodesic distances, colours.
#include <pybind11/stl.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "bindings.h"
#include "convert.h"
#include "pcofm/error.h"
#include "pcofm/geometry/agd.h"
#include "pcofm/geometry/descriptors.h"
#include "pcofm/geometry/eigenbasis.h"
#include "pcofm/geometry/geodesics.h"
#include "pcofm/geometry/laplacian.h"
#include "pcofm/geometry/sdf.h"
#include "pcofm/mesh/mesh_io.h"
#include "pcofm/tools/bend.h"
#include "pcofm/tools/shapes.h"
#include "pcofm/tools/visualization.h"

namespace pcofm::python {
namespace {

py::tuple MeshTuple(const Mesh& mesh) { return py::make_tuple(ToNumpy(mesh.V), ToNumpy(mesh.F)); }

// The basis a Python Eigenbasis was made from must be self-consistent before a
// descriptor reads it: the library does not check sizes.
Eigenbasis MakeBasis(py::handle eigenvalues, py::handle eigenvectors, py::handle weights) {
  Eigenbasis b;
  b.eigenvalues = ToRealVector(eigenvalues, "eigenvalues");
  const Eigen::Index k = b.eigenvalues.size();
  b.eigenvectors = ToRealMatrix(eigenvectors, "eigenvectors", -1, k);
  const Eigen::Index n = b.eigenvectors.rows();
  if (weights.is_none())
    b.weights = Eigen::VectorXd::Ones(n);
  else
    b.weights = ToRealVector(weights, "weights", n);
  if ((b.weights.array() <= 0).any()) throw Error("weights", "must be positive");
  for (Eigen::Index i = 1; i < k; ++i)
    if (b.eigenvalues(i) < b.eigenvalues(i - 1))
      throw Error("eigenvalues", "must be in ascending order");
  return b;
}

// The sources of a distance query: indices into V, used by at least one face.
std::vector<int> Sources(py::handle sources, const Mesh& mesh) {
  std::vector<int> s = ToIndices(sources, "sources", mesh.V.rows());
  std::vector<bool> used(static_cast<size_t>(mesh.V.rows()), false);
  for (Eigen::Index i = 0; i < mesh.F.size(); ++i) used[mesh.F.data()[i]] = true;
  for (int v : s)
    if (!used[v]) throw Error("sources", "vertex " + std::to_string(v) + " belongs to no face");
  return s;
}

GeodesicMethod ParseMethod(const std::string& method) {
  if (method == "dijkstra") return GeodesicMethod::kDijkstra;
  if (method == "heat") return GeodesicMethod::kHeat;
  if (method == "exact") return GeodesicMethod::kExact;
  throw Error("method", "expected one of dijkstra|heat|exact, got '" + method + "'");
}

py::dict ShapeDict(const GeneratedShape& s) {
  py::dict d;
  d["kind"] = s.kind;
  d["V"] = ToNumpy(s.mesh.V);
  d["F"] = ToNumpy(s.mesh.F);
  d["symmetry"] = ToNumpy(s.symmetry);
  d["symmetry_y"] = ToNumpy(s.symmetry_y);
  py::list limbs;
  for (const auto& l : s.limbs) limbs.append(l.name);
  d["limbs"] = limbs;
  d["limb_of_vertex"] = ToNumpy(s.limb_of_vertex);
  return d;
}

ShapeOptions MakeShapeOptions(int target_vertices, std::uint32_t seed) {
  ShapeOptions o;
  o.target_vertices = target_vertices;
  o.seed = seed;
  return o;
}

}  // namespace

void BindGeometry(py::module_& m) {
  m.def(
      "load_mesh",
      [](const std::string& path, const std::string& format) {
        LoadOptions o;
        if (format != "auto") {
          o.format = FormatFromName(format);
          if (o.format == MeshFormat::kAuto)
            throw Error("format", "expected auto, off, obj, ply or stl, got '" + format + "'");
        }
        Mesh mesh;
        {
          py::gil_scoped_release release;
          mesh = LoadMesh(path, o);
        }
        return MeshTuple(mesh);
      },
      py::arg("path"), py::arg("format") = "auto",
      "(V float64 #V x 3, F int32 #F x 3) from an OFF/OBJ/PLY/STL file (optionally .xz).");

  m.def(
      "save_mesh",
      [](const std::string& path, py::handle V, py::handle F, py::handle colors, bool binary) {
        const Mesh mesh = ToMesh(V, F);
        Eigen::MatrixXd C;
        if (!colors.is_none()) C = ToRealMatrix(colors, "colors", mesh.V.rows(), 3);
        SaveOptions o;
        o.binary = binary;
        py::gil_scoped_release release;
        SaveMesh(path, mesh, C, o);
      },
      py::arg("path"), py::arg("V"), py::arg("F"), py::arg("colors") = py::none(),
      py::arg("binary") = false,
      "Writes an OFF/OBJ/PLY file (by extension), with per-vertex RGB colours in [0, 1].");

  m.def("shape_kinds", &ShapeKinds);
  m.def(
      "make_shape",
      [](const std::string& kind, int target_vertices, std::uint32_t seed) {
        GeneratedShape s;
        {
          py::gil_scoped_release release;
          s = MakeShape(kind, MakeShapeOptions(target_vertices, seed));
        }
        return ShapeDict(s);
      },
      py::arg("kind"), py::arg("target_vertices") = 6000, py::arg("seed") = 0);
  m.def(
      "bend_shape",
      [](const std::string& kind, int target_vertices, std::uint32_t seed,
         const std::vector<std::pair<std::string, double>>& bends) {
        GeneratedShape s;
        BentShape bent;
        {
          py::gil_scoped_release release;
          s = MakeShape(kind, MakeShapeOptions(target_vertices, seed));
          std::vector<Bend> b;
          for (const auto& [limb, angle] : bends) {
            if (s.FindLimb(limb) < 0) throw Error("bends", "no limb '" + limb + "' on the " + kind);
            Bend x;
            x.limb = limb;
            x.angle = angle;
            b.push_back(x);
          }
          bent = BendNearIsometric(s, b);
        }
        py::dict d = ShapeDict(s);
        d["V"] = ToNumpy(bent.mesh.V);
        return d;
      },
      py::arg("kind"), py::arg("target_vertices"), py::arg("seed"), py::arg("bends"));

  m.def(
      "cotangent_stiffness_triplets",
      [](py::handle V, py::handle F) {
        const Mesh mesh = ToMesh(V, F);
        Eigen::SparseMatrix<double> W;
        {
          py::gil_scoped_release release;
          W = CotangentStiffness(mesh.V, mesh.F);
        }
        const py::ssize_t nnz = W.nonZeros();
        py::array_t<std::int32_t> rows(nnz), cols(nnz);
        py::array_t<double> vals(nnz);
        py::ssize_t i = 0;
        for (int c = 0; c < W.outerSize(); ++c)
          for (Eigen::SparseMatrix<double>::InnerIterator it(W, c); it; ++it, ++i) {
            rows.mutable_data()[i] = static_cast<std::int32_t>(it.row());
            cols.mutable_data()[i] = static_cast<std::int32_t>(it.col());
            vals.mutable_data()[i] = it.value();
          }
        return py::make_tuple(rows, cols, vals, W.rows());
      },
      py::arg("V"), py::arg("F"));
  m.def(
      "lumped_mass",
      [](py::handle V, py::handle F) {
        const Mesh mesh = ToMesh(V, F);
        return ToNumpy(LumpedMass(mesh.V, mesh.F));
      },
      py::arg("V"), py::arg("F"));
  m.def(
      "surface_area",
      [](py::handle V, py::handle F) {
        const Mesh mesh = ToMesh(V, F);
        return SurfaceArea(mesh.V, mesh.F);
      },
      py::arg("V"), py::arg("F"));

  py::class_<Eigenbasis>(m, "Eigenbasis",
                         "The first k Laplace-Beltrami eigenpairs: Phi^T diag(weights) Phi = I.")
      .def(py::init(&MakeBasis), py::arg("eigenvalues"), py::arg("eigenvectors"),
           py::arg("weights") = py::none())
      .def_property_readonly("eigenvalues",
                             [](const Eigenbasis& b) { return ToNumpy(b.eigenvalues); })
      .def_property_readonly("eigenvectors",
                             [](const Eigenbasis& b) { return ToNumpy(b.eigenvectors); })
      .def_property_readonly("weights", [](const Eigenbasis& b) { return ToNumpy(b.weights); })
      .def_property_readonly("k", &Eigenbasis::k)
      .def_property_readonly(
          "coarse_size", [](const Eigenbasis& b) { return b.coarse_size; },
          "coarse-to-fine: the coarse problem's size (0: the exact solver)")
      .def_property_readonly(
          "max_residual", [](const Eigenbasis& b) { return b.max_residual; },
          "coarse-to-fine: the largest relative residual of the pairs")
      .def_property_readonly("num_vertices",
                             [](const Eigenbasis& b) { return b.eigenvectors.rows(); })
      .def(
          "project",
          [](const Eigenbasis& b, py::handle f, int k) {
            if (k > b.k()) throw Error("k", "more basis functions requested than the basis holds");
            py::array a = py::array::ensure(f);
            const bool vector = a && a.ndim() == 1;
            Eigen::MatrixXd F = vector
                                    ? Eigen::MatrixXd(ToRealVector(f, "f", b.eigenvectors.rows()))
                                    : ToRealMatrix(f, "f", b.eigenvectors.rows(), -1);
            Eigen::MatrixXd c = b.Project(F, k);
            if (vector) return py::object(ToNumpy(Eigen::VectorXd(c.col(0))));
            return py::object(ToNumpy(c));
          },
          py::arg("f"), py::arg("k") = -1,
          "Coefficients Phi^T diag(w) f of f (#V or #V x m) in the first k basis functions.")
      .def("__iter__",
           [](const Eigenbasis& b) {
             return py::iter(py::make_tuple(ToNumpy(b.eigenvalues), ToNumpy(b.eigenvectors)));
           })
      .def("__repr__", [](const Eigenbasis& b) {
        return "<pcofm.Eigenbasis k=" + std::to_string(b.k()) +
               " vertices=" + std::to_string(b.eigenvectors.rows()) + ">";
      });

  m.def(
      "_eigenbasis",
      [](py::handle V, py::handle F, const std::string& options) {
        const Mesh mesh = ToMesh(V, F);
        const DetectOptions o = OptionsFromJson(options);
        py::gil_scoped_release release;
        return ComputeEigenbasis(mesh.V, mesh.F, o.basis);
      },
      py::arg("V"), py::arg("F"), py::arg("options"));
  m.def(
      "_hks",
      [](const Eigenbasis& basis, const std::string& options, bool normalize) {
        HksOptions o = OptionsFromJson(options).hks;
        o.normalize = normalize;
        Eigen::MatrixXd h;
        {
          py::gil_scoped_release release;
          h = HeatKernelSignature(basis, o);
        }
        return ToNumpy(h);
      },
      py::arg("basis"), py::arg("options"), py::arg("normalize"));
  m.def(
      "_wks",
      [](const Eigenbasis& basis, const std::string& options, bool normalize) {
        WksOptions o = OptionsFromJson(options).wks;
        o.normalize = normalize;
        Eigen::MatrixXd w;
        {
          py::gil_scoped_release release;
          w = WaveKernelSignature(basis, o);
        }
        return ToNumpy(w);
      },
      py::arg("basis"), py::arg("options"), py::arg("normalize"));
  m.def(
      "_agd",
      [](py::handle V, py::handle F, const std::string& options, bool normalize) {
        const Mesh mesh = ToMesh(V, F);
        AgdOptions o = OptionsFromJson(options).agd;
        o.normalize = normalize;
        AgdResult r;
        {
          py::gil_scoped_release release;
          r = AverageGeodesicDistance(mesh.V, mesh.F, o);
        }
        py::dict d;
        d["agd"] = ToNumpy(r.agd);
        d["sources"] = ToNumpy(r.sources);
        d["source_distances"] = ToNumpy(r.source_distances);
        d["max_geodesic_distance"] = r.max_geodesic_distance;
        return d;
      },
      py::arg("V"), py::arg("F"), py::arg("options"), py::arg("normalize"));
  m.def(
      "_sdf",
      [](py::handle V, py::handle F, const std::string& options) {
        const Mesh mesh = ToMesh(V, F);
        const SdfOptions o = OptionsFromJson(options).sdf;
        Eigen::VectorXd s;
        {
          py::gil_scoped_release release;
          s = ShapeDiameterFunction(mesh.V, mesh.F, o);
        }
        return ToNumpy(s);
      },
      py::arg("V"), py::arg("F"), py::arg("options"));

  m.def(
      "geodesic_distance",
      [](py::handle V, py::handle F, py::handle sources, const std::string& method,
         bool per_source) {
        const Mesh mesh = ToMesh(V, F);
        const std::vector<int> s = Sources(sources, mesh);
        const GeodesicMethod how = ParseMethod(method);
        Eigen::MatrixXd D;
        {
          py::gil_scoped_release release;
          if (how == GeodesicMethod::kExact) {
            D = ExactGeodesicDistances(mesh.V, mesh.F, s);
            if (!per_source) D = D.rowwise().minCoeff().eval();
          } else if (how == GeodesicMethod::kHeat) {
            if (per_source)
              D = HeatGeodesics(mesh.V, mesh.F).DistanceMatrix(s);
            else
              D = HeatGeodesicDistance(mesh.V, mesh.F, s);
          } else if (per_source) {
            D.resize(mesh.V.rows(), static_cast<Eigen::Index>(s.size()));
            for (size_t i = 0; i < s.size(); ++i)
              D.col(static_cast<Eigen::Index>(i)) = DijkstraDistances(mesh.V, mesh.F, {s[i]});
          } else {
            D = DijkstraDistances(mesh.V, mesh.F, s);
          }
        }
        if (!per_source) return py::object(ToNumpy(Eigen::VectorXd(D.col(0))));
        return py::object(ToNumpy(D));
      },
      py::arg("V"), py::arg("F"), py::arg("sources"), py::arg("method") = "heat",
      py::arg("per_source") = false,
      "Geodesic distance of every vertex from the nearest source (#V), or with per_source=True\n"
      "from each source (#V x len(sources)). method: heat (default), dijkstra or exact.");

  // A heat-method solver that keeps its factorisations (geodesics.h).
  struct PyHeatGeodesics {
    std::unique_ptr<HeatGeodesics> heat;
    Mesh mesh;
  };
  py::class_<PyHeatGeodesics>(
      m, "HeatGeodesics", "Heat-method geodesics with the factorisations kept for many queries.")
      .def(py::init([](py::handle V, py::handle F, double time_factor, bool intrinsic_delaunay) {
             auto h = std::make_unique<PyHeatGeodesics>();
             h->mesh = ToMesh(V, F);
             HeatGeodesicsOptions o;
             o.time_factor = time_factor;
             o.intrinsic_delaunay = intrinsic_delaunay;
             py::gil_scoped_release release;
             h->heat = std::make_unique<HeatGeodesics>(h->mesh.V, h->mesh.F, o);
             return h;
           }),
           py::arg("V"), py::arg("F"), py::arg("time_factor") = 1.0,
           py::arg("intrinsic_delaunay") = true)
      .def(
          "distance",
          [](const PyHeatGeodesics& h, py::handle sources) {
            const std::vector<int> s = Sources(sources, h.mesh);
            Eigen::VectorXd d;
            {
              py::gil_scoped_release release;
              d = h.heat->Distance(s);
            }
            return ToNumpy(d);
          },
          py::arg("sources"))
      .def(
          "distance_matrix",
          [](const PyHeatGeodesics& h, py::handle sources) {
            const std::vector<int> s = Sources(sources, h.mesh);
            Eigen::MatrixXd d;
            {
              py::gil_scoped_release release;
              d = h.heat->DistanceMatrix(s);
            }
            return ToNumpy(d);
          },
          py::arg("sources"))
      .def_property_readonly("num_vertices",
                             [](const PyHeatGeodesics& h) { return h.heat->num_vertices(); });

  m.def(
      "symmetry_colors",
      [](py::handle V, py::handle F, py::handle T) {
        const Mesh mesh = ToMesh(V, F);
        const std::vector<int> map = ToIndices(T, "T", mesh.V.rows(), false, mesh.V.rows());
        Eigen::MatrixXd C;
        {
          py::gil_scoped_release release;
          C = SymmetryColors(mesh.V, mesh.F, map);
        }
        return ToNumpy(C);
      },
      py::arg("V"), py::arg("F"), py::arg("T"),
      "#V x 3 RGB in [0, 1]: a vertex and its image share a hue, the two halves differ in "
      "lightness.");
}

}  // namespace pcofm::python
