#pragma once
// Shared data of network calibration (Nowak 2019): radar sites, their plots and each radar's
// answer (one record for both methods), SI units.

#include <Eigen/Core>

#include <limits>
#include <string>
#include <vector>

namespace fmcwnet::calibration {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One radar of the network, in the common ENU frame (x = east, y = north, z = up).
struct RadarSite {
  std::string id;
  Eigen::Vector3d enu_m = Eigen::Vector3d::Zero();
  // Azimuth of the site's true north in the common frame (meridian convergence): a bearing
  // measured from true north at the site equals (bearing in the frame) - north_offset_rad.
  double north_offset_rad = 0.0;
  // Height in the vertical datum of a known drone height (ellipsoidal for geodetic sites); NaN =
  // the up coordinate enu_m.z().
  double height_m = kNaN;
  double sigma_range_m = kNaN;      // NaN = unknown
  double sigma_azimuth_rad = kNaN;  // NaN = unknown
};

// One radar measurement ("plot"): slant range and azimuth from the radar's own north.
struct Plot {
  double time_s = 0.0;
  int radar = 0;                // index into the site list
  double range_m = 0.0;         // slant (3D) range
  double azimuth_rad = 0.0;     // measured, clockwise from the radar's (biased) north
  double elevation_rad = kNaN;  // NaN = not measured (2D radar)
};

// One radar's answer of either calibration method (CalibrationResult::radars of the paper's
// per-epoch method, BatchResult::radars of the batch solve), in site order. The first block is
// filled by both methods; the rest by the one named, the others keep their defaults.
struct RadarCalibration {
  double bias_rad = kNaN;        // measured = true + bias (eq. (3)); eq. (12) for the paper
  double correction_rad = kNaN;  // c = -bias (eq. (23))
  double std_rad = kNaN;  // standard error (paper: spread / sqrt(epochs); batch: normal matrix)
  double residual_rms_azimuth_rad =
      kNaN;                            // paper: of wrap(per-epoch error - bias); batch: of plots
  double residual_rms_range_m = kNaN;  // paper: at the epoch solutions; batch: of plots
  // The paper's method.
  int epochs_used = 0;  // epochs that used the radar
  // The batch solve.
  double crb_rad = kNaN;        // Cramer-Rao bound of the bias at the estimate
  double clock_offset_s = 0.0;  // true time = radar time + clock offset
  double clock_offset_std_s = kNaN;
  double range_bias_m = 0.0;  // measured range = true range + range bias
  double range_bias_std_m = kNaN;
  Eigen::Vector2d site_offset_m = Eigen::Vector2d::Zero();  // true site = reported + offset (e, n)
  Eigen::Vector2d site_offset_std_m = Eigen::Vector2d::Constant(kNaN);
  double sigma_range_m = kNaN;  // noise used: given by the site or estimated from residuals
  double sigma_azimuth_rad = kNaN;
  bool sigma_estimated = false;
  int plots = 0;  // plots of this radar in the input
  int plots_used = 0;
  int rejected_gate = 0;           // residual beyond gate_sigma: false plot or another target
  int rejected_outside_track = 0;  // no friend track at that time
  double residual_chi2 = kNaN;     // sum of squared normalized residuals of the used plots
  double residual_chi2_dof = kNaN;
  double drift_chi2 = kNaN;  // segment means of the normalized residuals (radar moved?)
  int drift_dof = 0;
  // Radial speed of the fitted trajectory toward the radar at its used plots: the fastest approach
  // (most negative) and recession (most positive), Nowak 2019 section 3, point 4.
  double min_radial_speed_mps = kNaN;
  double max_radial_speed_mps = kNaN;
};

}  // namespace fmcwnet::calibration
