// Batch maximum-likelihood calibration: one solve of a whole calibration flight at 2 Hz
// (the paper's 4-radar square, 10 min 40 s, and 3-radar triangle, 11 min 10 s), clean and with
// every realistic fault, and the Cramer-Rao bound; accuracy beside the time (counters).
#include <benchmark/benchmark.h>

#include <cmath>

#include "fmcwnet/calibration/batch.hpp"
#include "fmcwnet/calibration/faults.hpp"
#include "fmcwnet/calibration/faults_montecarlo.hpp"
#include "fmcwnet/calibration/simulate.hpp"
#include "fmcwnet/core/angles.hpp"

namespace fc = fmcwnet::calibration;
using fmcwnet::deg_to_rad;
using fmcwnet::rad_to_deg;

namespace {

struct Flight {
  fc::FlightScenario scenario;
  fc::FaultedFlight faulted;
  fc::BatchOptions options;
};

// Every radar at 2 Hz with the paper's noise (1 m, 1 deg) and biases within +-15 deg.
Flight make_flight(const char* layout, const char* faults) {
  Flight f;
  fc::FlightScenario& sc = f.scenario;
  sc.layout = fc::builtin_layout(layout);
  const auto n = static_cast<Eigen::Index>(sc.layout.sites.size());
  sc.scan_rate_hz.setConstant(n, 2.0);
  sc.sigma_range_m.setConstant(n, 1.0);
  sc.sigma_azimuth_rad.setConstant(n, deg_to_rad(1.0));
  sc.bias_rad = Eigen::VectorXd::LinSpaced(n, deg_to_rad(-14.0), deg_to_rad(13.0));
  sc.scan_phase_s.setConstant(n, fc::kNaN);
  const fc::FaultOptions fo = fc::parse_faults(faults);
  fmcwnet::Rng rng(7);
  f.faulted = fc::apply_faults(sc.layout, fc::simulate_flight(sc, 5), fo, rng);
  fc::FaultMonteCarloOptions study;
  study.faults = fo;
  f.options = fc::batch_options_for(study);  // what the fault study fits for these faults
  return f;
}

void BM_BatchCalibration(benchmark::State& state, const char* layout, const char* faults) {
  const Flight f = make_flight(layout, faults);
  fc::BatchResult r;
  for (auto _ : state) {
    r = fc::calibrate_batch(f.faulted.sites, f.faulted.plots, f.options);
    benchmark::DoNotOptimize(r.radars.data());
  }
  double se = 0.0, std_sum = 0.0, crb_sum = 0.0;
  const auto n = static_cast<double>(r.radars.size());
  for (std::size_t i = 0; i < r.radars.size(); ++i) {
    const double e = r.radars[i].bias_rad - f.scenario.bias_rad[Eigen::Index(i)];
    se += e * e;
    std_sum += r.radars[i].std_rad;
    crb_sum += r.radars[i].crb_rad;
  }
  state.counters["plots"] = static_cast<double>(f.faulted.plots.size());
  state.counters["iterations"] = r.iterations;
  state.counters["rms_err_deg"] = rad_to_deg(std::sqrt(se / n));
  state.counters["mean_std_deg"] = rad_to_deg(std_sum / n);
  state.counters["mean_crb_deg"] = rad_to_deg(crb_sum / n);
  state.counters["warnings"] = static_cast<double>(r.warnings.size());
}

void BM_BatchCrb(benchmark::State& state) {
  const Flight f = make_flight("square", "none");
  const fc::Route route(f.scenario.layout);
  fc::DroneTrack truth;
  const int samples = static_cast<int>(route.duration_s() / 0.5) + 1;
  truth.time_s.resize(samples);
  truth.enu_m.resize(samples, 3);
  int seg = 0;
  for (int k = 0; k < samples; ++k) {
    truth.time_s(k) = 0.5 * k;
    truth.enu_m.row(k) = route.position(0.5 * k, seg).transpose();
  }
  std::vector<fc::RadarSite> sites = f.scenario.layout.sites;
  for (auto& s : sites) {
    s.sigma_range_m = 1.0;
    s.sigma_azimuth_rad = deg_to_rad(1.0);
  }
  fc::BatchCrb c;
  for (auto _ : state) {
    c = fc::batch_crb(sites, f.faulted.plots, truth);
    benchmark::DoNotOptimize(c.bias_rad.data());
  }
  state.counters["crb_R1_deg"] = rad_to_deg(c.bias_rad[0]);
}

}  // namespace

BENCHMARK_CAPTURE(BM_BatchCalibration, square_2hz, "square", "none")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BatchCalibration, triangle_2hz, "triangle", "none")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BatchCalibration, square_2hz_realistic, "square", "realistic")
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BatchCrb)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
