// Functional map problems (functional_map.h), solvers (solvers.h) and the
// functional <-> pointwise conversions (pointwise_map.h).
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "bindings.h"
#include "convert.h"
#include "pcofm/error.h"
#include "pcofm/fmap/functional_map.h"
#include "pcofm/fmap/pointwise_map.h"
#include "pcofm/fmap/solvers.h"

namespace pcofm::python {
namespace {

py::list BreakdownList(const std::vector<TermValue>& terms) {
  py::list out;
  for (const auto& t : terms) {
    py::dict d;
    d["name"] = t.name;
    d["kind"] = t.kind;
    d["weight"] = t.weight;
    d["value"] = t.value;
    d["weighted"] = t.weighted;
    out.append(d);
  }
  return out;
}

// (C, stats) of a solve.
py::tuple SolveResult(const SolverResult& r) {
  py::dict stats;
  stats["solver"] = r.solver;
  stats["objective"] = r.objective;
  stats["orthogonality_error"] = r.orthogonality_error;
  stats["determinant"] = r.determinant;
  stats["iterations"] = r.iterations;
  stats["seconds"] = r.seconds;
  stats["termination"] = r.termination;
  stats["converged"] = r.converged;
  // Relative Riemannian gradient norm; NaN for ls, ir and zoomout (C not on O(k)).
  stats["gradient_norm"] = r.gradient_norm;
  stats["initial_gradient_norm"] = r.initial_gradient_norm;
  stats["inner_iterations"] = r.inner_iterations;
  stats["hessian_products"] = r.hessian_products;
  stats["breakdown"] = BreakdownList(r.breakdown);
  return py::make_tuple(ToNumpy(r.C), stats);
}

py::tuple Solve(const FunctionalMapProblem& problem, const std::string& solver, py::handle start,
                py::handle basis, int determinant, int max_iterations, double gradient_tolerance,
                double function_tolerance, double parameter_tolerance, double max_seconds,
                const std::string& retraction, int zoomout_start_k, int zoomout_step,
                int icp_iterations, int num_samples, bool verbose) {
  SolverOptions o;
  o.solver = ParseSolverType(solver);
  o.determinant = determinant;
  o.max_iterations = max_iterations;
  o.gradient_tolerance = gradient_tolerance;
  o.function_tolerance = function_tolerance;
  o.parameter_tolerance = parameter_tolerance;
  o.max_seconds = max_seconds;
  if (retraction == "cayley")
    o.retraction = OrthogonalGroupManifold::Retraction::kCayley;
  else if (retraction == "exponential")
    o.retraction = OrthogonalGroupManifold::Retraction::kExponential;
  else
    throw Error("retraction", "expected cayley or exponential, got '" + retraction + "'");
  if (determinant != 0 && determinant != 1 && determinant != -1)
    throw Error("determinant", "expected 0, 1 or -1, got " + std::to_string(determinant));
  o.zoomout.start_k = zoomout_start_k;
  o.zoomout.step = zoomout_step;
  o.zoomout.num_samples = num_samples;
  o.icp.iterations = icp_iterations;
  o.icp.num_samples = num_samples;
  o.verbose = verbose;
  Eigenbasis b;
  if (!basis.is_none()) {
    b = basis.cast<Eigenbasis>();
    o.basis = &b;
  }
  const int k = problem.k();
  const bool has_start = !start.is_none();
  Eigen::MatrixXd C0;
  if (has_start) C0 = ToRealMatrix(start, "start", k, k);
  SolverResult r;
  {
    py::gil_scoped_release release;
    r = has_start ? OptimizeMap(problem, o, C0) : OptimizeMap(problem, o);
  }
  return SolveResult(r);
}

}  // namespace

void BindMaps(py::module_& m) {
  py::class_<FunctionalMapProblem>(m, "FunctionalMapProblem",
                                   "Eq. 6 as a sum of named, weighted terms (functional_map.h).")
      .def(py::init<int>(), py::arg("k"))
      .def_property_readonly("k", &FunctionalMapProblem::k)
      .def(
          "add_descriptor_term",
          [](FunctionalMapProblem& p, const std::string& name, py::handle A, py::handle B,
             double weight) {
            const Eigen::MatrixXd a = ToRealMatrix(A, "A", p.k(), -1);
            const Eigen::MatrixXd b = ToRealMatrix(B, "B", p.k(), -1);
            p.AddDescriptorTerm(name, a, b, weight);
          },
          py::arg("name"), py::arg("A"), py::arg("B"), py::arg("weight") = 1.0,
          "||C A - B||^2, A and B k x q.")
      .def(
          "add_region_term",
          [](FunctionalMapProblem& p, const std::string& name, py::handle A, py::handle B,
             double weight) {
            const Eigen::MatrixXd a = ToRealMatrix(A, "A", p.k(), -1);
            const Eigen::MatrixXd b = ToRealMatrix(B, "B", p.k(), -1);
            p.AddRegionTerm(name, a, b, weight);
          },
          py::arg("name"), py::arg("A"), py::arg("B"), py::arg("weight") = 1.0,
          "||C A - B||^2 for region indicator columns (kind 'region').")
      .def(
          "add_laplacian_commutativity",
          [](FunctionalMapProblem& p, const std::string& name, py::handle eigenvalues,
             double weight) {
            p.AddLaplacianCommutativity(name, ToRealVector(eigenvalues, "eigenvalues", p.k()),
                                        weight);
          },
          py::arg("name"), py::arg("eigenvalues"), py::arg("weight") = 1.0,
          "||C R - R C||^2, R = diag(eigenvalues).")
      .def(
          "add_operator_commutativity",
          [](FunctionalMapProblem& p, const std::string& name, py::handle X, py::handle Y,
             double weight) {
            const Eigen::MatrixXd x = ToRealMatrix(X, "X", p.k(), p.k());
            const Eigen::MatrixXd y = ToRealMatrix(Y, "Y", p.k(), p.k());
            p.AddOperatorCommutativity(name, x, y, weight);
          },
          py::arg("name"), py::arg("X"), py::arg("Y"), py::arg("weight") = 1.0,
          "||C X - Y C||^2, X and Y k x k.")
      .def("remove_term", &FunctionalMapProblem::RemoveTerm, py::arg("name"))
      .def("set_weight", &FunctionalMapProblem::SetWeight, py::arg("name"), py::arg("weight"))
      .def("weight", &FunctionalMapProblem::Weight, py::arg("name"))
      .def("has_term", &FunctionalMapProblem::HasTerm, py::arg("name"))
      .def_property_readonly("term_names", &FunctionalMapProblem::TermNames)
      .def(
          "term_kind",
          [](const FunctionalMapProblem& p, const std::string& name) {
            return p.Term(name).kind();
          },
          py::arg("name"))
      .def(
          "evaluate",
          [](const FunctionalMapProblem& p, py::handle C) {
            const Eigen::MatrixXd c = ToRealMatrix(C, "C", p.k(), p.k());
            Eigen::MatrixXd g;
            const double f = p.Evaluate(c, &g);
            return py::make_tuple(f, ToNumpy(g));
          },
          py::arg("C"), "(f(C), df/dC).")
      .def(
          "breakdown",
          [](const FunctionalMapProblem& p, py::handle C) {
            return BreakdownList(p.Breakdown(ToRealMatrix(C, "C", p.k(), p.k())));
          },
          py::arg("C"), "Every term's value at C: [{name, kind, weight, value, weighted}].")
      .def("truncated", &FunctionalMapProblem::Truncated, py::arg("k0"))
      .def("solve", &Solve, py::arg("solver") = SolverName(SolverOptions{}.solver),
           py::arg("start") = py::none(), py::arg("basis") = py::none(), py::arg("determinant") = 0,
           py::arg("max_iterations") = SolverOptions{}.max_iterations,
           py::arg("gradient_tolerance") = SolverOptions{}.gradient_tolerance,
           py::arg("function_tolerance") = SolverOptions{}.function_tolerance,
           py::arg("parameter_tolerance") = SolverOptions{}.parameter_tolerance,
           py::arg("max_seconds") = SolverOptions{}.max_seconds, py::arg("retraction") = "cayley",
           py::arg("zoomout_start_k") = ZoomOutOptions{}.start_k,
           py::arg("zoomout_step") = ZoomOutOptions{}.step,
           py::arg("icp_iterations") = IcpOptions{}.iterations, py::arg("num_samples") = 0,
           py::arg("verbose") = false,
           "Minimises the problem (OptimizeMap); returns (C, stats). Solvers:\n"
           "riemannian-trust-region (default), ceres-lbfgs, ceres-trust-region, wen-yin, ls,\n"
           "ir, zoomout (ir and zoomout need basis=). stats: objective, converged,\n"
           "termination, gradient_norm (relative Riemannian), iterations, seconds, ...")
      .def("__repr__", [](const FunctionalMapProblem& p) {
        std::string s = "<pcofm.FunctionalMapProblem k=" + std::to_string(p.k()) + " terms=[";
        for (const auto& n : p.TermNames()) s += (s.back() == '[' ? "" : ", ") + n;
        return s + "]>";
      });

  m.def("solver_names", [] {
    std::vector<std::string> names;
    for (SolverType t : AllSolverTypes()) names.push_back(SolverName(t));
    return names;
  });
  m.def(
      "project_to_orthogonal",
      [](py::handle M, int determinant) {
        return ToNumpy(ProjectToOrthogonal(ToRealMatrix(M, "M"), determinant));
      },
      py::arg("M"), py::arg("determinant") = 0);
  m.def(
      "orthogonality_error",
      [](py::handle C) {
        const Eigen::MatrixXd c = ToRealMatrix(C, "C");
        if (c.rows() != c.cols()) throw Error("C", "must be square");
        return OrthogonalityError(c);
      },
      py::arg("C"));
  m.def(
      "functional_to_pointwise",
      [](py::handle C, py::handle source_basis, py::handle target_basis) {
        const Eigen::MatrixXd c = ToRealMatrix(C, "C");
        const Eigen::MatrixXd src = ToRealMatrix(source_basis, "source_basis");
        const Eigen::MatrixXd dst =
            target_basis.is_none() ? src : ToRealMatrix(target_basis, "target_basis");
        std::vector<int> T;
        {
          py::gil_scoped_release release;
          T = FunctionalToPointwise(c, src, dst);
        }
        return ToNumpy(T);
      },
      py::arg("C"), py::arg("source_basis"), py::arg("target_basis") = py::none(),
      "T (#V_source) with T[y] = argmin_z ||Phi_target[z] - (Phi_source C^T)[y]|| "
      "(pointwise_map.h).\n"
      "The bases are eigenvector matrices (#V x >= k); target_basis=None: a self-map.");
  m.def(
      "pointwise_to_functional",
      [](py::handle preimage, py::handle source_basis, py::handle target_weights,
         py::handle target_basis, int k) {
        const Eigen::MatrixXd src = ToRealMatrix(source_basis, "source_basis");
        const Eigen::MatrixXd dst =
            target_basis.is_none() ? src : ToRealMatrix(target_basis, "target_basis");
        const Eigen::VectorXd w = ToRealVector(target_weights, "target_weights", dst.rows());
        const std::vector<int> S = ToIndices(preimage, "preimage", src.rows(), false, dst.rows());
        return ToNumpy(PointwiseToFunctional(S, src, dst, w, k));
      },
      py::arg("preimage"), py::arg("source_basis"), py::arg("target_weights"),
      py::arg("target_basis") = py::none(), py::arg("k") = 0,
      "C = Phi_target^T diag(w) P Phi_source with P(x, preimage[x]) = 1 (for an involution pass "
      "T).");
}

}  // namespace pcofm::python
