#include "fmcwnet/calibration/geodesy.hpp"

#include <GeographicLib/LocalCartesian.hpp>

#include <cmath>

#include "fmcwnet/core/error.hpp"

namespace fmcwnet::calibration {

EnuSites geodetic_to_enu(const Eigen::Ref<const Eigen::VectorXd>& lat_deg,
                         const Eigen::Ref<const Eigen::VectorXd>& lon_deg,
                         const Eigen::Ref<const Eigen::VectorXd>& height_m, int origin_index) {
  const Eigen::Index n = lat_deg.size();
  FMCWNET_REQUIRE(n >= 1, "sites: at least one site is needed");
  FMCWNET_REQUIRE(lon_deg.size() == n && height_m.size() == n,
                  "sites: lat_deg, lon_deg and height_m must have the same length, got "
                      << n << ", " << lon_deg.size() << ", " << height_m.size());
  FMCWNET_REQUIRE(origin_index >= 0 && origin_index < n,
                  "origin_index must be in [0, " << n << "), got " << origin_index);
  for (Eigen::Index i = 0; i < n; ++i) {
    FMCWNET_REQUIRE_AT(std::isfinite(lat_deg[i]) && std::abs(lat_deg[i]) < 90.0, "sites", i,
                       "lat_deg", "must be finite and in (-90, 90), got " << lat_deg[i]);
    FMCWNET_REQUIRE_AT(std::isfinite(lon_deg[i]) && std::abs(lon_deg[i]) <= 180.0, "sites", i,
                       "lon_deg", "must be finite and in [-180, 180], got " << lon_deg[i]);
    FMCWNET_REQUIRE_AT(std::isfinite(height_m[i]) && std::abs(height_m[i]) < 1.0e5, "sites", i,
                       "height_m", "must be finite and within 100 km, got " << height_m[i]);
  }
  const GeographicLib::LocalCartesian frame(lat_deg[origin_index], lon_deg[origin_index],
                                            height_m[origin_index]);
  EnuSites out;
  out.enu_m.resize(n, 3);
  out.north_offset_rad.resize(n);
  std::vector<double> m(9);
  for (Eigen::Index i = 0; i < n; ++i) {
    double x, y, z;
    frame.Forward(lat_deg[i], lon_deg[i], height_m[i], x, y, z, m);
    out.enu_m.row(i) << x, y, z;
    // v_frame = M * v_site (row-major M): the site's north (0, 1, 0) is column 1 of M.
    out.north_offset_rad[i] = std::atan2(m[1], m[4]);
  }
  return out;
}

Eigen::Matrix<double, Eigen::Dynamic, 3> enu_to_geodetic(
    double origin_lat_deg, double origin_lon_deg, double origin_height_m,
    const Eigen::Ref<const Eigen::Matrix<double, Eigen::Dynamic, 3>>& enu_m) {
  FMCWNET_REQUIRE(std::isfinite(origin_lat_deg) && std::abs(origin_lat_deg) < 90.0 &&
                      std::isfinite(origin_lon_deg) && std::isfinite(origin_height_m),
                  "origin: lat_deg must be in (-90, 90) and lon_deg, height_m finite, got "
                      << origin_lat_deg << ", " << origin_lon_deg << ", " << origin_height_m);
  const GeographicLib::LocalCartesian frame(origin_lat_deg, origin_lon_deg, origin_height_m);
  Eigen::Matrix<double, Eigen::Dynamic, 3> out(enu_m.rows(), 3);
  for (Eigen::Index k = 0; k < enu_m.rows(); ++k) {
    FMCWNET_REQUIRE(enu_m.row(k).allFinite(), "point " << k << ": enu_m must be finite");
    double lat, lon, h;
    frame.Reverse(enu_m(k, 0), enu_m(k, 1), enu_m(k, 2), lat, lon, h);
    out.row(k) << lat, lon, h;
  }
  return out;
}

std::vector<RadarSite> sites_from_geodetic(const std::vector<std::string>& ids,
                                           const Eigen::Ref<const Eigen::VectorXd>& lat_deg,
                                           const Eigen::Ref<const Eigen::VectorXd>& lon_deg,
                                           const Eigen::Ref<const Eigen::VectorXd>& height_m,
                                           int origin_index) {
  const EnuSites enu = geodetic_to_enu(lat_deg, lon_deg, height_m, origin_index);
  FMCWNET_REQUIRE(ids.empty() || ids.size() == static_cast<std::size_t>(lat_deg.size()),
                  "sites: ids must be empty or one per site, got " << ids.size());
  std::vector<RadarSite> sites(static_cast<std::size_t>(lat_deg.size()));
  for (std::size_t i = 0; i < sites.size(); ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    if (!ids.empty()) sites[i].id = ids[i];
    sites[i].enu_m = enu.enu_m.row(r).transpose();
    sites[i].north_offset_rad = enu.north_offset_rad[r];
    sites[i].height_m = height_m[r];
  }
  return sites;
}

}  // namespace fmcwnet::calibration
