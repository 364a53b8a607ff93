// Full-data likelihood refinement: single target at the CRB, RELAX on two targets closer than the
// FFT resolution, the clutter-projected model, determinism, bad input.
#include <gtest/gtest.h>

#include <cmath>

#include "estimator_fixtures.hpp"
#include "fmcwnet/core/error.hpp"
#include "fmcwnet/detection/detector.hpp"
#include "fmcwnet/detection/refine.hpp"

namespace fmcwnet::detection {
namespace {

using testing::numeric_crb;
using testing::simulate;
using testing::small_waveform;
using testing::target;
using testing::truth_of;

void expect_within(const Detection& d, const Scatterer& s, const CrbResult& b, double sigmas) {
  EXPECT_NEAR(d.range_m, s.range_m, sigmas * b.range_m);
  EXPECT_NEAR(d.radial_velocity_mps, s.radial_velocity_mps, sigmas * b.velocity_mps);
  EXPECT_NEAR(d.azimuth_rad, s.azimuth_rad, sigmas * b.azimuth_rad);
}

TEST(Refine, FromTheFftChainToTheCrb) {
  const Waveform w = small_waveform();
  const Scatterer s = target(88.8, -17.0, -5.2, -8.0);
  const SimulationResult sim = simulate(w, {s}, 31);
  const DetectionResult coarse = detect_fft<double>(sim.cube, w);
  ASSERT_EQ(coarse.model_order, 1);
  const RefineResult r = refine<double>(sim.cube, w, coarse.detections);
  ASSERT_EQ(r.detections.size(), 1u);
  expect_within(r.detections[0], s, crb(w, truth_of(s), s.snr_db), 5.0);
  // The fitted amplitude is the simulated one (relative error ~ 1 / sqrt(integrated SNR)).
  EXPECT_NEAR(
      std::abs(r.amplitudes[0] - sim.target_amplitudes[0]) / std::abs(sim.target_amplitudes[0]),
      0.0, 5.0 / std::sqrt(std::pow(10.0, s.snr_db / 10.0) * sim.cube.data.size()));
  EXPECT_NEAR(r.noise_power, 1.0, 0.05);
}

TEST(Refine, RelaxSeparatesTwoTargetsCloserThanTheResolution) {
  const Waveform w = small_waveform();  // 0.75 m range resolution
  const Scatterer a = target(60.0, 5.0, 2.0, 10.0, 0.1), b = target(60.5, 5.0, 2.0, 10.0, 1.9);
  const SimulationResult sim = simulate(w, {a, b}, 8);
  // Starts a quarter of a bin off each target.
  Detection ia = truth_of(a), ib = truth_of(b);
  ia.range_m -= 0.2;
  ib.range_m += 0.2;
  const RefineResult r = refine<double>(sim.cube, w, {ia, ib});
  ASSERT_EQ(r.detections.size(), 2u);
  const std::vector<CrbResult> bound = numeric_crb(w, {a, b});  // the two-target CRB
  const bool first_is_a = r.detections[0].range_m < r.detections[1].range_m;
  expect_within(r.detections[first_is_a ? 0 : 1], a, bound[0], 5.0);
  expect_within(r.detections[first_is_a ? 1 : 0], b, bound[1], 5.0);
}

TEST(Refine, ProjectedModelStaysUnbiasedNearZeroDopplerUnderClutter) {
  const Waveform w = small_waveform();
  // 0.6 Doppler bins from zero, beside a wall 50 dB stronger.
  const Scatterer s = target(70.0, 8.0, 0.6 * w.velocity_resolution_mps(), 0.0);
  const Scatterer wall = target(40.0, -5.0, 0.0, 50.0);
  const SimulationResult sim = simulate(w, {s}, 12, {wall});
  RefineOptions o;
  o.remove_chirp_mean = true;
  const RefineResult r = refine<double>(sim.cube, w, {truth_of(s)}, o);
  ASSERT_EQ(r.detections.size(), 1u);
  expect_within(r.detections[0], s, numeric_crb(w, {s}, true)[0], 5.0);
}

TEST(Refine, SameResultOnOneAndTwoThreads) {
  const Waveform w = small_waveform();
  const SimulationResult sim =
      simulate(w, {target(50.0, 3.0, 1.0, -5.0), target(51.0, -3.0, 1.5, -5.0)}, 2);
  const DetectionResult coarse = detect_fft<double>(sim.cube, w);
  RefineOptions o;
  o.threads = 1;
  const RefineResult one = refine<double>(sim.cube, w, coarse.detections, o);
  o.threads = 2;
  const RefineResult two = refine<double>(sim.cube, w, coarse.detections, o);
  ASSERT_EQ(one.detections.size(), two.detections.size());
  for (std::size_t i = 0; i < one.detections.size(); ++i) {
    EXPECT_EQ(one.detections[i].range_m, two.detections[i].range_m);
    EXPECT_EQ(one.detections[i].radial_velocity_mps, two.detections[i].radial_velocity_mps);
    EXPECT_EQ(one.detections[i].azimuth_rad, two.detections[i].azimuth_rad);
  }
}

TEST(Refine, DropsDuplicatesAndFitsBelowTheSnrFloor) {
  const Waveform w = small_waveform();
  const Scatterer s = target(100.0, 0.0, 4.0, -10.0);
  const SimulationResult sim = simulate(w, {s}, 17);
  Detection dup = truth_of(s), nothing = truth_of(s);
  dup.range_m += 0.1;
  nothing.range_m = 150.0;  // only noise there
  const RefineResult r = refine<double>(sim.cube, w, {truth_of(s), dup, nothing});
  ASSERT_EQ(r.detections.size(), 1u);
  EXPECT_NEAR(r.detections[0].range_m, s.range_m, 5.0 * crb(w, truth_of(s), s.snr_db).range_m);
}

TEST(Refine, RejectsBadInput) {
  const Waveform w = small_waveform();
  const SimulationResult sim = simulate(w, {}, 1);
  Detection bad;
  bad.range_m = std::nan("");
  EXPECT_THROW(refine<double>(sim.cube, w, {bad}), InvalidInput);
  RefineOptions o;
  o.max_sweeps = 0;
  EXPECT_THROW(refine<double>(sim.cube, w, {}, o), InvalidInput);
  EXPECT_TRUE(refine<double>(sim.cube, w, {}).detections.empty());
}

}  // namespace
}  // namespace fmcwnet::detection
