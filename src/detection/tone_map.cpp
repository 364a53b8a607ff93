#include "fmcwnet/detection/tone_map.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "fmcwnet/core/angles.hpp"

namespace fmcwnet::detection {
namespace {

double wrap_centered(double x) {
  return x - std::floor(x + 0.5);
}  // to [-1/2, 1/2)

// (range, velocity, sin(azimuth)): the parameters in which the phase is (nearly) linear.
using Params = std::array<double, 3>;

// tone_map.hpp's formula, in cycles relative to (0, 0, 0).
double phase_cycles(const Waveform& w, const Params& x, double l, double p, double n) {
  const SignalModel& m = w.model;
  const double c = kSpeedOfLight, S = w.slope_hz_per_s(), Ts = w.sample_period_s();
  const double beta = 2.0 * x[1] / c, tau0 = 2.0 * x[0] / c;
  const double tn = n * Ts, tc = 0.5 * (w.samples_per_chirp - 1) * Ts;
  const double a = beta * p * w.chirp_interval_s, b = beta * tn;
  const double e = l * w.spacing_m() * x[2] / c;
  const double C = m.range_doppler_coupling ? 1.0 : 0.0, M = m.range_migration ? 1.0 : 0.0,
               I = m.instantaneous_frequency ? 1.0 : 0.0;
  const double q = C * b + I * e + M * I * a;
  return w.carrier_hz * (a + C * b + e) + S * tau0 * tn + S * (C * b + I * e) * (tn - tau0) +
         S * a * (M * (tn - tc) + I * (tc - tau0)) - 0.5 * S * q * q;
}

// The gradient at the cube's centre: central differences, exact for the quadratic phase.
NormalizedTone tone_of(const Waveform& w, const Params& x) {
  const double lc = 0.5 * (w.elements() - 1), pc = 0.5 * (w.chirps_per_frame - 1),
               nc = 0.5 * (w.samples_per_chirp - 1);
  auto at = [&](double l, double p, double n) { return phase_cycles(w, x, l, p, n); };
  NormalizedTone t;
  t.fast = 0.5 * (at(lc, pc, nc + 1.0) - at(lc, pc, nc - 1.0));
  t.slow = 0.5 * (at(lc, pc + 1.0, nc) - at(lc, pc - 1.0, nc));
  t.spatial = 0.5 * (at(lc + 1.0, pc, nc) - at(lc - 1.0, pc, nc));
  return t;
}

Params params_of(const Detection& d) {
  return {d.range_m, d.radial_velocity_mps, std::sin(d.azimuth_rad)};
}

// d tone / d (R, v, sin(phi)) at x (cycles per unit); the tone is nearly linear in x.
std::array<std::array<double, 3>, 3> jacobian_of(const Waveform& w, const Params& x) {
  const Params step{1.0, 0.1, 1e-3};
  std::array<std::array<double, 3>, 3> J{};
  for (int j = 0; j < 3; ++j) {
    Params hi = x, lo = x;
    hi[j] += step[j];
    lo[j] -= step[j];
    const NormalizedTone a = tone_of(w, hi), b = tone_of(w, lo);
    J[0][j] = (a.fast - b.fast) / (2.0 * step[j]);
    J[1][j] = (a.slow - b.slow) / (2.0 * step[j]);
    J[2][j] = (a.spatial - b.spatial) / (2.0 * step[j]);
  }
  return J;
}

}  // namespace

double beat_cycles(const Waveform& w, const Detection& t, double l, double p, double n) {
  return phase_cycles(w, params_of(t), l, p, n);
}

double migration_cycles(const Waveform& w, const Detection& t) {
  const Params x = params_of(t);
  const double lc = 0.5 * (w.elements() - 1), pc = 0.5 * (w.chirps_per_frame - 1),
               nc = 0.5 * (w.samples_per_chirp - 1);
  auto at = [&](double dp, double dn) { return phase_cycles(w, x, lc, pc + dp, nc + dn); };
  return 0.25 * (at(1.0, 1.0) - at(1.0, -1.0) - at(-1.0, 1.0) + at(-1.0, -1.0));
}

NormalizedTone tone_of_target(const Waveform& w, const Detection& t) {
  return tone_of(w, params_of(t));
}

Detection target_of_tone(const Waveform& w, const NormalizedTone& tone) {
  const NormalizedTone want{tone.fast - std::floor(tone.fast), wrap_centered(tone.slow),
                            wrap_centered(tone.spatial)};
  // Start: the separable inverse at the carrier (eq. (22) corrected), coupling included.
  const double f_v = want.slow / w.chirp_interval_s;
  Params x;
  x[1] = 0.5 * f_v * w.wavelength_m();
  x[0] = (want.fast * w.sample_rate_hz - (w.model.range_doppler_coupling ? f_v : 0.0)) *
         kSpeedOfLight / (2.0 * w.slope_hz_per_s());
  x[2] = want.spatial * w.wavelength_m() / w.spacing_m();
  // Newton steps on the (nearly linear) model: the terms beyond the separable inverse are of
  // relative size S T_sym / f_0 and S T_frame T_s / (f_0 T_s), so three steps reach double precision.
  const auto J = jacobian_of(w, x);
  Eigen::Matrix3d A;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) A(i, j) = J[i][j];
  const Eigen::PartialPivLU<Eigen::Matrix3d> lu(A);
  for (int it = 0; it < 6; ++it) {
    const NormalizedTone got = tone_of(w, x);
    const Eigen::Vector3d r(wrap_centered(want.fast - got.fast), wrap_centered(want.slow - got.slow),
                            wrap_centered(want.spatial - got.spatial));
    const Eigen::Vector3d dx = lu.solve(r);
    if (!dx.allFinite()) break;
    for (int j = 0; j < 3; ++j) x[j] += dx(j);
    if (r.cwiseAbs().sum() < 1e-13) break;
  }
  Detection d;
  d.range_m = x[0];
  d.radial_velocity_mps = x[1];
  d.azimuth_rad = std::asin(std::clamp(x[2], -1.0, 1.0));
  return d;
}

std::array<std::array<double, 3>, 3> tone_jacobian(const Waveform& w, const Detection& t) {
  auto J = jacobian_of(w, params_of(t));
  for (auto& row : J) row[2] *= std::cos(t.azimuth_rad);  // d sin(phi) / d phi
  return J;
}

double doppler_hz(const Waveform& w, double v, double range_m) {
  const double tc = 0.5 * (w.samples_per_chirp - 1) * w.sample_period_s();
  const double tau0 = 2.0 * range_m / kSpeedOfLight;
  const double f =
      w.carrier_hz + (w.model.instantaneous_frequency ? w.slope_hz_per_s() * (tc - tau0) : 0.0);
  return 2.0 * v * f / kSpeedOfLight;
}

double bins_apart(const NormalizedTone& a, const NormalizedTone& b, int N, int P, int L) {
  double d = 0.0;
  if (N >= 2) d = std::max(d, std::abs(wrap_centered(a.fast - b.fast)) * N);
  if (P >= 2) d = std::max(d, std::abs(wrap_centered(a.slow - b.slow)) * P);
  if (L >= 2) d = std::max(d, std::abs(wrap_centered(a.spatial - b.spatial)) * L);
  return d;
}

}  // namespace fmcwnet::detection
