// The extension module pcofm._pcofm. The public Python API is python/pcofm/
// __init__.py, which wraps these functions (keyword options, scipy.sparse).
//
// Conventions:
//  - arrays in, arrays out: every input goes through convert.h (validated and
//    copied before the GIL is released), every output is a new numpy array;
//  - pcofm::Error becomes pcofm.Error (a subclass of ValueError) with the same
//    message "subject: problem", and attributes .subject and .problem;
//  - every call that can take long releases the GIL while the library works;
//  - options are the dotted names of pcofm/symmetry/options.h, passed in as JSON text
//    (nested or flat, as an options file), so names, parsing and error
//    messages are the library's own.
#include <pybind11/pybind11.h>

#include <exception>

#include "bindings.h"
#include "pcofm/error.h"

namespace py = pybind11;

#ifdef PCOFM_HAVE_OPENBLAS
extern "C" void openblas_set_num_threads(int);
#endif

PYBIND11_MODULE(_pcofm, m) {
#ifdef PCOFM_HAVE_OPENBLAS
  openblas_set_num_threads(1);  // as the CLI (app/main.cpp): the stages use the cores
#endif
  m.doc() = "pcofm: global intrinsic reflectional symmetry of triangle meshes (C++ core)";

  // pcofm.Error(ValueError), with .subject and .problem.
  static py::handle error_type =
      py::exception<pcofm::Error>(m, "Error", PyExc_ValueError).release();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const pcofm::Error& e) {
      py::object exc = py::reinterpret_borrow<py::object>(error_type)(e.what());
      exc.attr("subject") = e.subject();
      exc.attr("problem") = e.problem();
      PyErr_SetObject(error_type.ptr(), exc.ptr());
    }
  });

  pcofm::python::BindGeometry(m);
  pcofm::python::BindMaps(m);
  pcofm::python::BindPipeline(m);
}
