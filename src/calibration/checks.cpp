#include "fmcwnet/calibration/checks.hpp"

#include <cmath>

#include "fmcwnet/core/angles.hpp"
#include "fmcwnet/core/error.hpp"

namespace fmcwnet::calibration {
namespace {
bool unknown_or_positive(double v) { return std::isnan(v) || (std::isfinite(v) && v > 0.0); }
}  // namespace

void check_sites(const std::vector<RadarSite>& sites) {
  FMCWNET_REQUIRE_AT(sites.size() >= 2, "sites", InvalidInput::kNoIndex, "radar",
                     "at least 2 radars are needed, got " << sites.size());
  for (std::size_t i = 0; i < sites.size(); ++i) {
    const RadarSite& s = sites[i];
    FMCWNET_REQUIRE_AT(s.enu_m.allFinite(), "sites", i, "enu_m", "position must be finite");
    FMCWNET_REQUIRE_AT(std::isfinite(s.north_offset_rad), "sites", i, "north_offset_rad",
                       "must be finite");
    FMCWNET_REQUIRE_AT(std::isnan(s.height_m) || std::isfinite(s.height_m), "sites", i, "height_m",
                       "must be finite or unknown (NaN)");
    FMCWNET_REQUIRE_AT(unknown_or_positive(s.sigma_range_m), "sites", i, "sigma_range_m",
                       "must be positive (> 0) or unknown, got " << s.sigma_range_m);
    FMCWNET_REQUIRE_AT(unknown_or_positive(s.sigma_azimuth_rad), "sites", i, "sigma_azimuth_rad",
                       "must be positive (> 0) or unknown");
    if (s.id.empty()) continue;
    for (std::size_t j = 0; j < i; ++j)
      FMCWNET_REQUIRE_AT(sites[j].id != s.id, "sites", i, "radar",
                         "duplicate radar id '" << s.id << "' (an earlier site has it)");
  }
}

void check_plots(const std::vector<Plot>& plots, int radars, bool measured) {
  for (std::size_t k = 0; k < plots.size(); ++k) {
    const Plot& q = plots[k];
    FMCWNET_REQUIRE_AT(q.radar >= 0 && q.radar < radars, "plots", k, "radar",
                       "radar index " << q.radar << " is not a site in [0, " << radars << ")");
    FMCWNET_REQUIRE_AT(std::isfinite(q.time_s), "plots", k, "time_s", "must be finite");
    if (!measured) continue;
    FMCWNET_REQUIRE_AT(std::isfinite(q.range_m) && q.range_m > 0.0, "plots", k, "range_m",
                       "must be finite and > 0, got " << q.range_m);
    FMCWNET_REQUIRE_AT(std::isfinite(q.azimuth_rad) && std::abs(q.azimuth_rad) <= 2.0 * kPi,
                       "plots", k, "azimuth_rad", "must be finite and within one turn of north");
    FMCWNET_REQUIRE_AT(std::isnan(q.elevation_rad) ||
                           (std::isfinite(q.elevation_rad) && std::abs(q.elevation_rad) < kPi / 2),
                       "plots", k, "elevation_rad",
                       "must be strictly between -90 and 90 deg, or not measured");
  }
}

}  // namespace fmcwnet::calibration
