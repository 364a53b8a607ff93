// The _core extension module: one flat module, bound per concept in bind_<concept>.cpp.
#include <pybind11/pybind11.h>

#include <fmcwnet/core.hpp>

namespace py = pybind11;

namespace fmcwnet::python {
void bind_calibration(py::module_& m);        // bind_calibration.cpp (paper method, simulation)
void bind_calibration_batch(py::module_& m);  // bind_calibration_batch.cpp (batch ML solve)
void bind_detection(py::module_& m);          // bind_detection.cpp (MUSIC, simulation)
void bind_detection_fft_chain(py::module_& m);  // bind_detection_fft_chain.cpp (range-Doppler, CFAR)
void bind_detection_refinement(py::module_& m);  // bind_detection_refinement.cpp (CRB, refine, zoom)
void bind_tracking(py::module_& m);              // bind_tracking.cpp (per-radar tracker)
void bind_detector(py::module_& m);              // bind_detector.cpp (the streaming Detector)
}  // namespace fmcwnet::python

PYBIND11_MODULE(_core, m) {
  m.doc() = "fmcwnet C++ core (Eigen, FFTW, GeographicLib). Use the fmcwnet package, not this module.";
  m.attr("__version__") = fmcwnet::version();
  fmcwnet::python::bind_calibration(m);
  fmcwnet::python::bind_calibration_batch(m);
  fmcwnet::python::bind_detection(m);
  fmcwnet::python::bind_detection_fft_chain(m);
  fmcwnet::python::bind_detection_refinement(m);
  fmcwnet::python::bind_tracking(m);
  fmcwnet::python::bind_detector(m);
}
