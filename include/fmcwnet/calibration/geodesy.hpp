#pragma once
// WGS84 sites -> one common ENU frame (GeographicLib LocalCartesian), with each site's meridian
// convergence: a radar measures azimuth from true north at its own site, and in the common frame
// that north is rotated by about dlon * sin(lat).

#include <Eigen/Core>

#include <vector>

#include "fmcwnet/calibration/types.hpp"

namespace fmcwnet::calibration {

struct EnuSites {
  Eigen::Matrix<double, Eigen::Dynamic, 3> enu_m;  // (n, 3) east, north, up
  Eigen::VectorXd north_offset_rad;                // (n,) azimuth in the frame of each site's north
};

// Converts sites given by latitude/longitude (degrees) and ellipsoidal height (m) into the
// LocalCartesian frame centred on site `origin_index`. north_offset_rad is exact: the azimuth in
// the frame of the site's local north unit vector (LocalCartesian rotation matrix).
EnuSites geodetic_to_enu(const Eigen::Ref<const Eigen::VectorXd>& lat_deg,
                         const Eigen::Ref<const Eigen::VectorXd>& lon_deg,
                         const Eigen::Ref<const Eigen::VectorXd>& height_m, int origin_index = 0);

// The inverse: points of the LocalCartesian frame centred on (origin lat/lon in degrees, origin
// ellipsoidal height in m) -> rows (lat_deg, lon_deg, height_m).
Eigen::Matrix<double, Eigen::Dynamic, 3> enu_to_geodetic(
    double origin_lat_deg, double origin_lon_deg, double origin_height_m,
    const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 3>>& enu_m);

// The same, as RadarSite records (height_m keeps the ellipsoidal height, the datum of a known drone
// height); ids may be empty.
std::vector<RadarSite> sites_from_geodetic(const std::vector<std::string>& ids,
                                           const Eigen::Ref<const Eigen::VectorXd>& lat_deg,
                                           const Eigen::Ref<const Eigen::VectorXd>& lon_deg,
                                           const Eigen::Ref<const Eigen::VectorXd>& height_m,
                                           int origin_index = 0);

}  // namespace fmcwnet::calibration
