#include "fmcwnet/calibration/montecarlo.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "fmcwnet/calibration/simulate.hpp"
#include "fmcwnet/core/error.hpp"
#include "fmcwnet/core/limits.hpp"
#include "core/parallel.hpp"
#include "fmcwnet/core/random.hpp"

namespace fmcwnet::calibration {
namespace {

// Runs per parallel task: each task owns its buffers, so the inner loop does not allocate.
constexpr int kRunsPerTask = 64;

template <typename Set>
double pick(Rng& rng, const Set& set) {
  return set[static_cast<std::size_t>(rng.index(set.size()))];
}

void validate_set(const std::vector<double>& set, const char* field) {
  FMCWNET_REQUIRE(!set.empty(), field << " must not be empty");
  for (const double v : set)
    FMCWNET_REQUIRE(std::isfinite(v) && v >= 0.0,
                    field << " values must be non-negative, got " << v);
}

}  // namespace

void validate(const MonteCarloOptions& options, int radars) {
  validate(options.calibration, radars);
  FMCWNET_REQUIRE_AT(options.runs >= 1, "options", InvalidInput::kNoIndex, "runs",
                     "must be at least 1, got " << options.runs);
  FMCWNET_REQUIRE_AT(options.first_run >= 0, "options", InvalidInput::kNoIndex, "first_run",
                     "must be >= 0, got " << options.first_run);
  FMCWNET_REQUIRE_AT(options.threads >= 0 && options.threads <= kMaxThreads, "options",
                     InvalidInput::kNoIndex, "threads",
                     "must be in [0, " << kMaxThreads << "] (0 = all cores), got " << options.threads);
  // The per-run results: before, after and the fault study's paper/batch/bound arrays (runs, n).
  require_memory(8.0 * 6.0 * options.runs * std::max(radars, 1), "options", "runs",
                 (std::to_string(options.runs) + " runs of " + std::to_string(radars) + " radars").c_str());
  validate_set(options.sigma_range_set_m, "sigma_range_set_m");
  validate_set(options.sigma_azimuth_set_rad, "sigma_azimuth_set_rad");
  validate_set(options.scan_rate_set_hz, "scan_rate_set_hz");
  for (const double v : options.scan_rate_set_hz)
    FMCWNET_REQUIRE(v > 0.0, "scan_rate_set_hz values must be positive, got " << v);
  FMCWNET_REQUIRE(std::isfinite(options.max_bias_rad) && options.max_bias_rad >= 0.0 &&
                      options.max_bias_rad <= kPi,
                  "max_bias_rad must be in [0, pi], got " << options.max_bias_rad);
}

void draw_run_settings(const MonteCarloOptions& options, Eigen::Index radars, Rng& rng,
                       FlightScenario& sc) {
  sc.scan_rate_hz.resize(radars);
  sc.sigma_range_m.resize(radars);
  sc.sigma_azimuth_rad.resize(radars);
  sc.bias_rad.resize(radars);
  sc.scan_phase_s.setConstant(radars, kNaN);  // drawn by the simulator
  for (Eigen::Index i = 0; i < radars; ++i) {  // section 3, points 2e-2h
    sc.sigma_range_m[i] = pick(rng, options.sigma_range_set_m);
    sc.sigma_azimuth_rad[i] = pick(rng, options.sigma_azimuth_set_rad);
    sc.scan_rate_hz[i] = pick(rng, options.scan_rate_set_hz);
    sc.bias_rad[i] = rng.uniform(-options.max_bias_rad, options.max_bias_rad);
  }
}

FlightScenario run_settings(const Layout& layout, const MonteCarloOptions& options,
                            std::uint64_t run) {
  validate(layout);
  validate(options, static_cast<int>(layout.sites.size()));
  FlightScenario sc;
  sc.layout = layout;
  Rng rng(options.seed, run);
  draw_run_settings(options, static_cast<Eigen::Index>(layout.sites.size()), rng, sc);
  return sc;
}

SimulatedFlight simulate_run(const FlightScenario& scenario, const MonteCarloOptions& options,
                             std::uint64_t run) {
  validate(scenario);
  const auto n = static_cast<Eigen::Index>(scenario.layout.sites.size());
  validate(options, static_cast<int>(n));
  Rng rng(options.seed, run);
  FlightScenario drawn;
  draw_run_settings(options, n, rng, drawn);  // the run's draws, in the Monte Carlo's order
  const Route route(scenario.layout);
  std::vector<Track> tracks;
  std::vector<TrackTruth> truth;
  simulate_tracks(scenario, route, rng, tracks, &truth);
  return merge_tracks(tracks, truth);
}

MonteCarloResult montecarlo(const Layout& layout, const MonteCarloOptions& options) {
  validate(layout);
  const auto n = static_cast<Eigen::Index>(layout.sites.size());
  validate(options, static_cast<int>(n));

  MonteCarloResult res;
  res.layout = layout.name;
  for (const RadarSite& s : layout.sites) res.radar_ids.push_back(s.id);
  res.runs = options.runs;
  res.first_run = options.first_run;
  res.seed = options.seed;
  res.before_rad.resize(options.runs, n);
  res.after_rad.resize(options.runs, n);
  res.sigma_range_m.resize(options.runs, n);
  res.sigma_azimuth_rad.resize(options.runs, n);
  res.scan_rate_hz.resize(options.runs, n);
  res.epochs.resize(options.runs);

  const Route route(layout);
  const int tasks = (options.runs + kRunsPerTask - 1) / kRunsPerTask;
  const auto start = std::chrono::steady_clock::now();
  parallel_for(static_cast<std::size_t>(tasks), options.threads, [&](std::size_t task) {
    FlightScenario sc;
    sc.layout = layout;
    std::vector<Track> tracks;
    CalibrationWorkspace ws;
    CalibrationResult cal;
    const int first = static_cast<int>(task) * kRunsPerTask;
    const int last = std::min(options.runs, first + kRunsPerTask);
    for (int run = first; run < last; ++run) {
      Rng rng(options.seed, static_cast<std::uint64_t>(options.first_run) + std::uint64_t(run));
      draw_run_settings(options, n, rng, sc);
      simulate_tracks(sc, route, rng, tracks);
      for (std::size_t i = 0; i < tracks.size(); ++i)  // eq. (5): 2D radars, no elevation
        compute_distances(layout.sites[i], options.calibration, tracks[i]);
      calibrate_tracks(layout.sites, tracks, options.calibration, ws, cal);
      for (Eigen::Index i = 0; i < n; ++i) {
        res.before_rad(run, i) = sc.bias_rad[i];
        const double c = cal.radars[std::size_t(i)].correction_rad;
        res.after_rad(run, i) = std::isfinite(c) ? wrap_angle(sc.bias_rad[i] + c) : kNaN;
        res.sigma_range_m(run, i) = sc.sigma_range_m[i];
        res.sigma_azimuth_rad(run, i) = sc.sigma_azimuth_rad[i];
        res.scan_rate_hz(run, i) = sc.scan_rate_hz[i];
      }
      res.epochs[run] = cal.epochs;
    }
  });
  res.elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return res;
}

std::vector<RadarSummary> summarize(const MonteCarloResult& r) {
  const Eigen::Index n = r.before_rad.cols();
  const double six = deg_to_rad(6.0);
  std::vector<RadarSummary> out(static_cast<std::size_t>(n));
  auto stats = [six](const std::vector<double>& v) {
    ErrorStats s;
    if (v.empty()) return s;
    double sum = 0.0, best = std::abs(v[0]), worst = 0.0, above = 0.0;
    for (const double e : v) {
      sum += e;
      best = std::min(best, std::abs(e));
      worst = std::max(worst, std::abs(e));
      above += std::abs(e) > six ? 1.0 : 0.0;
    }
    const double m = static_cast<double>(v.size());
    s.mean_rad = sum / m;
    double ss = 0.0;
    for (const double e : v) ss += (e - s.mean_rad) * (e - s.mean_rad);
    s.std_rad = v.size() > 1 ? std::sqrt(ss / (m - 1.0)) : kNaN;
    s.best_rad = best;
    s.worst_rad = worst;
    s.above_6deg_fraction = above / m;
    return s;
  };
  std::vector<double> before, after;
  for (Eigen::Index i = 0; i < n; ++i) {
    RadarSummary& s = out[std::size_t(i)];
    before.clear();
    after.clear();
    double worse = 0.0;
    for (Eigen::Index run = 0; run < r.before_rad.rows(); ++run) {
      const double b = r.before_rad(run, i), a = r.after_rad(run, i);
      if (!std::isfinite(a)) {
        ++s.failed_runs;
        continue;
      }
      before.push_back(b);
      after.push_back(a);
      worse += std::abs(a) > std::abs(b) ? 1.0 : 0.0;
    }
    s.before = stats(before);
    s.after = stats(after);
    s.worse_fraction = after.empty() ? kNaN : worse / static_cast<double>(after.size());
  }
  return out;
}

}  // namespace fmcwnet::calibration
