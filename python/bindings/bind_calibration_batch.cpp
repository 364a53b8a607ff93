// Batch maximum-likelihood calibration bindings: the batch solve, its Cramer-Rao bound,
// the realistic faults and the fault Monte Carlo. numpy in and out; heavy calls release the GIL.
// Stubs: the "calibration batch" section of _core.pyi.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <variant>

#include "calibration_args.hpp"
#include "calibration_fields.hpp"
#include "fmcwnet/calibration/batch.hpp"
#include "fmcwnet/calibration/faults.hpp"
#include "fmcwnet/calibration/faults_montecarlo.hpp"
#include "fmcwnet/calibration/layout.hpp"
#include "fmcwnet/core/error.hpp"
#include "layout_arg.hpp"

namespace py = pybind11;

namespace fmcwnet::python {
namespace {

fc::DroneTrack make_track(const std::optional<Vec>& time_s, const std::optional<RowsX3>& enu,
                          const char* what) {
  fc::DroneTrack t;
  FMCWNET_REQUIRE(time_s.has_value() == enu.has_value(),
                  what << ": give both the times and the positions");
  if (!time_s) return t;
  t.time_s = *time_s;
  t.enu_m = *enu;
  return t;
}

fc::FaultOptions faults_of(const std::variant<fc::FaultOptions, std::string>& faults) {
  return std::holds_alternative<std::string>(faults)
             ? fc::parse_faults(std::get<std::string>(faults))
             : std::get<fc::FaultOptions>(faults);
}

void bind_options(py::module_& m) {
  py::class_<fc::BatchOptions>(m, "BatchOptions",
                               "Options of the batch maximum-likelihood calibration.")
      .def(py::init<>())
      .def(
          "validate", [](const fc::BatchOptions& o) { fc::validate(o); },
          "The options' own checks: fmcwnet.InputError (source 'options', field).")
      .def_readwrite("knot_spacing_s", &fc::BatchOptions::knot_spacing_s)
      .def_readwrite("acceleration_sigma_mps2", &fc::BatchOptions::acceleration_sigma_mps2)
      .def_readwrite("acceleration_huber_k", &fc::BatchOptions::acceleration_huber_k)
      .def_readwrite("max_speed_mps", &fc::BatchOptions::max_speed_mps)
      .def_readwrite("estimate_clock_offset", &fc::BatchOptions::estimate_clock_offset)
      .def_readwrite("estimate_range_bias", &fc::BatchOptions::estimate_range_bias)
      .def_readwrite("site_sigma_m", &fc::BatchOptions::site_sigma_m)
      .def_readwrite("estimate_height", &fc::BatchOptions::estimate_height)
      .def_readwrite("drone_height_m", &fc::BatchOptions::drone_height_m)
      .def_readwrite("assumed_elevation_rad", &fc::BatchOptions::assumed_elevation_rad)
      .def_readwrite("huber_k", &fc::BatchOptions::huber_k)
      .def_readwrite("gate_sigma", &fc::BatchOptions::gate_sigma)
      .def_readwrite("track_sigma_m", &fc::BatchOptions::track_sigma_m)
      .def_readwrite("track_sigma_up_m", &fc::BatchOptions::track_sigma_up_m)
      .def_readwrite("warn_probability", &fc::BatchOptions::warn_probability)
      .def_readwrite("separation_radial_speed_mps", &fc::BatchOptions::separation_radial_speed_mps)
      .def_readwrite("consistency_segments", &fc::BatchOptions::consistency_segments)
      .def_readwrite("max_iterations", &fc::BatchOptions::max_iterations)
      .def_readwrite("max_outer_iterations", &fc::BatchOptions::max_outer_iterations)
      .def("__repr__", [](const fc::BatchOptions& o) {
        return "BatchOptions(knot_spacing_s=" + std::to_string(o.knot_spacing_s) +
               ", estimate_clock_offset=" + (o.estimate_clock_offset ? "True" : "False") +
               ", estimate_range_bias=" + (o.estimate_range_bias ? "True" : "False") +
               ", estimate_height=" + (o.estimate_height ? "True" : "False") +
               ", drone_height_m=" + std::to_string(o.drone_height_m) + ")";
      });

  py::class_<fc::FaultOptions>(m, "FaultOptions", "Realistic faults for the Monte Carlo.")
      .def(py::init<>())
      .def_readwrite("clock", &fc::FaultOptions::clock)
      .def_readwrite("missed", &fc::FaultOptions::missed)
      .def_readwrite("false_plots", &fc::FaultOptions::false_plots)
      .def_readwrite("height", &fc::FaultOptions::height)
      .def_readwrite("site", &fc::FaultOptions::site)
      .def_readwrite("range_bias", &fc::FaultOptions::range_bias)
      .def_readwrite("clock_offset_max_s", &fc::FaultOptions::clock_offset_max_s)
      .def_readwrite("missed_min_fraction", &fc::FaultOptions::missed_min_fraction)
      .def_readwrite("missed_max_fraction", &fc::FaultOptions::missed_max_fraction)
      .def_readwrite("track_drops", &fc::FaultOptions::track_drops)
      .def_readwrite("drop_min_s", &fc::FaultOptions::drop_min_s)
      .def_readwrite("drop_max_s", &fc::FaultOptions::drop_max_s)
      .def_readwrite("false_fraction", &fc::FaultOptions::false_fraction)
      .def_readwrite("height_min_m", &fc::FaultOptions::height_min_m)
      .def_readwrite("height_max_m", &fc::FaultOptions::height_max_m)
      .def_readwrite("site_sigma_m", &fc::FaultOptions::site_sigma_m)
      .def_readwrite("range_bias_max_m", &fc::FaultOptions::range_bias_max_m)
      .def("any", &fc::FaultOptions::any)
      .def("__repr__",
           [](const fc::FaultOptions& f) { return "FaultOptions('" + fc::fault_names(f) + "')"; });
  m.def("parse_faults", &fc::parse_faults, py::arg("faults"),
        "'clock,missed,false,height,site,range-bias' (any subset), 'realistic' (all) or 'none'. "
        "ValueError naming an unknown fault.");
  m.def("fault_names", &fc::fault_names, py::arg("faults"),
        "The enabled faults, comma-separated ('none').");
}

void bind_result(py::module_& m) {
  py::class_<fc::BatchResult> result(m, "BatchResult",
                                     "Per-radar estimates of one batch calibration.");
  def_radars(result, batch_radar_fields())
      .def_readonly("drone_height_m", &fc::BatchResult::drone_height_m)
      .def_readonly("drone_height_std_m", &fc::BatchResult::drone_height_std_m)
      .def_property_readonly("plot_status",
                             [](const fc::BatchResult& r) {
                               VecI64 v(static_cast<Eigen::Index>(r.plot_status.size()));
                               for (std::size_t k = 0; k < r.plot_status.size(); ++k)
                                 v[Eigen::Index(k)] = static_cast<int>(r.plot_status[k]);
                               return v;
                             })
      .def_readonly("clock_reference", &fc::BatchResult::clock_reference)
      .def_readonly("iterations", &fc::BatchResult::iterations)
      .def_readonly("converged", &fc::BatchResult::converged)
      .def_readonly("settled", &fc::BatchResult::settled)
      .def_readonly("chi2", &fc::BatchResult::chi2)
      .def_readonly("chi2_dof", &fc::BatchResult::chi2_dof)
      .def_readonly("warnings", &fc::BatchResult::warnings)
      .def_property_readonly("trajectory_t0_s",
                             [](const fc::BatchResult& r) { return r.trajectory.t0_s; })
      .def_property_readonly("trajectory_t_end_s",
                             [](const fc::BatchResult& r) { return r.trajectory.t_end_s(); })
      .def_property_readonly("trajectory_knot_spacing_s",
                             [](const fc::BatchResult& r) { return r.trajectory.knot_spacing_s; })
      .def_property_readonly(
          "trajectory_control_m",
          [](const fc::BatchResult& r) { return RowsX2(r.trajectory.control_m); })
      .def(
          "trajectory_at",
          [](const fc::BatchResult& r, const Eigen::Ref<const Vec>& t) {
            RowsX2 out(t.size(), 2);
            for (Eigen::Index k = 0; k < t.size(); ++k)
              out.row(k) = r.trajectory.position(t[k]).transpose();
            return out;
          },
          py::arg("time_s"),
          "(t,) -> (t, 2) fitted drone east/north (frame time axis: radar 0's clock, or true time "
          "with a drone track).");
}

void bind_montecarlo(py::module_& m) {
  py::class_<fc::FaultMonteCarloResult>(m, "FaultMonteCarloResult",
                                        "Per-run errors of the paper's method and the batch solve.")
      .def_readonly("layout", &fc::FaultMonteCarloResult::layout)
      .def_readonly("radar_ids", &fc::FaultMonteCarloResult::radar_ids)
      .def_readonly("faults", &fc::FaultMonteCarloResult::faults)
      .def_readonly("runs", &fc::FaultMonteCarloResult::runs)
      .def_readonly("first_run", &fc::FaultMonteCarloResult::first_run)
      .def_readonly("seed", &fc::FaultMonteCarloResult::seed)
      .def_readonly("elapsed_s", &fc::FaultMonteCarloResult::elapsed_s)
      .def_readonly("before_rad", &fc::FaultMonteCarloResult::before_rad)
      .def_readonly("paper_rad", &fc::FaultMonteCarloResult::paper_rad)
      .def_readonly("batch_rad", &fc::FaultMonteCarloResult::batch_rad)
      .def_readonly("batch_std_rad", &fc::FaultMonteCarloResult::batch_std_rad)
      .def_readonly("crb_rad", &fc::FaultMonteCarloResult::crb_rad)
      .def_readonly("sigma_range_m", &fc::FaultMonteCarloResult::sigma_range_m)
      .def_readonly("sigma_azimuth_rad", &fc::FaultMonteCarloResult::sigma_azimuth_rad)
      .def_readonly("scan_rate_hz", &fc::FaultMonteCarloResult::scan_rate_hz)
      .def_readonly("clock_offset_s", &fc::FaultMonteCarloResult::clock_offset_s)
      .def_readonly("range_bias_m", &fc::FaultMonteCarloResult::range_bias_m)
      .def_readonly("batch_clock_error_s", &fc::FaultMonteCarloResult::batch_clock_error_s)
      .def_readonly("batch_range_bias_error_m",
                    &fc::FaultMonteCarloResult::batch_range_bias_error_m)
      .def_readonly("drone_height_m", &fc::FaultMonteCarloResult::drone_height_m)
      .def_readonly("batch_height_m", &fc::FaultMonteCarloResult::batch_height_m)
      .def_property_readonly("batch_warnings",
                             [](const fc::FaultMonteCarloResult& r) {
                               return VecI64(r.batch_warnings.cast<std::int64_t>());
                             })
      .def_property_readonly("batch_rejected",
                             [](const fc::FaultMonteCarloResult& r) {
                               return VecI64(r.batch_rejected.cast<std::int64_t>());
                             })
      .def_property_readonly("false_plots",
                             [](const fc::FaultMonteCarloResult& r) {
                               return VecI64(r.false_plots.cast<std::int64_t>());
                             })
      .def_property_readonly("false_plots_rejected",
                             [](const fc::FaultMonteCarloResult& r) {
                               return VecI64(r.false_plots_rejected.cast<std::int64_t>());
                             })
      .def(
          "summary", [](const fc::FaultMonteCarloResult& r) { return list_of(fc::summarize(r)); },
          "Per radar, for 'paper' and 'batch': mean, std, rmse, p99 (99th percentile of |error|), "
          "worst, worse_fraction, max_worsening_rad, failed_runs; and the batch RMSE over the RMS "
          "bound.");

  m.def(
      "fault_summary",
      [](const fc::RunMatrix& before, const fc::RunMatrix& paper, const fc::RunMatrix& batch,
         const fc::RunMatrix& crb) {
        fc::FaultMonteCarloResult r;
        r.before_rad = before;
        r.paper_rad = paper;
        r.batch_rad = batch;
        r.crb_rad = crb;
        const std::pair<const char*, const fc::RunMatrix*> others[] = {
            {"paper_rad", &paper}, {"batch_rad", &batch}, {"crb_rad", &crb}};
        for (const auto& [name, m] : others)
          FMCWNET_REQUIRE(m->rows() == before.rows() && m->cols() == before.cols(),
                          name << ": shape (" << m->rows() << ", " << m->cols()
                               << ") differs from before_rad's (" << before.rows() << ", "
                               << before.cols() << ")");
        return list_of(fc::summarize(r));
      },
      py::arg("before_rad"), py::arg("paper_rad"), py::arg("batch_rad"), py::arg("crb_rad"),
      "FaultMonteCarloResult.summary() of per-run arrays (runs, n), e.g. chunks of one study "
      "concatenated in run order: the same C++ statistics.");

  m.def(
      "fault_montecarlo",
      [](const LayoutArg& layout, int runs, std::uint64_t seed, int threads,
         const std::variant<fc::FaultOptions, std::string>& faults,
         const std::optional<fc::BatchOptions>& batch,
         const std::optional<fc::CalibrationOptions>& calibration, int first_run,
         bool fit_fault_unknowns, bool batch_knows_noise, bool compute_crb) {
        const fc::Layout l = layout_of(layout);
        fc::FaultMonteCarloOptions o;
        o.paper.runs = runs;
        o.paper.seed = seed;
        o.paper.threads = threads;
        if (calibration) o.paper.calibration = *calibration;
        o.faults = faults_of(faults);
        if (batch) o.batch = *batch;
        o.paper.first_run = first_run;
        o.fit_fault_unknowns = fit_fault_unknowns;
        o.batch_knows_noise = batch_knows_noise;
        o.compute_crb = compute_crb;
        py::gil_scoped_release release;
        return fc::fault_montecarlo(l, o);
      },
      py::arg("layout"), py::arg("runs") = 1000, py::arg("seed") = 1, py::arg("threads") = 0,
      py::arg("faults") = "realistic", py::arg("batch_options") = py::none(),
      py::arg("calibration_options") = py::none(), py::arg("first_run") = 0,
      py::arg("fit_fault_unknowns") = true, py::arg("batch_knows_noise") = false,
      py::arg("compute_crb") = true,
      "The paper's section 3 study with faults, solved by the paper's method and the batch solve "
      "on the "
      "same runs (runs first_run .. first_run + runs - 1; chunks concatenate to the same "
      "numbers).");
}

}  // namespace

void bind_calibration_batch(py::module_& m) {
  bind_options(m);
  bind_result(m);

  m.def(
      "calibrate_batch",
      [](const Eigen::Ref<const RowsX3>& site_enu, const Eigen::Ref<const Vec>& north,
         const Eigen::Ref<const Vec>& time_s, const Eigen::Ref<const VecI64>& radar,
         const Eigen::Ref<const Vec>& range_m, const Eigen::Ref<const Vec>& azimuth_rad,
         const std::optional<Vec>& elevation_rad, const std::optional<Vec>& sigma_range_m,
         const std::optional<Vec>& sigma_azimuth_rad,
         const std::optional<fc::BatchOptions>& options, const std::optional<Vec>& track_time_s,
         const std::optional<RowsX3>& track_enu_m,
         const std::optional<std::vector<std::string>>& radar_ids) {
        const auto sites = make_sites(site_enu, north, sigma_range_m, sigma_azimuth_rad, radar_ids);
        const auto plots =
            make_plots(site_enu.rows(), time_s, radar, range_m, azimuth_rad, elevation_rad);
        const fc::DroneTrack track = make_track(track_time_s, track_enu_m, "drone track");
        const fc::BatchOptions opt = options.value_or(fc::BatchOptions{});
        py::gil_scoped_release release;
        return fc::calibrate_batch(sites, plots, opt, track);
      },
      py::arg("site_enu_m"), py::arg("north_offset_rad"), py::arg("time_s"), py::arg("radar"),
      py::arg("range_m"), py::arg("azimuth_rad"), py::arg("elevation_rad") = py::none(),
      py::arg("sigma_range_m") = py::none(), py::arg("sigma_azimuth_rad") = py::none(),
      py::arg("options") = py::none(), py::arg("track_time_s") = py::none(),
      py::arg("track_enu_m") = py::none(), py::arg("radar_ids") = py::none(),
      "One robust maximum-likelihood solve over every plot (spline trajectory, per-radar biases, "
      "optional clock "
      "offsets / range biases / drone height). sigma_* NaN = estimated from the residuals. A drone "
      "track "
      "(true time, frame ENU) is a prior on the trajectory. ValueError naming the field on bad "
      "input.");

  m.def(
      "batch_crb",
      [](const Eigen::Ref<const RowsX3>& site_enu, const Eigen::Ref<const Vec>& north,
         const Eigen::Ref<const Vec>& sigma_range_m, const Eigen::Ref<const Vec>& sigma_azimuth_rad,
         const Eigen::Ref<const Vec>& time_s, const Eigen::Ref<const VecI64>& radar,
         const Eigen::Ref<const Vec>& truth_time_s, const Eigen::Ref<const RowsX3>& truth_enu_m,
         const std::optional<fc::BatchOptions>& options, const std::optional<Vec>& track_time_s,
         const std::optional<RowsX3>& track_enu_m) {
        const auto sites =
            make_sites(site_enu, north, Vec(sigma_range_m), Vec(sigma_azimuth_rad), std::nullopt);
        const auto plots =
            make_plots(site_enu.rows(), time_s, radar, std::nullopt, std::nullopt, std::nullopt);
        const fc::DroneTrack truth =
            make_track(Vec(truth_time_s), RowsX3(truth_enu_m), "true track");
        const fc::DroneTrack gnss = make_track(track_time_s, track_enu_m, "drone track");
        const fc::BatchOptions opt = options.value_or(fc::BatchOptions{});
        fc::BatchCrb c;
        {
          py::gil_scoped_release release;
          c = fc::batch_crb(sites, plots, truth, opt, gnss);
        }
        py::dict d;
        d["bias_rad"] =
            Vec(Eigen::Map<const Vec>(c.bias_rad.data(), Eigen::Index(c.bias_rad.size())));
        d["clock_offset_s"] = Vec(
            Eigen::Map<const Vec>(c.clock_offset_s.data(), Eigen::Index(c.clock_offset_s.size())));
        d["range_bias_m"] =
            Vec(Eigen::Map<const Vec>(c.range_bias_m.data(), Eigen::Index(c.range_bias_m.size())));
        d["drone_height_m"] = c.drone_height_m;
        return d;
      },
      py::arg("site_enu_m"), py::arg("north_offset_rad"), py::arg("sigma_range_m"),
      py::arg("sigma_azimuth_rad"), py::arg("time_s"), py::arg("radar"), py::arg("truth_time_s"),
      py::arg("truth_enu_m"), py::arg("options") = py::none(), py::arg("track_time_s") = py::none(),
      py::arg("track_enu_m") = py::none(),
      "Cramer-Rao lower bounds (standard deviations) of the batch model for plots at the given "
      "(true) times and "
      "radars along the true track: {'bias_rad', 'clock_offset_s', 'range_bias_m' (NaN where not "
      "estimated), "
      "'drone_height_m'}.");

  m.def(
      "apply_faults",
      [](const fc::Layout& layout, const Eigen::Ref<const Vec>& time_s,
         const Eigen::Ref<const VecI64>& radar, const Eigen::Ref<const Vec>& range_m,
         const Eigen::Ref<const Vec>& azimuth_rad, const Eigen::Ref<const RowsX3>& drone_enu_m,
         const std::variant<fc::FaultOptions, std::string>& faults, std::uint64_t seed) {
        fc::SimulatedFlight clean;
        clean.plots = make_plots(static_cast<Eigen::Index>(layout.sites.size()), time_s, radar,
                                 Vec(range_m), Vec(azimuth_rad), std::nullopt);
        clean.drone_enu_m = drone_enu_m;
        const fc::FaultOptions f = faults_of(faults);
        fc::FaultedFlight ff;
        {
          py::gil_scoped_release release;
          Rng rng(seed);
          ff = fc::apply_faults(layout, clean, f, rng);
        }
        const auto p = static_cast<Eigen::Index>(ff.plots.size());
        Vec t(p), r(p), a(p), tt(p);
        VecI64 rad(p);
        VecBool fp(p);
        for (Eigen::Index k = 0; k < p; ++k) {
          const fc::Plot& q = ff.plots[std::size_t(k)];
          t[k] = q.time_s;
          rad[k] = q.radar;
          r[k] = q.range_m;
          a[k] = q.azimuth_rad;
          tt[k] = ff.true_time_s[std::size_t(k)];
          fp[k] = ff.false_plot[std::size_t(k)];
        }
        RowsX3 sites(static_cast<Eigen::Index>(ff.sites.size()), 3);
        for (std::size_t i = 0; i < ff.sites.size(); ++i)
          sites.row(Eigen::Index(i)) = ff.sites[i].enu_m.transpose();
        py::dict d;
        d["time_s"] = t;
        d["radar"] = rad;
        d["range_m"] = r;
        d["azimuth_rad"] = a;
        d["false_plot"] = fp;
        d["true_time_s"] = tt;
        d["site_enu_m"] = sites;
        d["clock_offset_s"] = ff.clock_offset_s;
        d["range_bias_m"] = ff.range_bias_m;
        d["drone_height_m"] = ff.drone_height_m;
        return d;
      },
      py::arg("layout"), py::arg("time_s"), py::arg("radar"), py::arg("range_m"),
      py::arg("azimuth_rad"), py::arg("drone_enu_m"), py::arg("faults") = "realistic",
      py::arg("seed") = 1,
      "The realistic faults applied to a clean simulated flight (simulate_flight's arrays), drawn "
      "from "
      "Rng(seed): the faulted plots sorted by radar time stamp plus the drawn truth.");

  bind_montecarlo(m);
}

}  // namespace fmcwnet::python
