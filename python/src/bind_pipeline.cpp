// Options (options.h), PrepareShape / DetectSymmetry (pipeline.h) and the
// JSON report (report.h).
#include <pybind11/stl.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "bindings.h"
#include "convert.h"
#include "pcofm/error.h"
#include "pcofm/symmetry/options.h"
#include "pcofm/symmetry/pipeline.h"
#include "pcofm/tools/report.h"

namespace pcofm::python {
namespace {

// Thrown out of the progress callback to stop the pipeline when Python has an
// error to raise (an exception in the callback, or Ctrl-C); the error itself
// is kept in Progress and restored once the GIL is held again.
struct Interrupted {};

class Progress {
 public:
  explicit Progress(py::object callback) : callback_(std::move(callback)) {}
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // The DetectOptions::progress of one run: checks for Ctrl-C at every stage
  // end and calls the user's callback(stage, seconds), with the GIL held.
  std::function<void(const std::string&, double)> Function() {
    return [this](const std::string& stage, double seconds) {
      py::gil_scoped_acquire gil;
      if (type_ != nullptr) throw Interrupted{};
      if (PyErr_CheckSignals() == 0) {
        if (callback_.is_none()) return;
        try {
          callback_(stage, seconds);
          return;
        } catch (py::error_already_set& e) {
          e.restore();
        }
      }
      PyErr_Fetch(&type_, &value_, &trace_);
      throw Interrupted{};
    };
  }
  // With the GIL held: raise the kept error.
  [[noreturn]] void Raise() {
    PyErr_Restore(type_, value_, trace_);
    type_ = value_ = trace_ = nullptr;
    throw py::error_already_set();
  }

 private:
  py::object callback_;
  PyObject* type_ = nullptr;
  PyObject* value_ = nullptr;
  PyObject* trace_ = nullptr;
};

// A DetectSymmetry result with what its report needs.
struct Result {
  SymmetryResult result;
  DetectOptions options;  // progress cleared
  ReportInput input;

  std::string ReportJson(int indent) const {
    return SymmetryReportJson(result, options, input, indent);
  }
};

py::object JsonLoads(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}

std::unique_ptr<Result> RunDetect(const PreparedShape* prepared, const Mesh* mesh,
                                  const std::string& options_json, py::object progress,
                                  const std::string& input_path) {
  DetectOptions o = OptionsFromJson(options_json);
  Progress p(std::move(progress));
  o.progress = p.Function();
  auto r = std::make_unique<Result>();
  try {
    py::gil_scoped_release release;
    r->result = prepared ? DetectSymmetry(*prepared, o) : DetectSymmetry(*mesh, o);
  } catch (const Interrupted&) {
    p.Raise();
  }
  o.progress = nullptr;
  r->options = o;
  r->input.path = input_path;
  r->input.num_vertices = prepared ? prepared->input_vertices : mesh->num_vertices();
  r->input.num_faces =
      prepared ? static_cast<int>(prepared->cleaned.mesh.F.rows()) : mesh->num_faces();
  return r;
}

}  // namespace

DetectOptions OptionsFromJson(const std::string& json) {
  DetectOptions o;
  if (!json.empty()) ParseDetectOptions(json, "options", false, &o);
  return o;
}

void BindPipeline(py::module_& m) {
  m.def(
      "list_options",
      [] {
        py::list out;
        for (const auto& o : ListDetectOptions()) {
          py::dict d;
          d["name"] = o.name;
          d["type"] = o.type;
          d["default"] = o.default_value;
          d["description"] = o.description;
          d["range"] = o.range;
          out.append(d);
        }
        return out;
      },
      "Every option of detect_symmetry: [{name, type, default, description, range}], in a "
      "stable order.");
  m.def(
      "_paper_options_json", [] { return DetectOptionsToJson(DetectOptions::Paper(), -1); },
      "DetectOptions::Paper() as JSON: Algorithm 1 as published.");
  m.def(
      "_options_json",
      [](const std::string& options, int indent) {
        return DetectOptionsToJson(OptionsFromJson(options), indent);
      },
      py::arg("options"), py::arg("indent") = 2);

  py::class_<PreparedShape>(m, "PreparedShape",
                            "The cleaned, unit-area mesh with its basis and descriptors "
                            "(PrepareShape): the expensive first stages, reusable by "
                            "detect_symmetry runs that change only later options.")
      .def_property_readonly("V", [](const PreparedShape& s) { return ToNumpy(s.V); })
      .def_property_readonly("F", [](const PreparedShape& s) { return ToNumpy(s.F); })
      .def_property_readonly("scale", [](const PreparedShape& s) { return s.scale; })
      .def_property_readonly("basis", [](const PreparedShape& s) { return s.basis; })
      .def_property_readonly("hks", [](const PreparedShape& s) { return ToNumpy(s.hks); })
      .def_property_readonly("wks", [](const PreparedShape& s) { return ToNumpy(s.wks); })
      .def_property_readonly("agd", [](const PreparedShape& s) { return ToNumpy(s.agd.agd); })
      .def_property_readonly("agd_sources",
                             [](const PreparedShape& s) { return ToNumpy(s.agd.sources); })
      .def_property_readonly("sdf", [](const PreparedShape& s) { return ToNumpy(s.sdf); })
      .def_property_readonly("max_geodesic_distance",
                             [](const PreparedShape& s) { return s.max_geodesic_distance; })
      .def_property_readonly("new_to_old",
                             [](const PreparedShape& s) { return ToNumpy(s.cleaned.new_to_old); })
      .def_property_readonly("old_to_new",
                             [](const PreparedShape& s) { return ToNumpy(s.cleaned.old_to_new); })
      .def_property_readonly("timings", [](const PreparedShape& s) {
        std::vector<std::pair<std::string, double>> t;
        for (const auto& x : s.timings) t.emplace_back(x.name, x.seconds);
        return t;
      });
  m.def(
      "_prepare_shape",
      [](py::handle V, py::handle F, const std::string& options) {
        const Mesh mesh = ToMesh(V, F);
        const DetectOptions o = OptionsFromJson(options);
        py::gil_scoped_release release;
        return std::make_unique<PreparedShape>(PrepareShape(mesh, o));
      },
      py::arg("V"), py::arg("F"), py::arg("options"));

  py::class_<Result>(m, "SymmetryResult", "The outcome of detect_symmetry (pipeline.h).")
      .def_property_readonly(
          "vertex_map", [](const Result& r) { return ToNumpy(r.result.vertex_map); },
          "#V int32: T[v] = the mirror vertex of v (input numbering).")
      .def_property_readonly(
          "functional_map", [](const Result& r) { return ToNumpy(r.result.C2); },
          "k x k: C2, the final functional map (in the eigenbasis of the cleaned mesh).")
      .def_property_readonly("C1", [](const Result& r) { return ToNumpy(r.result.C1); })
      .def_property_readonly("C2", [](const Result& r) { return ToNumpy(r.result.C2); })
      .def_property_readonly(
          "pairs", [](const Result& r) { return ToNumpy(r.result.pairs.pairs); },
          "#P1 x 2 int32: the symmetric point pairs of step 1.2 (input numbering).")
      .def_property_readonly(
          "stationary", [](const Result& r) { return ToNumpy(r.result.pairs.stationary); },
          "Vertices of the invariant set that map to themselves.")
      .def_property_readonly(
          "voted_pairs",
          [](const Result& r) {
            std::vector<std::pair<int, int>> p;
            for (const auto& q : r.result.voted_pairs) p.emplace_back(q.source, q.target);
            return ToNumpy(p);
          },
          "#P2 x 2 int32: the pairs the electors voted for (step 2.1).")
      .def_property_readonly("invariant_set",
                             [](const Result& r) { return ToNumpy(r.result.invariant_set.points); })
      .def_property_readonly("path", [](const Result& r) { return r.result.path; })
      .def_property_readonly(
          "refined", [](const Result& r) { return r.result.refined; },
          "whether the map is ZoomOut's (False: the unrefined C2's verified better)")
      .def_property_readonly("confidence", [](const Result& r) { return r.result.confidence; })
      .def_property_readonly("reliable", [](const Result& r) { return r.result.reliable; })
      .def_property_readonly("objective", [](const Result& r) { return r.result.objective; })
      .def_property_readonly("orthogonality_error",
                             [](const Result& r) { return r.result.orthogonality_error; })
      .def_property_readonly("involution_rate",
                             [](const Result& r) { return r.result.involution_rate; })
      .def_property_readonly("distortion", [](const Result& r) { return r.result.distortion; })
      .def_property_readonly("worst_distortion",
                             [](const Result& r) { return r.result.worst_distortion; })
      .def_property_readonly(
          "symmetries",
          [](const Result& r) {
            py::list out;
            for (const FoundSymmetry& f : r.result.symmetries) {
              py::dict d;
              d["source"] = f.source;
              d["vertex_map"] = ToNumpy(f.vertex_map);
              d["functional_map"] = ToNumpy(f.C);
              d["pairs"] = ToNumpy(f.pairs);
              d["confidence"] = f.confidence;
              d["reliable"] = f.reliable;
              d["involution_rate"] = f.involution_rate;
              d["distortion"] = f.distortion;
              d["worst_distortion"] = f.worst_distortion;
              d["orientation_reversal"] = f.orientation_reversal;
              out.append(d);
            }
            return out;
          },
          "max_symmetries > 1: the distinct reflections found, most confident first, as "
          "dicts (source, vertex_map, functional_map, pairs, confidence, reliable, "
          "involution_rate, distortion, orientation_reversal); [] otherwise.")
      .def_property_readonly(
          "repairs", [](const Result& r) { return r.result.repairs; },
          "what the clean-up repaired in the input, one line each")
      .def_property_readonly(
          "warnings", [](const Result& r) { return r.result.warnings; },
          "what the input lacked that a stage needed, and what ran instead (e.g. no SDF ray "
          "hit a flat sheet), one line each")
      .def_property_readonly("max_geodesic_distance",
                             [](const Result& r) { return r.result.max_geodesic_distance; })
      .def_property_readonly("timings",
                             [](const Result& r) {
                               std::vector<std::pair<std::string, double>> t;
                               for (const auto& x : r.result.timings)
                                 t.emplace_back(x.name, x.seconds);
                               return t;
                             })
      .def_property_readonly(
          "report", [](const Result& r) { return JsonLoads(r.ReportJson(-1)); },
          "The JSON report of the CLI's --report, as a dict (report.h).")
      .def("report_json", &Result::ReportJson, py::arg("indent") = 2)
      .def("__repr__", [](const Result& r) {
        return "<pcofm.SymmetryResult path=" + r.result.path +
               " vertices=" + std::to_string(r.result.vertex_map.size()) +
               " confidence=" + std::to_string(r.result.confidence) + ">";
      });

  m.def(
      "_detect_symmetry",
      [](py::handle V, py::handle F, const std::string& options, py::object progress,
         const std::string& input_path) {
        const Mesh mesh = ToMesh(V, F);
        return RunDetect(nullptr, &mesh, options, std::move(progress), input_path);
      },
      py::arg("V"), py::arg("F"), py::arg("options"), py::arg("progress"), py::arg("input_path"));
  m.def(
      "_detect_symmetry_prepared",
      [](const PreparedShape& shape, const std::string& options, py::object progress) {
        return RunDetect(&shape, nullptr, options, std::move(progress), "");
      },
      py::arg("shape"), py::arg("options"), py::arg("progress"));
}

}  // namespace pcofm::python
