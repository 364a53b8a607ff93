#pragma once
// Zoom mode (the method a radar engineer would run beside the paper's; run by Detector,
// detector.hpp): coarse detection on the range-Doppler map (CA/OS-CFAR), detected cells grouped
// into objects, then per object a band-passed, decimated window of
// the frame, the same 3D smoothed MUSIC on it (music_spectrum_peaks, music.hpp) so that the
// sub-array spans most of the observation time instead of L1 of N samples, its peaks mapped back
// to the frame's frequencies, and the final full-data likelihood refinement of all of them
// jointly (refine.hpp), which is what reaches the CRB.
//
// The window (per axis, fast time then chirps): mix down to the cell's frequency nu_c, low-pass
// with a linear-phase Kaiser-windowed sinc (unit DC gain), keep every D-th fully overlapped output.
// A tone nu of the frame becomes the tone D (nu - nu_c) of the window, exactly (amplitude H(nu -
// nu_c), a constant phase): the window is again a sum of 3D sinusoids. Passband |nu - nu_c| <=
// 1 / (4 D), stopband from 3 / (4 D): nothing aliases into the passband, and only MUSIC peaks in
// the passband are kept (the transition band holds aliases of neighbouring cells).

#include <vector>

#include "fmcwnet/detection/cube.hpp"
#include "fmcwnet/detection/fft_chain.hpp"
#include "fmcwnet/detection/music.hpp"
#include "fmcwnet/detection/refine.hpp"
#include "fmcwnet/detection/tone_map.hpp"
#include "fmcwnet/detection/waveform.hpp"

namespace fmcwnet::detection {

// The zoom method's own settings; the windows' estimator (sub-array, model order,
// forward-backward, clutter) is the MusicOptions beside it and the coarse stage the FftOptions
// (DetectorOptions, detector.hpp).
struct ZoomOptions {
  // The windows' MUSIC grid (window tones, fast axis centred). A window's MUSIC only seeds the
  // full-data refinement, which sets the precision: (128, 64, 32) samples the pseudo-spectrum of
  // the (8, 8, 2) sub-array 16, 8 and 16 times per beamwidth (1 / L_i). MusicOptions::grid is the
  // whole-band grid of the paper's method (kMusic), not used here.
  Grid grid = {128, 64, 32};
  int range_decimation = 0;      // D along fast time; 0 = automatic (plan_zoom)
  int doppler_decimation = 0;    // D along chirps; 0 = automatic
  double snapshot_ratio = 2.0;   // automatic D: effective snapshots >= ratio * L1 L2 L3
  double stopband_db = 50.0;     // Kaiser low-pass attenuation
  int max_windows = 8;           // objects zoomed per frame, strongest first; the rest are counted
                                 // in DetectionResult::windows_dropped
  int max_peaks_per_window = 4;  // MUSIC peaks kept per window (strongest pseudo-spectrum first)
  int max_model_order = 8;       // K of a window's MUSIC is at most this (bounded cost per window)
  RefineOptions refine;          // final fit (remove_chirp_mean follows the rest)
};

// Decimation of one axis: factor D, low-pass taps, window length (fully overlapped outputs).
struct Decimation {
  int factor = 1;
  int taps = 1;
  int outputs = 0;
};
Decimation decimation(int samples, int factor, double stopband_db);

// The two decimations of a window. Automatic factors maximize the product of the sub-array's
// aperture fractions (L1 D_r / N) (L2 D_d / P) subject to L_i <= window length and
// effective snapshots (N'-L1+1)(P'-L2+1)(L-L3+1) (x2 with forward-backward) >= snapshot_ratio *
// L1 L2 L3, so that the sample covariance is full rank and MDL/AIC see real noise eigenvalues;
// D = 1 on both axes when nothing qualifies. InvalidInput if a requested D leaves fewer samples
// than the sub-array.
struct ZoomPlan {
  Decimation fast, slow;
};
ZoomPlan plan_zoom(int samples, int chirps, int elements, const MusicOptions& estimator,
                   const ZoomOptions& options);

// Taps of the Kaiser low-pass for decimation by D: odd, (A - 7.95) / (2.285 pi / D) + 1 rounded up.
int lowpass_length(int decimation, double stopband_db);
// Kaiser-windowed sinc low-pass for decimation by D (odd length, sum 1; {1} for D = 1).
std::vector<double> lowpass_taps(int decimation, double stopband_db);

struct ZoomWindow {
  CubeD cube;                  // (L, P', N')
  FrequencyMap map;            // window tone -> frame tone: offset nu_c, scale 1 / D
  double fast_passband = 0.5;  // |window tone| kept, cycles per window sample (1/4 when D > 1)
  double slow_passband = 0.5;
};

// The window of one cell centred on (centre.fast, centre.slow) (centre.spatial is ignored).
template <typename T>
ZoomWindow zoom_window(CubeView<T> cube, const NormalizedTone& centre, const Decimation& fast,
                       const Decimation& slow, double stopband_db);
// The same into `out`, reusing its storage (with the calling thread's scratch: no allocation once
// the sizes have been seen).
template <typename T>
void zoom_window(CubeView<T> cube, const NormalizedTone& centre, const Decimation& fast,
                 const Decimation& slow, double stopband_db, ZoomWindow& out);

}  // namespace fmcwnet::detection
