// The streaming Detector: bit-identical on 1 and 2 threads, a stream of frames gives exactly what
// one-shot calls give, the int16 path equals the float path, the max_windows budget drops and
// counts, a dense frame's extended target is bounded and counted while its drones stay accurate,
// bad options are rejected by the constructor with the field named.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "../detection/estimator_fixtures.hpp"
#include "fmcwnet/core/error.hpp"
#include "fmcwnet/detection/detector.hpp"

namespace fmcwnet::detection {
namespace {

using testing::simulate;
using testing::small_waveform;
using testing::target;

DetectorOptions options_for(DetectionMethod method, int threads) {
  DetectorOptions o;
  o.method = method;
  o.threads = threads;
  if (method == DetectionMethod::kZoom) o.estimator.grid = {128, 64, 32};
  if (method == DetectionMethod::kMusic) o.estimator.grid = {256, 64, 32};
  return o;
}

void expect_identical(const DetectionResult& a, const DetectionResult& b) {
  EXPECT_EQ(a.model_order, b.model_order);
  EXPECT_EQ(a.objects, b.objects);
  EXPECT_EQ(a.windows_dropped, b.windows_dropped);
  ASSERT_EQ(a.detections.size(), b.detections.size());
  for (std::size_t i = 0; i < a.detections.size(); ++i) {
    EXPECT_EQ(a.detections[i].range_m, b.detections[i].range_m) << i;
    EXPECT_EQ(a.detections[i].azimuth_rad, b.detections[i].azimuth_rad) << i;
    EXPECT_EQ(a.detections[i].radial_velocity_mps, b.detections[i].radial_velocity_mps) << i;
    EXPECT_EQ(a.detections[i].power_db, b.detections[i].power_db) << i;
  }
}

// Two drones moving between frames (range advances by v * frame time).
std::vector<Scatterer> drones_at(int frame, const Waveform& w) {
  const double t = frame * w.frame_duration_s();
  return {target(40.0 + 3.0 * t, 6.0, 3.0, -5.0), target(130.0 - 5.0 * t, -9.0, -5.0, -5.0)};
}

class EveryMethod : public ::testing::TestWithParam<DetectionMethod> {};

TEST_P(EveryMethod, BitIdenticalOnOneAndTwoThreads) {
  const Waveform w = small_waveform();
  const CubeD cube = simulate(w, drones_at(0, w), 3).cube;
  Detector one(w, options_for(GetParam(), 1)), two(w, options_for(GetParam(), 2));
  const DetectionResult a = one.process(cube.view());
  const DetectionResult b = two.process(cube.view());
  EXPECT_EQ(a.detections.size(), 2u);
  expect_identical(a, b);
}

TEST_P(EveryMethod, StreamedFramesEqualOneShotCalls) {
  const Waveform w = small_waveform();
  Detector streaming(w, options_for(GetParam(), 2));
  for (int f = 0; f < 100; ++f) {
    const CubeF cube = cube_cast<float>(simulate(w, drones_at(f, w), 100 + f).cube);
    const DetectionResult streamed = streaming.process(cube.view());
    const DetectionResult once = Detector(w, options_for(GetParam(), 2)).process(cube.view());
    expect_identical(streamed, once);
    if (::testing::Test::HasFailure()) FAIL() << "frame " << f;
  }
}

TEST_P(EveryMethod, Int16PathEqualsFloatPath) {
  const Waveform w = small_waveform();
  const CubeD sim = simulate(w, drones_at(0, w), 5).cube;
  // A 12-bit front end's integers, as int16 I/Q pairs and as the same values in complex64.
  std::vector<std::int16_t> iq(2 * sim.data.size());
  CubeF as_float(sim.L, sim.P, sim.N);
  for (std::size_t i = 0; i < sim.data.size(); ++i) {
    iq[2 * i] = static_cast<std::int16_t>(
        std::lround(std::clamp(80.0 * sim.data[i].real(), -2048.0, 2047.0)));
    iq[2 * i + 1] = static_cast<std::int16_t>(
        std::lround(std::clamp(80.0 * sim.data[i].imag(), -2048.0, 2047.0)));
    as_float.data[i] = {static_cast<float>(iq[2 * i]), static_cast<float>(iq[2 * i + 1])};
  }
  Detector d(w, options_for(GetParam(), 2));
  const DetectionResult from_int16 = d.process(Int16CubeView{iq.data(), sim.L, sim.P, sim.N});
  const DetectionResult from_float = d.process(as_float.view());
  EXPECT_EQ(from_int16.detections.size(), 2u);
  expect_identical(from_int16, from_float);
}

INSTANTIATE_TEST_SUITE_P(Detector, EveryMethod,
                         ::testing::Values(DetectionMethod::kMusic, DetectionMethod::kZoom,
                                           DetectionMethod::kFft));

TEST(DetectorBudget, WindowsBeyondMaxWindowsAreDroppedAndCounted) {
  const Waveform w = small_waveform();
  // Six drones far apart in range (one object each), 3 dB apart in strength.
  std::vector<Scatterer> drones;
  for (int k = 0; k < 6; ++k)
    drones.push_back(target(25.0 + 27.0 * k, -10.0 + 4.0 * k, -6.0 + 2.0 * k, 4.0 - 3.0 * k));
  const CubeD cube = simulate(w, drones, 11).cube;
  DetectorOptions o = options_for(DetectionMethod::kZoom, 2);
  const DetectionResult all = Detector(w, o).process(cube.view());
  EXPECT_EQ(all.objects, 6);
  EXPECT_EQ(all.windows_dropped, 0);
  EXPECT_EQ(all.detections.size(), 6u);
  o.zoom.max_windows = 2;
  const DetectionResult budget = Detector(w, o).process(cube.view());
  EXPECT_EQ(budget.objects, 6);
  EXPECT_EQ(budget.windows_dropped, 4);
  ASSERT_EQ(budget.detections.size(), 2u);
  // The two zoomed are the two strongest drones.
  for (const Detection& d : budget.detections)
    EXPECT_TRUE(std::abs(d.range_m - drones[0].range_m) < 1.0 ||
                std::abs(d.range_m - drones[1].range_m) < 1.0)
        << d.range_m;
}

// A dense frame (bench_detector's "dense" scene): the preset radar, an extended target (32
// scatterers over 2 m at 150 m, walking speed) and four drones at -20 dB. The extended target's
// fits are counted and refined coarsely (RefineOptions::max_joint_group); the drones are found at
// the accuracy of the unbounded refinement (max_joint_group = 0), within a few CRB standard
// deviations of the truth.
TEST(DetectorDenseScene, ExtendedTargetIsBoundedAndCountedDronesStayAccurate) {
  const Waveform w = choi2018_waveform();
  const std::vector<Scatterer> drones = {
      target(300.0, 5.0, 4.0, -20.0), target(520.0, -12.0, -6.0, -20.0),
      target(800.0, 15.0, 2.5, -20.0), target(1100.0, -4.0, -3.5, -20.0)};
  std::vector<Scatterer> scene = drones;
  for (int k = 0; k < 32; ++k)
    scene.push_back(target(150.0 + 2.0 * k / 31.0, -3.0 + 0.2 * k, 1.2 + 0.02 * k, -15.0, 0.0));
  const CubeD cube = simulate(w, scene, 2024).cube;
  DetectorOptions o;
  o.method = DetectionMethod::kZoom;
  o.estimator = choi2018_estimator();
  o.fft.map.remove_chirp_mean = true;
  o.threads = 2;
  const DetectionResult bounded = Detector(w, o).process(cube.view());
  o.zoom.refine.max_joint_group = 0;  // no limit: every group refined to convergence
  const DetectionResult unbounded = Detector(w, o).process(cube.view());
  EXPECT_GT(bounded.extended_fits, 0);
  EXPECT_EQ(unbounded.extended_fits, 0);
  auto nearest = [](const DetectionResult& r, const Scatterer& t) {
    const Detection* best = nullptr;
    for (const Detection& d : r.detections)
      if (!best || std::abs(d.range_m - t.range_m) < std::abs(best->range_m - t.range_m)) best = &d;
    return best;
  };
  for (const Scatterer& t : drones) {
    const CrbResult b = crb(w, testing::truth_of(t), t.snr_db);
    const Detection* d = nearest(bounded, t);
    const Detection* u = nearest(unbounded, t);
    ASSERT_TRUE(d && u);
    EXPECT_LT(std::abs(d->range_m - t.range_m), 4.0 * b.range_m) << t.range_m;
    EXPECT_LT(std::abs(d->radial_velocity_mps - t.radial_velocity_mps), 4.0 * b.velocity_mps);
    EXPECT_LT(std::abs(d->azimuth_rad - t.azimuth_rad), 4.0 * b.azimuth_rad);
    // The drones' fits are the unbounded refinement's to a small fraction of their spread.
    EXPECT_LT(std::abs(d->range_m - u->range_m), 0.1 * b.range_m);
    EXPECT_LT(std::abs(d->radial_velocity_mps - u->radial_velocity_mps), 0.1 * b.velocity_mps);
    EXPECT_LT(std::abs(d->azimuth_rad - u->azimuth_rad), 0.1 * b.azimuth_rad);
  }
}

// The constructor's InvalidInput message names the field.
std::string rejection(const Waveform& w, const DetectorOptions& o) {
  try {
    Detector d(w, o);
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "accepted";
}

TEST(DetectorOptions, BadOptionsRejectedByTheConstructorNamingTheField) {
  const Waveform w = small_waveform();
  const DetectorOptions good = options_for(DetectionMethod::kZoom, 1);
  EXPECT_EQ(rejection(w, good), "accepted");
  auto expect_named = [&](DetectorOptions o, const std::string& field) {
    const std::string m = rejection(w, o);
    EXPECT_NE(m.find(field), std::string::npos) << field << ": " << m;
  };
  DetectorOptions o = good;
  o.threads = -1;
  expect_named(o, "threads");
  o = good;
  o.estimator.subarray.L1 = 300;
  expect_named(o, "subarray");
  o = good;
  o.estimator.grid.Q = 0;
  expect_named(o, "grid");
  o = good;
  o.estimator.model_order = {OrderRule::kFixed, 128};
  expect_named(o, "estimator.model_order");
  o = good;
  o.zoom.grid.G = 0;
  expect_named(o, "zoom: grid.G");
  o = good;
  o.zoom.grid = {1 << 12, 1 << 12, 1 << 12};
  expect_named(o, "grid points");
  o = good;
  o.zoom.max_windows = 0;
  expect_named(o, "zoom.max_windows");
  o = good;
  o.zoom.max_model_order = 0;
  expect_named(o, "zoom.max_model_order");
  o = good;
  o.zoom.range_decimation = 400;
  expect_named(o, "zoom.range_decimation");
  o = good;
  o.zoom.stopband_db = 5.0;
  expect_named(o, "zoom.stopband_db");
  o = good;
  o.zoom.refine.max_sweeps = 0;
  expect_named(o, "refine.max_sweeps");
  o = good;
  o.zoom.refine.max_joint_group = -1;
  expect_named(o, "refine.max_joint_group");
  o = good;
  o.zoom.refine.extended_sweeps = 0;
  expect_named(o, "refine.extended_sweeps");
  o = good;
  o.fft.cfar.pfa = 1.5;
  expect_named(o, "cfar.pfa");
  o = good;
  o.fft.map.range_padding = 0;
  expect_named(o, "range_padding");
  o = options_for(DetectionMethod::kFft, 1);
  o.fft.max_detections = -1;
  expect_named(o, "fft.max_detections");
  Waveform bad = w;
  bad.rx = 0;
  EXPECT_THROW(Detector(bad, good), InvalidInput);
}

TEST(DetectorFrames, WrongShapeAndNonFiniteSamplesAreRejected) {
  const Waveform w = small_waveform();
  Detector d(w, options_for(DetectionMethod::kFft, 1));
  CubeF cube(w.rx, w.chirps_per_frame, w.samples_per_chirp + 1);
  EXPECT_THROW(d.process(cube.view()), InvalidInput);
  CubeF nan(w.rx, w.chirps_per_frame, w.samples_per_chirp);
  nan(1, 2, 3) = {std::nanf(""), 0.0f};
  try {
    d.process(nan.view());
    FAIL() << "accepted a NaN";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("(1, 2, 3)"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fmcwnet::detection
