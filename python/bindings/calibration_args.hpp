#pragma once
// Shared by the calibration binding files: sites and plots from numpy arrays, with one-line
// errors naming the field and the 0-based row (the Python layer maps rows to file rows).
#include <Eigen/Core>

#include <fmcwnet/calibration/types.hpp>
#include <fmcwnet/core/error.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace fmcwnet::python {

// The array types of the calibration bindings (numpy row-major where rows are records).
namespace fc = fmcwnet::calibration;
using RowsX3 = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using RowsX2 = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;
using Rows = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using Vec = Eigen::VectorXd;
using VecI64 = Eigen::Matrix<std::int64_t, Eigen::Dynamic, 1>;
using VecBool = Eigen::Matrix<bool, Eigen::Dynamic, 1>;

// Sites from arrays; sigma arrays optional (NaN entries = unknown), heights optional (the
// datum of a known drone height).
inline std::vector<calibration::RadarSite> make_sites(
    const Eigen::Ref<const RowsX3>& enu,
    const Eigen::Ref<const Eigen::VectorXd>& north,
    const std::optional<Eigen::VectorXd>& sigma_range,
    const std::optional<Eigen::VectorXd>& sigma_azimuth,
    const std::optional<std::vector<std::string>>& ids,
    const std::optional<Eigen::VectorXd>& height = std::nullopt) {
  const Eigen::Index n = enu.rows();
  auto check = [n](Eigen::Index size, const char* field) {
    FMCWNET_REQUIRE_AT(size == n, "sites", InvalidInput::kNoIndex, field,
                       "one value per site expected (" << n << "), got " << size);
  };
  check(north.size(), "north_offset_rad");
  if (sigma_range) check(sigma_range->size(), "sigma_range_m");
  if (sigma_azimuth) check(sigma_azimuth->size(), "sigma_azimuth_rad");
  if (ids) check(static_cast<Eigen::Index>(ids->size()), "radar_ids");
  if (height) check(height->size(), "site_height_m");
  std::vector<calibration::RadarSite> sites(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    calibration::RadarSite& s = sites[std::size_t(i)];
    s.enu_m = enu.row(i).transpose();
    s.north_offset_rad = north[i];
    if (sigma_range) s.sigma_range_m = (*sigma_range)[i];
    if (sigma_azimuth) s.sigma_azimuth_rad = (*sigma_azimuth)[i];
    if (ids) s.id = (*ids)[std::size_t(i)];
    if (height) s.height_m = (*height)[i];
  }
  return sites;
}

inline std::vector<calibration::Plot> make_plots(
    Eigen::Index sites, const Eigen::Ref<const Eigen::VectorXd>& time_s,
    const Eigen::Ref<const Eigen::Matrix<std::int64_t, Eigen::Dynamic, 1>>& radar,
    const std::optional<Eigen::VectorXd>& range_m,
    const std::optional<Eigen::VectorXd>& azimuth_rad,
    const std::optional<Eigen::VectorXd>& elevation_rad) {
  const Eigen::Index p = time_s.size();
  auto check = [p](Eigen::Index size, const char* field) {
    FMCWNET_REQUIRE_AT(size == p, "plots", InvalidInput::kNoIndex, field,
                       "one value per plot expected (" << p << "), got " << size);
  };
  check(radar.size(), "radar");
  if (range_m) check(range_m->size(), "range_m");
  if (azimuth_rad) check(azimuth_rad->size(), "azimuth_rad");
  if (elevation_rad) check(elevation_rad->size(), "elevation_rad");
  std::vector<calibration::Plot> plots(static_cast<std::size_t>(p));
  for (Eigen::Index k = 0; k < p; ++k) {
    calibration::Plot& q = plots[std::size_t(k)];
    FMCWNET_REQUIRE_AT(radar[k] >= 0 && radar[k] < sites, "plots", k, "radar",
                       "radar index " << radar[k] << " is not a site in [0, " << sites << ")");
    q.time_s = time_s[k];
    q.radar = static_cast<int>(radar[k]);
    q.range_m = range_m ? (*range_m)[k] : 0.0;
    q.azimuth_rad = azimuth_rad ? (*azimuth_rad)[k] : 0.0;
    q.elevation_rad = elevation_rad ? (*elevation_rad)[k] : calibration::kNaN;
  }
  return plots;
}

}  // namespace fmcwnet::python
