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

template <typename T>
DetectionResult detect_fft(CubeView<T> cube, const Waveform& w, const FftOptions& o) {
  FMCWNET_REQUIRE(o.max_detections >= 0,
                  "fft.max_detections must be >= 0, got " << o.max_detections);
  const RangeDopplerMap map = range_doppler_map(cube, w, o.map);
  const CfarResult c = cfar(map, o.cfar);
  DetectionResult r;
  for (const CfarPeak& p : c.peaks) {
    if (o.max_detections > 0 && static_cast<int>(r.detections.size()) >= o.max_detections) break;
    r.detections.push_back(detection_of_peak(map, p, w));
  }
  r.model_order = static_cast<int>(r.detections.size());
  return r;
}

template DetectionResult detect_fft<float>(CubeView<float>, const Waveform&, const FftOptions&);
template DetectionResult detect_fft<double>(CubeView<double>, const Waveform&, const FftOptions&);

}  // namespace fmcwnet::detection
