#pragma once
// The conventional front end: windowed, zero-padded range FFT (fast time) and Doppler FFT (slow
// time) per element, and the range-Doppler power map summed non-coherently over the elements.

#include <complex>
#include <vector>

#include "fmcwnet/detection/cube.hpp"
#include "fmcwnet/detection/waveform.hpp"

namespace fmcwnet::detection {

enum class Window { kRectangular, kHann, kHamming, kBlackman };

// Symmetric window of n samples (n = 1: {1}).
std::vector<double> window_coefficients(Window window, int n);

struct RangeDopplerOptions {
  Window range_window = Window::kHann;
  Window doppler_window = Window::kHann;
  int range_padding = 1;           // range FFT length = range_padding * N (zero-padding)
  int doppler_padding = 1;         // Doppler FFT length = doppler_padding * P
  bool remove_chirp_mean = false;  // stationary clutter: subtract the mean over chirps (sec. 6.1)
};

struct RangeDopplerMap {
  int elements = 0;          // L
  int doppler_bins = 0;      // P_fft; row m holds slow-time frequency (m - P_fft/2) / P_fft
  int range_bins = 0;        // N_fft; column k holds fast-time frequency k / N_fft
  int valid_range_bins = 0;  // N_fft (complex sampling) or N_fft / 2 (real sampling)
  std::vector<std::complex<double>> spectrum;        // [l][m][k]
  std::vector<double> power;                         // [m][k] = sum_l |spectrum[l][m][k]|^2
  RangeDopplerOptions options;                       // how it was made
  std::vector<double> range_window, doppler_window;  // the windows used (length N and P)
  double coherent_gain = 0.0;  // |spectrum| of a unit-amplitude tone on a bin centre
  double noise_gain = 0.0;     // E|spectrum|^2 per unit noise power per element
  std::vector<std::complex<double>> chirp_mean;  // scratch: [l][n] mean over chirps
  std::vector<std::complex<double>> windowed;    // scratch: [l][p][n_fft] the windowed rows

  double power_at(int m, int k) const {
    return power[static_cast<std::size_t>(m) * range_bins + k];
  }
  const std::complex<double>& at(int l, int m, int k) const {
    return spectrum[(static_cast<std::size_t>(l) * doppler_bins + m) * range_bins + k];
  }
  // Normalized frequencies of a (fractional) cell index: cycles per sample / per chirp.
  double fast_cycles(double k) const { return k / range_bins; }
  double slow_cycles(double m) const { return (m - doppler_bins / 2) / doppler_bins; }
};

// Throws InvalidInput unless the cube has the waveform's shape (L, P, N) and finite samples. The
// samples are scanned on up to `threads` threads of the current pool (0 = all of them).
template <typename T>
void check_cube(CubeView<T> cube, const Waveform& waveform, const char* where, int threads = 0);

// Throws InvalidInput naming the field (paddings in [1, 64]).
void check_range_doppler_options(const RangeDopplerOptions& options);

template <typename T>
RangeDopplerMap range_doppler_map(CubeView<T> cube, const Waveform& waveform,
                                  const RangeDopplerOptions& options = {});
// The same into `map`, reusing its storage: no allocation for a stream of frames of one layout.
template <typename T>
void range_doppler_map(CubeView<T> cube, const Waveform& waveform,
                       const RangeDopplerOptions& options, RangeDopplerMap& map);

// Off-grid peak of cell (m, k): fractional (doppler_index, range_index). Jacobsen's estimator with
// Candan's bias correction for an unpadded rectangular window, else a parabola through the log
// power (exact for a Gaussian main lobe, close for Hann/Hamming/Blackman); Doppler wraps, range
// does not (no interpolation at the first and last valid range bins).
struct FractionalCell {
  double doppler_index = 0.0;
  double range_index = 0.0;
};
FractionalCell interpolate_peak(const RangeDopplerMap& map, int m, int k);

// Spatial frequency (cycles per element) from the phase difference of adjacent elements at cell
// (m, k): arg(sum_l X_{l+1} conj(X_l)) / (2 pi); 0 for one element.
double phase_comparison_cycles(const RangeDopplerMap& map, int m, int k);

}  // namespace fmcwnet::detection
