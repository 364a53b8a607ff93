#include "fmcwnet/detection/fft_chain.hpp"

#include <cmath>

#include "fmcwnet/core/error.hpp"
#include "fmcwnet/detection/tone_map.hpp"

namespace fmcwnet::detection {

Detection detection_of_peak(const RangeDopplerMap& map, const CfarPeak& peak, const Waveform& w) {
  NormalizedTone tone;
  tone.fast = map.fast_cycles(peak.range_index);
  tone.slow = map.slow_cycles(peak.doppler_index);
  tone.spatial = phase_comparison_cycles(map, peak.doppler_bin, peak.range_bin);
  Detection d = target_of_tone(w, tone);
  const double gain = map.elements * map.coherent_gain * map.coherent_gain;
  d.power_db = 10.0 * std::log10(std::max(peak.power / gain, 1e-300));
  return d;
}

}  // namespace fmcwnet::detection
