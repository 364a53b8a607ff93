// The _core extension module: one flat module, bound per concept in bind_<concept>.cpp.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <fmcwnet/core.hpp>
#include <fmcwnet/core/error.hpp>
#include <fmcwnet/core/limits.hpp>

namespace py = pybind11;

namespace fmcwnet::python {
void bind_calibration(py::module_& m);        // bind_calibration.cpp (paper method, simulation)
void bind_calibration_batch(py::module_& m);  // bind_calibration_batch.cpp (batch ML solve)
void bind_detection(py::module_& m);          // bind_detection.cpp (MUSIC, simulation)
void bind_detection_fft_chain(py::module_& m);  // bind_detection_fft_chain.cpp (range-Doppler, CFAR)
void bind_detection_refinement(py::module_& m);  // bind_detection_refinement.cpp (CRB, refine, zoom)
void bind_tracking(py::module_& m);              // bind_tracking.cpp (per-radar tracker)
void bind_detector(py::module_& m);             // bind_detector.cpp (the streaming Detector)
}  // namespace fmcwnet::python

PYBIND11_MODULE(_core, m) {
  m.doc() = "fmcwnet C++ core (Eigen, FFTW, GeographicLib). Use the fmcwnet package, not this module.";
  m.attr("__version__") = fmcwnet::version();
  m.def("wrap_angle", py::vectorize([](double a) { return fmcwnet::wrap_angle(a); }), py::arg("a"),
        "Angle(s) in radians wrapped to (-pi, pi] (the one wrap of docs/conventions.md): a float for a "
        "float, else an array.");
  m.attr("MEMORY_BUDGET_BYTES") = fmcwnet::kMemoryBudgetBytes;  // fmcwnet/core/limits.hpp
  m.def("require_plots", &fmcwnet::require_plots, py::arg("duration_s"), py::arg("total_rate_hz"),
        py::arg("source") = "options", py::arg("field") = "scan_rate_hz",
        "fmcwnet.InputError unless the flight's plots fit the core's budget (MAX_PLOTS).");
  m.attr("MAX_PLOTS") = fmcwnet::kMaxPlots;
  // fmcwnet::InvalidInput -> fmcwnet.InputError (a ValueError) with the structured fields:
  // .reason, .source (the core's name: "plots", "sites", "options", ...), .index (0-based) and
  // .field; the Python layer adds file names and rows (fmcwnet.errors.InputError.located).
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const fmcwnet::InvalidInput& e) {
      py::object cls = py::module_::import("fmcwnet.errors").attr("InputError");
      py::object none = py::none();
      py::object err = cls(e.reason(), py::arg("source") = e.source().empty() ? none : py::str(e.source()),
                           py::arg("index") = e.index() < 0 ? none : py::int_(e.index()),
                           py::arg("field") = e.field().empty() ? none : py::str(e.field()));
      PyErr_SetObject(cls.ptr(), err.ptr());
    }
  });
  fmcwnet::python::bind_calibration(m);
  fmcwnet::python::bind_calibration_batch(m);
  fmcwnet::python::bind_detection(m);
  fmcwnet::python::bind_detection_fft_chain(m);
  fmcwnet::python::bind_detection_refinement(m);
  fmcwnet::python::bind_tracking(m);
  fmcwnet::python::bind_detector(m);
}
