#pragma once
// The Monte Carlo study of Nowak 2019, section 3: many simulated calibration flights over one
// layout, with per-run and per-radar noise, scan rate and constant azimuth error drawn from the
// paper's sets; multithreaded and deterministic (run r uses Rng(seed, r)).

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

#include "fmcwnet/calibration/calibrate.hpp"
#include "fmcwnet/calibration/layout.hpp"
#include "fmcwnet/calibration/simulate.hpp"
#include "fmcwnet/core/angles.hpp"
#include "fmcwnet/core/random.hpp"

namespace fmcwnet::calibration {

struct MonteCarloOptions {
  int runs = 95000;
  // The runs are first_run .. first_run + runs - 1 (run r uses Rng(seed, r)): chunks of a bigger
  // study computed anywhere concatenate to the same numbers.
  int first_run = 0;
  std::uint64_t seed = 1;
  int threads = 0;  // 0 = all cores
  // Section 3, points 2e-2h ("RMS azimuth ... m" means degrees, conventions).
  std::vector<double> sigma_range_set_m{0.6, 0.8, 1.0, 1.2};
  std::vector<double> sigma_azimuth_set_rad{deg_to_rad(0.8), deg_to_rad(1.0), deg_to_rad(1.2),
                                            deg_to_rad(1.4)};
  std::vector<double> scan_rate_set_hz{2.0, 1.0, 1.5, 0.5};
  double max_bias_rad = deg_to_rad(15.0);  // uniform in [-max, max)
  CalibrationOptions calibration;          // 2D radars: the assumed 5 deg elevation
};

using RunMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct MonteCarloResult {
  std::string layout;
  std::vector<std::string> radar_ids;
  int runs = 0;
  int first_run = 0;
  std::uint64_t seed = 0;
  double elapsed_s = 0.0;  // wall time of the runs
  // (runs, n): constant azimuth error before (the drawn bias) and after calibration
  // (bias + correction, wrapped; NaN where the radar got no epoch).
  RunMatrix before_rad, after_rad;
  RunMatrix sigma_range_m, sigma_azimuth_rad, scan_rate_hz;  // drawn per run
  Eigen::VectorXi epochs;                                    // (runs,)
};

// Checks the options for a layout of `radars` radars (FMCWNET_REQUIRE naming the field).
void validate(const MonteCarloOptions& options, int radars);

// One run's sensor settings (section 3, points 2e-2h, per radar independently): sigma_range_m,
// sigma_azimuth_rad, scan_rate_hz and bias_rad drawn from `rng` radar by radar; scan phases NaN
// (drawn by the simulator). Resizes the per-radar vectors of `sc`; sc.layout is not touched.
void draw_run_settings(const MonteCarloOptions& options, Eigen::Index radars, Rng& rng,
                       FlightScenario& sc);

MonteCarloResult montecarlo(const Layout& layout, const MonteCarloOptions& options = {});

// Run `run` of montecarlo(layout, options) as one flight. run_settings: the run's sensor settings
// (draw_run_settings with Rng(options.seed, run)). simulate_run: the flight of `scenario` from that
// same generator, advanced past the settings' draws, so that with the drawn settings it is exactly
// the run the Monte Carlo solves (settings changed in `scenario` keep the noise of the run).
FlightScenario run_settings(const Layout& layout, const MonteCarloOptions& options,
                            std::uint64_t run);
SimulatedFlight simulate_run(const FlightScenario& scenario, const MonteCarloOptions& options,
                             std::uint64_t run);

// Tables 1 and 2 of the paper (with its best/worst labels fixed) and the derived fractions.
struct ErrorStats {  // NaN where undefined (no runs; std of one run)
  double mean_rad = kNaN, std_rad = kNaN;
  double best_rad = kNaN;   // min |error|
  double worst_rad = kNaN;  // max |error|
  double above_6deg_fraction = kNaN;
};
struct RadarSummary {
  ErrorStats before, after;
  double worse_fraction = kNaN;  // runs with |after| > |before|
  int failed_runs = 0;           // runs without a correction (after NaN), excluded above
};
std::vector<RadarSummary> summarize(const MonteCarloResult& result);

}  // namespace fmcwnet::calibration
