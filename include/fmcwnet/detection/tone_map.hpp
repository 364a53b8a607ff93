#pragma once
// The beat-signal model of one moving point target (conventions.md "Beat signal"; Choi 2018
// eqs. (3)-(5) without the paper's approximations; docs/detection.md "Signal model"), in ONE place:
// the simulator evaluates beat_cycles(), every estimator maps the 3D sinusoid it fits to a target
// with target_of_tone(), and the CRB uses the Jacobian of tone_of_target().
//
// Exact de-chirp (y = tx conj(rx)) of a target at R(t) = R_0 + v t, t = p T_PRI + n T_s from the
// frame start, t_n = n T_s from the chirp start, element l delayed by l d sin(phi) / c:
//   phase = 2 pi (f_0 tau + S tau t_n - S tau^2 / 2),  tau = 2 R(t) / c + l d sin(phi) / c,
// f_0 = carrier_hz (the start of the sweep). With a = 2 v p T_PRI / c (motion from chirp to
// chirp), b = 2 v t_n / c (motion within the chirp), e = l d sin(phi) / c, tau_0 = 2 R_0 / c and
// the flags C, M, I of Waveform::model (coupling, migration, instantaneous frequency), in cycles
// relative to (l, p, n) = (0, 0, 0):
//   f_0 (a + C b + e) + S tau_0 t_n + S (C b + I e)(t_n - tau_0)
//     + S a (M (t_n - t_c) + I (t_c - tau_0)) - S q^2 / 2,   q = C b + I e + M I a,
// t_c = (N - 1) T_s / 2 the centre of the sampled chirp. All flags on, this is the exact phase
// above (the t_c terms cancel); all off, it is the separable stationary-range model.
//
// Range and velocity always refer to the frame START (t = 0, the frame's time stamp). The phase is
// a quadratic polynomial in (l, p, n); the separable 3D sinusoid an estimator fits,
//   y[l,p,n] = a exp(j 2 pi (fast n + slow p + spatial l)),
// has, by the symmetry of the quadratic terms about the cube's centre, the frequencies of the
// phase's gradient at the centre ((L-1)/2, (P-1)/2, (N-1)/2): that gradient is the tone.

#include <array>

#include "fmcwnet/detection/cube.hpp"
#include "fmcwnet/detection/waveform.hpp"

namespace fmcwnet::detection {

// Cycles per fast-time sample, per chirp and per element.
struct NormalizedTone {
  double fast = 0.0;
  double slow = 0.0;
  double spatial = 0.0;
};

// The de-chirped phase of `target` (range_m, radial_velocity_mps and azimuth_rad at the frame
// start) at element l, chirp p, sample n (real-valued indices allowed), in cycles relative to
// (0, 0, 0), under waveform.model (formula above).
double beat_cycles(const Waveform& waveform, const Detection& target, double l, double p,
                   double n);

// Physical target -> tone at the cube's centre (not wrapped).
NormalizedTone tone_of_target(const Waveform& waveform, const Detection& target);

// The phase's mixed derivative d^2 / dn dp at the centre, cycles per sample per chirp: the drift of
// the fast-time tone from chirp to chirp (range migration, 2 S v T_PRI T_s / c), the one
// non-separable term large enough to matter to a fit of overlapping targets.
double migration_cycles(const Waveform& waveform, const Detection& target);

// Tone -> physical target at the frame start (power_db = 0), the inverse of tone_of_target
// (Newton iterations from the separable inverse). `fast` is read modulo 1 in [0, 1) (complex
// sampling: f_b in [0, f_s)), `slow` and `spatial` modulo 1 in [-1/2, 1/2); |sin(phi)| is clamped
// to 1.
Detection target_of_tone(const Waveform& waveform, const NormalizedTone& tone);

// d(fast, slow, spatial) / d(range_m, radial_velocity_mps, azimuth_rad) at `target`, cycles per
// unit: row i = tone axis, column j = parameter.
std::array<std::array<double, 3>, 3> tone_jacobian(const Waveform& waveform,
                                                   const Detection& target);

// The motion model for phase compensation between transmit slots (TDM-MIMO): the Doppler
// frequency 2 v f_D / c of a target at range_m, with f_D the mean instantaneous frequency of its
// echoes over the sampled chirp, f_0 + S (t_c - tau_0) (f_0 without instantaneous_frequency). A
// slot started dt later sees the phase advanced by 2 pi doppler_hz dt.
double doppler_hz(const Waveform& waveform, double radial_velocity_mps, double range_m);

// Distance of two tones in FFT bins of a (samples, chirps, elements) cube: the largest wrapped
// difference over the axes with two or more samples, each times that axis' length.
double bins_apart(const NormalizedTone& a, const NormalizedTone& b, int samples, int chirps,
                  int elements);

}  // namespace fmcwnet::detection
