#pragma once
// Shared data of network calibration (Nowak 2019): radar sites and their plots, SI units.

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

}  // namespace fmcwnet::calibration
