#include "fmcwnet/detection/music_spectrum.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

#include "core/parallel.hpp"
#include "core/stable_sort.hpp"
#include "detection/dft.hpp"
#include "fmcwnet/core/angles.hpp"
#include "fmcwnet/core/error.hpp"
#include "fmcwnet/core/limits.hpp"

namespace fmcwnet::detection {
namespace {

using cd = std::complex<double>;

int wrap_index(int i, int n) {
  return ((i % n) + n) % n;
}

// 1 / (||a||^2 - signal power), the noise-subspace projection floored at a relative 1e-15 (a
// steering vector inside the signal subspace) so the spectrum stays finite.
double pseudo_spectrum(double norm2, double signal) {
  return 1.0 / std::max(norm2 - signal, 1e-15 * norm2);
}

void check_inputs(const SubspaceRef& Us, const Subarray& s, const Grid& grid, const char* where) {
  FMCWNET_REQUIRE(s.L1 >= 1 && s.L2 >= 1 && s.L3 >= 1, where << ": sub-array sizes must be >= 1");
  check_grid(grid, where);
  FMCWNET_REQUIRE(Us.rows() == s.size(), where << ": Us has " << Us.rows()
                                               << " rows, the sub-array L1*L2*L3 = " << s.size());
  FMCWNET_REQUIRE(Us.cols() < s.size(),
                  where << ": K = " << Us.cols()
                        << " leaves no noise subspace (L1*L2*L3 = " << s.size() << ")");
  FMCWNET_REQUIRE(Us.allFinite(), where << ": Us has non-finite entries");
}

}  // namespace

void check_grid(const Grid& grid, const char* where) {
  FMCWNET_REQUIRE(grid.Q >= 1, where << ": grid.Q (range) must be >= 1, got " << grid.Q);
  FMCWNET_REQUIRE(grid.G >= 1, where << ": grid.G (Doppler) must be >= 1, got " << grid.G);
  FMCWNET_REQUIRE(grid.W >= 1, where << ": grid.W (azimuth) must be >= 1, got " << grid.W);
  const double points = double(grid.Q) * double(grid.G) * double(grid.W);
  FMCWNET_REQUIRE_AT(points <= kMaxGridPoints, where, InvalidInput::kNoIndex, "grid",
                     points << " grid points (Q * G * W) exceed the limit of " << kMaxGridPoints);
}

namespace {

// The fast evaluation of music_spectrum.hpp, one range index (slab) at a time. Only antenna lags
// m3 >= 0 are carried (the sum is Hermitian in m3 after the fast-time and chirp transforms):
// coefficients(q, B) gives B[g][k], k = 0 .. L3-1, and f(q, g, w) = Re B[g][0] +
// 2 sum_{k >= 1} Re(B[g][k] exp(j 2 pi k w / W)).
// Its tables live in the constructing thread's scratch (kept between calls: no allocation once
// sized), so one kernel per thread at a time (music_spectrum and music_peaks make one each).
struct SpectrumKernelScratch {
  Eigen::MatrixXcd Pi;
  std::vector<cd> c, lines, a1, tw;
};

SpectrumKernelScratch& spectrum_kernel_scratch() {
  thread_local SpectrumKernelScratch scratch;
  return scratch;
}

class SpectrumKernel {
 public:
  SpectrumKernel(const SubspaceRef& Us, const Subarray& s, const Grid& grid)
      : s_(s),
        grid_(grid),
        n1_(2 * s.L1 - 1),
        n2_(2 * s.L2 - 1),
        a1_(spectrum_kernel_scratch().a1),
        tw_(spectrum_kernel_scratch().tw) {
    const int m = s.size();
    // c_m = sum_i Pi[i, i + m] over the 3D lag m = j - i (m3 >= 0), Pi = Us Us^H; stored
    // [m3][m2][m1], each times exp(j 2 pi m . nu_0) so that grid index 0 is the first grid
    // frequency.
    Eigen::MatrixXcd& Pi = spectrum_kernel_scratch().Pi;
    Pi.resize(m, m);
    Pi.noalias() = Us * Us.adjoint();
    std::vector<cd>& c = spectrum_kernel_scratch().c;
    c.assign(static_cast<std::size_t>(n1_) * n2_ * s.L3, cd(0.0));
    for (int j = 0; j < m; ++j) {
      const int j1 = j % s.L1, j2 = (j / s.L1) % s.L2, j3 = j / (s.L1 * s.L2);
      for (int i = 0; i < m; ++i) {
        const int i1 = i % s.L1, i2 = (i / s.L1) % s.L2, i3 = i / (s.L1 * s.L2);
        if (j3 < i3) continue;
        const int k1 = j1 - i1 + s.L1 - 1, k2 = j2 - i2 + s.L2 - 1, k3 = j3 - i3;
        c[(static_cast<std::size_t>(k3) * n2_ + k2) * n1_ + k1] += Pi(i, j);
      }
    }
    const double off1 = grid.fast(0.0), off2 = grid.slow(0.0), off3 = grid.spatial(0.0);
    for (int k3 = 0; k3 < s.L3; ++k3)
      for (int k2 = 0; k2 < n2_; ++k2)
        for (int k1 = 0; k1 < n1_; ++k1)
          c[(static_cast<std::size_t>(k3) * n2_ + k2) * n1_ + k1] *=
              cis(off1 * (k1 - s.L1 + 1) + off2 * (k2 - s.L2 + 1) + off3 * k3);
    // Fast time: one inverse DFT of length Q per (m3, m2) line -> A1[m3][m2][q].
    const int Q = grid.Q;
    std::vector<cd>& lines = spectrum_kernel_scratch().lines;
    lines.assign(static_cast<std::size_t>(s.L3) * n2_ * Q, cd(0.0));
    for (int line = 0; line < s.L3 * n2_; ++line)
      for (int k1 = 0; k1 < n1_; ++k1)
        lines[static_cast<std::size_t>(line) * Q + wrap_index(k1 - s.L1 + 1, Q)] +=
            c[static_cast<std::size_t>(line) * n1_ + k1];
    a1_.resize(lines.size());
    dft_batch(lines.data(), a1_.data(), Q, s.L3 * n2_, 1, Q, DftDirection::kInverse);
    tw_.resize(static_cast<std::size_t>(s.L3) * grid.W);
    for (int k = 0; k < s.L3; ++k)
      for (int w = 0; w < grid.W; ++w)
        tw_[static_cast<std::size_t>(k) * grid.W + w] = cis(static_cast<double>(k) * w / grid.W);
  }

  const Subarray& subarray() const { return s_; }
  const cd* twiddles(int k) const { return &tw_[static_cast<std::size_t>(k) * grid_.W]; }

  // Chirps: inverse DFTs of length G of the L3 antenna lags of this q -> B[g][m3] (G x L3).
  void coefficients(int q, cd* B) const {
    const int G = grid_.G, L3 = s_.L3;
    std::fill(B, B + static_cast<std::size_t>(G) * L3, cd(0.0));
    for (int k3 = 0; k3 < L3; ++k3)
      for (int k2 = 0; k2 < n2_; ++k2)
        B[static_cast<std::size_t>(wrap_index(k2 - s_.L2 + 1, G)) * L3 + k3] +=
            a1_[(static_cast<std::size_t>(k3) * n2_ + k2) * grid_.Q + q];
    dft_batch(B, G, L3, L3, 1, DftDirection::kInverse);
  }

  // f(q, g, w) for all (g, w) into out[g * W + w]; B: G x L3 scratch.
  void signal(int q, double* out, cd* B) const {
    coefficients(q, B);
    const int G = grid_.G, W = grid_.W;
    for (int g = 0; g < G; ++g) {
      const cd* b = &B[static_cast<std::size_t>(g) * s_.L3];
      double* dst = out + static_cast<std::size_t>(g) * W;
      for (int w = 0; w < W; ++w) dst[w] = b[0].real();
      for (int k = 1; k < s_.L3;
           ++k) {  // + 2 Re(b_k tw_k(w)), written out (no complex-multiply calls)
        const double br = 2.0 * b[k].real(), bi = 2.0 * b[k].imag();
        const cd* t = twiddles(k);
        for (int w = 0; w < W; ++w) dst[w] += br * t[w].real() - bi * t[w].imag();
      }
    }
  }

 private:
  Subarray s_;
  Grid grid_;
  int n1_, n2_;  // lags along fast time and chirps
  std::vector<cd>&a1_, &tw_;
};

}  // namespace

Spectrum music_spectrum(const SubspaceRef& Us, const Subarray& s, const Grid& grid, int threads) {
  check_inputs(Us, s, grid, "music_spectrum");
  const SpectrumKernel kernel(Us, s, grid);
  const double m = s.size();
  const std::size_t slab = static_cast<std::size_t>(grid.G) * grid.W;
  Spectrum out;
  out.grid = grid;
  out.values.resize(grid.size());
  parallel_for(static_cast<std::size_t>(grid.Q), threads, [&](std::size_t q) {
    std::vector<cd> B(static_cast<std::size_t>(grid.G) * s.L3);
    double* row = &out.values[q * slab];
    kernel.signal(static_cast<int>(q), row, B.data());
    for (std::size_t i = 0; i < slab; ++i) row[i] = pseudo_spectrum(m, row[i]);
  });
  return out;
}

Spectrum music_spectrum_direct(const SubspaceRef& Us, const Subarray& s, const Grid& grid,
                               int threads) {
  check_inputs(Us, s, grid, "music_spectrum_direct");
  const int m = s.size();
  Spectrum out;
  out.grid = grid;
  out.values.resize(grid.size());
  parallel_for(static_cast<std::size_t>(grid.Q), threads, [&](std::size_t qi) {
    const int q = static_cast<int>(qi);
    Eigen::VectorXcd a(m);
    for (int g = 0; g < grid.G; ++g)
      for (int w = 0; w < grid.W; ++w) {
        const NormalizedTone nu = grid.tone(q, g, w);
        for (int i3 = 0; i3 < s.L3; ++i3)  // eq. (19): a = s_w (x) s_g (x) s_q
          for (int i2 = 0; i2 < s.L2; ++i2)
            for (int i1 = 0; i1 < s.L1; ++i1)
              a((i3 * s.L2 + i2) * s.L1 + i1) = cis(nu.fast * i1 + nu.slow * i2 + nu.spatial * i3);
        const double signal = (Us.adjoint() * a).squaredNorm();
        out.values[(static_cast<std::size_t>(q) * grid.G + g) * grid.W + w] =
            pseudo_spectrum(a.squaredNorm(), signal);
      }
  });
  return out;
}

SignalPower signal_power(const SubspaceRef& Us, const Subarray& s, const NormalizedTone& nu) {
  const int m = s.size();
  FMCWNET_REQUIRE(Us.rows() == m, "signal_power: Us has " << Us.rows() << " rows, expected " << m);
  // The steering vector and the element positions in scratch kept by the thread (no allocation
  // per call once the sub-array size has been seen).
  thread_local std::vector<cd> e;
  thread_local std::vector<Eigen::Vector3d> x;
  e.resize(static_cast<std::size_t>(m));
  x.resize(static_cast<std::size_t>(m));
  for (int i = 0; i < m; ++i) {
    const int i1 = i % s.L1, i2 = (i / s.L1) % s.L2, i3 = i / (s.L1 * s.L2);
    x[i] = Eigen::Vector3d(i1, i2, i3);
    e[i] = cis(nu.fast * i1 + nu.slow * i2 + nu.spatial * i3);
  }
  SignalPower r;
  const double tpi = 2.0 * kPi;
  for (int k = 0; k < Us.cols(); ++k) {
    cd b = 0.0;
    Eigen::Vector3cd db = Eigen::Vector3cd::Zero();
    Eigen::Matrix3cd ddb = Eigen::Matrix3cd::Zero();
    for (int i = 0; i < m; ++i) {
      const cd wi = std::conj(Us(i, k)) * e[i];  // b = u^H a
      b += wi;
      db += wi * x[i].cast<cd>();
      ddb += wi * (x[i] * x[i].transpose()).cast<cd>();
    }
    db *= cd(0.0, tpi);  // d/dnu of exp(j 2 pi nu.x) = j 2 pi x exp(...)
    ddb *= -tpi * tpi;
    r.value += std::norm(b);
    for (int a = 0; a < 3; ++a) {
      r.gradient(a) += 2.0 * (std::conj(b) * db(a)).real();
      for (int c = 0; c < 3; ++c)
        r.hessian(a, c) += 2.0 * (std::conj(db(a)) * db(c) + std::conj(b) * ddb(a, c)).real();
    }
  }
  return r;
}

namespace {

// Damped Newton ascent of the signal power (descent of the noise projection) from a grid cell,
// over the axes that have an aperture and a grid, kept within one cell of the start.
NormalizedTone refine(const SubspaceRef& Us, const Subarray& s, const Grid& grid,
                      NormalizedTone start) {
  const bool active[3] = {s.L1 > 1 && grid.Q > 1, s.L2 > 1 && grid.G > 1, s.L3 > 1 && grid.W > 1};
  const double cell[3] = {1.0 / grid.Q, 1.0 / grid.G, 1.0 / grid.W};
  Eigen::Vector3d x0(start.fast, start.slow, start.spatial), x = x0;
  auto tone = [](const Eigen::Vector3d& v) { return NormalizedTone{v(0), v(1), v(2)}; };
  SignalPower f = signal_power(Us, s, tone(x));
  // At most 3 axes: fixed-capacity matrices (no heap).
  using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3>;
  using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1>;
  int idx[3], n = 0;
  for (int a = 0; a < 3; ++a)
    if (active[a]) idx[n++] = a;
  for (int iter = 0; iter < 30; ++iter) {
    if (n == 0) break;
    Mat H(n, n);
    Vec g(n);
    for (int i = 0; i < n; ++i) {
      g(i) = f.gradient(idx[i]);
      for (int j = 0; j < n; ++j) H(i, j) = f.hessian(idx[i], idx[j]);
    }
    Vec step(n);
    Eigen::LLT<Mat> llt(-H);  // concave here: Newton
    if (llt.info() == Eigen::Success) {
      step = llt.solve(g);
    } else {  // not concave: a quarter cell uphill per axis
      for (int i = 0; i < n; ++i) step(i) = (g(i) >= 0.0 ? 0.25 : -0.25) * cell[idx[i]];
    }
    Eigen::Vector3d delta = Eigen::Vector3d::Zero();
    for (int i = 0; i < n; ++i) delta(idx[i]) = step(i);
    bool improved = false;
    for (int half = 0; half < 40 && !improved; ++half, delta *= 0.5) {
      Eigen::Vector3d y = x + delta;
      for (int a = 0; a < 3; ++a) y(a) = std::clamp(y(a), x0(a) - cell[a], x0(a) + cell[a]);
      const SignalPower fy = signal_power(Us, s, tone(y));
      if (fy.value > f.value) {
        improved = true;
        const double moved = (y - x).cwiseAbs().maxCoeff();
        x = y;
        f = fy;
        if (moved < 1e-13) return tone(x);
      }
    }
    if (!improved) break;
  }
  return tone(x);
}

}  // namespace

namespace {

struct Candidate {
  double value;
  std::size_t index;  // (q G + g) W + w
};

// A range slab of stored values (spectrum_peaks): value(g, w), and the azimuth maxima of a row by
// a scan: row[w] >= row[w-1] and row[w] > row[w+1] (interior, branch-free) plus both ends.
struct ValueSlab {
  const double* v = nullptr;
  int W = 0;
  const double* bound = nullptr;  // per row: an upper bound of its values (here its maximum)
  double value(int g, int w) const { return v[static_cast<std::size_t>(g) * W + w]; }
  int row_candidates(int g, int* hits) const {
    const double* row = v + static_cast<std::size_t>(g) * W;
    int n = 0;
    if (W <= 3) {
      for (int w = 0; w < W; ++w) hits[n++] = w;
      return n;
    }
    hits[n++] = 0;
    bool rising = row[1] >= row[0];
    for (int w = 1; w + 1 < W; ++w) {
      const bool next_rising = row[w + 1] >= row[w];
      hits[n] = w;
      n += rising & !next_rising;
      rising = next_rising;
    }
    hits[n++] = W - 1;
    return n;
  }
};

// A range slab as SpectrumKernel coefficients B[g][k] (music_peaks): f is evaluated where it is
// compared, rows whose bound is below the value under test are passed without evaluation. Along
// azimuth f = b0 + 2 |b1| cos(2 pi w / W + arg b1) when L3 = 2: the row's maxima are the grid
// points either side of w = -arg(b1) W / (2 pi); with L3 = 1 the row is flat (the plateau's maximum
// is its last index); L3 > 2 scans the evaluated row.
struct CoefficientSlab {
  const SpectrumKernel* kernel = nullptr;
  const cd* B = nullptr;
  int W = 0, L3 = 0;
  const double* bound = nullptr;    // per row: b0 + 2 sum_k |b_k| >= every f of the row
  mutable std::vector<double> row;  // L3 > 2 scan buffer
  double value(int g, int w) const {
    const cd* b = B + static_cast<std::size_t>(g) * L3;
    double f = b[0].real();
    for (int k = 1; k < L3; ++k) {
      const cd t = kernel->twiddles(k)[w];
      f += 2.0 * (b[k].real() * t.real() - b[k].imag() * t.imag());
    }
    return f;
  }
  int row_candidates(int g, int* hits) const {
    const cd* b = B + static_cast<std::size_t>(g) * L3;
    if (W <= 3) {
      for (int w = 0; w < W; ++w) hits[w] = w;
      return W;
    }
    if (L3 == 1 || (L3 == 2 && b[1] == cd(0.0))) {
      hits[0] = W - 1;
      return 1;
    }
    if (L3 == 2) {
      double wc = -std::arg(b[1]) * W / (2.0 * kPi);
      wc -= W * std::floor(wc / W);
      const int lo = static_cast<int>(std::floor(wc)) % W, hi = (lo + 1) % W;
      const double vlo = value(g, lo), vhi = value(g, hi);
      if (vlo == vhi) {
        hits[0] = lo;
        hits[1] = hi;
        return 2;
      }
      hits[0] = vlo > vhi ? lo : hi;
      return 1;
    }
    row.resize(static_cast<std::size_t>(W));
    for (int w = 0; w < W; ++w) row[w] = value(g, w);
    return ValueSlab{row.data(), W}.row_candidates(0, hits);
  }
};

// Local maxima over q in [q0, q1): 26-neighbourhood, Doppler and azimuth wrap, range does not; one
// maximum per plateau (>= towards a smaller flat index, > towards a larger). `slab(q)` returns the
// slab of range index q, valid while q-1 .. q+1 are in use. Keeps only points that can be among
// the chunk's `count` largest maxima.
//
// `shared` is the largest count-th best value any chunk has found: no point below it can be among
// the `count` largest maxima of the grid, so skipping those cannot change the result (only the
// work depends on the schedule).
template <typename Slab>
void chunk_maxima(const Grid& grid, int q0, int q1, int count, std::size_t room,
                  std::atomic<double>& shared, Slab&& slab, std::vector<Candidate>& found) {
  const int Q = grid.Q, G = grid.G, W = grid.W;
  thread_local std::vector<int> gm, gp, wm, wp, hits;  // the thread's scratch, kept
  gm.resize(G), gp.resize(G), wm.resize(W), wp.resize(W),
      hits.resize(static_cast<std::size_t>(W) + 1);
  for (int g = 0; g < G; ++g) gm[g] = wrap_index(g - 1, G), gp[g] = wrap_index(g + 1, G);
  for (int w = 0; w < W; ++w) wm[w] = wrap_index(w - 1, W), wp[w] = wrap_index(w + 1, W);
  found.clear();
  // Kept to the best `count` (+ ties) once it holds `count`: `room` for the largest count a caller
  // may ask (its subspace's dimension) and ties, so a stream of frames does not grow it.
  found.reserve(room);
  double threshold = -std::numeric_limits<double>::infinity();
  const auto* prev = q0 > 0 ? &slab(q0 - 1) : nullptr;
  const auto* cur = &slab(q0);
  for (int q = q0; q < q1; ++q) {
    const auto* next = q + 1 < Q ? &slab(q + 1) : nullptr;
    threshold = std::max(threshold, shared.load(std::memory_order_relaxed));
    for (int g = 0; g < G; ++g) {
      if (cur->bound[g] < threshold) continue;  // no value of this row can qualify
      const int gs[3] = {gm[g], g, gp[g]};
      const int n_hits = cur->row_candidates(g, hits.data());
      for (int h = 0; h < n_hits; ++h) {
        const int w = hits[h];
        const double v = cur->value(g, w);
        if (v < threshold) continue;
        const int self = g * W + w;
        const int ws[3] = {wm[w], w, wp[w]};
        // v against one neighbouring row (q + dq, gs[a]); a row bounded below v passes whole.
        auto beats_row = [&](const auto* slab, int dq, int a) {
          if (!slab || slab->bound[gs[a]] < v) return true;
          for (int c = 0; c < 3; ++c) {
            const int other = gs[a] * W + ws[c];
            if (dq == 0 && other == self) continue;
            const double u = slab->value(gs[a], ws[c]);
            const bool earlier = dq < 0 || (dq == 0 && other < self);
            if (earlier ? v < u : v <= u) return false;
          }
          return true;
        };
        bool is_max = true;
        for (int a = 0; a < 3 && is_max; ++a)
          is_max = beats_row(cur, 0, a) && beats_row(prev, -1, a) && beats_row(next, 1, a);
        if (!is_max) continue;
        found.push_back({v, (static_cast<std::size_t>(q) * G + g) * W + w});
        if (static_cast<int>(found.size()) >= count) {  // keep the chunk's best `count` (+ ties)
          std::nth_element(
              found.begin(), found.begin() + (count - 1), found.end(),
              [](const Candidate& x, const Candidate& y) { return x.value > y.value; });
          threshold = std::max(threshold, found[count - 1].value);
          found.erase(std::remove_if(found.begin(), found.end(),
                                     [&](const Candidate& c) { return c.value < threshold; }),
                      found.end());
          double seen = shared.load(std::memory_order_relaxed);
          while (seen < threshold &&
                 !shared.compare_exchange_weak(seen, threshold, std::memory_order_relaxed)) {
          }
        }
      }
    }
    prev = cur;
    cur = next;
  }
}

// The `count` largest maxima over [0, q_stop), chunk by chunk in parallel; deterministic. Into
// `all`; the per-chunk lists are the calling thread's scratch (kept: no allocation once sized).
template <typename MakeSlab>
void grid_maxima(const Grid& grid, int q_stop, int count, int threads, int max_count,
                 MakeSlab&& make_slab, std::vector<Candidate>& all) {
  const std::size_t room = 2 * static_cast<std::size_t>(std::max(count, max_count)) + 8;
  constexpr int kChunk = 32;
  const int chunks = (q_stop + kChunk - 1) / kChunk;
  thread_local std::vector<std::vector<Candidate>> per_chunk;
  if (per_chunk.size() < static_cast<std::size_t>(chunks)) per_chunk.resize(chunks);
  std::atomic<double> shared{-std::numeric_limits<double>::infinity()};
  std::vector<std::vector<Candidate>>& lists = per_chunk;  // the pool's threads fill the caller's
  parallel_for_static(static_cast<std::size_t>(chunks), threads, [&](std::size_t c) {
    const int q0 = static_cast<int>(c) * kChunk, q1 = std::min(q_stop, q0 + kChunk);
    auto slab = make_slab();
    chunk_maxima(grid, q0, q1, count, room, shared, slab, lists[c]);
  });
  all.clear();
  all.reserve(static_cast<std::size_t>(chunks) * room);
  for (int c = 0; c < chunks; ++c) all.insert(all.end(), lists[c].begin(), lists[c].end());
  std::sort(all.begin(), all.end(), [](const Candidate& a, const Candidate& b) {
    return a.value != b.value ? a.value > b.value : a.index < b.index;
  });
  if (static_cast<int>(all.size()) > count) all.resize(static_cast<std::size_t>(count));
}

void refine_all(const std::vector<Candidate>& cand, const SubspaceRef& Us, const Subarray& s,
                const Grid& grid, std::vector<SpectrumPeak>& peaks) {
  peaks.clear();
  peaks.reserve(static_cast<std::size_t>(Us.rows()));  // at most K < rows peaks: no growth
  for (const Candidate& c : cand) {
    SpectrumPeak p;
    p.w = static_cast<int>(c.index % grid.W);
    p.g = static_cast<int>((c.index / grid.W) % grid.G);
    p.q = static_cast<int>(c.index / (static_cast<std::size_t>(grid.W) * grid.G));
    p.tone = refine(Us, s, grid, grid.tone(p.q, p.g, p.w));
    p.value = pseudo_spectrum(s.size(), signal_power(Us, s, p.tone).value);
    peaks.push_back(p);
  }
  // Descending by value, ties in candidate order.
  stable_sort_in_place(
      peaks, [](const SpectrumPeak& a, const SpectrumPeak& b) { return a.value > b.value; });
}

int range_stop(const Grid& grid, int q_end) {
  return q_end > 0 ? std::min(q_end, grid.Q) : grid.Q;
}

}  // namespace

std::vector<SpectrumPeak> spectrum_peaks(const Spectrum& sp, const SubspaceRef& Us,
                                         const Subarray& s, int count, int q_end) {
  const Grid& grid = sp.grid;
  check_inputs(Us, s, grid, "spectrum_peaks");
  FMCWNET_REQUIRE(sp.values.size() == grid.size(),
                  "spectrum_peaks: spectrum size does not match its grid");
  if (count <= 0) return {};
  const std::size_t slab = static_cast<std::size_t>(grid.G) * grid.W;
  thread_local std::vector<Candidate> cand;
  grid_maxima(
      grid, range_stop(grid, q_end), count, 0, static_cast<int>(Us.rows()),
      [&] {
        // The ring of the last three slabs: the running thread's scratch, kept.
        thread_local std::vector<ValueSlab> ring_store(3);
        thread_local std::vector<double> bound_store;
        bound_store.resize(3 * static_cast<std::size_t>(grid.G));
        return
            [&, ring = ring_store.data(), bounds = bound_store.data()](int q) -> const ValueSlab& {
              const std::size_t r = static_cast<std::size_t>(q % 3);
              const double* v = &sp.values[static_cast<std::size_t>(q) * slab];
              double* b = &bounds[r * grid.G];
              for (int g = 0; g < grid.G; ++g)
                b[g] = *std::max_element(v + g * grid.W, v + (g + 1) * grid.W);
              ring[r] = ValueSlab{v, grid.W, b};
              return ring[r];
            };
      },
      cand);
  std::vector<SpectrumPeak> peaks;
  refine_all(cand, Us, s, grid, peaks);
  return peaks;
}

std::vector<SpectrumPeak> music_peaks(const SubspaceRef& Us, const Subarray& s, const Grid& grid,
                                      int count, int q_end, int threads) {
  std::vector<SpectrumPeak> peaks;
  music_peaks(Us, s, grid, count, q_end, threads, peaks);
  return peaks;
}

void music_peaks(const SubspaceRef& Us, const Subarray& s, const Grid& grid, int count, int q_end,
                 int threads, std::vector<SpectrumPeak>& out) {
  check_inputs(Us, s, grid, "music_peaks");
  out.clear();
  if (count <= 0) return;
  const SpectrumKernel kernel(Us, s, grid);
  const std::size_t slab = static_cast<std::size_t>(grid.G) * s.L3;
  // Maxima of the pseudo-spectrum are maxima of the signal power f (P = 1 / (||a||^2 - f)).
  thread_local std::vector<Candidate> cand;
  grid_maxima(
      grid, range_stop(grid, q_end), count, threads, static_cast<int>(Us.rows()),
      [&] {
        // The ring of the last three slabs' coefficients: the running thread's scratch, kept.
        thread_local std::vector<CoefficientSlab> ring_store(3);
        thread_local std::vector<cd> coeff_store;
        thread_local std::vector<double> bound_store;
        coeff_store.resize(3 * slab);
        bound_store.resize(3 * static_cast<std::size_t>(grid.G));
        return [&, coeff = coeff_store.data(), ring = ring_store.data(),
                bounds = bound_store.data()](int q) -> const CoefficientSlab& {
          const std::size_t r = static_cast<std::size_t>(q % 3);
          cd* B = &coeff[r * slab];
          kernel.coefficients(q, B);
          double* bound = &bounds[r * grid.G];
          for (int g = 0; g < grid.G; ++g) {
            const cd* b = B + static_cast<std::size_t>(g) * s.L3;
            bound[g] = b[0].real();
            for (int k = 1; k < s.L3; ++k) bound[g] += 2.0 * std::abs(b[k]);
            bound[g] += 1e-12 * std::abs(bound[g]);  // rounding margin: never below a grid value
          }
          ring[r].kernel = &kernel;
          ring[r].B = B;
          ring[r].W = grid.W;
          ring[r].L3 = s.L3;
          ring[r].bound = bound;
          return ring[r];
        };
      },
      cand);
  refine_all(cand, Us, s, grid, out);
}

}  // namespace fmcwnet::detection
