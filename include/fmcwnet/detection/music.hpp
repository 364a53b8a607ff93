#pragma once
// The paper's detector (Choi 2018, section 4 + 6.1): clutter mitigation, smoothed 3D
// autocorrelation (eqs. (16)-(17)), EVD + MDL (eq. (18)), MUSIC pseudo-spectrum (eqs. (19)-(20),
// corrected), the K strongest peaks (eq. (21)) mapped to range, velocity, azimuth (eq. (22),
// corrected: tone_map.hpp) and refined off the grid.
//
// The whole pipeline on a frame is run by Detector (detector.hpp; method kMusic is the published
// method on the whole band, kZoom the zoomed chain of zoom.hpp). Here the building block:
// music_spectrum_peaks(cube, window options), the MUSIC on any (whole or already mixed down and
// decimated) cube; each peak's tone is mapped back to the original cube's normalized frequencies
// through a FrequencyMap, so target_of_tone(waveform, peak.tone) gives physics.

#include <complex>
#include <vector>

#include "fmcwnet/detection/autocorrelation.hpp"
#include "fmcwnet/detection/clutter.hpp"
#include "fmcwnet/detection/cube.hpp"
#include "fmcwnet/detection/music_spectrum.hpp"
#include "fmcwnet/detection/subspace.hpp"
#include "fmcwnet/detection/tone_map.hpp"
#include "fmcwnet/detection/waveform.hpp"

namespace fmcwnet::detection {

struct MusicOptions {
  Subarray subarray;              // (L1, L2, L3) = (fast time, chirps, antennas)
  Grid grid;                      // (Q, G, W), same axes
  ModelOrderOptions model_order;  // MDL (the paper's), AIC or a fixed K
  ClutterMitigation clutter = ClutterMitigation::kNone;
  bool forward_backward = false;
  int threads = 0;  // 0 = all cores (a Detector uses DetectorOptions::threads instead)
};

// The preset radar's estimator (data/radars/choi2018.json, Choi 2018 section 5): sub-array
// (8, 8, 2), grid (512, 128, 64), MDL, subspace clutter mitigation.
MusicOptions choi2018_estimator();

// Original-cube normalized frequency of a window tone: nu = offset + scale * nu_window per axis.
// A window mixed down by nu_c and decimated by D on an axis has offset nu_c, scale 1 / D.
struct FrequencyMap {
  NormalizedTone offset{0.0, 0.0, 0.0};
  NormalizedTone scale{1.0, 1.0, 1.0};
  NormalizedTone apply(const NormalizedTone& window) const {
    return {offset.fast + scale.fast * window.fast, offset.slow + scale.slow * window.slow,
            offset.spatial + scale.spatial * window.spatial};
  }
};

struct MusicWindowOptions {
  Subarray subarray;
  Grid grid;  // grid.fast_centered for a window mixed down to its centre
  ModelOrderOptions model_order;
  bool forward_backward = false;
  bool real_sampling = false;  // I-only data: search positive fast frequencies, K/2 peaks
  int max_peaks = 0;           // report at most this many peaks (0: K)
  int max_model_order = 0;     // K is at most this (0: no bound)
  FrequencyMap map;            // window -> original-cube frequencies
  int threads = 0;
};

struct MusicPeak {
  NormalizedTone window_tone;      // in the analysed cube's normalized frequencies
  NormalizedTone tone;             // map.apply(window_tone)
  double spectrum = 0.0;           // pseudo-spectrum value at the refined peak
  std::complex<double> amplitude;  // least-squares amplitude on the analysed cube
};

struct MusicPeaksResult {
  int model_order = 0;          // K
  Eigen::VectorXd eigenvalues;  // of R, descending
  double effective_snapshots = 0.0;
  std::vector<MusicPeak> peaks;  // strongest pseudo-spectrum first
};

// Autocorrelation -> EVD -> K -> fast spectrum -> peaks (no clutter mitigation: do it first).
template <typename T>
MusicPeaksResult music_spectrum_peaks(CubeView<T> cube, const MusicWindowOptions& options);
// The same into `out`, reusing its storage: with the calling thread's scratch (autocorrelation,
// eigensystem, subspace, kept between calls) no allocation once the sizes have been seen.
template <typename T>
void music_spectrum_peaks(CubeView<T> cube, const MusicWindowOptions& options,
                          MusicPeaksResult& out);

// Least-squares amplitudes of tones on a whole cube: a = (A^H A)^-1 A^H y with
// A[:, k] = exp(j 2 pi (fast_k n + slow_k p + spatial_k l)).
template <typename T>
std::vector<std::complex<double>> tone_amplitudes(CubeView<T> cube,
                                                  const std::vector<NormalizedTone>& tones);

// The paper-mode intermediate products, for plots (Figs 17-19) and the bindings.
struct MusicSpectrumResult {
  Spectrum spectrum;
  int model_order = 0;
  Eigen::VectorXd eigenvalues;
  Eigen::MatrixXcd signal_subspace;  // Us, (L1 L2 L3) x K
};
// direct = true evaluates the spectrum steering vector by steering vector (the reference).
template <typename T>
MusicSpectrumResult music_frame_spectrum(CubeView<T> cube, const Waveform& waveform,
                                         const MusicOptions& options, bool direct = false);

// Throws InvalidInput naming the field unless `grid` fits the sub-array (a grid size of 1 along
// every axis without aperture) and the grid-point and sub-array limits; `where` is the section
// ("estimator", "zoom").
void check_music_grid(const Subarray& subarray, const Grid& grid, const char* where);

// Throws InvalidInput naming the field (estimator.*): sub-array vs the waveform's cube, grid
// sizes, model order vs L1 L2 L3, clutter mitigation vs chirps.
void check_music_options(const Waveform& waveform, const MusicOptions& options);

// check_music_options plus the cube: shape vs waveform, non-finite samples.
template <typename T>
void check_music_input(CubeView<T> cube, const Waveform& waveform, const MusicOptions& options);

}  // namespace fmcwnet::detection
