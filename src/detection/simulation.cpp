#include "fmcwnet/detection/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "fmcwnet/core/angles.hpp"
#include "fmcwnet/core/error.hpp"
#include "fmcwnet/core/limits.hpp"
#include "fmcwnet/core/random.hpp"
#include "fmcwnet/detection/tone_map.hpp"

namespace fmcwnet::detection {
namespace {

using cd = std::complex<double>;

// exp(j 2 pi x) with x in cycles, reduced first so large phases keep their precision.
cd cis_cycles(double x) {
  return std::polar(1.0, 2.0 * kPi * (x - std::round(x)));
}

void check_scatterer(const Waveform& w, const Scatterer& s, const char* list, std::size_t i,
                     bool stationary) {
  // One rule for the simulator's scatterers (the Python API and CLI use it): inside the
  // waveform's unambiguous range, field of view and velocity, with an SNR whose amplitude is
  // finite in the cube. source = "targets" / "clutter", index i, the field.
  const double fov = w.elements() >= 2 ? w.field_of_view_rad() : 0.5 * kPi;
  const double vmax = w.max_velocity_mps();
  FMCWNET_REQUIRE_AT(std::isfinite(s.range_m) && s.range_m > 0.0 && s.range_m < w.max_range_m(),
                     list, i, "range_m",
                     "must be in (0, " << w.max_range_m() << ") m (the unambiguous range), got "
                                       << s.range_m);
  FMCWNET_REQUIRE_AT(std::isfinite(s.azimuth_rad) && std::abs(s.azimuth_rad) < fov, list, i,
                     "azimuth_deg",
                     rad_to_deg(s.azimuth_rad) << " deg is outside the field of view +-"
                                               << rad_to_deg(fov) << " deg");
  FMCWNET_REQUIRE_AT(std::isfinite(s.radial_velocity_mps), list, i, "radial_velocity_mps",
                     "must be finite");
  FMCWNET_REQUIRE_AT(!stationary || s.radial_velocity_mps == 0.0, list, i, "radial_velocity_mps",
                     "must be 0 for stationary clutter, got " << s.radial_velocity_mps);
  FMCWNET_REQUIRE_AT(s.radial_velocity_mps >= -vmax && s.radial_velocity_mps < vmax, list, i,
                     "radial_velocity_mps",
                     s.radial_velocity_mps << " m/s is outside [-" << vmax << ", " << vmax
                                           << ") m/s, the unambiguous velocity");
  FMCWNET_REQUIRE_AT(std::isfinite(s.snr_db) && std::abs(s.snr_db) <= kMaxSnrDb, list, i, "snr_db",
                     "must be within +-" << kMaxSnrDb << " dB, got " << s.snr_db);
  FMCWNET_REQUIRE_AT(!s.amplitude || (std::isfinite(*s.amplitude) && *s.amplitude >= 0.0), list, i,
                     "amplitude", "must be finite and >= 0");
  FMCWNET_REQUIRE_AT(!s.phase_rad || std::isfinite(*s.phase_rad), list, i, "phase_rad",
                     "must be finite");
}

cd beat_amplitude(const Scatterer& s, double noise_power, Rng& rng) {
  const double mag =
      s.amplitude ? *s.amplitude : std::sqrt(noise_power * std::pow(10.0, s.snr_db / 10.0));
  const double phase = s.phase_rad ? *s.phase_rad : rng.uniform(-kPi, kPi);
  return std::polar(mag, phase);
}

// Adds a * exp(j 2 pi beat_cycles) of one scatterer to the cube (the model of waveform.model,
// tone_map.hpp). Each row (l, p) is a quadratic in n: three evaluations give its coefficients.
void add_scatterer(const Waveform& w, const Scatterer& s, cd a, CubeD& cube) {
  Detection t;
  t.range_m = s.range_m;
  t.radial_velocity_mps = s.radial_velocity_mps;
  t.azimuth_rad = s.azimuth_rad;
  for (int l = 0; l < cube.L; ++l)
    for (int p = 0; p < cube.P; ++p) {
      const double c0 = beat_cycles(w, t, l, p, 0.0), c1 = beat_cycles(w, t, l, p, 1.0),
                   c2 = beat_cycles(w, t, l, p, 2.0);
      const double quad = 0.5 * (c2 - 2.0 * c1 + c0), lin = c1 - c0 - quad;
      cd* row = &cube(l, p, 0);
      for (int n = 0; n < cube.N; ++n) row[n] += a * cis_cycles(c0 + (lin + quad * n) * n);
    }
}

}  // namespace

std::vector<cd> transmit_chirp(const Waveform& w) {
  w.validate();
  std::vector<cd> tx(w.samples_per_chirp);
  const double S = w.slope_hz_per_s(), Ts = w.sample_period_s();
  for (int n = 0; n < w.samples_per_chirp; ++n) tx[n] = cis_cycles(0.5 * S * (n * Ts) * (n * Ts));
  return tx;
}

std::vector<cd> echo_chirp(const Waveform& w, const Scatterer& s, cd a, int element, int chirp) {
  w.validate();
  check_scatterer(w, s, "echo", 0, false);
  FMCWNET_REQUIRE(element >= 0 && element < w.rx,
                  "echo element must be in [0, " << w.rx << "), got " << element);
  FMCWNET_REQUIRE(chirp >= 0 && chirp < w.chirps_per_frame,
                  "echo chirp must be in [0, " << w.chirps_per_frame << "), got " << chirp);
  const double c = kSpeedOfLight, S = w.slope_hz_per_s(), Ts = w.sample_period_s();
  const double tau0 = 2.0 * s.range_m / c;
  const cd alpha = std::conj(a) * cis_cycles(w.carrier_hz * tau0 - 0.5 * S * tau0 * tau0);
  std::vector<cd> rx(w.samples_per_chirp);
  for (int n = 0; n < w.samples_per_chirp; ++n) {
    const double t = n * Ts;
    const double tau =
        2.0 * (s.range_m + s.radial_velocity_mps * (chirp * w.chirp_interval_s + t)) / c +
        element * w.spacing_m() * std::sin(s.azimuth_rad) / c;
    // tx(t - tau) exp(-j 2 pi f_c tau): the carrier delayed with the baseband chirp.
    rx[n] = alpha * cis_cycles(0.5 * S * (t - tau) * (t - tau) - w.carrier_hz * tau);
  }
  return rx;
}

std::vector<cd> dechirp(const std::vector<cd>& tx, const std::vector<cd>& rx) {
  FMCWNET_REQUIRE(tx.size() == rx.size(),
                  "dechirp: tx has " << tx.size() << " samples but rx has " << rx.size());
  std::vector<cd> y(tx.size());
  for (std::size_t i = 0; i < tx.size(); ++i)
    y[i] = tx[i] * std::conj(rx[i]);  // eq. (3) erratum: IF = LO - RF
  return y;
}

SimulationResult simulate_frame(const Waveform& w, const SimulationOptions& o) {
  w.validate();
  if (w.tx > 1) return simulate_tdm_frame(w, o);
  for (std::size_t i = 0; i < o.targets.size(); ++i)
    check_scatterer(w, o.targets[i], "targets", i, false);
  for (std::size_t i = 0; i < o.clutter.size(); ++i)
    check_scatterer(w, o.clutter[i], "clutter", i, true);
  FMCWNET_REQUIRE(std::isfinite(o.noise_power) && o.noise_power > 0.0,
                  "simulation.noise_power must be positive and finite, got " << o.noise_power);
  FMCWNET_REQUIRE(!o.leakage_snr_db || std::isfinite(*o.leakage_snr_db),
                  "simulation.leakage_snr_db must be finite");
  FMCWNET_REQUIRE(std::isfinite(o.leakage_range_m) && o.leakage_range_m >= 0.0 &&
                      o.leakage_range_m < w.max_range_m(),
                  "simulation.leakage_range_m must be in [0, " << w.max_range_m() << "), got "
                                                               << o.leakage_range_m);
  FMCWNET_REQUIRE(std::isfinite(o.leakage_drift_hz), "simulation.leakage_drift_hz must be finite");
  FMCWNET_REQUIRE(o.adc_bits == 0 || (o.adc_bits >= 2 && o.adc_bits <= 24),
                  "simulation.adc_bits must be 0 (off) or in [2, 24], got " << o.adc_bits);
  FMCWNET_REQUIRE(
      std::isfinite(o.adc_full_scale) && o.adc_full_scale >= 0.0,
      "simulation.adc_full_scale must be >= 0 (0 = frame peak), got " << o.adc_full_scale);

  SimulationResult r;
  r.cube = CubeD(w.rx, w.chirps_per_frame, w.samples_per_chirp);
  r.noise_power = o.noise_power;
  Rng phases(o.seed, 0), noise(o.seed, 1);
  for (const Scatterer& s : o.targets) {
    r.target_amplitudes.push_back(beat_amplitude(s, o.noise_power, phases));
    add_scatterer(w, s, r.target_amplitudes.back(), r.cube);
  }
  for (const Scatterer& s : o.clutter) {
    r.clutter_amplitudes.push_back(beat_amplitude(s, o.noise_power, phases));
    add_scatterer(w, s, r.clutter_amplitudes.back(), r.cube);
  }
  if (o.leakage_snr_db) {  // a (near) zero-Doppler tone near DC with its own coupling phase per
                           // element
    Scatterer leak;
    leak.range_m = o.leakage_range_m;
    leak.snr_db = *o.leakage_snr_db;
    leak.radial_velocity_mps =
        0.5 * o.leakage_drift_hz * w.wavelength_m();  // drift as a slow-time tone
    CubeD one(1, w.chirps_per_frame, w.samples_per_chirp);
    for (int l = 0; l < w.rx; ++l) {
      std::fill(one.data.begin(), one.data.end(), cd(0.0));
      add_scatterer(w, leak, beat_amplitude(leak, o.noise_power, phases), one);
      cd* dst = &r.cube(l, 0, 0);
      for (std::size_t i = 0; i < one.data.size(); ++i) dst[i] += one.data[i];
    }
  }
  if (o.noise) {
    const double sigma = std::sqrt(0.5 * o.noise_power);
    for (cd& y : r.cube.data) {
      const double re = noise.normal(), im = noise.normal();
      y += cd(sigma * re, sigma * im);
    }
  }
  if (w.sampling == Sampling::kReal)
    for (cd& y : r.cube.data) y = cd(y.real(), 0.0);
  if (o.adc_bits > 0) {  // uniform mid-tread quantizer on I and Q, clipped to the full scale
    double fs = o.adc_full_scale;
    if (fs == 0.0)
      for (const cd& y : r.cube.data) fs = std::max({fs, std::abs(y.real()), std::abs(y.imag())});
    if (fs > 0.0) {
      const double top = std::ldexp(1.0, o.adc_bits - 1), step = fs / top;
      auto q = [&](double x) { return std::clamp(std::round(x / step), -top, top - 1.0) * step; };
      for (cd& y : r.cube.data) y = cd(q(y.real()), q(y.imag()));
    }
  }
  return r;
}

}  // namespace fmcwnet::detection
