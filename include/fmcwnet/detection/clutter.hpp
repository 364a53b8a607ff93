#pragma once
// Stationary clutter mitigation before the autocorrelation (section 6.1, Choi 2018, with the
// docs/conventions.md erratum: the mean over chirps is removed before the subspace projection).
//
// kMean: y[l,p,n] -= (1/P) sum_p y[l,p,n] (removes every zero-Doppler return exactly).
// kSubspace: kMean, then the subspace projection of eqs. (23)-(24) after Tivive et al. [30] (wall
// clutter), done on the data's slow-time axis: the slow-time vectors x_{l,n} = y[l, :, n] of the
// mean-removed cube give the P x P Gram matrix C = (1/(L N)) sum x x^H; its eigenvectors v_i that
//   (a) stand above the noise: mu_i > 2 (1 + sqrt(P / (L N)))^2 median(mu) (twice the
//       Marchenko-Pastur edge of white noise), and
//   (b) are low-frequency: at least half of their energy within |nu| <= band_cycles (cycles/chirp)
// span the residual clutter subspace V_c (drifting leakage, slowly fluctuating returns); every
// x_{l,n} is replaced by (I - V_c V_c^H) x_{l,n} (P_c of eq. (23)). The paper writes P_c R~ with
// R~ = R - m e^T on the correlation matrix; projecting the data instead keeps R Hermitian.

#include <complex>

#include "fmcwnet/detection/cube.hpp"

namespace fmcwnet::detection {

enum class ClutterMitigation { kNone, kMean, kSubspace };

struct ClutterOptions {
  ClutterMitigation method = ClutterMitigation::kMean;
  double band_cycles =
      0.0;          // clutter band half-width in cycles per chirp; 0 = 1/P (one Doppler cell)
  int threads = 1;  // for the subspace's Gram matrix and projection (0 = all cores)
};

template <typename T>
struct ClutterResult {
  Cube<T> cube;           // the mitigated frame
  int subspace_rank = 0;  // dim V_c (kSubspace)
};

template <typename T>
ClutterResult<T> mitigate_clutter(CubeView<T> cube, const ClutterOptions& options);
// The same into `out`, reusing its storage (with the calling thread's scratch, kept between calls:
// no allocation once the sizes have been seen).
template <typename T>
void mitigate_clutter(CubeView<T> cube, const ClutterOptions& options, ClutterResult<T>& out);

}  // namespace fmcwnet::detection
