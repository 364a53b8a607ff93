// Stationary clutter mitigation (section 6.1, Choi 2018): a drone masked by strong clutter is lost
// without it and found with it; the subspace projection also removes a slowly drifting leakage
// that the mean removal leaves behind.
#include <fmcwnet/detection.hpp>

#include <gtest/gtest.h>

#include <cmath>

namespace fmcwnet::detection {
namespace {

using cd = std::complex<double>;

Waveform reference_waveform() {  // the benchmark's: N = 256 (7.5 m bins), P = 64, L = 2
  Waveform w = choi2018_waveform();
  w.samples_per_chirp = 256;
  w.required_max_range_m.reset();
  return w;
}

SimulationOptions masked_drone(double leakage_drift_hz) {
  SimulationOptions o;
  o.targets = {point_target(400.0, deg_to_rad(5.0), 3.0, -5.0)};
  const double ranges[] = {150, 260, 530, 700, 880, 1040, 1210, 1400};
  const double azimuths[] = {-20, 12, -5, 25, 0, -14, 8, 18};
  for (int i = 0; i < 8; ++i)
    o.clutter.push_back(point_target(ranges[i], deg_to_rad(azimuths[i]), 0.0, 35.0));
  o.leakage_snr_db = 50.0;
  o.leakage_drift_hz = leakage_drift_hz;
  o.adc_bits = 12;
  o.seed = 7;
  return o;
}

// Within half a sub-array resolution cell of the drone on every axis (test_paper_experiments.cpp).
bool near_drone(const Waveform& w, const MusicOptions& mo, const Detection& d, const Scatterer& t) {
  const double range_cell = w.range_resolution_m() * w.samples_per_chirp / mo.subarray.L1;
  const double velocity_cell = w.wavelength_m() / (2.0 * mo.subarray.L2 * w.chirp_interval_s);
  const double sine_cell = w.wavelength_m() / (mo.subarray.L3 * w.spacing_m());
  return std::abs(d.range_m - t.range_m) < 0.5 * range_cell &&
         std::abs(d.radial_velocity_mps - t.radial_velocity_mps) < 0.5 * velocity_cell &&
         std::abs(std::sin(d.azimuth_rad) - std::sin(t.azimuth_rad)) < 0.5 * sine_cell;
}

int detections_near(const Waveform& w, const MusicOptions& mo, const DetectionResult& r,
                    const Scatterer& t) {
  int n = 0;
  for (const Detection& d : r.detections) n += near_drone(w, mo, d, t);
  return n;
}

MusicOptions reference_options(ClutterMitigation c) {
  MusicOptions mo;
  mo.subarray = {8, 8, 2};
  mo.grid = {256, 64, 32};
  mo.clutter = c;
  return mo;
}

TEST(Clutter, MaskedDroneLostWithoutMitigationFoundWithIt) {
  const Waveform w = reference_waveform();
  const SimulationOptions o = masked_drone(0.0);
  const CubeD cube = simulate_frame(w, o).cube;
  const Scatterer& t = o.targets[0];

  const DetectionResult none =
      detect_music(cube.view(), w, reference_options(ClutterMitigation::kNone));
  EXPECT_GE(none.model_order, 9);  // MDL counts the clutter (8 returns + leakage) ...
  EXPECT_EQ(detections_near(w, reference_options(ClutterMitigation::kNone), none, t),
            0);  // ... and the drone is lost
  for (const Detection& d : none.detections)
    EXPECT_LT(std::abs(d.radial_velocity_mps), 0.1);  // all zero Doppler

  for (ClutterMitigation c : {ClutterMitigation::kMean, ClutterMitigation::kSubspace}) {
    const MusicOptions mo = reference_options(c);
    const DetectionResult r = detect_music(cube.view(), w, mo);
    EXPECT_EQ(r.model_order, 1);
    ASSERT_EQ(r.detections.size(), 1u);
    EXPECT_TRUE(near_drone(w, mo, r.detections[0], t));
  }
}

// A leakage whose phase drifts by 30 Hz (0.48 cycles over the 16 ms frame) is not zero-Doppler:
// the mean removal leaves most of its 50 dB, detected as false targets near zero range; the
// subspace projection takes its low-frequency slow-time component out and leaves the drone alone.
TEST(Clutter, SubspaceRemovesDriftingLeakageThatTheMeanLeaves) {
  const Waveform w = reference_waveform();
  const SimulationOptions o = masked_drone(30.0);
  const CubeD cube = simulate_frame(w, o).cube;
  const DetectionResult mean =
      detect_music(cube.view(), w, reference_options(ClutterMitigation::kMean));
  int near_zero = 0;
  for (const Detection& d : mean.detections) near_zero += d.range_m < 10.0;
  EXPECT_GE(near_zero, 1);
  EXPECT_EQ(detections_near(w, reference_options(ClutterMitigation::kMean), mean, o.targets[0]), 1);

  const MusicOptions mo = reference_options(ClutterMitigation::kSubspace);
  const DetectionResult sub = detect_music(cube.view(), w, mo);
  ASSERT_EQ(sub.detections.size(), 1u);
  EXPECT_TRUE(near_drone(w, mo, sub.detections[0], o.targets[0]));
  EXPECT_EQ(mitigate_clutter(cube.view(), {ClutterMitigation::kSubspace, 0.0}).subspace_rank, 1);
}

TEST(Clutter, MeanRemovesZeroDopplerExactlySubspaceKeepsSlowDrones) {
  Waveform w = reference_waveform();
  w.samples_per_chirp = 128;
  SimulationOptions o;
  o.noise = false;
  o.clutter = {point_target(100.0, deg_to_rad(10.0), 0.0, 40.0),
               point_target(600.0, deg_to_rad(-3.0), 0.0, 40.0)};
  const CubeD clutter_only = simulate_frame(w, o).cube;
  const CubeD mean = mitigate_clutter(clutter_only.view(), {ClutterMitigation::kMean, 0.0}).cube;
  double peak = 0.0;
  for (const cd& y : mean.data) peak = std::max(peak, std::abs(y));
  EXPECT_LT(peak, 1e-9);

  // Noise and the paper's slow drone (-0.7 m/s: 1.8 Doppler cells of this frame): no clutter
  // subspace is found, the data pass unchanged apart from the mean.
  SimulationOptions d;
  d.targets = {point_target(966.0, deg_to_rad(13.5), -0.7, 0.0)};
  const CubeD cube = simulate_frame(w, d).cube;
  const auto sub = mitigate_clutter(cube.view(), {ClutterMitigation::kSubspace, 0.0});
  EXPECT_EQ(sub.subspace_rank, 0);
  const CubeD m = mitigate_clutter(cube.view(), {ClutterMitigation::kMean, 0.0}).cube;
  EXPECT_EQ(sub.cube.data, m.data);
  EXPECT_THROW(mitigate_clutter(cube.view(), {ClutterMitigation::kSubspace, 0.6}), InvalidInput);
}

}  // namespace
}  // namespace fmcwnet::detection
