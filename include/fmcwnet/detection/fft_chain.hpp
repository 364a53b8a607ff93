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
  bool range_doppler_coupling = false;  // subtract f_v from the beat frequency (conventions.md)
  int max_detections = 0;               // 0 = every CFAR cluster
};

// One CFAR peak in physical units: range from the fast-time frequency f_b = 2 S R / c (minus f_v
// with coupling), velocity from the slow-time frequency f_v = 2 v / lambda, azimuth from the
// phase comparison of the elements at the peak cell, sin(phi) = (lambda / d) * cycles.
// power_db = 10 log10 of |a|^2 estimated from the peak cell (per element and sample).
Detection detection_of_peak(const RangeDopplerMap& map, const CfarPeak& peak,
                            const Waveform& waveform, bool coupling);

}  // namespace fmcwnet::detection
