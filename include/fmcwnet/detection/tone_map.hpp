#pragma once
// The 3D sinusoid of one target in normalized frequencies and back to physical units
// (conventions.md beat contract; corrected eq. (22), Choi 2018):
//   y[l,p,n] = a exp(j 2 pi (fast n + slow p + spatial l)),
//   fast = f_b T_s, f_b = 2 S R / c (+ f_v with range-Doppler coupling), slow = f_v T_PRI,
//   f_v = 2 v / lambda, spatial = (d / lambda) sin(phi).

#include "fmcwnet/detection/cube.hpp"
#include "fmcwnet/detection/waveform.hpp"

namespace fmcwnet::detection {

// Cycles per fast-time sample, per chirp and per element.
struct NormalizedTone {
  double fast = 0.0;
  double slow = 0.0;
  double spatial = 0.0;
};

// Physical target -> tone (not wrapped).
NormalizedTone tone_of_target(const Waveform& waveform, const Detection& target, bool coupling);

// Tone -> physical target (power_db = 0). `fast` is read modulo 1 in [0, 1) (complex sampling:
// f_b in [0, f_s)), `slow` and `spatial` modulo 1 in [-1/2, 1/2); |sin(phi)| is clamped to 1.
Detection target_of_tone(const Waveform& waveform, const NormalizedTone& tone, bool coupling);

// Distance of two tones in FFT bins of a (samples, chirps, elements) cube: the largest wrapped
// difference over the axes with two or more samples, each times that axis' length.
double bins_apart(const NormalizedTone& a, const NormalizedTone& b, int samples, int chirps,
                  int elements);

}  // namespace fmcwnet::detection
