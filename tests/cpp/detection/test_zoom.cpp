// Zoom mode: the window is an exact sum of sinusoids; the paper's experiments (preset radar) with
// and without strong stationary clutter; two targets closer than the FFT resolution; RMSE vs CRB.
#include <gtest/gtest.h>

#include <cmath>

#include "estimator_fixtures.hpp"
#include "fmcwnet/core/error.hpp"
#include "fmcwnet/detection/detector.hpp"

namespace fmcwnet::detection {
namespace {

using testing::numeric_crb;
using testing::simulate;
using testing::small_waveform;
using testing::target;
using testing::truth_of;

// The zoom method's settings: the windows' estimator, the zoom settings, the coarse stage.
struct ZoomSetup {
  MusicOptions music;
  ZoomOptions zoom;
  FftOptions coarse;
};
ZoomSetup zoom_options() {
  ZoomSetup z;
  z.music.grid = {128, 64, 32};  // per window: the decimated band, not the whole band
  return z;
}
template <typename T>
DetectionResult run_zoom(const Cube<T>& cube, const Waveform& w, const ZoomSetup& z) {
  return detect_zoom<T>(cube, w, z.music, z.zoom, z.coarse);
}

// Matches detections to targets (nearest range) and checks each within `sigmas` CRB standard
// deviations.
void expect_found(const DetectionResult& r, const std::vector<Scatterer>& truth,
                  const std::vector<CrbResult>& bound, double sigmas) {
  ASSERT_EQ(r.detections.size(), truth.size());
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const Detection* best = &r.detections[0];
    for (const Detection& d : r.detections)
      if (std::abs(d.range_m - truth[k].range_m) < std::abs(best->range_m - truth[k].range_m))
        best = &d;
    EXPECT_NEAR(best->range_m, truth[k].range_m, sigmas * bound[k].range_m) << k;
    EXPECT_NEAR(best->radial_velocity_mps, truth[k].radial_velocity_mps,
                sigmas * bound[k].velocity_mps)
        << k;
    EXPECT_NEAR(best->azimuth_rad, truth[k].azimuth_rad, sigmas * bound[k].azimuth_rad) << k;
  }
}

TEST(ZoomWindow, IsAnExactSinusoidOfTheShiftedDecimatedFrequency) {
  const Waveform w = testing::separable(small_waveform());
  const Scatterer s = target(61.3, 9.0, 2.7, 0.0);
  const CubeD cube = testing::contract_cube(w, {s}, 1.0, 1, false);
  const NormalizedTone tone = tone_of_target(w, truth_of(s));
  const NormalizedTone centre{tone.fast + 0.9 / w.samples_per_chirp,
                              tone.slow - 0.3 / w.chirps_per_frame, 0.0};
  const Decimation fast = decimation(w.samples_per_chirp, 12, 50.0),
                   slow = decimation(w.chirps_per_frame, 2, 50.0);
  const ZoomWindow win = zoom_window<double>(cube, centre, fast, slow, 50.0);
  ASSERT_EQ(win.cube.N, fast.outputs);
  ASSERT_EQ(win.cube.P, slow.outputs);
  const std::complex<double> step_n = std::polar(1.0, 2.0 * kPi * 12.0 * (tone.fast - centre.fast));
  const std::complex<double> step_p = std::polar(1.0, 2.0 * kPi * 2.0 * (tone.slow - centre.slow));
  const std::complex<double> step_l = std::polar(1.0, 2.0 * kPi * tone.spatial);
  for (int l = 0; l < win.cube.L; ++l)
    for (int p = 0; p < win.cube.P; ++p)
      for (int n = 0; n < win.cube.N; ++n) {
        const std::complex<double> z = win.cube(l, p, n);
        if (n + 1 < win.cube.N) {
          EXPECT_LT(std::abs(win.cube(l, p, n + 1) - z * step_n), 1e-9 * std::abs(z));
        }
        if (p + 1 < win.cube.P) {
          EXPECT_LT(std::abs(win.cube(l, p + 1, n) - z * step_p), 1e-9 * std::abs(z));
        }
        if (l + 1 < win.cube.L) {
          EXPECT_LT(std::abs(win.cube(l + 1, p, n) - z * step_l), 1e-9 * std::abs(z));
        }
      }
  // Passband gain ~1 (Kaiser ripple 10^(-50/20)).
  EXPECT_NEAR(std::abs(win.cube(0, 0, 0)), 1.0, 0.01);
}

TEST(ZoomPlan, SubArraySpansMoreOfTheFrameAndTheCovarianceIsFullRank) {
  const Waveform w = choi2018_waveform();
  const ZoomSetup z = zoom_options();
  const ZoomPlan plan = plan_zoom(w.samples_per_chirp, w.chirps_per_frame, w.rx, z.music, z.zoom);
  const Subarray& s = z.music.subarray;
  const double snapshots =
      double(plan.fast.outputs - s.L1 + 1) * (plan.slow.outputs - s.L2 + 1) * (w.rx - s.L3 + 1);
  EXPECT_GE(snapshots, z.zoom.snapshot_ratio * s.size());
  // The paper's whole-band sub-array spans L1 / N = 0.3 % of a chirp; the zoomed one ~30 %.
  EXPECT_GT(double(s.L1) * plan.fast.factor / w.samples_per_chirp, 0.25);
  ZoomOptions bad = z.zoom;
  bad.range_decimation = 400;
  EXPECT_THROW(plan_zoom(w.samples_per_chirp, w.chirps_per_frame, w.rx, z.music, bad),
               InvalidInput);
}

// The paper's three experiments (section 6.2) with the preset radar at -20 dB per sample and
// element (35 dB integrated); tolerance 5 sigma of the CRB (two-target CRB for experiment 3); the
// simulator's analytic model leaves no model term.
std::vector<std::vector<Scatterer>> experiments() {
  return {{target(966.0, 13.5, -0.7, -20.0, 0.4)},
          {target(1005.0, 4.5, 3.4, -20.0, 2.2)},
          {target(339.0, 8.8, 3.1, -20.0, 0.2), target(247.0, -11.5, -3.0, -20.0, 2.0)}};
}

TEST(DetectZoom, PaperExperiments) {
  const Waveform w = choi2018_waveform();
  std::uint64_t seed = 40;
  for (const auto& truth : experiments()) {
    const SimulationResult sim = simulate(w, truth, ++seed);
    const DetectionResult r = run_zoom(cube_cast<float>(sim.cube), w, zoom_options());
    expect_found(r, truth, numeric_crb(w, truth), 5.0);
  }
}

TEST(DetectZoom, PaperExperimentsUnderStrongStationaryClutter) {
  const Waveform w = choi2018_waveform();
  // Walls and buildings 40 dB above the drones, Tx->Rx leakage 50 dB above; mean removal (6.1).
  std::vector<Scatterer> clutter;
  for (double r : {150.0, 480.0, 790.0, 1210.0})
    clutter.push_back(target(r, -20.0 + r / 100.0, 0.0, 20.0));
  std::uint64_t seed = 50;
  for (const auto& truth : experiments()) {
    SimulationOptions o;
    o.targets = truth;
    o.clutter = clutter;
    o.leakage_snr_db = 30.0;
    o.seed = ++seed;
    const SimulationResult sim = simulate_frame(w, o);
    ZoomSetup z = zoom_options();
    z.music.clutter = ClutterMitigation::kMean;
    const DetectionResult r = run_zoom(sim.cube, w, z);
    expect_found(r, truth, numeric_crb(w, truth, true), 5.0);
  }
}

TEST(DetectZoom, PhysicalEchoAtTheFrameStart) {
  // Experiment 2 de-chirped from the physical echo (echo_chirp: exact delay, Doppler during the
  // chirp and over the frame): found at the frame-start range and velocity within 5 CRB, where the
  // separable model would be 2.4 m / m/s * 3.4 + 2.7 cm off.
  const Waveform w = choi2018_waveform();
  const std::vector<Scatterer> truth = {target(1005.0, 4.5, 3.4, -20.0, 2.2)};
  SimulationOptions o;
  o.targets = truth;
  o.seed = 60;
  const SimulationResult sim = simulate_frame(w, o);
  const DetectionResult r = run_zoom(sim.cube, w, zoom_options());
  expect_found(r, truth, {crb(w, truth_of(truth[0]), truth[0].snr_db)}, 5.0);
}

TEST(DetectZoom, ResolvesTwoTargetsCloserThanTheFftResolution) {
  const Waveform w = small_waveform();  // 0.75 m range resolution
  const std::vector<Scatterer> truth = {target(60.0, 5.0, 2.0, 20.0, 0.1),
                                        target(60.5, 5.0, 2.0, 20.0, 1.9)};
  const SimulationResult sim = simulate(w, truth, 3);
  const DetectionResult fft = detect_fft<double>(sim.cube, w);
  int near_pair = 0;
  for (const Detection& d : fft.detections) near_pair += std::abs(d.range_m - 60.25) < 2.0 ? 1 : 0;
  EXPECT_EQ(near_pair, 1) << "the FFT chain sees one target";
  ZoomSetup z = zoom_options();
  z.music.forward_backward = true;  // the two echoes are coherent (same Doppler and azimuth)
  const DetectionResult zoom = run_zoom(sim.cube, w, z);
  expect_found(zoom, truth, numeric_crb(w, truth), 5.0);
}

// Zoom-mode RMSE within 2x of the CRB above the threshold SNR, 20 seeded frames per SNR (the
// longer sweep is scripts/study_detection_accuracy.py).
TEST(DetectZoom, RmseWithinTwiceTheCrbAboveThreshold) {
  const Waveform w = small_waveform();
  for (double snr_db : {-5.0, -15.0}) {  // 37 and 27 dB integrated
    const Scatterer s = target(73.4, -9.0, 3.7, snr_db);
    const CrbResult b = crb(w, truth_of(s), snr_db);
    double er = 0.0, ev = 0.0, ea = 0.0;
    const int runs = 20;
    for (int i = 0; i < runs; ++i) {
      const SimulationResult sim = simulate(w, {s}, 700 + i);
      const DetectionResult r = run_zoom(sim.cube, w, zoom_options());
      ASSERT_EQ(r.model_order, 1) << snr_db << " run " << i;
      er += std::pow(r.detections[0].range_m - s.range_m, 2);
      ev += std::pow(r.detections[0].radial_velocity_mps - s.radial_velocity_mps, 2);
      ea += std::pow(r.detections[0].azimuth_rad - s.azimuth_rad, 2);
    }
    EXPECT_LT(std::sqrt(er / runs), 2.0 * b.range_m) << snr_db;
    EXPECT_LT(std::sqrt(ev / runs), 2.0 * b.velocity_mps) << snr_db;
    EXPECT_LT(std::sqrt(ea / runs), 2.0 * b.azimuth_rad) << snr_db;
  }
}

TEST(DetectZoom, SameResultOnOneAndTwoThreadsAndBadOptions) {
  const Waveform w = small_waveform();
  const SimulationResult sim =
      simulate(w, {target(40.0, 3.0, 1.0, -5.0), target(130.0, -8.0, -6.0, -5.0)}, 2);
  ZoomSetup z = zoom_options();
  z.music.threads = 1;
  const DetectionResult one = run_zoom(sim.cube, w, z);
  z.music.threads = 2;
  const DetectionResult two = run_zoom(sim.cube, w, z);
  ASSERT_EQ(one.model_order, 2);
  ASSERT_EQ(two.model_order, 2);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(one.detections[i].range_m, two.detections[i].range_m);
    EXPECT_EQ(one.detections[i].azimuth_rad, two.detections[i].azimuth_rad);
  }
  z.zoom.max_windows = 0;
  EXPECT_THROW(run_zoom(sim.cube, w, z), InvalidInput);
  z = zoom_options();
  z.music.subarray.L1 = 300;
  EXPECT_THROW(run_zoom(sim.cube, w, z), InvalidInput);
}

}  // namespace
}  // namespace fmcwnet::detection
