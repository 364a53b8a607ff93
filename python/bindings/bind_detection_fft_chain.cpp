// The conventional front end: range-Doppler map, CFAR and the FFT chain (Waveform, Detection and
// DetectionResult are bound in bind_detection.cpp). Cubes: numpy complex64 / complex128 (L, P, N).
// Heavy calls release the GIL.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <fmcwnet/core/angles.hpp>
#include <fmcwnet/core/error.hpp>
#include <fmcwnet/detection/cfar.hpp>
#include <fmcwnet/detection/fft_chain.hpp>
#include <fmcwnet/detection/range_doppler.hpp>

#include "array_out.hpp"
#include "cube_arg.hpp"

#include <complex>
#include <string>
#include <vector>

namespace py = pybind11;

namespace fmcwnet::python {
namespace {

using namespace fmcwnet::detection;

const char* window_name(Window w) {
  switch (w) {
    case Window::kRectangular:
      return "rectangular";
    case Window::kHann:
      return "hann";
    case Window::kHamming:
      return "hamming";
    case Window::kBlackman:
      return "blackman";
  }
  return "hann";
}
Window window_of(const std::string& s) {
  if (s == "rectangular" || s == "none") return Window::kRectangular;
  if (s == "hann") return Window::kHann;
  if (s == "hamming") return Window::kHamming;
  FMCWNET_REQUIRE(
      s == "blackman",
      "window must be 'hann', 'hamming', 'blackman' or 'rectangular' ('none'), got '" << s << "'");
  return Window::kBlackman;
}
CfarKind cfar_kind_of(const std::string& s) {
  FMCWNET_REQUIRE(s == "ca" || s == "os", "cfar.kind must be 'ca' or 'os', got '" << s << "'");
  return s == "ca" ? CfarKind::kCellAveraging : CfarKind::kOrderedStatistic;
}

}  // namespace

void bind_detection_fft_chain(py::module_& m) {
  py::class_<RangeDopplerOptions>(
      m, "RangeDopplerOptions",
      "Windowed, zero-padded range and Doppler FFTs, summed over the elements.")
      .def(py::init([](const std::string& range_window, const std::string& doppler_window,
                       int range_padding, int doppler_padding, bool remove_chirp_mean) {
             RangeDopplerOptions o;
             o.range_window = window_of(range_window);
             o.doppler_window = window_of(doppler_window);
             o.range_padding = range_padding;
             o.doppler_padding = doppler_padding;
             o.remove_chirp_mean = remove_chirp_mean;
             return o;
           }),
           py::arg("range_window") = "hann", py::arg("doppler_window") = "hann",
           py::arg("range_padding") = 1, py::arg("doppler_padding") = 1,
           py::arg("remove_chirp_mean") = false)
      .def_property(
          "range_window", [](const RangeDopplerOptions& o) { return window_name(o.range_window); },
          [](RangeDopplerOptions& o, const std::string& s) { o.range_window = window_of(s); })
      .def_property(
          "doppler_window",
          [](const RangeDopplerOptions& o) { return window_name(o.doppler_window); },
          [](RangeDopplerOptions& o, const std::string& s) { o.doppler_window = window_of(s); })
      .def_readwrite("range_padding", &RangeDopplerOptions::range_padding)
      .def_readwrite("doppler_padding", &RangeDopplerOptions::doppler_padding)
      .def_readwrite("remove_chirp_mean", &RangeDopplerOptions::remove_chirp_mean);

  py::class_<CfarOptions>(m, "CfarOptions",
                          "2D CA-/OS-CFAR on the range-Doppler map (Doppler wraps).")
      .def(py::init([](const std::string& kind, int guard_range, int guard_doppler, int train_range,
                       int train_doppler, double pfa, double os_rank_fraction, int threads) {
             CfarOptions o;
             o.kind = cfar_kind_of(kind);
             o.guard_range = guard_range;
             o.guard_doppler = guard_doppler;
             o.train_range = train_range;
             o.train_doppler = train_doppler;
             o.pfa = pfa;
             o.os_rank_fraction = os_rank_fraction;
             o.threads = threads;
             return o;
           }),
           py::arg("kind") = "ca", py::arg("guard_range") = 2, py::arg("guard_doppler") = 2,
           py::arg("train_range") = 8, py::arg("train_doppler") = 4, py::arg("pfa") = 1e-6,
           py::arg("os_rank_fraction") = 0.75, py::arg("threads") = 0)
      .def_property(
          "kind",
          [](const CfarOptions& o) { return o.kind == CfarKind::kCellAveraging ? "ca" : "os"; },
          [](CfarOptions& o, const std::string& s) { o.kind = cfar_kind_of(s); })
      .def_readwrite("guard_range", &CfarOptions::guard_range)
      .def_readwrite("guard_doppler", &CfarOptions::guard_doppler)
      .def_readwrite("train_range", &CfarOptions::train_range)
      .def_readwrite("train_doppler", &CfarOptions::train_doppler)
      .def_readwrite("pfa", &CfarOptions::pfa)
      .def_readwrite("os_rank_fraction", &CfarOptions::os_rank_fraction)
      .def_readwrite("threads", &CfarOptions::threads);

  py::class_<FftOptions>(m, "FftOptions",
                         "The conventional chain: range-Doppler map, CFAR, phase comparison.")
      .def(py::init(
               [](const RangeDopplerOptions& map, const CfarOptions& cfar, int max_detections) {
                 return FftOptions{map, cfar, max_detections};
               }),
           py::arg("map") = RangeDopplerOptions(), py::arg("cfar") = CfarOptions(),
           py::arg("max_detections") = 0)
      .def_readwrite("map", &FftOptions::map)
      .def_readwrite("cfar", &FftOptions::cfar)
      .def_readwrite("max_detections", &FftOptions::max_detections);

  py::class_<RangeDopplerMap>(m, "RangeDopplerMap",
                              "Range-Doppler spectra per element and the summed power map.")
      .def_readonly("elements", &RangeDopplerMap::elements)
      .def_readonly("doppler_bins", &RangeDopplerMap::doppler_bins)
      .def_readonly("range_bins", &RangeDopplerMap::range_bins)
      .def_readonly("valid_range_bins", &RangeDopplerMap::valid_range_bins)
      .def_readonly("coherent_gain", &RangeDopplerMap::coherent_gain)
      .def_readonly("noise_gain", &RangeDopplerMap::noise_gain)
      .def_property_readonly("power",
                             [](const RangeDopplerMap& r) {
                               return array_of(r.power, {r.doppler_bins, r.range_bins});
                             })
      .def_property_readonly("spectrum",
                             [](const RangeDopplerMap& r) {
                               return array_of(r.spectrum,
                                               {r.elements, r.doppler_bins, r.range_bins});
                             })
      .def(
          "range_m",
          [](const RangeDopplerMap& r, const Waveform& w) {
            std::vector<double> v(r.range_bins);
            for (int k = 0; k < r.range_bins; ++k)
              v[k] =
                  r.fast_cycles(k) * w.sample_rate_hz * kSpeedOfLight / (2.0 * w.slope_hz_per_s());
            return array_of(v, {r.range_bins});
          },
          py::arg("waveform"), "(N_fft,) range of each column, f_b = 2 S R / c (no coupling).")
      .def(
          "radial_velocity_mps",
          [](const RangeDopplerMap& r, const Waveform& w) {
            std::vector<double> v(r.doppler_bins);
            for (int i = 0; i < r.doppler_bins; ++i)
              v[i] = 0.5 * r.slow_cycles(i) / w.chirp_interval_s * w.wavelength_m();
            return array_of(v, {r.doppler_bins});
          },
          py::arg("waveform"), "(P_fft,) radial velocity of each row (centred: row P_fft/2 is 0).");

  m.def(
      "range_doppler_map",
      [](const py::object& cube, const Waveform& w, const RangeDopplerOptions& o) {
        return with_cube(cube, [&](auto v) { return range_doppler_map(v, w, o); });
      },
      py::arg("cube"), py::arg("waveform"), py::arg("options") = RangeDopplerOptions(),
      "Windowed range and Doppler FFTs of an (L, P, N) cube; power = sum over elements (for plots "
      "and CFAR).");

  py::class_<CfarPeak>(m, "CfarPeak")
      .def_readonly("doppler_bin", &CfarPeak::doppler_bin)
      .def_readonly("range_bin", &CfarPeak::range_bin)
      .def_readonly("doppler_index", &CfarPeak::doppler_index)
      .def_readonly("range_index", &CfarPeak::range_index)
      .def_readonly("power", &CfarPeak::power)
      .def_readonly("threshold", &CfarPeak::threshold)
      .def_readonly("cells", &CfarPeak::cells);
  m.def(
      "cfar",
      [](const RangeDopplerMap& map, const CfarOptions& o) {
        CfarResult r;
        {
          py::gil_scoped_release release;
          r = cfar(map, o);
        }
        py::dict out;
        const std::vector<py::ssize_t> shape{map.doppler_bins, map.range_bins};
        py::array_t<bool> det(shape);
        for (std::size_t i = 0; i < r.detected.size(); ++i)
          det.mutable_data()[i] = r.detected[i] != 0;
        out["detected"] = det;
        out["threshold"] = array_of(r.threshold, shape);
        out["peaks"] = py::cast(r.peaks);
        return out;
      },
      py::arg("map"), py::arg("options") = CfarOptions(),
      "CFAR on a RangeDopplerMap: {'detected': bool (P_fft, N_fft), 'threshold': (P_fft, N_fft) (0 "
      "outside the "
      "valid range bins), 'peaks': [CfarPeak] one per cluster, strongest first}.");
}

}  // namespace fmcwnet::python
