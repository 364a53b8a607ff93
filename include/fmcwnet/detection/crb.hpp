#pragma once
// Cramer-Rao bound of one target's range, radial velocity and azimuth (at the frame start) under
// the beat-signal model of waveform.model (tone_map.hpp), with a deterministic unknown amplitude
// and phase and complex white noise of known variance s2 (derivation: docs/detection-accuracy.md).
// With SNR = |a|^2 / s2 per sample and element and M = N P L, the frequencies of the 3D sinusoid
// at the cube's centre decouple, var(w_i) >= 6 / (SNR M (N_i^2 - 1)), N_i the samples on axis i,
// and (R, v, phi) follow through the Jacobian of the tone at the centre (tone_jacobian): coupling,
// migration and the instantaneous frequency included. The model's non-separable (bilinear and
// quadratic) phase terms are orthogonal to the tone's and carry a fraction (B / f_0)^2 / 12 of the
// information: left out.

#include <array>

#include "fmcwnet/detection/cube.hpp"
#include "fmcwnet/detection/tone_map.hpp"
#include "fmcwnet/detection/waveform.hpp"

namespace fmcwnet::detection {

struct CrbResult {  // standard deviations; infinite on an axis with one sample
  double range_m = 0.0;
  double velocity_mps = 0.0;
  double azimuth_rad = 0.0;
};

// Variance bounds of (w_r, w_d, w_s) in rad^2 per (sample, chirp, element) for a linear SNR.
std::array<double, 3> frequency_crb(int samples, int chirps, int elements, double snr);

// target: where the Jacobian is taken (its range and velocity enter only through the model's
// small cross terms). A parameter that the cube cannot identify (one chirp: velocity, and range
// when the Doppler enters the beat; one element: azimuth) has an infinite bound.
CrbResult crb(const Waveform& waveform, const Detection& target, double snr_db);

}  // namespace fmcwnet::detection
