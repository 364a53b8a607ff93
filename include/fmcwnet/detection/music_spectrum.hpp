#pragma once
// MUSIC pseudo-spectrum on a (range x Doppler x azimuth) grid, eqs. (19)-(21) of Choi 2018, with
// the eq. (20) erratum: P(a) = 1 / (a^H Un Un^H a) = 1 / (||a||^2 - ||Us^H a||^2).
//
// Grid (Q, G, W) along (fast time, chirps, antennas) in normalized frequency (cycles per sample,
// per chirp, per element), sub-array (L1, L2, L3) in the same order (autocorrelation.hpp):
//   fast(q)    = q / Q            q in [0, Q)   (or (q - Q/2) / Q when fast_centered, zoom windows)
//   slow(g)    = (g - G/2) / G    g in [0, G)   (centred: the paper's g = -G/2 .. G/2 - 1)
//   spatial(w) = (w - W/2) / W    w in [0, W)   (integer division for odd sizes)
// and the steering vector (eq. (19)) a[(i3 L2 + i2) L1 + i1] = exp(j 2 pi (fast i1 + slow i2 +
// spatial i3)). A sub-array size of 1 with grid size 1 on an axis gives the 1D and 2D spectra.
//
// Fast evaluation: sum_k |u_k^H a|^2 = sum_m c_m exp(j 2 pi nu.m) with c_m = sum_i Pi[i, i + m] the
// sums along the (3D) diagonals of the projector Pi = Us Us^H, i.e. the autocorrelation of the K
// signal eigenvectors reshaped to L3 x L2 x L1. Its values on the whole grid are one zero-padded 3D
// DFT of c (lags |m_i| < L_i, Hermitian: c_-m = conj(c_m)), computed pruned, axis by axis: FFTs
// along fast time and chirps over the nonzero lines only (FFTW plans cached, dft.hpp), then the
// real-valued sum over the 2 L3 - 1 antenna lags. Cost ~ Q G W (2 L3 - 1) independent of K,
// instead of Q G W L1 L2 L3 (K + 1) for the direct evaluation. Work is split over the range index,
// each index written by one thread: the same bits on any thread count.

#include <Eigen/Dense>

#include <complex>
#include <cstddef>
#include <vector>

#include "fmcwnet/detection/autocorrelation.hpp"
#include "fmcwnet/detection/tone_map.hpp"

namespace fmcwnet::detection {

// The signal subspace Us ((L1 L2 L3) x K, orthonormal columns): a matrix or a block of one (the
// leading columns of a kept buffer), without a copy.
using SubspaceRef = Eigen::Ref<const Eigen::MatrixXcd>;

struct Grid {
  int Q = 512;                 // fast time (range)
  int G = 128;                 // chirps (Doppler)
  int W = 64;                  // antennas (azimuth)
  bool fast_centered = false;  // fast(q) = (q - Q/2) / Q (a zoomed, mixed-down window)
  std::size_t size() const { return static_cast<std::size_t>(Q) * G * W; }
  double fast(double q) const { return (q - (fast_centered ? Q / 2 : 0)) / Q; }
  double slow(double g) const { return (g - G / 2) / G; }
  double spatial(double w) const { return (w - W / 2) / W; }
  NormalizedTone tone(double q, double g, double w) const { return {fast(q), slow(g), spatial(w)}; }
};

// Throws InvalidInput naming the field unless every size is >= 1.
void check_grid(const Grid& grid, const char* where);

struct Spectrum {
  Grid grid;
  std::vector<double> values;  // [q][g][w], C order
  double at(int q, int g, int w) const {
    return values[(static_cast<std::size_t>(q) * grid.G + g) * grid.W + w];
  }
};

// Us: (L1 L2 L3) x K orthonormal signal eigenvectors (K >= 0). threads 0 = all cores.
Spectrum music_spectrum(const SubspaceRef& Us, const Subarray& subarray, const Grid& grid,
                        int threads = 0);
// The reference: steering vector by steering vector, ||a||^2 - sum_k |u_k^H a|^2 at every point.
Spectrum music_spectrum_direct(const SubspaceRef& Us, const Subarray& subarray, const Grid& grid,
                               int threads = 0);

// sum_k |u_k^H a(nu)|^2 and its gradient / Hessian in nu = (fast, slow, spatial) (cycles).
struct SignalPower {
  double value = 0.0;
  Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
  Eigen::Matrix3d hessian = Eigen::Matrix3d::Zero();
};
SignalPower signal_power(const SubspaceRef& Us, const Subarray& subarray, const NormalizedTone& nu);

struct SpectrumPeak {
  int q = 0, g = 0, w = 0;  // grid cell of the local maximum
  NormalizedTone tone;      // refined off the grid (normalized frequency of the analysed cube)
  double value = 0.0;       // pseudo-spectrum at the refined tone
};

// The `count` strongest local maxima (26-neighbourhood; wrap-aware along Doppler and azimuth, not
// along range), strongest first, each refined off the grid by damped Newton steps on the
// continuous pseudo-spectrum (kept within one grid cell of its maximum). Only range cells
// q < q_end are searched (q_end <= 0: all; real sampling: Q / 2, the positive beat frequencies).
std::vector<SpectrumPeak> spectrum_peaks(const Spectrum& spectrum, const SubspaceRef& Us,
                                         const Subarray& subarray, int count, int q_end = 0);

// The same peaks as spectrum_peaks(music_spectrum(Us, subarray, grid), ...) without storing the
// spectrum: range slabs are evaluated chunk by chunk (3 slabs live per thread) and searched on the
// signal power sum_k |u_k^H a|^2 (same maxima, no division), deterministic on any thread count.
std::vector<SpectrumPeak> music_peaks(const SubspaceRef& Us, const Subarray& subarray,
                                      const Grid& grid, int count, int q_end = 0, int threads = 0);
// The same into `out`, reusing its storage (with the threads' scratch, kept between calls: no
// allocation once the sizes have been seen).
void music_peaks(const SubspaceRef& Us, const Subarray& subarray, const Grid& grid, int count,
                 int q_end, int threads, std::vector<SpectrumPeak>& out);

}  // namespace fmcwnet::detection
