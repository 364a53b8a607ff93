#pragma once
// Calibration-flight simulator (Nowak 2019, section 3): a drone flies a layout's route; each radar
// scans at its own rate and phase and reports plots in the real-data format: slant range from the
// 3D geometry + noise, azimuth = true bearing from the radar's own true north + constant bias +
// noise (wrapped), no elevation (2D radars), nothing beyond the detection range.

#include <Eigen/Core>

#include <cstdint>
#include <vector>

#include "fmcwnet/calibration/calibrate.hpp"
#include "fmcwnet/calibration/layout.hpp"
#include "fmcwnet/calibration/types.hpp"
#include "fmcwnet/core/random.hpp"

namespace fmcwnet::calibration {

struct FlightScenario {
  Layout layout;
  // Per radar (n).
  Eigen::VectorXd scan_rate_hz;
  Eigen::VectorXd sigma_range_m;
  Eigen::VectorXd sigma_azimuth_rad;
  Eigen::VectorXd bias_rad;      // eq. (3): A_m = A + bias
  Eigen::VectorXd scan_phase_s;  // first plot time; NaN = drawn uniformly in [0, 1 / rate)
};

// Checks a scenario (FMCWNET_REQUIRE naming the field and radar).
void validate(const FlightScenario& scenario);

// Truth of one simulated track, plot by plot.
struct TrackTruth {
  std::vector<double> range_m, azimuth_rad;  // noise- and bias-free, own north
  std::vector<double> drone_enu_m;           // (p, 3) row-major
  double scan_phase_s = 0.0;
};

// Simulates every radar's track (time, range_m, azimuth_rad filled; distance_m left empty) into
// `tracks`, reusing its storage. Draws from `rng` radar by radar: the scan phase (if NaN), then
// per plot the range and the azimuth noise. The route must be Route(scenario.layout).
void simulate_tracks(const FlightScenario& scenario, const Route& route, Rng& rng,
                     std::vector<Track>& tracks, std::vector<TrackTruth>* truth = nullptr);

struct SimulatedFlight {
  std::vector<Plot> plots;  // sorted by time (ties: radar order)
  std::vector<double> true_range_m, true_azimuth_rad;        // per plot
  Eigen::Matrix<double, Eigen::Dynamic, 3> drone_enu_m;      // (p, 3) per plot
  Eigen::VectorXd scan_phase_s;                              // (n,) as used
};

// Per-radar tracks and their truth (simulate_tracks) merged into one flight in time order (ties:
// radar order).
SimulatedFlight merge_tracks(const std::vector<Track>& tracks,
                             const std::vector<TrackTruth>& truth);

// One flight with Rng(seed): the same plots as simulate_tracks(), merged in time order.
SimulatedFlight simulate_flight(const FlightScenario& scenario, std::uint64_t seed);

}  // namespace fmcwnet::calibration
