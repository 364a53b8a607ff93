#include "fmcwnet/detection/autocorrelation.hpp"

#include <algorithm>
#include <vector>

#include "core/parallel.hpp"

namespace fmcwnet::detection {

void check_subarray(const Subarray& s, int L, int P, int N, const char* where) {
  FMCWNET_REQUIRE(s.L1 >= 1 && s.L1 <= N, where << ": subarray.L1 (fast time) must be in [1, N = "
                                                << N << "], got " << s.L1);
  FMCWNET_REQUIRE(s.L2 >= 1 && s.L2 <= P,
                  where << ": subarray.L2 (chirps) must be in [1, P = " << P << "], got " << s.L2);
  FMCWNET_REQUIRE(s.L3 >= 1 && s.L3 <= L, where << ": subarray.L3 (antennas) must be in [1, L = "
                                                << L << "], got " << s.L3);
}

namespace detail {
// The kStructured evaluation: the sums sum_s y[s + a] conj(y[s + b]) (not / M), lower triangle
// filled; products and fast-time sums in T, everything else accumulated in double.
template <typename T>
void structured_autocorrelation_sums(CubeView<T> cube, const Subarray& s, int threads,
                                     Eigen::MatrixXcd& R);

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

namespace detail {
namespace {

using cd = std::complex<double>;

struct Index3 {
  int a3, a2, a1;
};

}  // namespace

// Entry (i, j), i >= j, of sum_s y[s + a] conj(y[s + b]) with a = index i, b = index j
// (autocorrelation.hpp): box S = [0, S3) x [0, S2) x [0, S1), S_k = extent - L_k + 1.
// Into R (resized; its storage reused). The split samples and the entry lists are the calling
// thread's scratch, kept between calls (no allocation once sized).
template <typename T>
void structured_autocorrelation_sums(CubeView<T> cube, const Subarray& s, int threads,
                                     Eigen::MatrixXcd& R) {
  const int m = s.size();
  const int S3 = cube.L - s.L3 + 1, S2 = cube.P - s.L2 + 1, S1 = cube.N - s.L1 + 1;
  auto split = [&](int i) { return Index3{i / (s.L1 * s.L2), (i / s.L1) % s.L2, i % s.L1}; };
  auto index = [&](int a3, int a2, int a1) { return (a3 * s.L2 + a2) * s.L1 + a1; };
  // Real and imaginary parts apart, so the fast-time sums vectorize as plain real dot products.
  // (thread_local storage is named through references: the loop bodies below run on the pool's
  // threads and must see the caller's.)
  thread_local std::vector<T> re_store, im_store;
  std::vector<T>&re = re_store, &im = im_store;
  re.resize(cube.size());
  im.resize(cube.size());
  for (std::size_t i = 0; i < cube.size(); ++i) {
    re[i] = cube.data[i].real();
    im[i] = cube.data[i].imag();
  }
  auto at = [&](int l, int p, int n) {
    return (static_cast<std::size_t>(l) * cube.P + p) * cube.N + n;
  };
  // sum_{t < n} u[t] conj(v[t]) for the rows starting at flat offsets iu, iv.
  // One pass over the four rows, kLanes independent partial sums (vectorised without reassociation,
  // added in lane order: the same sum on every thread count).
  auto row_dot = [&](std::size_t iu, std::size_t iv, int n) {
    constexpr int kLanes = 16;
    const T *ur = &re[iu], *ui = &im[iu], *vr = &re[iv], *vi = &im[iv];
    T sr[kLanes] = {}, si[kLanes] = {};
    int t = 0;
    for (; t + kLanes <= n; t += kLanes)
      for (int j = 0; j < kLanes; ++j) {
        sr[j] += ur[t + j] * vr[t + j] + ui[t + j] * vi[t + j];
        si[j] += ui[t + j] * vr[t + j] - ur[t + j] * vi[t + j];
      }
    for (int j = 0; t < n; ++t, ++j) {
      sr[j] += ur[t] * vr[t] + ui[t] * vi[t];
      si[j] += ui[t] * vr[t] - ur[t] * vi[t];
    }
    double r = 0.0, i = 0.0;
    for (int j = 0; j < kLanes; ++j) {
      r += sr[j];
      i += si[j];
    }
    return cd(r, i);
  };
  R.setZero(m, m);
  thread_local std::vector<std::pair<int, int>> base_store, chirp_store, fast_store;
  std::vector<std::pair<int, int>>&base = base_store, &chirp_chains = chirp_store,
                             &fast_chains = fast_store;

  // 1. Full sums for min(a1, b1) = 0 and min(a2, b2) = 0.
  base.clear();
  for (int i = 0; i < m; ++i)
    for (int j = 0; j <= i; ++j) {
      const Index3 a = split(i), b = split(j);
      if (std::min(a.a1, b.a1) == 0 && std::min(a.a2, b.a2) == 0) base.emplace_back(i, j);
    }
  parallel_for(base.size(), threads, [&](std::size_t e) {
    const Index3 a = split(base[e].first), b = split(base[e].second);
    cd acc = 0.0;
    for (int s3 = 0; s3 < S3; ++s3)
      for (int s2 = 0; s2 < S2; ++s2)
        acc += row_dot(at(s3 + a.a3, s2 + a.a2, a.a1), at(s3 + b.a3, s2 + b.a2, b.a1), S1);
    R(base[e].first, base[e].second) = acc;
  });

  // 2. Along chirps: R[a + e2, b + e2] = R[a, b] + (rows a2 + S2, b2 + S2) - (rows a2, b2) (0-based
  //    from the new entry: last rows minus the rows that left), for min(a1, b1) = 0.
  chirp_chains.clear();
  for (const auto& ij : base) {
    const Index3 a = split(ij.first), b = split(ij.second);
    if (std::min(a.a1, b.a1) == 0 && a.a2 + 1 < s.L2 && b.a2 + 1 < s.L2) chirp_chains.push_back(ij);
  }
  parallel_for(chirp_chains.size(), threads, [&](std::size_t e) {
    Index3 a = split(chirp_chains[e].first), b = split(chirp_chains[e].second);
    cd value = R(chirp_chains[e].first, chirp_chains[e].second);
    while (a.a2 + 1 < s.L2 && b.a2 + 1 < s.L2) {
      cd face = 0.0;
      for (int s3 = 0; s3 < S3; ++s3)
        face += row_dot(at(s3 + a.a3, a.a2 + S2, a.a1), at(s3 + b.a3, b.a2 + S2, b.a1), S1) -
                row_dot(at(s3 + a.a3, a.a2, a.a1), at(s3 + b.a3, b.a2, b.a1), S1);
      ++a.a2;
      ++b.a2;
      value += face;
      R(index(a.a3, a.a2, a.a1), index(b.a3, b.a2, b.a1)) = value;
    }
  });

  // 3. Along fast time: R[a + e1, b + e1] = R[a, b] + samples (a1 + S1, b1 + S1) - samples (a1,
  // b1),
  //    summed over the (s3, s2) positions, from every entry with min(a1, b1) = 0.
  fast_chains.clear();
  for (int i = 0; i < m; ++i)
    for (int j = 0; j <= i; ++j) {
      const Index3 a = split(i), b = split(j);
      if (std::min(a.a1, b.a1) == 0 && a.a1 + 1 < s.L1 && b.a1 + 1 < s.L1)
        fast_chains.emplace_back(i, j);
    }
  parallel_for(fast_chains.size(), threads, [&](std::size_t e) {
    Index3 a = split(fast_chains[e].first), b = split(fast_chains[e].second);
    cd value = R(fast_chains[e].first, fast_chains[e].second);
    while (a.a1 + 1 < s.L1 && b.a1 + 1 < s.L1) {
      T fr = 0, fi = 0;  // one face: S3 x S2 samples, stride N apart
      for (int s3 = 0; s3 < S3; ++s3) {
        std::size_t u0 = at(s3 + a.a3, a.a2, a.a1), v0 = at(s3 + b.a3, b.a2, b.a1);
        for (int s2 = 0; s2 < S2; ++s2, u0 += cube.N, v0 += cube.N) {
          const std::size_t u1 = u0 + S1, v1 = v0 + S1;
          fr += re[u1] * re[v1] + im[u1] * im[v1] - re[u0] * re[v0] - im[u0] * im[v0];
          fi += im[u1] * re[v1] - re[u1] * im[v1] - im[u0] * re[v0] + re[u0] * im[v0];
        }
      }
      ++a.a1;
      ++b.a1;
      value += cd(static_cast<double>(fr), static_cast<double>(fi));
      R(index(a.a3, a.a2, a.a1), index(b.a3, b.a2, b.a1)) = value;
    }
  });
}

template void structured_autocorrelation_sums(CubeView<float>, const Subarray&, int,
                                              Eigen::MatrixXcd&);
template void structured_autocorrelation_sums(CubeView<double>, const Subarray&, int,
                                              Eigen::MatrixXcd&);

}  // namespace detail

template <typename T>
AutocorrelationResult smoothed_autocorrelation(CubeView<T> cube, const AutocorrelationOptions& o) {
  AutocorrelationResult r;
  smoothed_autocorrelation(cube, o, r);
  return r;
}

template <typename T>
void smoothed_autocorrelation(CubeView<T> cube, const AutocorrelationOptions& o,
                              AutocorrelationResult& r) {
  using MatT = Eigen::Matrix<std::complex<T>, Eigen::Dynamic, Eigen::Dynamic>;
  const Subarray& s = o.subarray;
  check_subarray(s, cube.L, cube.P, cube.N, "autocorrelation");
  FMCWNET_REQUIRE(cube.data != nullptr, "autocorrelation: empty cube");
  const int m = s.size();
  r.snapshots =
      static_cast<std::int64_t>(cube.N - s.L1 + 1) * (cube.P - s.L2 + 1) * (cube.L - s.L3 + 1);

  if (o.method == AutocorrelationMethod::kStructured) {
    detail::structured_autocorrelation_sums(cube, s, o.threads, r.R);
  } else {
    constexpr int kBlock = 2048;  // snapshot columns per Hermitian product (fixed: deterministic)
    constexpr int kWave = 16;     // blocks computed concurrently, then added in block order
    const std::int64_t blocks = (r.snapshots + kBlock - 1) / kBlock;
    r.R.setZero(m, m);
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
  if (o.forward_backward) {  // (R + J conj(R) J) / 2: J reverses both indices (all axes at once)
    // in place, entry (i, j) with its mirror (m-1-i, m-1-j), each pair once
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < m; ++i) {
        const int mi = m - 1 - i, mj = m - 1 - j;
        if (j * m + i > mj * m + mi) continue;  // the pair was done from its mirror
        const std::complex<double> a = r.R(i, j), b = r.R(mi, mj);
        r.R(i, j) = 0.5 * (a + std::conj(b));
        r.R(mi, mj) = 0.5 * (b + std::conj(a));
      }
    r.effective_snapshots *= 2.0;
  }
}

template AutocorrelationResult smoothed_autocorrelation(CubeView<float>,
                                                        const AutocorrelationOptions&);
template AutocorrelationResult smoothed_autocorrelation(CubeView<double>,
                                                        const AutocorrelationOptions&);
template void smoothed_autocorrelation(CubeView<float>, const AutocorrelationOptions&,
                                       AutocorrelationResult&);
template void smoothed_autocorrelation(CubeView<double>, const AutocorrelationOptions&,
                                       AutocorrelationResult&);

}  // namespace fmcwnet::detection
