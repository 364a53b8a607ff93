#pragma once
// Full-data likelihood refinement of detected targets (the step that reaches the CRB): for white
// Gaussian noise the ML estimate of one 3D sinusoid maximizes the 3D periodogram
// |u(w)^H y|^2 / ||u(w)||^2, u(w)[l,p,n] = exp(j (w_r n + w_d p + w_s l)), amplitude eliminated
// (a = u^H y / ||u||^2). Each target is refined by damped Newton steps on the log periodogram
// (analytic gradient and Hessian, three separable passes over the cube), and several targets
// jointly by cyclic RELAX (Li & Stoica 1996): subtract the others' fitted sinusoids, refine one,
// repeat until no frequency moves, so that targets closer than the FFT resolution are fitted as
// two sinusoids instead of being pulled together; then a joint Levenberg-Marquardt step over all
// frequencies and amplitudes (closed-form normal matrix) finishes what RELAX converges to slowly.
// Fits that converge onto one target are merged, fits below min_snr_db dropped.
//
// With remove_chirp_mean the cube's mean over chirps (stationary clutter, section 6.1) is removed
// first and the model becomes the projected sinusoid P u, P = I - 1 1^T / P along slow time, so the
// fit stays exact for a target near zero Doppler.

#include <complex>
#include <vector>

#include "fmcwnet/detection/cube.hpp"
#include "fmcwnet/detection/tone_map.hpp"
#include "fmcwnet/detection/waveform.hpp"

namespace fmcwnet::detection {

struct RefineOptions {
  int max_sweeps = 50;           // RELAX cycles over all targets
  int newton_iterations = 20;    // per target and sweep
  double tolerance_bins = 1e-6;  // converged when no frequency moves more than this (FFT bins)
  bool remove_chirp_mean = false;
  double merge_bins = 0.25;  // two fits closer than this on every axis (bins) are one target
  double min_snr_db = 13.0;  // drop fits with |a|^2 ||u||^2 / s2 below this (integrated SNR)
  int threads = 1;           // threads for the passes over the cube (0 = all cores)
  // A group of more than this many fits linked by pairs within 4 bins (every axis) is an
  // extended target (a car, a walking group: many scatterers fitted as a few sinusoids): no joint
  // step, at most extended_sweeps RELAX refits per fit, counted in RefineResult::extended_fits
  // (0: no limit, every group refined to convergence). A dense frame's cost stays bounded.
  int max_joint_group = 3;
  int extended_sweeps = 2;
};

struct RefineResult {
  std::vector<Detection> detections;             // strongest first; power_db = 10 log10 |a|^2
  std::vector<std::complex<double>> amplitudes;  // a of each detection (phase at l = p = n = 0)
  std::vector<NormalizedTone>
      tones;                   // fitted, cycles: fast in [0, 1), slow, spatial in [-1/2, 1/2)
  std::vector<double> snr_db;  // integrated SNR |a|^2 ||u||^2 / s2 of each
  double noise_power = 0.0;    // s2 estimated from the final residual
  int sweeps = 0;              // RELAX sweeps run
  int extended_fits = 0;       // detections of extended targets (refined coarsely: max_joint_group)
};

// Throws InvalidInput naming the field (refine.*).
void check_refine_options(const RefineOptions& options);

template <typename T>
RefineResult refine(CubeView<T> cube, const Waveform& waveform,
                    const std::vector<Detection>& initial, const RefineOptions& options = {});
// The same into `out`, reusing its storage: with the calling thread's scratch (the residual cube
// and the fit lists, kept between calls) no allocation once the sizes have been seen.
template <typename T>
void refine(CubeView<T> cube, const Waveform& waveform, const std::vector<Detection>& initial,
            const RefineOptions& options, RefineResult& out);

}  // namespace fmcwnet::detection
