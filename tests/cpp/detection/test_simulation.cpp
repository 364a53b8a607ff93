// De-chirp signs and the frame simulator against the beat-signal contract (docs/conventions.md).
#include <fmcwnet/detection.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <complex>

namespace fmcwnet::detection {
namespace {

using cd = std::complex<double>;

double arg_of(cd z) {
  return std::arg(z);
}

// Mean phase increment per step of y[i + step] conj(y[i]) over a row.
cd lag_product(const std::vector<cd>& a, const std::vector<cd>& b) {  // sum a conj(b)
  cd s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * std::conj(b[i]);
  return s;
}

std::vector<cd> dechirped(const Waveform& w, const Scatterer& s, int l, int p) {
  return dechirp(transmit_chirp(w), echo_chirp(w, s, cd(1.0, 0.0), l, p));
}

// The separable stationary-range tone (all model terms off), Hz and cycles per element.
struct SeparableTone {
  double fast_time_hz, slow_time_hz, spatial_cycles;
};
SeparableTone separable_tone(const Waveform& w, const Scatterer& s) {
  return {2.0 * w.slope_hz_per_s() * s.range_m / kSpeedOfLight,
          2.0 * s.radial_velocity_mps / w.wavelength_m(),
          w.spacing_m() / w.wavelength_m() * std::sin(s.azimuth_rad)};
}

class Dechirp : public ::testing::TestWithParam<std::tuple<double, double, double>> {};

// The tone of a de-chirped, delayed, Doppler-shifted echo sits where the analytic model puts it,
// with the contract's signs: f_b = 2SR/c > 0, receding = positive slow-time phase step,
// positive azimuth = element 1 lags element 0 by +2 pi (d/lambda) sin(phi).
TEST_P(Dechirp, ToneMatchesBeatModelWithSigns) {
  const auto [range, az_deg, v] = GetParam();
  const Waveform w = choi2018_waveform();
  Scatterer s;
  s.range_m = range;
  s.azimuth_rad = deg_to_rad(az_deg);
  s.radial_velocity_mps = v;
  const SeparableTone tone = separable_tone(w, s);
  const auto y00 = dechirped(w, s, 0, 0), y01 = dechirped(w, s, 0, 1), y10 = dechirped(w, s, 1, 0);

  // Fast time: phase step per sample; the exact echo adds the coupling f_v and < 20 Hz of
  // quadratic (eq. (5) gamma) and element terms.
  std::vector<cd> head(y00.begin() + 1, y00.end()), tail(y00.begin(), y00.end() - 1);
  const double step = arg_of(lag_product(head, tail));  // complex sampling: f_b in [0, f_s)
  const double fb = (step < 0.0 ? step + 2.0 * kPi : step) / (2.0 * kPi) * w.sample_rate_hz;
  EXPECT_LT(fb, 0.5 * w.sample_rate_hz * (range < 960.0 ? 1.0 : 2.0));
  EXPECT_NEAR(fb, tone.fast_time_hz + tone.slow_time_hz, 20.0);
  EXPECT_NEAR(tone.fast_time_hz, 2.0 * w.slope_hz_per_s() * range / kSpeedOfLight, 1e-6);

  // A delay step dtau moves the de-chirped phase by 2 pi dtau (f_c + S (t - tau)): beyond the
  // model's f_c part, the exact echo adds S (t_bar - tau0) dtau at the mean fast time t_bar: range
  // migration on the chirp step, dtau = 2 v T_PRI / c, and dtau = d sin(phi) / c on the element
  // step (< 0.01 rad).
  const double t_bar =
      0.5 * (w.samples_per_chirp - 1) / w.sample_rate_hz - 2.0 * range / kSpeedOfLight;
  const double S = w.slope_hz_per_s();

  // Slow time: chirp-to-chirp phase step 2 pi f_v T_PRI.
  const double dphi_p = arg_of(lag_product(y01, y00));
  const double migration = 2.0 * kPi * S * 2.0 * v * w.chirp_interval_s / kSpeedOfLight * t_bar;
  EXPECT_NEAR(dphi_p, 2.0 * kPi * tone.slow_time_hz * w.chirp_interval_s + migration, 1e-4);
  EXPECT_EQ(dphi_p > 0.0, v > 0.0);

  // Space: element 1 minus element 0 is +2 pi (d/lambda) sin(phi) (d = lambda here).
  const double dphi_l = arg_of(lag_product(y10, y00));
  const double element =
      2.0 * kPi * S * w.spacing_m() * std::sin(s.azimuth_rad) / kSpeedOfLight * t_bar;
  EXPECT_NEAR(dphi_l, 2.0 * kPi * tone.spatial_cycles + element, 1e-4);
  EXPECT_NEAR(tone.spatial_cycles, std::sin(s.azimuth_rad), 1e-12);
  EXPECT_EQ(dphi_l > 0.0, az_deg > 0.0);
}

INSTANTIATE_TEST_SUITE_P(Signs, Dechirp,
                         ::testing::Values(std::make_tuple(500.0, 10.0, 5.0),
                                           std::make_tuple(966.0, 13.5, -0.7),
                                           std::make_tuple(247.0, -11.5, -3.0),
                                           std::make_tuple(1005.0, -4.5, 3.4)));

// With the default model, the frame simulator is the exact de-chirp, sample by sample.
TEST(FrameSimulator, ExactModelEqualsDechirpedEcho) {
  Waveform w = choi2018_waveform();
  w.samples_per_chirp = 512;
  w.chirps_per_frame = 4;
  SimulationOptions o;
  Scatterer s;
  s.range_m = 339.0;
  s.azimuth_rad = deg_to_rad(8.8);
  s.radial_velocity_mps = 3.1;
  s.amplitude = 1.0;
  s.phase_rad = 0.0;
  o.targets = {s};
  o.noise = false;
  const CubeD cube = simulate_frame(w, o).cube;
  for (int l = 0; l < w.rx; ++l)
    for (int p = 0; p < w.chirps_per_frame; ++p) {
      const auto y = dechirped(w, s, l, p);
      for (int n = 0; n < w.samples_per_chirp; ++n) ASSERT_LT(std::abs(cube(l, p, n) - y[n]), 1e-7);
    }
}

// Model terms off: exactly a exp(j 2 pi (f_b n T_s + f_v p T_PRI + (d/lambda) sin(phi) l)).
TEST(FrameSimulator, AnalyticModelAndAmplitudes) {
  Waveform w = choi2018_waveform();
  w.model = SignalModel{false, false, false};
  w.samples_per_chirp = 256;
  w.chirps_per_frame = 8;
  SimulationOptions o;
  Scatterer s;
  s.range_m = 120.0;
  s.azimuth_rad = deg_to_rad(-20.0);
  s.radial_velocity_mps = -7.0;
  s.snr_db = 13.0;
  o.targets = {s};
  o.noise = false;
  o.noise_power = 2.0;
  const SimulationResult r = simulate_frame(w, o);
  const cd a = r.target_amplitudes.at(0);
  EXPECT_NEAR(std::norm(a), 2.0 * std::pow(10.0, 1.3), 1e-9);
  const SeparableTone t = separable_tone(w, s);
  for (int l = 0; l < w.rx; ++l)
    for (int p = 0; p < w.chirps_per_frame; ++p)
      for (int n = 0; n < w.samples_per_chirp; n += 17) {
        const double cyc = t.fast_time_hz * n / w.sample_rate_hz +
                           t.slow_time_hz * p * w.chirp_interval_s + t.spatial_cycles * l;
        ASSERT_LT(std::abs(r.cube(l, p, n) - a * std::polar(1.0, 2.0 * kPi * cyc)), 1e-9);
      }
}

TEST(FrameSimulator, NoisePowerSeedAndRealSampling) {
  Waveform w = choi2018_waveform();
  w.samples_per_chirp = 1024;
  w.chirps_per_frame = 16;
  SimulationOptions o;
  o.noise_power = 3.0;
  o.seed = 7;
  const CubeD a = simulate_frame(w, o).cube, b = simulate_frame(w, o).cube;
  EXPECT_EQ(a.data, b.data);
  double p = 0.0;
  for (const cd& y : a.data) p += std::norm(y);
  const double m = static_cast<double>(a.data.size());
  EXPECT_NEAR(p / m, 3.0, 4.0 * 3.0 / std::sqrt(m));  // E|w|^2 = sigma^2, std sigma^2/sqrt(m)
  o.seed = 8;
  EXPECT_NE(simulate_frame(w, o).cube.data, a.data);

  o.seed = 7;
  w.sampling = Sampling::kReal;
  w.required_max_range_m.reset();  // I only halves the maximum range
  const CubeD re = simulate_frame(w, o).cube;
  for (std::size_t i = 0; i < re.data.size(); ++i) {
    ASSERT_EQ(re.data[i].imag(), 0.0);
    ASSERT_EQ(re.data[i].real(), a.data[i].real());
  }
}

TEST(FrameSimulator, TwelveBitQuantizationError) {
  Waveform w = choi2018_waveform();
  w.samples_per_chirp = 1024;
  w.chirps_per_frame = 8;
  SimulationOptions o;
  o.adc_full_scale = 8.0;
  const CubeD exact = simulate_frame(w, o).cube;
  o.adc_bits = 12;
  const CubeD q = simulate_frame(w, o).cube;
  const double step = 8.0 / 2048.0;
  double e2 = 0.0;
  for (std::size_t i = 0; i < q.data.size(); ++i) {
    const cd e = q.data[i] - exact.data[i];
    ASSERT_LE(std::abs(e.real()), 0.5 * step + 1e-15);
    e2 += 0.5 * std::norm(e);
  }
  EXPECT_NEAR(e2 / q.data.size(), step * step / 12.0, 0.1 * step * step / 12.0);  // uniform error
}

TEST(FrameSimulator, ClutterAndLeakageAreZeroDoppler) {
  Waveform w = choi2018_waveform();
  w.samples_per_chirp = 128;
  w.chirps_per_frame = 8;
  SimulationOptions o;
  o.noise = false;
  Scatterer c;
  c.range_m = 50.0;
  c.azimuth_rad = 0.2;
  o.clutter = {c};
  o.leakage_snr_db = 40.0;
  const CubeD cube = simulate_frame(w, o).cube;
  for (int l = 0; l < w.rx; ++l)
    for (int p = 1; p < w.chirps_per_frame; ++p)
      for (int n = 0; n < w.samples_per_chirp; ++n)
        ASSERT_LT(std::abs(cube(l, p, n) - cube(l, 0, n)), 1e-9);
  o.clutter[0].radial_velocity_mps = 1.0;
  EXPECT_THROW(simulate_frame(w, o), InvalidInput);
}

TEST(FrameSimulator, RejectsBadInput) {
  const Waveform w = choi2018_waveform();
  SimulationOptions o;
  Scatterer s;
  s.range_m = w.max_range_m() + 1.0;
  o.targets = {s};
  try {
    simulate_frame(w, o);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_EQ(e.source(), "targets");
    EXPECT_EQ(e.index(), 0);
    EXPECT_EQ(e.field(), "range_m");
  }
  o.targets[0].range_m = 10.0;
  o.noise_power = 0.0;
  EXPECT_THROW(simulate_frame(w, o), InvalidInput);
}

TEST(WaveformValidation, PresetAndStatedRequirements) {
  Waveform w = choi2018_waveform();
  EXPECT_NO_THROW(w.validate());
  EXPECT_NEAR(rad_to_deg(w.field_of_view_rad()), 30.0, 1e-9);
  EXPECT_GE(w.max_range_m(), 1500.0);
  EXPECT_NEAR(w.range_resolution_m(), 0.75, 1e-3);
  w.stated_field_of_view_rad = deg_to_rad(40.0);  // d = lambda folds beyond +-30 deg
  EXPECT_THROW(w.validate(), InvalidInput);
  w.element_spacing_m = 0.5 * w.wavelength_m();
  EXPECT_NO_THROW(w.validate());
  w = choi2018_waveform();
  w.sampling = Sampling::kReal;  // I only: beat up to f_s / 2, 960 m < 1.5 km
  EXPECT_THROW(w.validate(), InvalidInput);
  w.required_max_range_m.reset();
  EXPECT_NO_THROW(w.validate());
}

}  // namespace
}  // namespace fmcwnet::detection
