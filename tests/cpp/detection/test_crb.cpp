// The Cramer-Rao bound: textbook closed form, a numerical Fisher matrix, a Monte Carlo NLS check.
#include <gtest/gtest.h>

#include <cmath>

#include "estimator_fixtures.hpp"
#include "fmcwnet/core/error.hpp"
#include "fmcwnet/detection/crb.hpp"
#include "fmcwnet/detection/refine.hpp"

namespace fmcwnet::detection {
namespace {

using testing::small_waveform;
using testing::target;

TEST(Crb, OneDimensionalSinusoidTextbookForm) {
  // One chirp, one element: var(w) >= 6 / (SNR N (N^2 - 1)) (Rife & Boorstyn 1974), R = c w / (4 pi
  // S T_s).
  Waveform w = testing::separable(small_waveform());  // the textbook sinusoid
  w.chirps_per_frame = 1;
  w.rx = 1;
  const double snr_db = 3.0, snr = std::pow(10.0, 0.3), N = w.samples_per_chirp;
  const double var_w = 6.0 / (snr * N * (N * N - 1.0));
  const double sigma_r =
      std::sqrt(var_w) * kSpeedOfLight / (4.0 * kPi * w.slope_hz_per_s() * w.sample_period_s());
  const CrbResult b = crb(w, Detection{}, snr_db);
  EXPECT_NEAR(b.range_m / sigma_r, 1.0, 1e-12);
  EXPECT_TRUE(std::isinf(b.velocity_mps));
  EXPECT_TRUE(std::isinf(b.azimuth_rad));
  // With the Doppler in the beat frequency, one chirp cannot tell range from velocity.
  w.model = SignalModel{};
  EXPECT_TRUE(std::isinf(crb(w, Detection{}, snr_db).range_m));
}

// The numerical Fisher matrix of the full moving-target model (estimator_fixtures.hpp: non-separable phase,
// derivative columns by differences, amplitude and phase as nuisance) agrees with the closed form
// + tone Jacobian: the non-separable terms carry a negligible share of the information.
TEST(Crb, MatchesANumericalFisherMatrixOfTheMovingTargetModel) {
  Waveform w = small_waveform();
  w.samples_per_chirp = 32;
  w.chirp_s = 32 / w.sample_rate_hz;
  w.chirps_per_frame = 8;
  w.rx = 3;
  w.element_spacing_m = 0.5 * w.wavelength_m();
  const Scatterer s = target(40.0, 23.0, 2.5, -3.0, 0.7);
  // Separable model: exact. Full model: the bilinear and quadratic terms add a share of about
  // (B / f_0)^2 / 12 = 6e-6 to the information, which the closed form leaves out.
  const double share = std::pow(w.bandwidth_hz / w.carrier_hz, 2) / 12.0;
  for (const SignalModel& m : {SignalModel{}, SignalModel{false, false, false}}) {
    w.model = m;
    const double tol = m.range_migration ? 2.0 * share : 1e-9;
    const CrbResult n = testing::numeric_crb(w, {s})[0];
    const CrbResult b = crb(w, testing::truth_of(s), s.snr_db);
    EXPECT_NEAR(b.range_m / n.range_m, 1.0, tol);
    EXPECT_NEAR(b.velocity_mps / n.velocity_mps, 1.0, tol);
    EXPECT_NEAR(b.azimuth_rad / n.azimuth_rad, 1.0, tol);
  }
}

// The NLS estimator (refine) attains the bound at moderate SNR: the sample variance of 400 seeded
// runs lies within the chi-square band of the CRB (the RMSE of m runs has a relative standard
// deviation of sqrt(1 / (2 m)) = 3.5 %; 4 sigma = 14 %).
TEST(Crb, MonteCarloNlsVarianceMatchesTheBound) {
  Waveform w = small_waveform();
  w.samples_per_chirp = 64;
  w.chirp_s = 64 / w.sample_rate_hz;
  w.chirps_per_frame = 16;
  const Scatterer s = target(20.3, 12.0, 3.3, -12.0);  // integrated SNR 21 dB: above threshold
  const CrbResult b = crb(w, testing::truth_of(s), s.snr_db);
  const int runs = 400;
  double sr = 0.0, sv = 0.0, sa = 0.0;
  for (int i = 0; i < runs; ++i) {
    const SimulationResult sim = testing::simulate(w, {s}, 5000 + i);
    RefineOptions o;
    o.min_snr_db = 0.0;
    const RefineResult r = refine<double>(sim.cube, w, {testing::truth_of(s)}, o);
    ASSERT_EQ(r.detections.size(), 1u);
    sr += std::pow(r.detections[0].range_m - s.range_m, 2);
    sv += std::pow(r.detections[0].radial_velocity_mps - s.radial_velocity_mps, 2);
    sa += std::pow(r.detections[0].azimuth_rad - s.azimuth_rad, 2);
  }
  const double tol = 4.0 * std::sqrt(0.5 / runs);
  EXPECT_NEAR(std::sqrt(sr / runs) / b.range_m, 1.0, tol);
  EXPECT_NEAR(std::sqrt(sv / runs) / b.velocity_mps, 1.0, tol);
  EXPECT_NEAR(std::sqrt(sa / runs) / b.azimuth_rad, 1.0, tol);
}

TEST(Crb, RejectsBadInput) {
  const Waveform w = small_waveform();
  Detection t;
  t.azimuth_rad = 2.0;
  EXPECT_THROW(crb(w, t, 0.0), InvalidInput);
  EXPECT_THROW(crb(w, Detection{}, std::nan("")), InvalidInput);
}

}  // namespace
}  // namespace fmcwnet::detection
