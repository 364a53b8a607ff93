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

// Fraction of the energy of v (slow time, length P) within |nu| <= band (cycles per chirp), on a
// 16x zero-padded DFT: the bins within the band summed directly, the total by Parseval's theorem
// (n sum_p |v_p|^2 for the n-point DFT), not by evaluating the other bins.
double low_frequency_fraction(const Eigen::Ref<const Eigen::VectorXcd>& v, double band) {
  const int P = static_cast<int>(v.size()), n = 16 * P;
  double inside = 0.0;
  for (int k = 0; k < n; ++k) {
    const double nu = static_cast<double>(k) / n - (k >= n / 2 ? 1.0 : 0.0);
    if (std::abs(nu) > band) continue;
    cd s = 0.0;
    for (int p = 0; p < P; ++p) s += v(p) * std::polar(1.0, -2.0 * kPi * nu * p);
    inside += std::norm(s);
  }
  const double total = static_cast<double>(n) * v.squaredNorm();
  return total > 0.0 ? inside / total : 0.0;
}

}  // namespace

template <typename S, typename T>
void remove_chirp_mean(const std::complex<S>* in, std::complex<T>* out, int L, int P, int N,
                       int threads) {
  // Tiles of kTile samples of an element on the pool, each with its means on the stack (no
  // scratch to size per thread); every mean summed over the chirps in order: the same bits on any
  // thread count.
  constexpr int kTile = 256;
  const int tiles = (N + kTile - 1) / kTile;
  parallel_for(static_cast<std::size_t>(L) * tiles, threads, [&](std::size_t job) {
    const int l = static_cast<int>(job / tiles), n0 = static_cast<int>(job % tiles) * kTile;
    const int width = 2 * std::min(kTile, N - n0);  // re, im per sample
    const std::size_t first = static_cast<std::size_t>(l) * P * N + n0;
    const S* x = reinterpret_cast<const S*>(in + first);
    T* y = reinterpret_cast<T*>(out + first);
    double mean[2 * kTile] = {};
    for (int p = 0; p < P; ++p)
      for (int i = 0; i < width; ++i) mean[i] += x[static_cast<std::size_t>(p) * 2 * N + i];
    for (int i = 0; i < width; ++i) mean[i] /= P;
    for (int p = 0; p < P; ++p)  // each sample read before it is written: out may be in (S = T)
      for (int i = 0; i < width; ++i) {
        const std::size_t j = static_cast<std::size_t>(p) * 2 * N + i;
        y[j] = static_cast<T>(static_cast<double>(x[j]) - mean[i]);
      }
  });
}
template void remove_chirp_mean(const std::complex<float>*, std::complex<float>*, int, int, int,
                                int);
template void remove_chirp_mean(const std::complex<float>*, std::complex<double>*, int, int, int,
                                int);
template void remove_chirp_mean(const std::complex<double>*, std::complex<double>*, int, int, int,
                                int);

template <typename T>
ClutterResult<T> mitigate_clutter(CubeView<T> cube, const ClutterOptions& o) {
  ClutterResult<T> r;
  mitigate_clutter(cube, o, r);
  return r;
}

template <typename T>
void mitigate_clutter(CubeView<T> cube, const ClutterOptions& o, ClutterResult<T>& r) {
  FMCWNET_REQUIRE(cube.data != nullptr && cube.L >= 1 && cube.P >= 1 && cube.N >= 1,
                  "clutter: empty cube");
  FMCWNET_REQUIRE(
      std::isfinite(o.band_cycles) && o.band_cycles >= 0.0 && o.band_cycles < 0.5,
      "clutter.band_cycles must be in [0, 0.5) cycles per chirp, got " << o.band_cycles);
  FMCWNET_REQUIRE(o.threads >= 0,
                  "clutter.threads must be >= 0 (0 = all cores), got " << o.threads);
  FMCWNET_REQUIRE(o.method == ClutterMitigation::kNone || cube.P >= 2,
                  "clutter mitigation needs at least 2 chirps, got P = " << cube.P);
  const int L = cube.L, P = cube.P, N = cube.N, threads = o.threads;
  // In the frame's precision (a float frame: float Gram and projection; docs/detection.md, "Where
  // the time goes"): the eigen-decomposition and the subspace choice in double.
  using ct = std::complex<T>;
  using RowMatT = Eigen::Matrix<ct, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  using MatT = Eigen::Matrix<ct, Eigen::Dynamic, Eigen::Dynamic>;
  r.cube.L = L;
  r.cube.P = P;
  r.cube.N = N;
  r.subspace_rank = 0;
  auto block = [&](int l) {
    return Eigen::Map<RowMatT>(&r.cube.data[static_cast<std::size_t>(l) * P * N], P, N);
  };

  // The frame copied, its chirp mean removed on the way (section 6.1).
  r.cube.data.resize(cube.size());
  if (o.method != ClutterMitigation::kNone)
    remove_chirp_mean(cube.data, r.cube.data.data(), L, P, N, threads);
  else
    r.cube.data.assign(cube.data, cube.data + cube.size());
  if (o.method == ClutterMitigation::kSubspace) {  // eqs. (23)-(24) after Tivive et al. [30]
    // C = sum over (l, n) of x_{l,n} x_{l,n}^H: the lower triangle of fixed column chunks in
    // parallel (a chunk count independent of the threads: the same sum on any thread count).
    constexpr int kChunks = 8;
    // The Gram sums, the EVD and the subspace: the calling thread's scratch, kept between calls
    // (thread_local storage named through references: the loop bodies run on the pool's threads).
    thread_local std::vector<MatT> partial_store(kChunks);
    thread_local Eigen::MatrixXcd C_store;
    thread_local HermitianEigensystem eig;
    thread_local Eigen::MatrixXcd vectors;  // P x P: the leading ones in its first columns
    thread_local std::vector<double> sorted;
    thread_local std::vector<int> chosen;
    thread_local MatT Vc_store;
    std::vector<MatT>& partial = partial_store;
    Eigen::MatrixXcd& C = C_store;
    MatT& Vc = Vc_store;
    // Products in column blocks of at most 4096 / P: Eigen packs its operands (P rows by the
    // block) on the stack below 128 KiB and allocates above.
    const int step = std::max(1, 4096 / P);
    for (MatT& part : partial) part.setZero(P, P);
    parallel_for(kChunks, threads, [&](std::size_t c) {
      const int begin = static_cast<int>(c) * N / kChunks;
      const int end = static_cast<int>(c + 1) * N / kChunks;
      for (int l = 0; l < L; ++l)
        for (int c0 = begin; c0 < end; c0 += step)
          partial[c].template selfadjointView<Eigen::Lower>().rankUpdate(
              block(l).middleCols(c0, std::min(step, end - c0)));
    });
    C.setZero(P, P);
    for (const MatT& part : partial) C += part.template cast<cd>();
    C.template triangularView<Eigen::StrictlyUpper>() = C.adjoint();  // the full Hermitian C
    C /= static_cast<double>(L) * N;
    // The eigenvalues (descending), and eigenvectors only for those above the noise (a): the
    // subspace's candidates (HermitianEigensystem: its checks; storage reused frame to frame).
    eig.compute(C);
    auto value = [&](int i) { return eig.values()(i); };
    sorted.resize(P);
    for (int i = 0; i < P; ++i) sorted[i] = value(i);
    std::nth_element(sorted.begin(), sorted.begin() + P / 2, sorted.end());
    const double median = sorted[P / 2];
    const double edge =
        std::pow(1.0 + std::sqrt(static_cast<double>(P) / (static_cast<double>(L) * N)), 2);
    const double band = o.band_cycles > 0.0 ? o.band_cycles : 1.0 / P;
    int above = 0;
    while (above < P && value(above) > 2.0 * edge * median) ++above;
    if (vectors.rows() != P) vectors.resize(P, P);
    eig.leading_vectors(above, Eigen::Ref<Eigen::MatrixXcd>(vectors.leftCols(above)));
    auto vector = [&](int i) { return vectors.col(i); };
    chosen.clear();
    for (int i = 0; i < above; ++i)
      if (low_frequency_fraction(vector(i), band) >= 0.5) chosen.push_back(i);
    r.subspace_rank = static_cast<int>(chosen.size());
    if (!chosen.empty()) {
      // P columns once, the first `rank` used: a rank that changes from frame to frame reallocates
      // nothing (here or in the coefficients below).
      if (Vc.rows() != P || Vc.cols() != P) Vc.resize(P, P);
      const int rank = r.subspace_rank;
      for (int i = 0; i < rank; ++i) Vc.col(i) = vector(chosen[i]).template cast<ct>();
      const auto V = Vc.leftCols(rank);
      parallel_for_static(static_cast<std::size_t>(L) * kChunks, threads, [&](std::size_t i) {
        const int l = static_cast<int>(i / kChunks), c = static_cast<int>(i % kChunks);
        const int begin = c * N / kChunks, end = (c + 1) * N / kChunks;
        thread_local MatT coeff;  // the running thread's; column blocks as above
        for (int c0 = begin; c0 < end; c0 += step) {
          const int cols = std::min(step, end - c0);
          auto Y = block(l).middleCols(c0, cols);
          if (coeff.rows() != P || coeff.cols() != step) coeff.resize(P, step);
          auto co = coeff.topLeftCorner(rank, cols);
          co.noalias() = V.adjoint() * Y;
          Y.noalias() -= V * co;  // P_c = I - Vc Vc^H
        }
      });
    }
  }
}

template ClutterResult<float> mitigate_clutter(CubeView<float>, const ClutterOptions&);
template ClutterResult<double> mitigate_clutter(CubeView<double>, const ClutterOptions&);
template void mitigate_clutter(CubeView<float>, const ClutterOptions&, ClutterResult<float>&);
template void mitigate_clutter(CubeView<double>, const ClutterOptions&, ClutterResult<double>&);

}  // namespace fmcwnet::detection
