#pragma once
// Flights for the batch-calibration tests, from the calibration simulator (simulate.hpp).

#include <Eigen/Core>

#include <vector>

#include "fmcwnet/calibration/layout.hpp"
#include "fmcwnet/calibration/simulate.hpp"
#include "fmcwnet/core/angles.hpp"

namespace batch_test {

namespace fc = fmcwnet::calibration;

// Every radar of `layout` scans at rate_hz with the given noise; biases in degrees.
inline fc::FlightScenario scenario(const fc::Layout& layout, double rate_hz, double sigma_range_m,
                                   double sigma_azimuth_deg, const std::vector<double>& bias_deg) {
  const auto n = static_cast<Eigen::Index>(layout.sites.size());
  fc::FlightScenario sc;
  sc.layout = layout;
  sc.scan_rate_hz.setConstant(n, rate_hz);
  sc.sigma_range_m.setConstant(n, sigma_range_m);
  sc.sigma_azimuth_rad.setConstant(n, fmcwnet::deg_to_rad(sigma_azimuth_deg));
  sc.bias_rad.resize(n);
  for (Eigen::Index i = 0; i < n; ++i)
    sc.bias_rad[i] = fmcwnet::deg_to_rad(bias_deg[std::size_t(i)]);
  sc.scan_phase_s.setConstant(n, fmcwnet::calibration::kNaN);
  return sc;
}

// The square's radars with one straight leg through the common coverage: a cubic spline
// reproduces a constant-velocity line exactly, so noise-free data must be fitted exactly.
inline fc::Layout straight_layout() {
  fc::Layout l = fc::builtin_layout("square");
  l.name = "straight";
  l.waypoints_en_m.resize(2, 2);
  l.waypoints_en_m << 150.0, 1850.0, 450.0, 1550.0;
  return l;
}

// The sites with a known noise model.
inline std::vector<fc::RadarSite> with_sigma(std::vector<fc::RadarSite> sites, double sigma_range_m,
                                             double sigma_azimuth_rad) {
  for (auto& s : sites) {
    s.sigma_range_m = sigma_range_m;
    s.sigma_azimuth_rad = sigma_azimuth_rad;
  }
  return sites;
}

}  // namespace batch_test
