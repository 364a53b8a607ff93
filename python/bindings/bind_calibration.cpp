// Calibration bindings (Nowak 2019): the paper's method, the flight simulator and the Monte Carlo.
// numpy in and out; heavy calls release the GIL. Stubs: the calibration section of _core.pyi.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <variant>

#include "array_out.hpp"
#include "calibration_args.hpp"
#include "fmcwnet/calibration/calibrate.hpp"
#include "fmcwnet/calibration/checks.hpp"
#include "fmcwnet/calibration/geodesy.hpp"
#include "fmcwnet/calibration/layout.hpp"
#include "fmcwnet/calibration/montecarlo.hpp"
#include "fmcwnet/calibration/simulate.hpp"
#include "fmcwnet/core/error.hpp"
#include "layout_arg.hpp"
#include "calibration_fields.hpp"

namespace py = pybind11;

namespace fmcwnet::python {
namespace {

VecI64 to_i64(const Eigen::VectorXi& v) {
  return v.cast<std::int64_t>();
}

VecI64 to_i64(const std::vector<int>& v) {
  return Eigen::Map<const Eigen::VectorXi>(v.data(), Eigen::Index(v.size())).cast<std::int64_t>();
}

fc::Layout make_layout(const std::string& name, const std::vector<std::string>& ids,
                       const Eigen::Ref<const RowsX3>& enu, const Eigen::Ref<const RowsX2>& wp,
                       double speed, double height, double detection_range) {
  FMCWNET_REQUIRE(
      ids.size() == static_cast<std::size_t>(enu.rows()),
      "layout: radar_ids needs one id per site (" << enu.rows() << "), got " << ids.size());
  fc::Layout l;
  l.name = name;
  l.sites.resize(ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) {
    l.sites[i].id = ids[i];
    l.sites[i].enu_m = enu.row(Eigen::Index(i)).transpose();
  }
  l.waypoints_en_m = wp.transpose();
  l.speed_mps = speed;
  l.height_m = height;
  l.detection_range_m = detection_range;
  fc::validate(l);
  return l;
}

RowsX3 site_matrix(const std::vector<fc::RadarSite>& sites) {
  RowsX3 m(static_cast<Eigen::Index>(sites.size()), 3);
  for (std::size_t i = 0; i < sites.size(); ++i) m.row(Eigen::Index(i)) = sites[i].enu_m;
  return m;
}

std::vector<std::string> site_ids(const std::vector<fc::RadarSite>& sites) {
  std::vector<std::string> ids;
  for (const auto& s : sites) ids.push_back(s.id);
  return ids;
}

fc::CalibrationResult run_calibrate(
    const Eigen::Ref<const RowsX3>& site_enu, const Eigen::Ref<const Vec>& north_offset,
    const Eigen::Ref<const Vec>& time_s, const Eigen::Ref<const VecI64>& radar,
    const Eigen::Ref<const Vec>& range_m, const Eigen::Ref<const Vec>& azimuth_rad,
    const std::optional<Vec>& elevation_rad, const std::optional<fc::CalibrationOptions>& options,
    const std::optional<Vec>& site_height, const std::optional<std::vector<std::string>>& ids) {
  const std::vector<fc::RadarSite> sites =
      make_sites(site_enu, north_offset, std::nullopt, std::nullopt, ids, site_height);
  const std::vector<fc::Plot> plots =
      make_plots(site_enu.rows(), time_s, radar, Vec(range_m), Vec(azimuth_rad), elevation_rad);
  const fc::CalibrationOptions opt = options.value_or(fc::CalibrationOptions{});
  py::gil_scoped_release release;
  return fc::calibrate(sites, plots, opt);
}

py::dict flight_dict(const fc::SimulatedFlight& f) {
  const auto p = static_cast<py::ssize_t>(f.plots.size());
  py::array_t<double> t(p), r(p), a(p);
  py::array_t<std::int64_t> radar(p);
  for (py::ssize_t k = 0; k < p; ++k) {
    const fc::Plot& q = f.plots[std::size_t(k)];
    t.mutable_at(k) = q.time_s;
    radar.mutable_at(k) = q.radar;
    r.mutable_at(k) = q.range_m;
    a.mutable_at(k) = q.azimuth_rad;
  }
  py::dict d;
  d["time_s"] = t;
  d["radar"] = radar;
  d["range_m"] = r;
  d["azimuth_rad"] = a;
  d["true_range_m"] = array_of(f.true_range_m);
  d["true_azimuth_rad"] = array_of(f.true_azimuth_rad);
  d["drone_enu_m"] = RowsX3(f.drone_enu_m);
  d["scan_phase_s"] = Vec(f.scan_phase_s);
  return d;
}

}  // namespace

void bind_calibration(py::module_& m) {
  py::class_<fc::CalibrationOptions>(m, "CalibrationOptions",
                                     "Options of the paper's per-epoch method (Nowak 2019).")
      .def(py::init<>())
      .def("validate", [](const fc::CalibrationOptions& o, int radars) { fc::validate(o, radars); },
           py::arg("radars"), "The options' own checks for a network of `radars`: fmcwnet.InputError "
           "(source 'options', field).")
      .def_readwrite("assumed_elevation_rad", &fc::CalibrationOptions::assumed_elevation_rad)
      .def_readwrite("drone_height_m", &fc::CalibrationOptions::drone_height_m)
      .def_readwrite("min_radars", &fc::CalibrationOptions::min_radars)
      .def_readwrite("max_gap_s", &fc::CalibrationOptions::max_gap_s)
      .def_readwrite("gap_periods", &fc::CalibrationOptions::gap_periods)
      .def_readwrite("min_gap_s", &fc::CalibrationOptions::min_gap_s)
      .def_readwrite("max_iterations", &fc::CalibrationOptions::max_iterations)
      .def_readwrite("convergence_m", &fc::CalibrationOptions::convergence_m)
      .def_readwrite("max_hdop", &fc::CalibrationOptions::max_hdop)
      .def_readwrite("min_epochs", &fc::CalibrationOptions::min_epochs)
      .def("__repr__", [](const fc::CalibrationOptions& o) {
        return "CalibrationOptions(assumed_elevation_rad=" +
               std::to_string(o.assumed_elevation_rad) +
               ", drone_height_m=" + std::to_string(o.drone_height_m) +
               ", min_radars=" + std::to_string(o.min_radars) + ")";
      });

  py::class_<fc::RadarCalibration> radar(
      m, "RadarCalibration",
      "One radar's answer of either method (CalibrationResult.radars, BatchResult.radars); the "
      "fields the other method does not fill keep their defaults (NaN, 0).");
  def_fields(radar, Fields<fc::RadarCalibration>::list());
  radar.def("__repr__", [](const fc::RadarCalibration& r) {
    return "RadarCalibration(bias_rad=" + std::to_string(r.bias_rad) +
           ", std_rad=" + std::to_string(r.std_rad) + ")";
  });

  py::class_<fc::CalibrationResult> result(
      m, "CalibrationResult", "Per-radar corrections and per-epoch data of one flight.");
  def_radars(result, paper_radar_fields())
      .def_readonly("epochs", &fc::CalibrationResult::epochs)
      .def_readonly("rejected_poor_geometry", &fc::CalibrationResult::rejected_poor_geometry)
      .def_readonly("rejected_diverged", &fc::CalibrationResult::rejected_diverged)
      .def_readonly("warnings", &fc::CalibrationResult::warnings)
      .def_property_readonly(
          "epoch_time_s", [](const fc::CalibrationResult& r) { return array_of(r.epoch_time_s); })
      .def_property_readonly(
          "epoch_reference_radar",
          [](const fc::CalibrationResult& r) { return to_i64(r.epoch_reference_radar); })
      .def_property_readonly(
          "epoch_iterations",
          [](const fc::CalibrationResult& r) { return to_i64(r.epoch_iterations); })
      .def_property_readonly("drone_en_m",
                             [](const fc::CalibrationResult& r) {
                               return array_of(r.drone_en_m, {r.epochs, 2});
                             })
      .def_property_readonly("epoch_bias_rad", [](const fc::CalibrationResult& r) {
        return array_of(r.epoch_bias_rad, {r.epochs, Eigen::Index(r.radars.size())});
      });

  m.def(
      "geodetic_to_enu",
      [](const Eigen::Ref<const Vec>& lat, const Eigen::Ref<const Vec>& lon,
         const Eigen::Ref<const Vec>& h, int origin_index) {
        const fc::EnuSites s = fc::geodetic_to_enu(lat, lon, h, origin_index);
        return py::make_tuple(RowsX3(s.enu_m), s.north_offset_rad);
      },
      py::arg("lat_deg"), py::arg("lon_deg"), py::arg("height_m"), py::arg("origin_index") = 0,
      "WGS84 sites -> (enu_m (n, 3), north_offset_rad (n,)) around site origin_index "
      "(GeographicLib LocalCartesian; north_offset_rad = meridian convergence).");
  m.def(
      "enu_to_geodetic",
      [](double lat0, double lon0, double h0, const Eigen::Ref<const RowsX3>& enu) {
        return RowsX3(fc::enu_to_geodetic(lat0, lon0, h0, enu));
      },
      py::arg("origin_lat_deg"), py::arg("origin_lon_deg"), py::arg("origin_height_m"),
      py::arg("enu_m"),
      "The inverse of geodetic_to_enu: (p, 3) ENU points of the frame centred on the origin -> "
      "(p, 3) rows lat_deg, lon_deg, height_m (GeographicLib LocalCartesian::Reverse).");

  m.def("calibrate", &run_calibrate, py::arg("site_enu_m"), py::arg("north_offset_rad"),
        py::arg("time_s"), py::arg("radar"), py::arg("range_m"), py::arg("azimuth_rad"),
        py::arg("elevation_rad") = py::none(), py::arg("options") = py::none(),
        py::arg("site_height_m") = py::none(), py::arg("radar_ids") = py::none(),
        "The paper's method end to end (eqs. (5), (12)-(25), Nowak 2019). fmcwnet.InputError "
        "(source, 0-based index, field) on bad input or when no common epoch exists.");

  m.def(
      "check_sites",
      [](const Eigen::Ref<const RowsX3>& site_enu, const Eigen::Ref<const Vec>& north,
         const std::optional<Vec>& sigma_range_m, const std::optional<Vec>& sigma_azimuth_rad,
         const std::optional<std::vector<std::string>>& radar_ids) {
        fc::check_sites(make_sites(site_enu, north, sigma_range_m, sigma_azimuth_rad, radar_ids));
      },
      py::arg("site_enu_m"), py::arg("north_offset_rad"), py::arg("sigma_range_m") = py::none(),
      py::arg("sigma_azimuth_rad") = py::none(), py::arg("radar_ids") = py::none(),
      "The sites' checks of both calibration methods (fmcwnet/calibration/checks.hpp); "
      "fmcwnet.InputError (source 'sites', 0-based index, field).");
  m.def(
      "check_plots",
      [](Eigen::Index sites, const Eigen::Ref<const Vec>& time_s, const Eigen::Ref<const VecI64>& radar,
         const Eigen::Ref<const Vec>& range_m, const Eigen::Ref<const Vec>& azimuth_rad,
         const std::optional<Vec>& elevation_rad) {
        fc::check_plots(make_plots(sites, time_s, radar, Vec(range_m), Vec(azimuth_rad), elevation_rad),
                        static_cast<int>(sites));
      },
      py::arg("sites"), py::arg("time_s"), py::arg("radar"), py::arg("range_m"), py::arg("azimuth_rad"),
      py::arg("elevation_rad") = py::none(),
      "The plots' checks of both calibration methods (fmcwnet/calibration/checks.hpp); "
      "fmcwnet.InputError (source 'plots', 0-based index, field).");

  m.def(
      "apply_corrections",
      [](const Eigen::Ref<const Vec>& azimuth, const Eigen::Ref<const VecI64>& radar,
         const Eigen::Ref<const Vec>& correction) {
        FMCWNET_REQUIRE(radar.size() == azimuth.size(),
                        "radar: one index per azimuth expected, got " << radar.size() << " for "
                                                                      << azimuth.size());
        Eigen::VectorXi r(radar.size());
        for (Eigen::Index k = 0; k < radar.size(); ++k) {
          FMCWNET_REQUIRE(radar[k] >= 0 && radar[k] < correction.size(),
                          "plot " << k << ": radar " << radar[k] << " has no correction ("
                                  << correction.size() << " radars)");
          r[k] = static_cast<int>(radar[k]);
        }
        return fc::apply_corrections(azimuth, r, correction);
      },
      py::arg("azimuth_rad"), py::arg("radar"), py::arg("correction_rad"),
      "eq. (24): wrap(azimuth + correction[radar]).");

  py::class_<fc::Layout>(m, "Layout", "Radar sites (ENU) and a calibration route.")
      .def(py::init(&make_layout), py::arg("name"), py::arg("radar_ids"), py::arg("site_enu_m"),
           py::arg("waypoints_en_m"), py::arg("speed_mps") = 10.0, py::arg("height_m") = 20.0,
           py::arg("detection_range_m") = 2500.0)
      .def_readonly("name", &fc::Layout::name)
      .def_property_readonly("radar_ids", [](const fc::Layout& l) { return site_ids(l.sites); })
      .def_property_readonly("site_enu_m", [](const fc::Layout& l) { return site_matrix(l.sites); })
      .def_property_readonly(
          "waypoints_en_m",
          [](const fc::Layout& l) { return RowsX2(l.waypoints_en_m.transpose()); })
      .def_readonly("speed_mps", &fc::Layout::speed_mps)
      .def_readonly("height_m", &fc::Layout::height_m)
      .def_readonly("detection_range_m", &fc::Layout::detection_range_m)
      .def_property_readonly("route_length_m",
                             [](const fc::Layout& l) { return fc::Route(l).length_m(); })
      .def_property_readonly("duration_s",
                             [](const fc::Layout& l) { return fc::Route(l).duration_s(); })
      .def(
          "drone_enu_at",
          [](const fc::Layout& l, const Eigen::Ref<const Vec>& t) {
            const fc::Route route(l);
            RowsX3 out(t.size(), 3);
            int seg = 0;
            for (Eigen::Index k = 0; k < t.size(); ++k)
              out.row(k) = route.position(t[k], seg).transpose();
            return out;
          },
          py::arg("time_s"), "(t,) -> (t, 3) drone position on the route (clamped to it).")
      .def("__repr__", [](const fc::Layout& l) {
        return "Layout('" + l.name + "', radars=" + std::to_string(l.sites.size()) +
               ", waypoints=" + std::to_string(l.waypoints_en_m.cols()) + ")";
      });

  m.def("builtin_layout", &fc::builtin_layout, py::arg("name"),
        "'triangle' or 'square' (identical to data/layouts/<name>.json).");
  m.def("builtin_layout_names", &fc::builtin_layout_names);
  m.def(
      "check_route",
      [](const fc::Layout& l, double step_s, double turn_window_s) {
        return route_report_dict(fc::check_route(l, step_s, turn_window_s));
      },
      py::arg("layout"), py::arg("step_s") = 0.1, py::arg("turn_window_s") = 5.0,
      "The paper's route criteria measured on a layout's route (per-radar arrays).");

  py::class_<fc::FlightScenario>(m, "FlightScenario",
                                 "A layout plus per-radar sensor settings of one flight.")
      .def(py::init([](const fc::Layout& layout, const Vec& rate, const Vec& sr, const Vec& sa,
                       const Vec& bias, const std::optional<Vec>& phase) {
             fc::FlightScenario s;
             s.layout = layout;
             s.scan_rate_hz = rate;
             s.sigma_range_m = sr;
             s.sigma_azimuth_rad = sa;
             s.bias_rad = bias;
             s.scan_phase_s = phase ? *phase : Vec::Constant(rate.size(), fc::kNaN);
             fc::validate(s);
             return s;
           }),
           py::arg("layout"), py::arg("scan_rate_hz"), py::arg("sigma_range_m"),
           py::arg("sigma_azimuth_rad"), py::arg("bias_rad"), py::arg("scan_phase_s") = py::none())
      .def_readonly("layout", &fc::FlightScenario::layout)
      .def_readonly("scan_rate_hz", &fc::FlightScenario::scan_rate_hz)
      .def_readonly("sigma_range_m", &fc::FlightScenario::sigma_range_m)
      .def_readonly("sigma_azimuth_rad", &fc::FlightScenario::sigma_azimuth_rad)
      .def_readonly("bias_rad", &fc::FlightScenario::bias_rad)
      .def_readonly("scan_phase_s", &fc::FlightScenario::scan_phase_s);

  m.def(
      "simulate_flight",
      [](const fc::FlightScenario& s, std::uint64_t seed) {
        fc::SimulatedFlight f;
        {
          py::gil_scoped_release release;
          f = fc::simulate_flight(s, seed);
        }
        py::dict d = flight_dict(f);
        d["bias_rad"] = s.bias_rad;
        return d;
      },
      py::arg("scenario"), py::arg("seed") = 1,
      "Plots in the real-data format, sorted by time, plus the truth (see _core.pyi).");

  m.def(
      "paper_sensor_sets",
      []() {
        const fc::MonteCarloOptions o;
        py::dict d;
        d["sigma_range_set_m"] = o.sigma_range_set_m;
        d["sigma_azimuth_set_rad"] = o.sigma_azimuth_set_rad;
        d["scan_rate_set_hz"] = o.scan_rate_set_hz;
        d["max_bias_rad"] = o.max_bias_rad;
        return d;
      },
      "The sets the Monte Carlo draws each radar's settings from (Nowak 2019, section 3, points "
      "2e-2h), and the bias limit: {sigma_range_set_m, sigma_azimuth_set_rad, scan_rate_set_hz, "
      "max_bias_rad}.");
  m.def(
      "check_study",
      [](const LayoutArg& layout, int runs, int threads) {
        fc::MonteCarloOptions o;
        o.runs = runs;
        o.threads = threads;
        fc::validate(o, static_cast<int>(layout_of(layout).sites.size()));
      },
      py::arg("layout"), py::arg("runs"), py::arg("threads") = 0,
      "The core's checks of a whole study's counts (every chunk together: the runs' memory "
      "budget, threads), before any work; InputError naming the field.");
  m.def(
      "run_settings",
      [](const LayoutArg& layout, std::uint64_t run, std::uint64_t seed) {
        fc::MonteCarloOptions o;
        o.seed = seed;
        return fc::run_settings(layout_of(layout), o, run);
      },
      py::arg("layout"), py::arg("run"), py::arg("seed") = 1,
      "Run `run`'s sensor settings of montecarlo(layout, seed=seed): Rng(seed, run), the paper's "
      "sets (scan phases NaN: drawn by the simulator).");
  m.def(
      "simulate_run",
      [](const fc::FlightScenario& s, std::uint64_t run, std::uint64_t seed) {
        fc::MonteCarloOptions o;
        o.seed = seed;
        fc::SimulatedFlight f;
        {
          py::gil_scoped_release release;
          f = fc::simulate_run(s, o, run);
        }
        py::dict d = flight_dict(f);
        d["bias_rad"] = s.bias_rad;
        return d;
      },
      py::arg("scenario"), py::arg("run"), py::arg("seed") = 1,
      "Run `run` of montecarlo(seed=seed) as a flight (same dict as simulate_flight): with the "
      "scenario of run_settings(layout, run, seed) exactly the plots that run solves.");

  py::class_<fc::MonteCarloResult>(m, "MonteCarloResult", "Per-run errors of the Monte Carlo.")
      .def_readonly("layout", &fc::MonteCarloResult::layout)
      .def_readonly("radar_ids", &fc::MonteCarloResult::radar_ids)
      .def_readonly("runs", &fc::MonteCarloResult::runs)
      .def_readonly("first_run", &fc::MonteCarloResult::first_run)
      .def_readonly("seed", &fc::MonteCarloResult::seed)
      .def_readonly("elapsed_s", &fc::MonteCarloResult::elapsed_s)
      .def_readonly("before_rad", &fc::MonteCarloResult::before_rad)
      .def_readonly("after_rad", &fc::MonteCarloResult::after_rad)
      .def_readonly("sigma_range_m", &fc::MonteCarloResult::sigma_range_m)
      .def_readonly("sigma_azimuth_rad", &fc::MonteCarloResult::sigma_azimuth_rad)
      .def_readonly("scan_rate_hz", &fc::MonteCarloResult::scan_rate_hz)
      .def_property_readonly("epochs",
                             [](const fc::MonteCarloResult& r) { return to_i64(r.epochs); })
      .def("summary", [](const fc::MonteCarloResult& r) { return list_of(fc::summarize(r)); },
           "Per radar: before/after mean, std, best (min |e|), worst (max |e|), fraction above "
           "6 deg; the fraction of runs where the radar got worse.");

  m.def(
      "montecarlo_summary",
      [](const fc::RunMatrix& before, const fc::RunMatrix& after) {
        FMCWNET_REQUIRE(after.rows() == before.rows() && after.cols() == before.cols(),
                        "after_rad: shape (" << after.rows() << ", " << after.cols()
                                             << ") differs from before_rad's (" << before.rows()
                                             << ", " << before.cols() << ")");
        fc::MonteCarloResult r;
        r.before_rad = before;
        r.after_rad = after;
        return list_of(fc::summarize(r));
      },
      py::arg("before_rad"), py::arg("after_rad"),
      "MonteCarloResult.summary() of per-run arrays (runs, n), e.g. chunks of one study "
      "concatenated in run order: the same C++ statistics.");

  m.def(
      "montecarlo",
      [](const LayoutArg& layout, int runs, std::uint64_t seed, int threads,
         const std::optional<fc::CalibrationOptions>& options, int first_run) {
        const fc::Layout l = layout_of(layout);
        fc::MonteCarloOptions o;
        o.runs = runs;
        o.seed = seed;
        o.threads = threads;
        o.first_run = first_run;
        if (options) o.calibration = *options;
        py::gil_scoped_release release;
        return fc::montecarlo(l, o);
      },
      py::arg("layout"), py::arg("runs") = 95000, py::arg("seed") = 1, py::arg("threads") = 0,
      py::arg("options") = py::none(), py::arg("first_run") = 0,
      "Section 3 of the paper on a layout (or a built-in layout's name): runs first_run .. "
      "first_run + runs - 1, run r uses Rng(seed, r), so the numbers depend neither on the "
      "thread count nor on how a study is split into chunks.");
}

}  // namespace fmcwnet::python
