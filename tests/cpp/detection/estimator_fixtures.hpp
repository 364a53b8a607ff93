#pragma once
// Shared test fixtures of the FFT chain / CFAR / CRB / refinement / zoom tests.

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <vector>

#include "fmcwnet/core/angles.hpp"
#include "fmcwnet/core/random.hpp"
#include "fmcwnet/detection/crb.hpp"
#include "fmcwnet/detection/cube.hpp"
#include "fmcwnet/detection/simulation.hpp"
#include "fmcwnet/detection/tone_map.hpp"
#include "fmcwnet/detection/waveform.hpp"

namespace fmcwnet::detection::testing {

// A small radar for fast tests: the preset's band and PRI, 20.48 us chirps of N = 256 samples
// (0.75 m resolution, 192 m maximum range), P = 32 chirps (0.78 m/s resolution), two elements at
// lambda.
inline Waveform small_waveform() {
  Waveform w = choi2018_waveform();
  w.samples_per_chirp = 256;
  w.chirp_s = 256 / w.sample_rate_hz;
  w.chirps_per_frame = 32;
  w.required_max_range_m.reset();
  return w;
}

inline Scatterer target(double range_m, double azimuth_deg, double velocity_mps, double snr_db,
                        double phase_rad = 0.3) {
  Scatterer s;
  s.range_m = range_m;
  s.azimuth_rad = deg_to_rad(azimuth_deg);
  s.radial_velocity_mps = velocity_mps;
  s.snr_db = snr_db;
  s.phase_rad = phase_rad;
  return s;
}

inline Detection truth_of(const Scatterer& s) {
  Detection d;
  d.range_m = s.range_m;
  d.azimuth_rad = s.azimuth_rad;
  d.radial_velocity_mps = s.radial_velocity_mps;
  return d;
}

// The waveform with every moving-target term of the model off: the separable contract below.
inline Waveform separable(Waveform w) {
  w.model = SignalModel{false, false, false};
  return w;
}

// The separable beat contract of docs/conventions.md written out directly (independent of the
// simulator; the data of a radar whose model terms are all off, see separable()):
// y[l,p,n] = a exp(j 2 pi (f_b n T_s + f_v p T_PRI + (d / lambda) sin(phi) l)) + noise.
inline CubeD contract_cube(const Waveform& w, const std::vector<Scatterer>& targets,
                           double noise_power, std::uint64_t seed, bool add_noise = true) {
  CubeD cube(w.rx, w.chirps_per_frame, w.samples_per_chirp);
  for (const Scatterer& s : targets) {
    const double a = std::sqrt(noise_power * std::pow(10.0, s.snr_db / 10.0));
    const double fb = 2.0 * w.slope_hz_per_s() * s.range_m / kSpeedOfLight;
    const double fv = 2.0 * s.radial_velocity_mps / w.wavelength_m();
    const double sp = w.spacing_m() / w.wavelength_m() * std::sin(s.azimuth_rad);
    for (int l = 0; l < cube.L; ++l)
      for (int p = 0; p < cube.P; ++p)
        for (int n = 0; n < cube.N; ++n) {
          const double cycles = fb * n * w.sample_period_s() + fv * p * w.chirp_interval_s + sp * l;
          cube(l, p, n) += std::polar(a, s.phase_rad.value_or(0.0) + 2.0 * kPi * cycles);
        }
  }
  if (!add_noise) return cube;
  Rng rng(seed, 7);
  const double sigma = std::sqrt(0.5 * noise_power);
  for (auto& y : cube.data) y += std::complex<double>(sigma * rng.normal(), sigma * rng.normal());
  return cube;
}

inline SimulationResult simulate(const Waveform& w, const std::vector<Scatterer>& targets,
                                 std::uint64_t seed, const std::vector<Scatterer>& clutter = {}) {
  SimulationOptions o;
  o.targets = targets;
  o.clutter = clutter;
  o.seed = seed;
  return simulate_frame(w, o);
}

// Numerical CRB (standard deviations of R, v, phi per target at the frame start) of
// y = sum_k a_k P u_k + w, u_k = exp(j 2 pi beat_cycles) the full (non-separable) model of
// w.model, complex white noise of power 1, from the Fisher matrix J = 2 Re(D^H D) over
// (R, v, phi, Re a, Im a) of every target, derivative columns by central differences of the phase;
// P removes the mean over chirps when `mean_removed` (the clutter-mitigated model). Independent of
// crb()'s tone Jacobian and frequency decoupling.
inline std::vector<CrbResult> numeric_crb(const Waveform& w, const std::vector<Scatterer>& targets,
                                          bool mean_removed = false) {
  const int L = w.rx, P = w.chirps_per_frame, N = w.samples_per_chirp,
            K = static_cast<int>(targets.size());
  const int M = L * P * N;
  Eigen::MatrixXcd D(M, 5 * K);
  for (int k = 0; k < K; ++k) {
    const Scatterer& s = targets[k];
    const std::complex<double> a =
        std::polar(std::sqrt(std::pow(10.0, s.snr_db / 10.0)), s.phase_rad.value_or(0.0));
    const Detection t = truth_of(s);
    const double step[3] = {1e-3, 1e-4, 1e-6};
    const std::complex<double> j2pi(0.0, 2.0 * kPi);
    int i = 0;
    for (int l = 0; l < L; ++l)
      for (int p = 0; p < P; ++p)
        for (int n = 0; n < N; ++n, ++i) {
          const std::complex<double> u = std::polar(1.0, 2.0 * kPi * beat_cycles(w, t, l, p, n));
          for (int j = 0; j < 3; ++j) {
            Detection hi = t, lo = t;
            double* hp[3] = {&hi.range_m, &hi.radial_velocity_mps, &hi.azimuth_rad};
            double* lp[3] = {&lo.range_m, &lo.radial_velocity_mps, &lo.azimuth_rad};
            *hp[j] += step[j];
            *lp[j] -= step[j];
            const double d =
                (beat_cycles(w, hi, l, p, n) - beat_cycles(w, lo, l, p, n)) / (2.0 * step[j]);
            D(i, 5 * k + j) = a * u * j2pi * d;
          }
          D(i, 5 * k + 3) = u;
          D(i, 5 * k + 4) = std::complex<double>(0.0, 1.0) * u;
        }
  }
  if (mean_removed)
    for (int c = 0; c < 5 * K; ++c)
      for (int l = 0; l < L; ++l)
        for (int n = 0; n < N; ++n) {
          std::complex<double> mean(0.0);
          for (int p = 0; p < P; ++p) mean += D((l * P + p) * N + n, c);
          mean /= double(P);
          for (int p = 0; p < P; ++p) D((l * P + p) * N + n, c) -= mean;
        }
  const Eigen::MatrixXd C = (2.0 * (D.adjoint() * D).real()).inverse();
  std::vector<CrbResult> out(K);
  for (int k = 0; k < K; ++k)
    out[k] = {std::sqrt(C(5 * k, 5 * k)), std::sqrt(C(5 * k + 1, 5 * k + 1)),
              std::sqrt(C(5 * k + 2, 5 * k + 2))};
  return out;
}

}  // namespace fmcwnet::detection::testing
