#include "fmcwnet/calibration/faults_montecarlo.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "fmcwnet/calibration/calibrate.hpp"
#include "fmcwnet/calibration/simulate.hpp"
#include "fmcwnet/core/error.hpp"
#include "core/parallel.hpp"
#include "fmcwnet/core/random.hpp"

namespace fmcwnet::calibration {
namespace {

constexpr std::uint64_t kFaultStream = 1ULL << 40;
constexpr double kTruthStep = 0.5;  // s: sampling of the true route for the bound

}  // namespace

BatchOptions batch_options_for(const FaultMonteCarloOptions& o) {
  BatchOptions b = o.batch;
  if (o.fit_fault_unknowns) {
    b.estimate_clock_offset = b.estimate_clock_offset || o.faults.clock;
    b.estimate_range_bias = b.estimate_range_bias || o.faults.range_bias;
    if (o.faults.site) b.site_sigma_m = std::max(b.site_sigma_m, o.faults.site_sigma_m);
  }
  return b;
}

FaultMonteCarloResult fault_montecarlo(const Layout& layout, const FaultMonteCarloOptions& o) {
  validate(layout);
  const auto n = static_cast<Eigen::Index>(layout.sites.size());
  const MonteCarloOptions& mc = o.paper;
  validate(mc, static_cast<int>(n));
  validate(o.faults);
  const BatchOptions bo = batch_options_for(o);

  FaultMonteCarloResult res;
  res.layout = layout.name;
  for (const RadarSite& s : layout.sites) res.radar_ids.push_back(s.id);
  res.faults = fault_names(o.faults);
  res.runs = mc.runs;
  res.first_run = mc.first_run;
  res.seed = mc.seed;
  for (RunMatrix* m :
       {&res.before_rad, &res.paper_rad, &res.batch_rad, &res.batch_std_rad, &res.crb_rad,
        &res.sigma_range_m, &res.sigma_azimuth_rad, &res.scan_rate_hz, &res.clock_offset_s,
        &res.range_bias_m, &res.batch_clock_error_s, &res.batch_range_bias_error_m})
    m->setConstant(mc.runs, n, kNaN);
  res.drone_height_m.setConstant(mc.runs, kNaN);
  res.batch_height_m.setConstant(mc.runs, kNaN);
  for (Eigen::VectorXi* v :
       {&res.batch_warnings, &res.batch_rejected, &res.false_plots, &res.false_plots_rejected})
    v->setZero(mc.runs);

  const Route route(layout);
  const auto start = std::chrono::steady_clock::now();
  parallel_for(static_cast<std::size_t>(mc.runs), mc.threads, [&](std::size_t run_index) {
    const auto run = static_cast<Eigen::Index>(run_index);  // row of the result
    const std::uint64_t stream = static_cast<std::uint64_t>(mc.first_run) + run_index;
    Rng rng(mc.seed, stream);
    FlightScenario sc;
    sc.layout = layout;
    draw_run_settings(mc, n, rng, sc);  // the same draws as montecarlo()
    std::vector<Track> tracks;
    std::vector<TrackTruth> truth;
    simulate_tracks(sc, route, rng, tracks, &truth);
    Rng fault_rng(mc.seed, kFaultStream + stream);
    const FaultedFlight ff = apply_faults(layout, merge_tracks(tracks, truth), o.faults, fault_rng);
    res.drone_height_m(run) = ff.drone_height_m;
    for (Eigen::Index i = 0; i < n; ++i) {
      res.before_rad(run, i) = sc.bias_rad[i];
      res.sigma_range_m(run, i) = sc.sigma_range_m[i];
      res.sigma_azimuth_rad(run, i) = sc.sigma_azimuth_rad[i];
      res.scan_rate_hz(run, i) = sc.scan_rate_hz[i];
      res.clock_offset_s(run, i) = ff.clock_offset_s(i);
      res.range_bias_m(run, i) = ff.range_bias_m(i);
    }
    for (const bool f : ff.false_plot) res.false_plots(run) += f ? 1 : 0;

    try {
      const CalibrationResult pc = calibrate(ff.sites, ff.plots, mc.calibration);
      for (Eigen::Index i = 0; i < n; ++i) {
        const double c = pc.radars[std::size_t(i)].correction_rad;
        if (std::isfinite(c)) res.paper_rad(run, i) = wrap_angle(sc.bias_rad[i] + c);
      }
    } catch (const InvalidInput&) {  // no common epoch: no correction (NaN)
    }

    std::vector<RadarSite> sites = ff.sites, noisy = ff.sites;
    for (Eigen::Index i = 0; i < n; ++i) {
      noisy[i].sigma_range_m = sc.sigma_range_m[i];
      noisy[i].sigma_azimuth_rad = sc.sigma_azimuth_rad[i];
    }
    try {
      const BatchResult br = calibrate_batch(o.batch_knows_noise ? noisy : sites, ff.plots, bo);
      for (Eigen::Index i = 0; i < n; ++i) {
        const RadarCalibration& r = br.radars[i];
        res.batch_rad(run, i) = wrap_angle(sc.bias_rad[i] + r.correction_rad);
        res.batch_std_rad(run, i) = r.std_rad;
        if (bo.estimate_clock_offset)
          res.batch_clock_error_s(run, i) = (r.clock_offset_s - br.radars[0].clock_offset_s) -
                                            (ff.clock_offset_s(i) - ff.clock_offset_s(0));
        if (bo.estimate_range_bias)
          res.batch_range_bias_error_m(run, i) = r.range_bias_m - ff.range_bias_m(i);
      }
      res.batch_height_m(run) = br.drone_height_m;
      res.batch_warnings(run) = static_cast<int>(br.warnings.size());
      for (std::size_t k = 0; k < br.plot_status.size(); ++k) {
        const bool rejected = br.plot_status[k] != PlotStatus::used;
        res.batch_rejected(run) += rejected ? 1 : 0;
        res.false_plots_rejected(run) += rejected && ff.false_plot[k] ? 1 : 0;
      }
    } catch (const InvalidInput&) {  // nothing to initialize from: no correction (NaN)
    }

    if (o.compute_crb) {  // the bound for the friend drone's plots at their true times
      std::vector<Plot> plots;
      for (std::size_t k = 0; k < ff.plots.size(); ++k)
        if (!ff.false_plot[k]) {
          plots.push_back(ff.plots[k]);
          plots.back().time_s = ff.true_time_s[k];
        }
      DroneTrack truth_track;
      const int samples = static_cast<int>(std::floor(route.duration_s() / kTruthStep)) + 1;
      truth_track.time_s.resize(samples);
      truth_track.enu_m.resize(samples, 3);
      int seg = 0;
      for (int k = 0; k < samples; ++k) {
        truth_track.time_s(k) = k * kTruthStep;
        truth_track.enu_m.row(k) = route.position(k * kTruthStep, seg).transpose();
        truth_track.enu_m(k, 2) = ff.drone_height_m;
      }
      try {
        const BatchCrb c = batch_crb(noisy, plots, truth_track, bo);
        for (Eigen::Index i = 0; i < n; ++i) res.crb_rad(run, i) = c.bias_rad[i];
      } catch (const InvalidInput&) {
      }
    }
  });
  res.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

std::vector<FaultRadarSummary> summarize(const FaultMonteCarloResult& r) {
  const Eigen::Index n = r.before_rad.cols();
  std::vector<FaultRadarSummary> out(static_cast<std::size_t>(n));
  // Statistics of one method over the compared runs of radar i.
  auto stats = [&](const RunMatrix& after, Eigen::Index i, const std::vector<Eigen::Index>& runs) {
    MethodErrorStats s;
    for (Eigen::Index run = 0; run < after.rows(); ++run)
      s.failed_runs += std::isfinite(after(run, i)) ? 0 : 1;
    if (runs.empty()) return s;
    std::vector<double> mag;
    double sum = 0.0, ss = 0.0, worse = 0.0;
    s.max_worsening_rad = 0.0;
    for (const Eigen::Index run : runs) {
      const double a = after(run, i), b = r.before_rad(run, i);
      sum += a;
      ss += a * a;
      mag.push_back(std::abs(a));
      worse += std::abs(a) > std::abs(b) ? 1.0 : 0.0;
      s.max_worsening_rad = std::max(s.max_worsening_rad, std::abs(a) - std::abs(b));
    }
    const double m = static_cast<double>(runs.size());
    s.mean_rad = sum / m;
    s.rmse_rad = std::sqrt(ss / m);
    double var = 0.0;
    for (const Eigen::Index run : runs) var += std::pow(after(run, i) - s.mean_rad, 2);
    s.std_rad = runs.size() > 1 ? std::sqrt(var / (m - 1.0)) : kNaN;
    std::sort(mag.begin(), mag.end());
    const std::size_t k99 = static_cast<std::size_t>(std::ceil(0.99 * m)) - 1;
    s.p99_rad = mag[std::min(k99, mag.size() - 1)];
    s.worst_rad = mag.back();
    s.worse_fraction = worse / m;
    return s;
  };
  for (Eigen::Index i = 0; i < n; ++i) {
    FaultRadarSummary& s = out[std::size_t(i)];
    std::vector<Eigen::Index> runs;  // compared: both methods gave a correction
    for (Eigen::Index run = 0; run < r.before_rad.rows(); ++run)
      if (std::isfinite(r.paper_rad(run, i)) && std::isfinite(r.batch_rad(run, i)))
        runs.push_back(run);
    s.compared_runs = static_cast<int>(runs.size());
    s.paper = stats(r.paper_rad, i, runs);
    s.batch = stats(r.batch_rad, i, runs);
    double c2 = 0.0, e2 = 0.0;
    int nc = 0;
    for (const Eigen::Index run : runs)
      if (std::isfinite(r.crb_rad(run, i))) {
        c2 += r.crb_rad(run, i) * r.crb_rad(run, i);
        e2 += r.batch_rad(run, i) * r.batch_rad(run, i);
        ++nc;
      }
    if (nc > 0) {
      s.crb_rms_rad = std::sqrt(c2 / nc);
      s.rmse_over_crb = std::sqrt(e2 / nc) / s.crb_rms_rad;  // on the same runs
    }
  }
  return out;
}

}  // namespace fmcwnet::calibration
