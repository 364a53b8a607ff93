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

#include <algorithm>
#include <complex>
#include <cstdint>
#include <vector>

#include "fmcwnet/core/error.hpp"
#include "fmcwnet/core/parallel.hpp"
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

namespace detail {
// The kStructured evaluation: the sums sum_s y[s + a] conj(y[s + b]) (not / M), lower triangle
// filled; products and fast-time sums in T, everything else accumulated in double.
template <typename T>
Eigen::MatrixXcd structured_autocorrelation_sums(CubeView<T> cube, const Subarray& s, int threads);

// Columns [first, first + count) of the snapshot matrix Y (column index runs n fastest, then p, l).
template <typename T>
void gather_snapshots(CubeView<T> cube, const Subarray& s, std::int64_t first, int count,
                      Eigen::Matrix<std::complex<T>, Eigen::Dynamic, Eigen::Dynamic>& Y) {
  const std::int64_t nn = cube.N - s.L1 + 1, np = cube.P - s.L2 + 1;
  for (int c = 0; c < count; ++c) {
    const std::int64_t idx = first + c;
    const int n = static_cast<int>(idx % nn), p = static_cast<int>((idx / nn) % np),
              l = static_cast<int>(idx / (nn * np));
    std::complex<T>* col = Y.col(c).data();
    for (int i3 = 0; i3 < s.L3; ++i3)
      for (int i2 = 0; i2 < s.L2; ++i2) {
        const std::complex<T>* src = &cube(l + i3, p + i2, n);
        std::copy(src, src + s.L1, col + (i3 * s.L2 + i2) * s.L1);
      }
  }
}
}  // namespace detail

template <typename T>
AutocorrelationResult smoothed_autocorrelation(CubeView<T> cube, const AutocorrelationOptions& o) {
  using MatT = Eigen::Matrix<std::complex<T>, Eigen::Dynamic, Eigen::Dynamic>;
  const Subarray& s = o.subarray;
  check_subarray(s, cube.L, cube.P, cube.N, "autocorrelation");
  FMCWNET_REQUIRE(cube.data != nullptr, "autocorrelation: empty cube");
  const int m = s.size();
  AutocorrelationResult r;
  r.snapshots =
      static_cast<std::int64_t>(cube.N - s.L1 + 1) * (cube.P - s.L2 + 1) * (cube.L - s.L3 + 1);

  if (o.method == AutocorrelationMethod::kStructured) {
    r.R = detail::structured_autocorrelation_sums(cube, s, o.threads);
  } else {
    constexpr int kBlock = 2048;  // snapshot columns per Hermitian product (fixed: deterministic)
    constexpr int kWave = 16;     // blocks computed concurrently, then added in block order
    const std::int64_t blocks = (r.snapshots + kBlock - 1) / kBlock;
    r.R = Eigen::MatrixXcd::Zero(m, m);
    std::vector<Eigen::MatrixXcd> partial(kWave);
    for (std::int64_t wave = 0; wave < blocks; wave += kWave) {
      const std::size_t n_wave =
          static_cast<std::size_t>(std::min<std::int64_t>(kWave, blocks - wave));
      parallel_for(n_wave, o.threads, [&](std::size_t i) {
        const std::int64_t first = (wave + static_cast<std::int64_t>(i)) * kBlock;
        const int count = static_cast<int>(std::min<std::int64_t>(kBlock, r.snapshots - first));
        MatT Y(m, count);
        detail::gather_snapshots(cube, s, first, count, Y);
        MatT Rb = MatT::Zero(m, m);
        Rb.template selfadjointView<Eigen::Lower>().rankUpdate(Y);  // lower triangle of Y Y^H
        partial[i] = Rb.template cast<std::complex<double>>();
      });
      for (std::size_t i = 0; i < n_wave; ++i) r.R += partial[i];  // fixed order
    }
  }
  for (int j = 1; j < m; ++j)  // fill the upper triangle
    for (int i = 0; i < j; ++i) r.R(i, j) = std::conj(r.R(j, i));
  r.R.diagonal() = r.R.diagonal().real().cast<std::complex<double>>();
  r.R /= static_cast<double>(r.snapshots);
  r.effective_snapshots = static_cast<double>(r.snapshots);
  if (o.forward_backward) {  // J conj(R) J: reverse both indices (all three axes at once)
    const Eigen::MatrixXcd back = r.R.conjugate().reverse();
    r.R = 0.5 * (r.R + back);
    r.effective_snapshots *= 2.0;
  }
  return r;
}

}  // namespace fmcwnet::detection
