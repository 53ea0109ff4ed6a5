// The parts of the pcofm._pcofm module, one function per source file.
#pragma once

#include <string>

#include <pybind11/pybind11.h>

#include "pcofm/symmetry/pipeline.h"

namespace pcofm::python {

namespace py = pybind11;

void BindGeometry(py::module_& m);  // bind_geometry.cpp: meshes, shapes, basis, descriptors
void BindMaps(py::module_& m);      // bind_maps.cpp: functional map problems and solvers
void BindPipeline(py::module_& m);  // bind_pipeline.cpp: options and DetectSymmetry

// DetectOptions{} with the options of a JSON text applied (ParseDetectOptions;
// "" or "{}" = the defaults). \throw pcofm::Error(name, problem).
DetectOptions OptionsFromJson(const std::string& json);

}  // namespace pcofm::python
