#pragma once
// The conventional FMCW chain beside MUSIC: windowed range and Doppler FFTs, non-coherent sum over
// the elements, 2D CFAR, clustering with off-grid peaks, phase-comparison azimuth (run by
// Detector, method kFft: detector.hpp).

#include "fmcwnet/detection/cfar.hpp"
#include "fmcwnet/detection/cube.hpp"
#include "fmcwnet/detection/range_doppler.hpp"
#include "fmcwnet/detection/waveform.hpp"

namespace fmcwnet::detection {

struct FftOptions {
  RangeDopplerOptions map;
  CfarOptions cfar;
  int max_detections = 0;               // 0 = every CFAR cluster
};

// One CFAR peak in physical units: its tone (fast- and slow-time frequency of the peak, the phase
// comparison of the elements at the peak cell) mapped by the beat-signal model of waveform.model
// (target_of_tone: coupling, migration and the instantaneous frequency; frame-start range).
// power_db = 10 log10 of |a|^2 estimated from the peak cell (per element and sample).
Detection detection_of_peak(const RangeDopplerMap& map, const CfarPeak& peak,
                            const Waveform& waveform);

}  // namespace fmcwnet::detection
