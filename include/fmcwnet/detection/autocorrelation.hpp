#pragma once
// Smoothed (sub-array averaged) autocorrelation of a beat cube: eq. (8) (1D), eq. (12) (2D) and
// eqs. (16)-(17) (3D), Choi 2018, optionally forward-backward averaged.
//
// Axis order, fixed everywhere in fmcwnet (eq. (17)/(19) erratum: the paper swaps L2 and L3):
//   L1 = fast-time samples, L2 = chirps, L3 = antennas (2 <= L3 <= L, not < N).
// The snapshot starting at (l, p, n) is the vector y with
//   y[(i3 * L2 + i2) * L1 + i1] = cube(l + i3, p + i2, n + i1),
// i.e. eq. (17)'s stacking, and its steering vector is a = s_w (x) s_g (x) s_q (Kronecker, first
// factor slowest). A sub-array size of 1 drops that axis: (L1, 1, 1) on one chirp of one element is
// eq. (8), (L1, 1, L3) on one chirp is eq. (12); on a whole cube they sum over the other snapshots.
//
// R = (1/M) sum_s y_s y_s^H (eq. (16) normalized by the number of snapshots M), two exact ways:
//  - kHermitianProduct: the snapshots are stacked as the columns of Y in fixed blocks and
//    R = Y Y^H via Eigen's rankUpdate in the input precision, blocks added in double in a fixed
//    order (O(m^2 M / 2) multiply-adds, m = L1 L2 L3).
//  - kStructured (default): Y is block-Hankel (sliding windows), so R[a + e, b + e] - R[a, b] is a
//    sum over one face of the snapshot box: only entries with min(a1, b1) = min(a2, b2) = 0 are
//    full sums over the M snapshots; the others follow by face updates along chirps, then along
//    fast time (about 15x fewer operations at the reference size, docs/detection.md); products and
//    the fast-time sums in the input precision, the rest in double.
// Both give the same R on any thread count.

#include <Eigen/Dense>

#include <complex>
#include <cstdint>

#include "fmcwnet/core/error.hpp"
#include "fmcwnet/detection/cube.hpp"

namespace fmcwnet::detection {

struct Subarray {
  int L1 = 8;  // fast-time samples
  int L2 = 8;  // chirps
  int L3 = 2;  // antennas
  int size() const { return L1 * L2 * L3; }
};

enum class AutocorrelationMethod { kStructured, kHermitianProduct };

struct AutocorrelationOptions {
  Subarray subarray;
  AutocorrelationMethod method = AutocorrelationMethod::kStructured;
  bool forward_backward = false;  // R <- (R + J conj(R) J) / 2 (persymmetric, decorrelates pairs)
  int threads = 0;                // 0 = all cores; the result is the same on any count
};

struct AutocorrelationResult {
  Eigen::MatrixXcd R;                // (L1 L2 L3)^2, Hermitian
  std::int64_t snapshots = 0;        // M = (N - L1 + 1)(P - L2 + 1)(L - L3 + 1)
  double effective_snapshots = 0.0;  // for MDL/AIC: M, or 2M with forward-backward averaging
};

// Throws InvalidInput (naming the field) unless 1 <= L_i <= the cube's extent on that axis.
void check_subarray(const Subarray& s, int L, int P, int N, const char* where);

// Explicitly instantiated for float (complex64 cubes) and double (complex128).
template <typename T>
AutocorrelationResult smoothed_autocorrelation(CubeView<T> cube, const AutocorrelationOptions& o);
extern template AutocorrelationResult smoothed_autocorrelation(CubeView<float>,
                                                               const AutocorrelationOptions&);
extern template AutocorrelationResult smoothed_autocorrelation(CubeView<double>,
                                                               const AutocorrelationOptions&);
// The same into `out`, reusing its storage: no allocation once `out` (and the calling thread's
// scratch) has seen the sizes, for a host that calls it frame after frame.
template <typename T>
void smoothed_autocorrelation(CubeView<T> cube, const AutocorrelationOptions& o,
                              AutocorrelationResult& out);
extern template void smoothed_autocorrelation(CubeView<float>, const AutocorrelationOptions&,
                                              AutocorrelationResult&);
extern template void smoothed_autocorrelation(CubeView<double>, const AutocorrelationOptions&,
                                              AutocorrelationResult&);

}  // namespace fmcwnet::detection
