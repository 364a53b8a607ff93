#include "fmcwnet/calibration/simulate.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "fmcwnet/core/angles.hpp"
#include "fmcwnet/core/error.hpp"
#include "fmcwnet/core/limits.hpp"

namespace fmcwnet::calibration {

void validate(const FlightScenario& s) {
  validate(s.layout);
  const auto n = static_cast<Eigen::Index>(s.layout.sites.size());
  auto check_size = [n](const Eigen::VectorXd& v, const char* field) {
    FMCWNET_REQUIRE(v.size() == n, "scenario: " << field << " needs one value per radar (" << n
                                                << "), got " << v.size());
  };
  check_size(s.scan_rate_hz, "scan_rate_hz");
  check_size(s.sigma_range_m, "sigma_range_m");
  check_size(s.sigma_azimuth_rad, "sigma_azimuth_rad");
  check_size(s.bias_rad, "bias_rad");
  check_size(s.scan_phase_s, "scan_phase_s");
  for (Eigen::Index i = 0; i < n; ++i) {
    FMCWNET_REQUIRE(std::isfinite(s.scan_rate_hz[i]) && s.scan_rate_hz[i] > 0.0,
                    "scenario radar " << i << ": scan_rate_hz must be positive, got "
                                      << s.scan_rate_hz[i]);
    FMCWNET_REQUIRE(std::isfinite(s.sigma_range_m[i]) && s.sigma_range_m[i] >= 0.0,
                    "scenario radar " << i << ": sigma_range_m must be non-negative, got "
                                      << s.sigma_range_m[i]);
    FMCWNET_REQUIRE(std::isfinite(s.sigma_azimuth_rad[i]) && s.sigma_azimuth_rad[i] >= 0.0,
                    "scenario radar " << i << ": sigma_azimuth_rad must be non-negative, got "
                                      << s.sigma_azimuth_rad[i]);
    FMCWNET_REQUIRE(std::isfinite(s.bias_rad[i]),
                    "scenario radar " << i << ": bias_rad must be finite, got " << s.bias_rad[i]);
  }
  // The time of each radar's first scan and the plots of the flight: bounded before simulating
  // (a loop per scan of each radar runs from the phase to the end of the flight).
  const double duration_s = route_duration_s(s.layout);
  for (Eigen::Index i = 0; i < n; ++i)
    FMCWNET_REQUIRE_AT(std::isnan(s.scan_phase_s[i]) ||
                           (std::isfinite(s.scan_phase_s[i]) &&
                            std::abs(s.scan_phase_s[i]) <=
                                duration_s + 1.0 / s.scan_rate_hz[i]),
                       "scenario radars", i, "scan_phase_s",
                       "must be NaN (drawn) or within the flight of " << duration_s
                                                                     << " s, got "
                                                                     << s.scan_phase_s[i]);
  require_plots(duration_s, s.scan_rate_hz.sum(), "scenario", "scan_rate_hz");
}

void simulate_tracks(const FlightScenario& s, const Route& route, Rng& rng,
                     std::vector<Track>& tracks, std::vector<TrackTruth>* truth) {
  const std::size_t n = s.layout.sites.size();
  tracks.resize(n);
  if (truth) truth->assign(n, TrackTruth{});
  const double duration = route.duration_s();
  const double max_range = s.layout.detection_range_m;
  for (std::size_t i = 0; i < n; ++i) {
    const auto e = static_cast<Eigen::Index>(i);
    const RadarSite& site = s.layout.sites[i];
    Track& tr = tracks[i];
    tr.clear();
    const double period = 1.0 / s.scan_rate_hz[e];
    const double phase = std::isnan(s.scan_phase_s[e]) ? rng.uniform(0.0, period)
                                                        : s.scan_phase_s[e];
    if (truth) (*truth)[i].scan_phase_s = phase;
    const double sr = s.sigma_range_m[e], sa = s.sigma_azimuth_rad[e];
    const double bias = s.bias_rad[e] - site.north_offset_rad;
    int seg = 0;
    for (long k = 0;; ++k) {
      const double t = phase + static_cast<double>(k) * period;
      if (t > duration) break;
      if (t < 0.0) continue;
      const Eigen::Vector3d p = route.position(t, seg);
      const Eigen::Vector3d los = p - site.enu_m;
      const double range = los.norm();
      if (range > max_range) continue;  // beyond the detection range: no plot
      const double measured_range = range + sr * rng.normal();
      const double true_bearing = azimuth_of(los.x(), los.y());  // in the frame
      const double measured_azimuth = wrap_angle(true_bearing + bias + sa * rng.normal());
      if (!(measured_range > 0.0)) continue;  // a radar reports no non-positive range
      tr.time_s.push_back(t);
      tr.range_m.push_back(measured_range);
      tr.azimuth_rad.push_back(measured_azimuth);
      if (truth) {
        TrackTruth& tt = (*truth)[i];
        tt.range_m.push_back(range);
        tt.azimuth_rad.push_back(wrap_angle(true_bearing - site.north_offset_rad));
        tt.drone_enu_m.insert(tt.drone_enu_m.end(), {p.x(), p.y(), p.z()});
      }
    }
  }
}

SimulatedFlight merge_tracks(const std::vector<Track>& tracks,
                             const std::vector<TrackTruth>& truth) {
  const std::size_t n = tracks.size();
  std::vector<std::pair<std::size_t, std::size_t>> rows;  // (radar, k)
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = 0; k < tracks[i].size(); ++k) rows.emplace_back(i, k);
  std::stable_sort(rows.begin(), rows.end(), [&](const auto& a, const auto& b) {
    return tracks[a.first].time_s[a.second] < tracks[b.first].time_s[b.second];
  });
  SimulatedFlight out;
  out.plots.resize(rows.size());
  out.true_range_m.resize(rows.size());
  out.true_azimuth_rad.resize(rows.size());
  out.drone_enu_m.resize(static_cast<Eigen::Index>(rows.size()), 3);
  out.scan_phase_s.resize(static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) out.scan_phase_s[Eigen::Index(i)] = truth[i].scan_phase_s;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const auto [i, k] = rows[r];
    Plot& p = out.plots[r];
    p.time_s = tracks[i].time_s[k];
    p.radar = static_cast<int>(i);
    p.range_m = tracks[i].range_m[k];
    p.azimuth_rad = tracks[i].azimuth_rad[k];
    out.true_range_m[r] = truth[i].range_m[k];
    out.true_azimuth_rad[r] = truth[i].azimuth_rad[k];
    for (int c = 0; c < 3; ++c)
      out.drone_enu_m(Eigen::Index(r), c) = truth[i].drone_enu_m[3 * k + std::size_t(c)];
  }
  return out;
}

SimulatedFlight simulate_flight(const FlightScenario& scenario, std::uint64_t seed) {
  validate(scenario);
  const Route route(scenario.layout);
  Rng rng(seed);
  std::vector<Track> tracks;
  std::vector<TrackTruth> truth;
  simulate_tracks(scenario, route, rng, tracks, &truth);
  return merge_tracks(tracks, truth);
}

}  // namespace fmcwnet::calibration
