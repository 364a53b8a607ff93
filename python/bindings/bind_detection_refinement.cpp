// The full-data stages beyond the front end: the Cramer-Rao bound, the likelihood refinement and
// the zoom mode (Waveform, Detection, DetectionResult and MusicOptions are bound in
// bind_detection.cpp). Cubes: numpy complex64 / complex128 (L, P, N). Heavy calls release the GIL.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <fmcwnet/core/angles.hpp>
#include <fmcwnet/core/error.hpp>
#include <fmcwnet/detection/crb.hpp>
#include <fmcwnet/detection/music.hpp>
#include <fmcwnet/detection/refine.hpp>
#include <fmcwnet/detection/zoom.hpp>

#include "array_out.hpp"
#include "cube_arg.hpp"
#include "grid_arg.hpp"

#include <vector>

namespace py = pybind11;

namespace fmcwnet::python {

using namespace fmcwnet::detection;

void bind_detection_refinement(py::module_& m) {
  py::class_<CrbResult>(m, "CrbResult",
                        "Cramer-Rao standard deviations (inf on an axis with one sample).")
      .def_readonly("range_m", &CrbResult::range_m)
      .def_readonly("velocity_mps", &CrbResult::velocity_mps)
      .def_readonly("azimuth_rad", &CrbResult::azimuth_rad)
      .def_property_readonly("azimuth_deg",
                             [](const CrbResult& r) { return rad_to_deg(r.azimuth_rad); });
  m.def("crb", &crb, py::arg("waveform"), py::arg("target"), py::arg("snr_db"),
        "CRB of one target's range, radial velocity and azimuth at the frame start under "
        "waveform.model; snr_db per sample and element (|a|^2 / noise).");

  py::class_<RefineOptions>(m, "RefineOptions",
                            "Full-data likelihood refinement (Newton + cyclic RELAX).")
      .def(py::init([](int max_sweeps, int newton_iterations, double tolerance_bins,
                       bool remove_chirp_mean, double merge_bins, double min_snr_db, int threads,
                       int max_joint_group, int extended_sweeps) {
             return RefineOptions{max_sweeps,        newton_iterations, tolerance_bins,
                                  remove_chirp_mean, merge_bins,        min_snr_db,
                                  threads,           max_joint_group,   extended_sweeps};
           }),
           py::arg("max_sweeps") = 50, py::arg("newton_iterations") = 20,
           py::arg("tolerance_bins") = 1e-6, py::arg("remove_chirp_mean") = false,
           py::arg("merge_bins") = 0.25, py::arg("min_snr_db") = 13.0, py::arg("threads") = 1,
           py::arg("max_joint_group") = 3, py::arg("extended_sweeps") = 2)
      .def_readwrite("max_sweeps", &RefineOptions::max_sweeps)
      .def_readwrite("newton_iterations", &RefineOptions::newton_iterations)
      .def_readwrite("tolerance_bins", &RefineOptions::tolerance_bins)
      .def_readwrite("remove_chirp_mean", &RefineOptions::remove_chirp_mean)
      .def_readwrite("merge_bins", &RefineOptions::merge_bins)
      .def_readwrite("min_snr_db", &RefineOptions::min_snr_db)
      .def_readwrite("threads", &RefineOptions::threads)
      .def_readwrite("max_joint_group", &RefineOptions::max_joint_group)
      .def_readwrite("extended_sweeps", &RefineOptions::extended_sweeps);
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
      .def_readonly("sweeps", &RefineResult::sweeps)
      .def_readonly("extended_fits", &RefineResult::extended_fits);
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
                          "Zoom method settings (zoom.hpp); the windows' estimator is a "
                          "MusicOptions and the coarse stage an FftOptions (Detector).")
      .def(py::init<>())
      .def_property(
          "grid", [](const ZoomOptions& o) { return triple_of(o.grid); },
          [](ZoomOptions& o, const Triple& t) { o.grid = grid_of(t); },
          "The windows' MUSIC grid (Q, G, W); MusicOptions.grid is the paper's whole band.")
      .def_readwrite("range_decimation", &ZoomOptions::range_decimation)
      .def_readwrite("doppler_decimation", &ZoomOptions::doppler_decimation)
      .def_readwrite("snapshot_ratio", &ZoomOptions::snapshot_ratio)
      .def_readwrite("stopband_db", &ZoomOptions::stopband_db)
      .def_readwrite("max_windows", &ZoomOptions::max_windows)
      .def_readwrite("max_peaks_per_window", &ZoomOptions::max_peaks_per_window)
      .def_readwrite("max_model_order", &ZoomOptions::max_model_order)
      .def_readwrite("refine", &ZoomOptions::refine)
      .def(
          "plan",
          [](const ZoomOptions& o, const Waveform& w, const MusicOptions& estimator) {
            const ZoomPlan p =
                plan_zoom(w.samples_per_chirp, w.chirps_per_frame, w.elements(), estimator, o);
            py::dict d;
            d["range_decimation"] = p.fast.factor;
            d["range_taps"] = p.fast.taps;
            d["range_samples"] = p.fast.outputs;
            d["doppler_decimation"] = p.slow.factor;
            d["doppler_taps"] = p.slow.taps;
            d["doppler_chirps"] = p.slow.outputs;
            return d;
          },
          py::arg("waveform"), py::arg("estimator") = MusicOptions{},
          "The window decimations chosen for this waveform (plan_zoom).");
}

}  // namespace fmcwnet::python
