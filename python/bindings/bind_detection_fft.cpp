// FFT chain, CFAR, CRB, refinement and zoom-mode bindings (Waveform, Detection, DetectionResult and
// MusicOptions are bound in bind_detection.cpp). Cubes: numpy complex64 / complex128 (L, P, N).
// Heavy calls release the GIL.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <fmcwnet/core/angles.hpp>
#include <fmcwnet/core/error.hpp>
#include <fmcwnet/detection/cfar.hpp>
#include <fmcwnet/detection/crb.hpp>
#include <fmcwnet/detection/fft_chain.hpp>
#include <fmcwnet/detection/range_doppler.hpp>
#include <fmcwnet/detection/refine.hpp>
#include <fmcwnet/detection/zoom.hpp>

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

template <typename T>
py::array_t<T> array_of(const std::vector<T>& v, std::vector<py::ssize_t> shape) {
  py::array_t<T> a(shape);
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

}  // namespace

void bind_detection_fft(py::module_& m) {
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
               [](const RangeDopplerOptions& map, const CfarOptions& cfar, bool coupling,
                  int max_detections) { return FftOptions{map, cfar, coupling, max_detections}; }),
           py::arg("map") = RangeDopplerOptions(), py::arg("cfar") = CfarOptions(),
           py::arg("range_doppler_coupling") = false, py::arg("max_detections") = 0)
      .def_readwrite("map", &FftOptions::map)
      .def_readwrite("cfar", &FftOptions::cfar)
      .def_readwrite("range_doppler_coupling", &FftOptions::range_doppler_coupling)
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

  m.def(
      "detect_fft",
      [](const py::object& cube, const Waveform& w, const FftOptions& o) {
        return with_cube(cube, [&](auto v) { return detect_fft(v, w, o); });
      },
      py::arg("cube"), py::arg("waveform"), py::arg("options") = FftOptions(),
      "The conventional chain: range-Doppler map, CFAR, clusters, off-grid peaks, phase-comparison "
      "azimuth.");

  py::class_<CrbResult>(m, "CrbResult",
                        "Cramer-Rao standard deviations (inf on an axis with one sample).")
      .def_readonly("range_m", &CrbResult::range_m)
      .def_readonly("velocity_mps", &CrbResult::velocity_mps)
      .def_readonly("azimuth_rad", &CrbResult::azimuth_rad)
      .def_property_readonly("azimuth_deg",
                             [](const CrbResult& r) { return rad_to_deg(r.azimuth_rad); });
  m.def("crb", &crb, py::arg("waveform"), py::arg("target"), py::arg("snr_db"),
        py::arg("coupling") = false,
        "CRB of one target's range, radial velocity and azimuth; snr_db per sample and element "
        "(|a|^2 / noise).");

  py::class_<RefineOptions>(m, "RefineOptions",
                            "Full-data likelihood refinement (Newton + cyclic RELAX).")
      .def(py::init([](int max_sweeps, int newton_iterations, double tolerance_bins,
                       bool remove_chirp_mean, bool coupling, double merge_bins, double min_snr_db,
                       int threads) {
             return RefineOptions{max_sweeps, newton_iterations, tolerance_bins, remove_chirp_mean,
                                  coupling,   merge_bins,        min_snr_db,     threads};
           }),
           py::arg("max_sweeps") = 50, py::arg("newton_iterations") = 20,
           py::arg("tolerance_bins") = 1e-6, py::arg("remove_chirp_mean") = false,
           py::arg("range_doppler_coupling") = false, py::arg("merge_bins") = 0.25,
           py::arg("min_snr_db") = 13.0, py::arg("threads") = 1)
      .def_readwrite("max_sweeps", &RefineOptions::max_sweeps)
      .def_readwrite("newton_iterations", &RefineOptions::newton_iterations)
      .def_readwrite("tolerance_bins", &RefineOptions::tolerance_bins)
      .def_readwrite("remove_chirp_mean", &RefineOptions::remove_chirp_mean)
      .def_readwrite("range_doppler_coupling", &RefineOptions::range_doppler_coupling)
      .def_readwrite("merge_bins", &RefineOptions::merge_bins)
      .def_readwrite("min_snr_db", &RefineOptions::min_snr_db)
      .def_readwrite("threads", &RefineOptions::threads);
  py::class_<RefineResult>(m, "RefineResult")
      .def_readonly("detections", &RefineResult::detections)
      .def_property_readonly("amplitudes",
                             [](const RefineResult& r) {
                               return array_of(r.amplitudes,
                                               {static_cast<py::ssize_t>(r.amplitudes.size())});
                             })
      .def_property_readonly("tones",
                             [](const RefineResult& r) {
                               std::vector<double> t;
                               for (const NormalizedTone& x : r.tones)
                                 t.insert(t.end(), {x.fast, x.slow, x.spatial});
                               return array_of(t, {static_cast<py::ssize_t>(r.tones.size()), 3});
                             })
      .def_property_readonly("snr_db",
                             [](const RefineResult& r) {
                               return array_of(r.snr_db,
                                               {static_cast<py::ssize_t>(r.snr_db.size())});
                             })
      .def_readonly("noise_power", &RefineResult::noise_power)
      .def_readonly("sweeps", &RefineResult::sweeps);
  m.def(
      "refine",
      [](const py::object& cube, const Waveform& w, const std::vector<Detection>& initial,
         const RefineOptions& o) {
        return with_cube(cube, [&](auto v) { return refine(v, w, initial, o); });
      },
      py::arg("cube"), py::arg("waveform"), py::arg("initial"),
      py::arg("options") = RefineOptions(),
      "Maximizes the full-data likelihood of every initial target jointly (cyclic RELAX of 3D "
      "periodograms).");
  m.def(
      "refine",
      [](const py::object& cube, const Waveform& w, const DetectionResult& initial,
         const RefineOptions& o) {
        return with_cube(cube, [&](auto v) { return refine(v, w, initial.detections, o); });
      },
      py::arg("cube"), py::arg("waveform"), py::arg("initial"),
      py::arg("options") = RefineOptions());

  py::class_<ZoomOptions>(m, "ZoomOptions",
                          "Zoom mode: coarse CFAR, zoomed MUSIC per cell, full-data refinement.")
      .def(py::init<>())
      .def_readwrite("coarse", &ZoomOptions::coarse)
      .def_readwrite("music", &ZoomOptions::music)
      .def_readwrite("range_decimation", &ZoomOptions::range_decimation)
      .def_readwrite("doppler_decimation", &ZoomOptions::doppler_decimation)
      .def_readwrite("snapshot_ratio", &ZoomOptions::snapshot_ratio)
      .def_readwrite("stopband_db", &ZoomOptions::stopband_db)
      .def_readwrite("max_cells", &ZoomOptions::max_cells)
      .def_readwrite("max_peaks_per_cell", &ZoomOptions::max_peaks_per_cell)
      .def_readwrite("refine", &ZoomOptions::refine)
      .def(
          "plan",
          [](const ZoomOptions& o, const Waveform& w) {
            const ZoomPlan p = plan_zoom(w.samples_per_chirp, w.chirps_per_frame, w.elements(), o);
            py::dict d;
            d["range_decimation"] = p.fast.factor;
            d["range_taps"] = p.fast.taps;
            d["range_samples"] = p.fast.outputs;
            d["doppler_decimation"] = p.slow.factor;
            d["doppler_taps"] = p.slow.taps;
            d["doppler_chirps"] = p.slow.outputs;
            return d;
          },
          py::arg("waveform"), "The window decimations chosen for this waveform (plan_zoom).");
  m.def(
      "detect_zoom",
      [](const py::object& cube, const Waveform& w, const ZoomOptions& o) {
        return with_cube(cube, [&](auto v) { return detect_zoom(v, w, o); });
      },
      py::arg("cube"), py::arg("waveform"), py::arg("options") = ZoomOptions(),
      "Zoom mode: CFAR cells, band-pass + decimation per cell, 3D smoothed MUSIC on each window, "
      "refinement.");
  m.def(
      "detect_zoom",
      [](const py::object& cube, const Waveform& w, const MusicOptions& o) {
        return with_cube(cube, [&](auto v) { return detect_zoom(v, w, o); });
      },
      py::arg("cube"), py::arg("waveform"), py::arg("options"));
}

}  // namespace fmcwnet::python
