// Tracking bindings: TrackerOptions, Tracker (one per radar), the assignment solver.
// Detections go in as an (n, 4) float array [range_m, azimuth_rad, radial_velocity_mps, power_db].
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <fmcwnet/core/error.hpp>
#include <fmcwnet/tracking/assignment.hpp>
#include <fmcwnet/tracking/tracker.hpp>

#include <string>
#include <vector>

namespace py = pybind11;

namespace fmcwnet::python {
namespace {

using namespace fmcwnet::tracking;
using DetectionRows = Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>;

struct TrackerBinding {
  explicit TrackerBinding(const TrackerOptions& o) : tracker(o) {}
  Tracker tracker;
  std::vector<Measurement> frame;  // reused: no allocation per frame in steady state
};

}  // namespace

void bind_tracking(py::module_& m) {
  py::class_<TrackerOptions> o(m, "TrackerOptions",
                               "Per-radar tracker settings (tracker.hpp, docs/tracking.md); validated on "
                               "construction and by validate().");
  o.def(py::init([](py::kwargs kw) {
          TrackerOptions t;
          py::object self = py::cast(t);
          for (auto item : kw) {
            const std::string key = py::str(item.first);
            FMCWNET_REQUIRE(py::hasattr(self, key.c_str()) && key != "validate" && key != "is_valid",
                            "tracker." << key << ": unknown option");
            self.attr(key.c_str()) = item.second;
          }
          t = self.cast<TrackerOptions>();
          t.validate();
          return t;
        }),
        "TrackerOptions(**fields): defaults for every field not given.")
      .def_readwrite("range_sigma_m", &TrackerOptions::range_sigma_m)
      .def_readwrite("azimuth_sigma_rad", &TrackerOptions::azimuth_sigma_rad)
      .def_readwrite("radial_velocity_sigma_mps", &TrackerOptions::radial_velocity_sigma_mps)
      .def_readwrite("range_acceleration_sigma_mps2", &TrackerOptions::range_acceleration_sigma_mps2)
      .def_readwrite("azimuth_acceleration_sigma_radps2", &TrackerOptions::azimuth_acceleration_sigma_radps2)
      .def_readwrite("initial_azimuth_rate_sigma_radps", &TrackerOptions::initial_azimuth_rate_sigma_radps)
      .def_readwrite("gate_chi2", &TrackerOptions::gate_chi2)
      .def_readwrite("confirm_hits", &TrackerOptions::confirm_hits)
      .def_readwrite("confirm_window", &TrackerOptions::confirm_window)
      .def_readwrite("max_misses", &TrackerOptions::max_misses)
      .def_readwrite("max_tracks", &TrackerOptions::max_tracks)
      .def("is_valid", [](const TrackerOptions& t) { return t.IsValid(); })
      .def("validate", &TrackerOptions::validate, "Raise ValueError naming the first bad field.");

  py::class_<TrackReport>(m, "TrackReport", "One live track after a frame's update (tracker.hpp).")
      .def_readonly("track_id", &TrackReport::track_id)
      .def_property_readonly("confirmed", [](const TrackReport& r) { return r.status == TrackStatus::kConfirmed; })
      .def_readonly("updated", &TrackReport::updated)
      .def_readonly("detection", &TrackReport::detection)
      .def_readonly("hits", &TrackReport::hits)
      .def_readonly("misses", &TrackReport::misses)
      .def_readonly("range_m", &TrackReport::range_m)
      .def_readonly("radial_velocity_mps", &TrackReport::radial_velocity_mps)
      .def_readonly("azimuth_rad", &TrackReport::azimuth_rad)
      .def_readonly("azimuth_rate_radps", &TrackReport::azimuth_rate_radps)
      .def_readonly("range_sigma_m", &TrackReport::range_sigma_m)
      .def_readonly("radial_velocity_sigma_mps", &TrackReport::radial_velocity_sigma_mps)
      .def_readonly("azimuth_sigma_rad", &TrackReport::azimuth_sigma_rad)
      .def_readonly("power_db", &TrackReport::power_db);

  py::class_<TrackerBinding>(m, "Tracker",
                             "Per-radar tracker: CV Kalman filters, gating, GNN, M-of-N (tracker.hpp). Not "
                             "thread-safe: one per radar.")
      .def(py::init<const TrackerOptions&>(), py::arg("options") = TrackerOptions{})
      .def(
          "update",
          [](TrackerBinding& self, double time_s, const Eigen::Ref<const DetectionRows>& detections) {
            self.frame.resize(static_cast<std::size_t>(detections.rows()));
            for (Eigen::Index i = 0; i < detections.rows(); ++i)
              self.frame[static_cast<std::size_t>(i)] = {detections(i, 0), detections(i, 1), detections(i, 2),
                                                         detections(i, 3)};
            return self.tracker.update(time_s, self.frame);
          },
          py::arg("time_s"), py::arg("detections"),
          "One frame: detections (n, 4) [range_m, azimuth_rad, radial_velocity_mps, power_db]; returns every "
          "live track (TrackReport list).")
      .def_property_readonly("options", [](const TrackerBinding& s) { return s.tracker.options(); })
      .def_property_readonly("frames", [](const TrackerBinding& s) { return s.tracker.frames(); })
      .def_property_readonly("confirmed_count", [](const TrackerBinding& s) { return s.tracker.confirmed_count(); })
      .def("reset", [](TrackerBinding& s) { s.tracker.reset(); });

  m.def("solve_assignment", &solve_assignment, py::arg("cost"),
        "Minimum-cost assignment (Hungarian): per row the column or -1.");
}

}  // namespace fmcwnet::python
