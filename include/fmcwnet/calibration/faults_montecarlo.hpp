#pragma once
// The realistic-fault Monte Carlo: the paper's section 3 study (same draws per run as
// montecarlo.hpp) with faults.hpp on top, solved by the paper's method and by the batch solve on
// the same runs, with the batch model's Cramer-Rao bound per run. Run r draws its flight from
// Rng(seed, r) exactly as montecarlo() does, and its faults from a stream of their own,
// Rng(seed, 2^40 + r), so the paper-model part of a run does not depend on the faults.

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

#include "fmcwnet/calibration/batch.hpp"
#include "fmcwnet/calibration/faults.hpp"
#include "fmcwnet/calibration/layout.hpp"
#include "fmcwnet/calibration/montecarlo.hpp"

namespace fmcwnet::calibration {

struct FaultMonteCarloOptions {
  // Runs (from paper.first_run: a chunk of a bigger study), seed, threads, the section 3 noise /
  // rate / bias sets, and the paper method's options.
  MonteCarloOptions paper;
  FaultOptions faults;
  BatchOptions batch;
  // The batch solve also estimates what the enabled faults add: clock offsets (clock), range
  // biases (range-bias) and site offsets under the site prior (site: site_sigma_m). The drone
  // height is estimated when batch.estimate_height is set.
  bool fit_fault_unknowns = true;
  // Sites carry each radar's true sigma for the batch solve; otherwise it estimates the noise
  // from the residuals (as with a sites file without sigma columns).
  bool batch_knows_noise = false;
  bool compute_crb = true;
};

// The batch options a run uses (fit_fault_unknowns applied).
BatchOptions batch_options_for(const FaultMonteCarloOptions& options);

struct FaultMonteCarloResult {
  std::string layout;
  std::vector<std::string> radar_ids;
  std::string faults;  // fault_names()
  int runs = 0;
  int first_run = 0;
  std::uint64_t seed = 0;
  double elapsed_s = 0.0;
  // (runs, n) constant azimuth error before calibration (the drawn bias) and after it (wrapped
  // bias + correction) for each method; NaN where a method produced no correction.
  RunMatrix before_rad, paper_rad, batch_rad;
  RunMatrix batch_std_rad;  // the batch solve's own standard errors
  RunMatrix crb_rad;        // the batch model's bound at the truth (NaN without compute_crb)
  RunMatrix sigma_range_m, sigma_azimuth_rad, scan_rate_hz;  // drawn per run
  RunMatrix clock_offset_s, range_bias_m;                    // drawn faults (0 when off)
  RunMatrix batch_clock_error_s;  // estimated - true, relative to radar 0 without a drone track
  RunMatrix batch_range_bias_error_m;
  Eigen::VectorXd drone_height_m, batch_height_m;
  Eigen::VectorXi batch_warnings;        // warnings of the batch result per run
  Eigen::VectorXi batch_rejected;        // plots rejected (gate + outside the track) per run
  Eigen::VectorXi false_plots;           // false plots injected per run
  Eigen::VectorXi false_plots_rejected;  // ... of which the batch solve rejected
};

FaultMonteCarloResult fault_montecarlo(const Layout& layout, const FaultMonteCarloOptions& options);

// Per radar and method: error statistics over the compared runs, those in which both methods
// gave the radar a correction (NaN where undefined: no compared run; std of one run).
struct MethodErrorStats {
  double mean_rad = kNaN, std_rad = kNaN, rmse_rad = kNaN;
  double p99_rad = kNaN;            // 99th percentile of |error|
  double worst_rad = kNaN;          // max |error|
  double worse_fraction = kNaN;     // runs with |after| > |before|
  double max_worsening_rad = kNaN;  // max(|after| - |before|), 0 if never worse
  int failed_runs = 0;              // runs in which this method gave no correction
};
struct FaultRadarSummary {
  MethodErrorStats paper, batch;
  int compared_runs = 0;         // runs with a correction from both methods
  double crb_rms_rad = kNaN;     // sqrt(mean(crb^2)) over the compared runs with a bound
  double rmse_over_crb = kNaN;   // batch RMSE / crb_rms_rad over those same runs
};
std::vector<FaultRadarSummary> summarize(const FaultMonteCarloResult& result);

}  // namespace fmcwnet::calibration
