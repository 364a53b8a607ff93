// Network north calibration (Nowak 2019): one per-epoch solve (reduced vs the printed full
// system), one whole calibration of an 11-minute flight, and Monte Carlo runs per second, with the
// accuracy beside the time (counters).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>

#include "fmcwnet/calibration/calibrate.hpp"
#include "fmcwnet/calibration/epoch_solver.hpp"
#include "fmcwnet/calibration/montecarlo.hpp"
#include "calibration/reference_full_system.hpp"
#include "fmcwnet/calibration/simulate.hpp"
#include "fmcwnet/core/angles.hpp"
#include "fmcwnet/core/random.hpp"

namespace fc = fmcwnet::calibration;
using fmcwnet::deg_to_rad;
using fmcwnet::rad_to_deg;

namespace {

// A batch of epochs of the built-in layout (n radars) at random route points, biases within
// +-15 deg, the paper's noise (1 m, 1 deg).
struct EpochBatch {
  std::vector<Eigen::Matrix2Xd> sites;
  std::vector<Eigen::VectorXd> offset, distance, azimuth, bias;
};

EpochBatch make_epochs(const std::string& layout, int count) {
  const fc::Layout l = fc::builtin_layout(layout);
  const fc::Route route(l);
  const auto n = static_cast<Eigen::Index>(l.sites.size());
  fmcwnet::Rng rng(5);
  EpochBatch b;
  for (int e = 0; e < count; ++e) {
    int seg = 0;
    const Eigen::Vector3d p = route.position(rng.uniform(0.0, route.duration_s()), seg);
    Eigen::Matrix2Xd s(2, n);
    Eigen::VectorXd d(n), a(n), bias(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      s.col(i) = l.sites[std::size_t(i)].enu_m.head<2>();
      const Eigen::Vector2d v = p.head<2>() - s.col(i);
      bias[i] = rng.uniform(deg_to_rad(-15.0), deg_to_rad(15.0));
      d[i] = v.norm() + rng.normal();
      a[i] = fmcwnet::wrap_angle(fmcwnet::azimuth_of(v.x(), v.y()) + bias[i] +
                                 deg_to_rad(1.0) * rng.normal());
    }
    b.sites.push_back(s);
    b.offset.push_back(Eigen::VectorXd::Zero(n));
    b.distance.push_back(d);
    b.azimuth.push_back(a);
    b.bias.push_back(bias);
  }
  return b;
}

const char* layout_of(int radars) { return radars == 3 ? "triangle" : "square"; }

void BM_EpochSolveReduced(benchmark::State& state) {
  const EpochBatch b = make_epochs(layout_of(int(state.range(0))), 256);
  const auto n = static_cast<Eigen::Index>(state.range(0));
  Eigen::VectorXd delta(n), res(n);
  std::size_t k = 0;
  double iterations = 0.0, err = 0.0;
  for (auto _ : state) {
    const fc::EpochSolution s = fc::solve_epoch(b.sites[k], b.offset[k], b.distance[k],
                                                b.azimuth[k], 20, 1.0, delta, res);
    benchmark::DoNotOptimize(delta.data());
    iterations += s.iterations;
    err += (delta - b.bias[k]).cwiseAbs().sum() / double(n);
    k = (k + 1) % b.sites.size();
  }
  state.counters["iterations"] = iterations / double(state.iterations());
  state.counters["mean_abs_err_deg"] = rad_to_deg(err / double(state.iterations()));
}

void BM_EpochSolveFullReference(benchmark::State& state) {
  const EpochBatch b = make_epochs(layout_of(int(state.range(0))), 256);
  const auto n = static_cast<Eigen::Index>(state.range(0));
  Eigen::VectorXd delta, res, delta_reduced(n), res_reduced(n);
  std::size_t k = 0;
  double max_diff = 0.0;
  for (auto _ : state) {
    fc::reference::solve_epoch_full(b.sites[k], b.offset[k], b.distance[k], b.azimuth[k], 20, 1.0,
                                    delta, res);
    benchmark::DoNotOptimize(delta.data());
    state.PauseTiming();
    fc::solve_epoch(b.sites[k], b.offset[k], b.distance[k], b.azimuth[k], 20, 1.0, delta_reduced,
                    res_reduced);
    max_diff = std::max(max_diff, (delta - delta_reduced).cwiseAbs().maxCoeff());
    state.ResumeTiming();
    k = (k + 1) % b.sites.size();
  }
  state.counters["max_diff_vs_reduced_rad"] = max_diff;
}

// One calibration of a whole flight (triangle 11 min 10 s, square 10 min 40 s), all radars at the
// given scan rate, the paper's noise and the assumed 5 deg elevation.
void BM_CalibrateFlight(benchmark::State& state) {
  fc::FlightScenario s;
  s.layout = fc::builtin_layout(layout_of(int(state.range(0))));
  const auto n = static_cast<Eigen::Index>(s.layout.sites.size());
  s.scan_rate_hz.setConstant(n, double(state.range(1)));
  s.sigma_range_m.setConstant(n, 1.0);
  s.sigma_azimuth_rad.setConstant(n, deg_to_rad(1.0));
  s.bias_rad = Eigen::VectorXd::LinSpaced(n, deg_to_rad(-12.0), deg_to_rad(14.0));
  s.scan_phase_s.setConstant(n, fc::kNaN);
  const fc::SimulatedFlight f = fc::simulate_flight(s, 1);
  fc::CalibrationResult r;
  for (auto _ : state) {
    r = fc::calibrate(s.layout.sites, f.plots);
    benchmark::DoNotOptimize(r.radars.data());
  }
  double max_err = 0.0, max_std = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const fc::RadarCalibration& x = r.radars[std::size_t(i)];
    max_err = std::max(max_err, std::abs(x.bias_rad - s.bias_rad[i]));
    max_std = std::max(max_std, x.std_rad);
  }
  state.counters["plots"] = double(f.plots.size());
  state.counters["epochs"] = r.epochs;
  state.counters["max_abs_err_deg"] = rad_to_deg(max_err);
  state.counters["max_std_deg"] = rad_to_deg(max_std);
}

// Monte Carlo of section 3: runs per second on 1 and 2 threads; after-calibration error std.
void BM_MonteCarlo(benchmark::State& state) {
  const fc::Layout l = fc::builtin_layout(layout_of(int(state.range(0))));
  fc::MonteCarloOptions o;
  o.runs = 512;
  o.threads = int(state.range(1));
  fc::MonteCarloResult r;
  for (auto _ : state) {
    r = fc::montecarlo(l, o);
    benchmark::DoNotOptimize(r.after_rad.data());
    o.seed++;
  }
  double worst_std = 0.0;
  for (const fc::RadarSummary& s : fc::summarize(r))
    worst_std = std::max(worst_std, s.after.std_rad);
  state.counters["runs_per_s"] =
      benchmark::Counter(double(o.runs) * double(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["after_std_deg_worst_radar"] = rad_to_deg(worst_std);
}

}  // namespace

BENCHMARK(BM_EpochSolveReduced)->Arg(3)->Arg(4);
BENCHMARK(BM_EpochSolveFullReference)->Arg(3)->Arg(4);
BENCHMARK(BM_CalibrateFlight)->Args({3, 1})->Args({4, 2})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MonteCarlo)->Args({3, 1})->Args({4, 1})->Args({3, 2})->Args({4, 2})
    ->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
