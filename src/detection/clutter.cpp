#include "fmcwnet/detection/clutter.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/parallel.hpp"
#include "detection/chirp_mean.hpp"
#include "fmcwnet/core/angles.hpp"
#include "fmcwnet/core/error.hpp"
#include "fmcwnet/detection/subspace.hpp"

namespace fmcwnet::detection {
namespace {

using cd = std::complex<double>;

// Fraction of the energy of v (slow time, length P) within |nu| <= band (cycles per chirp), from a
// 16x zero-padded DFT.
double low_frequency_fraction(const Eigen::VectorXcd& v, double band) {
  const int P = static_cast<int>(v.size()), n = 16 * P;
  double inside = 0.0, total = 0.0;
  for (int k = 0; k < n; ++k) {
    const double nu = static_cast<double>(k) / n - (k >= n / 2 ? 1.0 : 0.0);
    cd s = 0.0;
    for (int p = 0; p < P; ++p) s += v(p) * std::polar(1.0, -2.0 * kPi * nu * p);
    const double e = std::norm(s);
    total += e;
    if (std::abs(nu) <= band) inside += e;
  }
  return total > 0.0 ? inside / total : 0.0;
}

}  // namespace

template <typename T>
void remove_chirp_mean(std::complex<T>* data, int L, int P, int N) {
  std::vector<double> mean(2 * static_cast<std::size_t>(N));  // re, im per sample: row by row
  for (int l = 0; l < L; ++l) {
    T* plane = reinterpret_cast<T*>(data + static_cast<std::size_t>(l) * P * N);
    std::fill(mean.begin(), mean.end(), 0.0);
    for (int p = 0; p < P; ++p)
      for (int i = 0; i < 2 * N; ++i) mean[i] += plane[static_cast<std::size_t>(p) * 2 * N + i];
    for (double& m : mean) m /= P;
    for (int p = 0; p < P; ++p)
      for (int i = 0; i < 2 * N; ++i)
        plane[static_cast<std::size_t>(p) * 2 * N + i] =
            static_cast<T>(plane[static_cast<std::size_t>(p) * 2 * N + i] - mean[i]);
  }
}
template void remove_chirp_mean(std::complex<float>*, int, int, int);
template void remove_chirp_mean(std::complex<double>*, int, int, int);

template <typename T>
ClutterResult<T> mitigate_clutter(CubeView<T> cube, const ClutterOptions& o) {
  FMCWNET_REQUIRE(cube.data != nullptr && cube.L >= 1 && cube.P >= 1 && cube.N >= 1,
                  "clutter: empty cube");
  FMCWNET_REQUIRE(
      std::isfinite(o.band_cycles) && o.band_cycles >= 0.0 && o.band_cycles < 0.5,
      "clutter.band_cycles must be in [0, 0.5) cycles per chirp, got " << o.band_cycles);
  FMCWNET_REQUIRE(o.threads >= 0,
                  "clutter.threads must be >= 0 (0 = all cores), got " << o.threads);
  const int L = cube.L, P = cube.P, N = cube.N, threads = o.threads;
  // In the frame's precision (a float frame: float Gram and projection; docs/detection.md, "Where
  // the time goes"): the eigen-decomposition and the subspace choice in double.
  using ct = std::complex<T>;
  using RowMatT = Eigen::Matrix<ct, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  using MatT = Eigen::Matrix<ct, Eigen::Dynamic, Eigen::Dynamic>;
  ClutterResult<T> r;
  r.cube = Cube<T>(L, P, N);
  std::copy(cube.data, cube.data + cube.size(), r.cube.data.begin());
  auto block = [&](int l) {
    return Eigen::Map<RowMatT>(&r.cube.data[static_cast<std::size_t>(l) * P * N], P, N);
  };

  if (o.method != ClutterMitigation::kNone) {
    FMCWNET_REQUIRE(P >= 2, "clutter mitigation needs at least 2 chirps, got P = " << P);
    remove_chirp_mean(r.cube.data.data(), L, P, N);
  }
  if (o.method == ClutterMitigation::kSubspace) {  // eqs. (23)-(24) after Tivive et al. [30]
    // C = sum over (l, n) of x_{l,n} x_{l,n}^H: the lower triangle of fixed column chunks in
    // parallel (a chunk count independent of the threads: the same sum on any thread count).
    constexpr int kChunks = 8;
    std::vector<MatT> partial(kChunks, MatT::Zero(P, P));
    parallel_for(kChunks, threads, [&](std::size_t c) {
      const int begin = static_cast<int>(c) * N / kChunks;
      const int end = static_cast<int>(c + 1) * N / kChunks;
      for (int l = 0; l < L; ++l)
        partial[c].template selfadjointView<Eigen::Lower>().rankUpdate(
            block(l).middleCols(begin, end - begin));
    });
    Eigen::MatrixXcd C = Eigen::MatrixXcd::Zero(P, P);
    for (const MatT& part : partial) C += part.template cast<cd>();
    C = C.selfadjointView<Eigen::Lower>();
    C /= static_cast<double>(L) * N;
    const EigenDecomposition e = hermitian_eig(C);
    std::vector<double> sorted(e.values.data(), e.values.data() + P);
    std::nth_element(sorted.begin(), sorted.begin() + P / 2, sorted.end());
    const double median = sorted[P / 2];
    const double edge =
        std::pow(1.0 + std::sqrt(static_cast<double>(P) / (static_cast<double>(L) * N)), 2);
    const double band = o.band_cycles > 0.0 ? o.band_cycles : 1.0 / P;
    std::vector<int> chosen;
    for (int i = 0; i < P; ++i)
      if (e.values(i) > 2.0 * edge * median &&
          low_frequency_fraction(e.vectors.col(i), band) >= 0.5)
        chosen.push_back(i);
    r.subspace_rank = static_cast<int>(chosen.size());
    if (!chosen.empty()) {
      MatT Vc(P, r.subspace_rank);
      for (int i = 0; i < r.subspace_rank; ++i) Vc.col(i) = e.vectors.col(chosen[i]).cast<ct>();
      parallel_for(static_cast<std::size_t>(L) * kChunks, threads, [&](std::size_t i) {
        const int l = static_cast<int>(i / kChunks), c = static_cast<int>(i % kChunks);
        const int begin = c * N / kChunks, end = (c + 1) * N / kChunks;
        auto Y = block(l).middleCols(begin, end - begin);
        const MatT coeff = Vc.adjoint() * Y;
        Y -= Vc * coeff;  // P_c = I - Vc Vc^H
      });
    }
  }
  return r;
}

template ClutterResult<float> mitigate_clutter(CubeView<float>, const ClutterOptions&);
template ClutterResult<double> mitigate_clutter(CubeView<double>, const ClutterOptions&);

}  // namespace fmcwnet::detection
