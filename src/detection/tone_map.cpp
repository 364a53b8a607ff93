#include "fmcwnet/detection/tone_map.hpp"

#include <algorithm>
#include <cmath>

#include "fmcwnet/core/angles.hpp"

namespace fmcwnet::detection {
namespace {
double wrap_centered(double x) {
  return x - std::floor(x + 0.5);
}  // to [-1/2, 1/2)
}  // namespace

NormalizedTone tone_of_target(const Waveform& w, const Detection& t, bool coupling) {
  const double f_v = 2.0 * t.radial_velocity_mps / w.wavelength_m();
  const double f_b = 2.0 * w.slope_hz_per_s() * t.range_m / kSpeedOfLight + (coupling ? f_v : 0.0);
  NormalizedTone tone;
  tone.fast = f_b * w.sample_period_s();
  tone.slow = f_v * w.chirp_interval_s;
  tone.spatial = w.spacing_m() / w.wavelength_m() * std::sin(t.azimuth_rad);
  return tone;
}

Detection target_of_tone(const Waveform& w, const NormalizedTone& tone, bool coupling) {
  const double slow = wrap_centered(tone.slow);
  const double fast = tone.fast - std::floor(tone.fast);
  const double f_v = slow / w.chirp_interval_s;
  const double f_b = fast * w.sample_rate_hz - (coupling ? f_v : 0.0);  // eq. (22) corrected
  Detection d;
  d.range_m = f_b * kSpeedOfLight / (2.0 * w.slope_hz_per_s());
  d.radial_velocity_mps = 0.5 * f_v * w.wavelength_m();
  const double s = wrap_centered(tone.spatial) * w.wavelength_m() / w.spacing_m();
  d.azimuth_rad = std::asin(std::clamp(s, -1.0, 1.0));
  return d;
}

double bins_apart(const NormalizedTone& a, const NormalizedTone& b, int N, int P, int L) {
  double d = 0.0;
  if (N >= 2) d = std::max(d, std::abs(wrap_centered(a.fast - b.fast)) * N);
  if (P >= 2) d = std::max(d, std::abs(wrap_centered(a.slow - b.slow)) * P);
  if (L >= 2) d = std::max(d, std::abs(wrap_centered(a.spatial - b.spatial)) * L);
  return d;
}

}  // namespace fmcwnet::detection
