#pragma once
// Batch maximum-likelihood north calibration: one robust weighted nonlinear least-squares solve
// over every plot at its own time stamp (beyond Nowak 2019's per-epoch method; see
// docs/calibration-batch.md). Unknowns: the drone trajectory (uniform cubic B-spline in east and
// north), each radar's azimuth bias, and optionally each radar's clock offset and range bias and
// the drone's constant height.
//
// Measurement model of plot k of radar i (frame ENU, site s_i, north offset o_i):
//   range   = |p(t_k + clock_i) - s_i| + range_bias_i      (3D, p = (east, north, height))
//   azimuth = wrap(atan2(de, dn) - o_i + bias_i)            (measured = true + bias, eq. (3))

#include <Eigen/Core>

#include <string>
#include <vector>

#include "fmcwnet/calibration/batch_spline.hpp"
#include "fmcwnet/calibration/types.hpp"
#include "fmcwnet/core/angles.hpp"

namespace fmcwnet::calibration {

// Friend drone positions logged by its own GNSS receiver (true time, common ENU frame), e.g. from
// `--drone-track`: a prior on the trajectory. Empty = no track.
struct DroneTrack {
  Eigen::VectorXd time_s;
  Eigen::Matrix<double, Eigen::Dynamic, 3> enu_m;  // rows: east, north, up
  bool empty() const { return time_s.size() == 0; }
};

struct BatchOptions {
  // Trajectory: knot spacing of the spline and the motion prior (second differences of the control
  // points, i.e. acceleration at the knots, with this standard deviation; Huber beyond
  // acceleration_huber_k sigmas, 0 = Gaussian).
  double knot_spacing_s = 1.0;
  double acceleration_sigma_mps2 = 1.0;
  double acceleration_huber_k = 2.0;
  double max_speed_mps = 30.0;  // initialization: speed gate linking epochs into one track

  // Optional unknowns. Clock offsets are relative to a reference radar (BatchResult::
  // clock_reference) unless a drone track is given.
  bool estimate_clock_offset = false;
  bool estimate_range_bias = false;
  // Reported sites uncertain by this standard deviation per horizontal axis (e.g. 0.5 m for SBAS):
  // each site's east/north offset becomes an unknown with this prior, so that the standard errors
  // and the bound include the site uncertainty. 0 = sites exact.
  double site_sigma_m = 0.0;
  // Drone height (frame up): estimated as one constant, or fixed at drone_height_m, or (estimate
  // false and drone_height_m NaN) eq. (5): horizontal distance = range * cos(E) with E the measured
  // elevation or assumed_elevation_rad.
  bool estimate_height = true;
  double drone_height_m = kNaN;  // fixed height, or the initial value when estimated
  double assumed_elevation_rad = deg_to_rad(5.0);

  // Robust loss and gating: Huber with threshold huber_k (in sigmas) on each normalized residual;
  // a plot whose normalized (range, azimuth) distance exceeds gate_sigma is rejected.
  double huber_k = 3.0;
  double gate_sigma = 5.0;

  // Drone track prior (when a track is given): per-axis standard deviations, the receiver's
  // (a drone's single-frequency GNSS ~1-2 m, RTK ~0.02 m). The clock offsets are absolute through
  // it: their precision follows it (docs/calibration.md).
  double track_sigma_m = 2.0;
  double track_sigma_up_m = 4.0;

  // Consistency check: warn when a chi-square exceeds its quantile at 1 - warn_probability.
  double warn_probability = 1e-4;
  // Warn for a radar whose clock offset and range bias are both fitted when the friend was not
  // both approached and receded from at this radial speed (Nowak 2019, section 3, point 4: also the
  // route planner's criterion): with a near-constant radial speed the two trade against each other
  // (range + speed * clock), and range errors below the noise model's reach move them, and the
  // bias with them, by more than their standard errors.
  double separation_radial_speed_mps = 2.5;
  int consistency_segments = 10;  // time segments per radar for the residual-drift test

  int max_iterations = 50;       // Gauss-Newton / Levenberg-Marquardt per outer pass
  int max_outer_iterations = 4;  // noise re-estimation, gating and motion-prior reweighting passes
};

// Per-plot outcome, in input order.
enum class PlotStatus : int { used = 0, gate = 1, outside_track = 2 };

struct BatchResult {
  std::vector<RadarCalibration> radars;  // the batch solve's fields filled
  SplineTrajectory trajectory;
  double drone_height_m = kNaN;
  double drone_height_std_m = kNaN;
  std::vector<PlotStatus> plot_status;
  // The radar the clock offsets are relative to (its offset 0): without a drone track, the first
  // radar in site order with at least 10 plots (radar 0 if none has); -1 with a drone track or
  // without clock offsets.
  int clock_reference = -1;
  int iterations = 0;      // Gauss-Newton steps, all passes
  bool converged = false;  // the last pass met its convergence test
  bool settled = false;    // noise estimates and gating stopped changing (max_outer_iterations)
  double chi2 = kNaN;
  double chi2_dof = kNaN;
  std::vector<std::string> warnings;
};

// The options' own checks (ceres-style Options validation): InvalidInput with source "options"
// and the field. calibrate_batch() and batch_crb() call it.
void validate(const BatchOptions& options);

// The batch solve. Sites carry sigma_range_m / sigma_azimuth_rad when known (NaN: estimated from
// the residuals, robust scale). Throws InvalidInput on bad input.
BatchResult calibrate_batch(const std::vector<RadarSite>& sites, const std::vector<Plot>& plots,
                            const BatchOptions& options = {}, const DroneTrack& track = {});

// Cramer-Rao lower bounds (standard deviations) of the batch model's parameters.
struct BatchCrb {
  std::vector<double> bias_rad;
  std::vector<double> clock_offset_s;  // NaN where not estimated
  std::vector<double> range_bias_m;    // NaN where not estimated
  double drone_height_m = kNaN;        // NaN where not estimated
};

// The bound for a layout, route, scan times and noise: the Fisher information of the batch model
// at the true trajectory `truth` (time, east/north/up; the spline is fitted to it, the height is
// its mean up), for plots at their time stamps (taken as true times; measured values are not used)
// with each site's sigma_range_m and sigma_azimuth_rad (required). Same unknowns and motion prior
// as calibrate_batch with `options`; `gnss` adds the drone-track prior.
BatchCrb batch_crb(const std::vector<RadarSite>& sites, const std::vector<Plot>& plots,
                   const DroneTrack& truth, const BatchOptions& options = {},
                   const DroneTrack& gnss = {});

}  // namespace fmcwnet::calibration
