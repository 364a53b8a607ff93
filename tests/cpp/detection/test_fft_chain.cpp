// The conventional chain: range-Doppler map, phase-comparison azimuth, detect_fft.
#include <gtest/gtest.h>

#include <cmath>

#include "estimator_fixtures.hpp"
#include "fmcwnet/core/error.hpp"
#include "fmcwnet/detection/crb.hpp"
#include "fmcwnet/detection/detector.hpp"

namespace fmcwnet::detection {
namespace {

using testing::contract_cube;
using testing::simulate;
using testing::small_waveform;
using testing::target;

// Hann main lobe, parabola through the log power: worst bias 0.016 bins at N = 32..2560 (computed
// over a 0.025-bin grid of offsets; docs/detection-accuracy.md). Windowed estimators lose up to 2x
// in standard deviation against the CRB.
constexpr double kHannBiasBins = 0.02;
constexpr double kWindowLoss = 2.0;

struct Tolerance {
  double range_m, velocity_mps;
};
Tolerance fft_tolerance(const Waveform& w, const Scatterer& s) {
  const CrbResult b = crb(w, testing::truth_of(s), s.snr_db);
  return {kHannBiasBins * w.range_resolution_m() + 5.0 * kWindowLoss * b.range_m,
          kHannBiasBins * w.velocity_resolution_mps() + 5.0 * kWindowLoss * b.velocity_mps};
}

// Phase comparison at one cell: the phase difference of two elements has a standard deviation of
// about 1/sqrt(cell SNR) rad; map 5 of those to an azimuth.
double azimuth_tolerance(const Waveform& w, const Scatterer& s, const RangeDopplerMap& map) {
  const double snr_cell =
      std::pow(10.0, s.snr_db / 10.0) * map.coherent_gain * map.coherent_gain / map.noise_gain;
  const double sin_tol = 5.0 / std::sqrt(snr_cell) / (2.0 * kPi * w.spacing_m() / w.wavelength_m());
  return sin_tol / std::cos(s.azimuth_rad);
}

TEST(RangeDopplerMap, UnitToneOnABinHasTheCoherentGain) {
  const Waveform w = testing::separable(small_waveform());
  const Scatterer s =
      target(40 * w.range_resolution_m(), 0.0, 5 * w.velocity_resolution_mps(), 0.0);
  const CubeD clean = contract_cube(w, {s}, 1.0, 1, false);  // |a| = 1, no noise
  const RangeDopplerMap map = range_doppler_map<double>(clean, w);
  const int m = map.doppler_bins / 2 + 5, k = 40;
  EXPECT_NEAR(map.power_at(m, k), w.rx * map.coherent_gain * map.coherent_gain,
              1e-9 * w.rx * map.coherent_gain * map.coherent_gain);
  int best = 0;
  for (std::size_t i = 1; i < map.power.size(); ++i)
    if (map.power[i] > map.power[best]) best = static_cast<int>(i);
  EXPECT_EQ(best, m * map.range_bins + k);
  const FractionalCell c = interpolate_peak(map, m, k);
  EXPECT_NEAR(c.range_index, k, 1e-6);
  EXPECT_NEAR(c.doppler_index, m, 1e-6);
}

TEST(RangeDopplerMap, RejectsBadInput) {
  const Waveform w = small_waveform();
  CubeD cube(w.rx, w.chirps_per_frame, w.samples_per_chirp);
  RangeDopplerOptions o;
  o.range_padding = 0;
  EXPECT_THROW(range_doppler_map<double>(cube, w, o), InvalidInput);
  CubeD wrong(w.rx, w.chirps_per_frame, w.samples_per_chirp / 2);
  EXPECT_THROW(range_doppler_map<double>(wrong, w), InvalidInput);
  cube(1, 3, 7) = std::complex<double>(std::nan(""), 0.0);
  EXPECT_THROW(range_doppler_map<double>(cube, w), InvalidInput);
}

TEST(PhaseComparison, SignAndValueFollowTheContract) {
  const Waveform w = testing::separable(small_waveform());
  for (double az_deg : {20.0, -20.0, 13.5, -11.5}) {
    const Scatterer s = target(70.0, az_deg, 1.5, 0.0);
    const CubeD cube = contract_cube(w, {s}, 1.0, 3);  // independent of the simulator
    const DetectionResult r = detect_fft<double>(cube, w);
    ASSERT_GE(r.detections.size(), 1u) << az_deg;
    const RangeDopplerMap map = range_doppler_map<double>(cube, w);
    EXPECT_NEAR(r.detections[0].azimuth_rad, s.azimuth_rad, azimuth_tolerance(w, s, map)) << az_deg;
    EXPECT_EQ(r.detections[0].azimuth_rad > 0.0, az_deg > 0.0) << "positive toward element 0";
  }
}

TEST(DetectFft, FindsASimulatedTargetWithinItsResolutionTolerance) {
  const Waveform w = small_waveform();
  const Scatterer s = target(60.3, 10.0, 2.1, -5.0);
  const SimulationResult sim = simulate(w, {s}, 11);
  const DetectionResult r = detect_fft<double>(sim.cube, w);
  ASSERT_EQ(r.model_order, 1);
  const Tolerance tol = fft_tolerance(w, s);
  const RangeDopplerMap map = range_doppler_map<double>(sim.cube, w);
  EXPECT_NEAR(r.detections[0].range_m, s.range_m, tol.range_m);
  EXPECT_NEAR(r.detections[0].radial_velocity_mps, s.radial_velocity_mps, tol.velocity_mps);
  EXPECT_NEAR(r.detections[0].azimuth_rad, s.azimuth_rad, azimuth_tolerance(w, s, map));
  // power_db estimates |a|^2 from the peak cell: within the Hann scalloping loss (1.42 dB per
  // axis).
  EXPECT_NEAR(r.detections[0].power_db, s.snr_db, 2.9);
}

TEST(DetectFft, PaperExperimentOneWithThePreset) {
  const Waveform w = choi2018_waveform();
  const Scatterer s = target(966.0, 13.5, -0.7, -20.0);
  const SimulationResult sim = simulate(w, {s}, 5);
  const DetectionResult r = detect_fft<float>(cube_cast<float>(sim.cube), w);
  ASSERT_EQ(r.model_order, 1);
  const Tolerance tol = fft_tolerance(w, s);
  EXPECT_NEAR(r.detections[0].range_m, s.range_m, tol.range_m);
  EXPECT_NEAR(r.detections[0].radial_velocity_mps, s.radial_velocity_mps, tol.velocity_mps);
  const RangeDopplerMap map = range_doppler_map<double>(sim.cube, w);
  EXPECT_NEAR(r.detections[0].azimuth_rad, s.azimuth_rad, azimuth_tolerance(w, s, map));
}

TEST(DetectFft, MovingTargetTermsAreRemovedWhenModelled) {
  // The exact echo (default model) read with the model, and read as if the data were separable:
  // the latter is off by the coupling v f_0 / S plus the migration to mid-frame.
  const Waveform w = choi2018_waveform();
  const Scatterer s = target(500.0, 0.0, 10.0, -15.0);
  const SimulationResult sim = simulate(w, {s}, 2);
  const DetectionResult modelled = detect_fft<double>(sim.cube, w);
  const DetectionResult plain = detect_fft<double>(sim.cube, testing::separable(w));
  ASSERT_EQ(plain.model_order, 1);
  ASSERT_EQ(modelled.model_order, 1);
  const double shift =
      s.radial_velocity_mps * (w.carrier_hz / w.slope_hz_per_s() + 0.5 * w.frame_duration_s());
  const Tolerance tol = fft_tolerance(w, s);
  EXPECT_NEAR(plain.detections[0].range_m, s.range_m + shift, tol.range_m);
  EXPECT_NEAR(modelled.detections[0].range_m, s.range_m, tol.range_m);
  EXPECT_NEAR(modelled.detections[0].radial_velocity_mps, s.radial_velocity_mps, tol.velocity_mps);
  EXPECT_GT(shift, 3.0 * tol.range_m);  // the test separates the two
}

TEST(DetectFft, ChirpMeanRemovalSuppressesStationaryClutter) {
  const Waveform w = small_waveform();
  const Scatterer drone = target(90.0, 5.0, 3.0, -5.0);
  Scatterer wall = target(45.0, -10.0, 0.0, 40.0);
  const SimulationResult sim = simulate(w, {drone}, 4, {wall});
  FftOptions f;
  const DetectionResult raw = detect_fft<double>(sim.cube, w, f);
  bool clutter_seen = false;
  for (const Detection& d : raw.detections)
    clutter_seen |= std::abs(d.range_m - wall.range_m) < 1.0;
  EXPECT_TRUE(clutter_seen);
  f.map.remove_chirp_mean = true;
  const DetectionResult clean = detect_fft<double>(sim.cube, w, f);
  ASSERT_EQ(clean.model_order, 1);
  const Tolerance tol = fft_tolerance(w, drone);
  EXPECT_NEAR(clean.detections[0].range_m, drone.range_m, tol.range_m);
  EXPECT_NEAR(clean.detections[0].radial_velocity_mps, drone.radial_velocity_mps, tol.velocity_mps);
}

TEST(DetectFft, FloatAndDoubleCubesAgree) {
  const Waveform w = small_waveform();
  const SimulationResult sim = simulate(w, {target(120.0, -7.0, -4.0, -3.0)}, 9);
  const DetectionResult d = detect_fft<double>(sim.cube, w);
  const DetectionResult f = detect_fft<float>(cube_cast<float>(sim.cube), w);
  ASSERT_EQ(d.model_order, f.model_order);
  for (int i = 0; i < d.model_order; ++i) {
    EXPECT_NEAR(d.detections[i].range_m, f.detections[i].range_m, 1e-4);
    EXPECT_NEAR(d.detections[i].radial_velocity_mps, f.detections[i].radial_velocity_mps, 1e-4);
  }
}

}  // namespace
}  // namespace fmcwnet::detection
