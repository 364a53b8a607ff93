// The streaming Detector (detector.hpp): constructed once, process(cube) per frame with the GIL
// released. Frames: numpy complex64 / complex128 (L, P, N) or int16 (L, P, N, 2) I/Q pairs; a
// C-contiguous array is read in place (no copy), any other is copied to C order first.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <fmcwnet/core/error.hpp>
#include <fmcwnet/detection/detector.hpp>

#include "cube_arg.hpp"

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>

namespace py = pybind11;

namespace fmcwnet::python {
namespace {

using namespace fmcwnet::detection;

DetectionMethod method_of(const std::string& s) {
  if (s == "music") return DetectionMethod::kMusic;
  if (s == "zoom") return DetectionMethod::kZoom;
  FMCWNET_REQUIRE(s == "fft", "method must be 'music', 'zoom' or 'fft', got '" << s << "'");
  return DetectionMethod::kFft;
}
const char* method_name(DetectionMethod m) {
  switch (m) {
    case DetectionMethod::kMusic:
      return "music";
    case DetectionMethod::kZoom:
      return "zoom";
    case DetectionMethod::kFft:
      return "fft";
  }
  return "zoom";
}

// Python threads may share a Detector: their frames are processed one after the other.
struct SharedDetector {
  Detector detector;
  std::mutex mutex;
};

DetectionResult process(SharedDetector& shared, const py::object& obj) {
  Detector& d = shared.detector;
  FMCWNET_REQUIRE(py::isinstance<py::array>(obj), "cube must be a numpy array");
  const auto arr = py::reinterpret_borrow<py::array>(obj);
  if (arr.dtype().equal(py::dtype::of<std::int16_t>())) {
    FMCWNET_REQUIRE(arr.ndim() == 4 && arr.shape(3) == 2,
                    "an int16 cube must have shape (L, P, N, 2) (I, Q pairs)");
    const auto a = py::array_t<std::int16_t, py::array::c_style>::ensure(obj);
    FMCWNET_REQUIRE(a, "cube could not be read as a C-contiguous array");
    const Int16CubeView v{a.data(), static_cast<int>(a.shape(0)), static_cast<int>(a.shape(1)),
                          static_cast<int>(a.shape(2))};
    py::gil_scoped_release release;
    std::lock_guard<std::mutex> lock(shared.mutex);
    return d.process(v);
  }
  return with_cube(obj, [&](auto v) {
    std::lock_guard<std::mutex> lock(shared.mutex);
    return d.process(v);
  });
}

}  // namespace

void bind_detector(py::module_& m) {
  py::class_<SharedDetector>(m, "Detector",
                       "Streaming detector (detector.hpp): validated and planned once, then "
                       "process(cube) per frame. One frame at a time per Detector.")
      .def(py::init([](const Waveform& w, const std::string& method, const MusicOptions& estimator,
                       const FftOptions& fft, const ZoomOptions& zoom, int threads) {
             DetectorOptions o;
             o.method = method_of(method);
             o.estimator = estimator;
             o.fft = fft;
             o.zoom = zoom;
             o.threads = threads;
             return std::unique_ptr<SharedDetector>(new SharedDetector{Detector(w, o), {}});
           }),
           py::arg("waveform"), py::arg("method") = "zoom", py::arg("estimator") = MusicOptions{},
           py::arg("fft") = FftOptions{}, py::arg("zoom") = ZoomOptions{}, py::arg("threads") = 0)
      .def("process", &process, py::arg("cube"),
           "Detections of one frame: complex64 / complex128 (L, P, N) or int16 (L, P, N, 2).")
      .def_property_readonly(
          "method",
          [](const SharedDetector& d) { return method_name(d.detector.options().method); })
      .def_property_readonly("threads",
                             [](const SharedDetector& d) { return d.detector.options().threads; })
      .def_property_readonly("waveform",
                             [](const SharedDetector& d) { return d.detector.waveform(); });
}

}  // namespace fmcwnet::python
