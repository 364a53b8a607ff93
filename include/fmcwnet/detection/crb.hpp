#pragma once
// Cramer-Rao bound of one target's range, radial velocity and azimuth under the 3D sinusoid of
// conventions.md, y[l,p,n] = a exp(j (w_r n + w_d p + w_s l)) + w, with a deterministic unknown
// amplitude and phase and complex white noise of known variance s2 (derivation:
// docs/detection-accuracy.md). With SNR = |a|^2 / s2 per sample and element and M = N P L,
// the frequencies decouple and var(w_i) >= 6 / (SNR M (N_i^2 - 1)), N_i the samples on axis i;
// (R, v, phi) follow through the Jacobian of w_r = 2 pi T_s (2 S R / c + kappa 2 v / lambda),
// w_d = 2 pi T_PRI 2 v / lambda, w_s = 2 pi (d / lambda) sin(phi) (kappa = 1 with coupling).

#include <array>

#include "fmcwnet/detection/cube.hpp"
#include "fmcwnet/detection/waveform.hpp"

namespace fmcwnet::detection {

struct CrbResult {  // standard deviations; infinite on an axis with one sample
  double range_m = 0.0;
  double velocity_mps = 0.0;
  double azimuth_rad = 0.0;
};

// Variance bounds of (w_r, w_d, w_s) in rad^2 per (sample, chirp, element) for a linear SNR.
std::array<double, 3> frequency_crb(int samples, int chirps, int elements, double snr);

// target: its azimuth sets the Jacobian of sin(phi); range and velocity do not enter the bound.
CrbResult crb(const Waveform& waveform, const Detection& target, double snr_db,
              bool coupling = false);

}  // namespace fmcwnet::detection
