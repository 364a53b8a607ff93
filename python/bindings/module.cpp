// The _core extension module: one flat module, bound per concept in bind_<concept>.cpp.
#include <pybind11/pybind11.h>

#include <fmcwnet/core.hpp>

namespace py = pybind11;

namespace fmcwnet::python {
void bind_calibration(py::module_& m);
void bind_detection(py::module_& m);
}  // namespace fmcwnet::python

PYBIND11_MODULE(_core, m) {
  m.doc() = "fmcwnet C++ core (Eigen, FFTW, GeographicLib). Use the fmcwnet package, not this module.";
  m.attr("__version__") = fmcwnet::version();
  fmcwnet::python::bind_calibration(m);
  fmcwnet::python::bind_detection(m);
}
