#include "fmcwnet/detection/refine.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "core/parallel.hpp"
#include "core/stable_sort.hpp"
#include "detection/chirp_mean.hpp"
#include "fmcwnet/core/angles.hpp"
#include "fmcwnet/core/error.hpp"
#include "fmcwnet/detection/range_doppler.hpp"

namespace fmcwnet::detection {
namespace {

using cd = std::complex<double>;
using Freq = std::array<double, 3>;  // (w_r, w_d, w_s) rad per sample, chirp, element

struct Moments {
  cd M[3][3][3] = {};
};

// A sweep or a joint step that lowers the residual by less than this many noise powers (a change
// of the log-likelihood of 1e-3: estimates within ~0.05 standard deviations of the optimum) has
// converged, whatever the frequencies still do (a model that does not fit, e.g. an extended target
// fitted as a few sinusoids, would otherwise iterate to the limits).
constexpr double kNegligibleNoisePowers = 1e-3;

// a u(w) with or without the migration term (ToneFitter::add).
struct Tone {
  Freq w;
  cd a;
  bool migrating;
};

struct Eval {
  double f = -std::numeric_limits<double>::infinity();  // log periodogram log(|u^H r|^2 / ||Pu||^2)
  double grad[3] = {0.0, 0.0, 0.0};
  double hess[3][3] = {{0.0}};
  cd y_raw;        // u^H r with indices from 0 (the amplitude numerator)
  double g = 0.0;  // ||P u||^2
};

// out[n] = base[n] exp(j delta (n - centre)), n = 0..N-1 (base null: 1): blocks of 64 from two
// short recurrences (no sine per sample, products independent of each other).
void rotate_row(const cd* base, int N, double delta, double centre, cd* out) {
  constexpr int kBlock = 64;
  double G[2 * kBlock];
  const cd step = std::polar(1.0, delta);
  cd g(1.0);
  for (int k = 0; k < kBlock; ++k, g *= step) {
    G[2 * k] = g.real();
    G[2 * k + 1] = g.imag();
  }
  const cd block_step = std::polar(1.0, delta * kBlock);
  cd H = std::polar(1.0, -delta * centre);
  const double* b = reinterpret_cast<const double*>(base);
  double* o = reinterpret_cast<double*>(out);
  for (int blk = 0; blk * kBlock < N; ++blk, H *= block_step) {  // real arithmetic: no NaN checks
    const int start = blk * kBlock, end = std::min(N, start + kBlock);
    const double hr = H.real(), hi = H.imag();
    if (!b) {
      for (int n = start; n < end; ++n) {
        const double gr = G[2 * (n - start)], gi = G[2 * (n - start) + 1];
        o[2 * n] = hr * gr - hi * gi;
        o[2 * n + 1] = hr * gi + hi * gr;
      }
      continue;
    }
    for (int n = start; n < end; ++n) {
      const double gr = G[2 * (n - start)], gi = G[2 * (n - start) + 1];
      const double er = hr * gr - hi * gi, ei = hr * gi + hi * gr;
      o[2 * n] = b[2 * n] * er - b[2 * n + 1] * ei;
      o[2 * n + 1] = b[2 * n] * ei + b[2 * n + 1] * er;
    }
  }
}

// sum_n x_n^q y[n] e[n], q = 0..Order, of one row (interleaved re, im; x_n = xn[n]) into out
// (re, im per q). KLanes independent partial sums per component, added in lane order at the end:
// the loop vectorises without reassociation, and the sum is the same on every thread count.
template <int Order>
void row_moments(const double* y, const double* e, const double* xn, int N, double out[6]) {
  constexpr int kLanes = 8;
  double acc[6][kLanes] = {};
  int n = 0;
  for (; n + kLanes <= N; n += kLanes)
    for (int j = 0; j < kLanes; ++j) {
      const int t = n + j;
      const double tr = y[2 * t] * e[2 * t] - y[2 * t + 1] * e[2 * t + 1];
      const double ti = y[2 * t] * e[2 * t + 1] + y[2 * t + 1] * e[2 * t];
      acc[0][j] += tr;
      acc[1][j] += ti;
      if (Order >= 1) {
        acc[2][j] += xn[t] * tr;
        acc[3][j] += xn[t] * ti;
      }
      if (Order >= 2) {
        acc[4][j] += xn[t] * xn[t] * tr;
        acc[5][j] += xn[t] * xn[t] * ti;
      }
    }
  for (int j = 0; n < N; ++n, ++j) {  // the tail, lane by lane
    const double tr = y[2 * n] * e[2 * n] - y[2 * n + 1] * e[2 * n + 1];
    const double ti = y[2 * n] * e[2 * n + 1] + y[2 * n + 1] * e[2 * n];
    acc[0][j] += tr;
    acc[1][j] += ti;
    acc[2][j] += xn[n] * tr;
    acc[3][j] += xn[n] * ti;
    acc[4][j] += xn[n] * xn[n] * tr;
    acc[5][j] += xn[n] * xn[n] * ti;
  }
  for (int c = 0; c < 6; ++c) {
    out[c] = 0.0;
    for (int j = 0; j < kLanes; ++j) out[c] += acc[c][j];
  }
}

// sum of x[i]^2, i < n, in kLanes independent partial sums (as row_moments).
double squared_norm(const double* x, std::size_t n) {
  constexpr int kLanes = 8;
  double acc[kLanes] = {};
  std::size_t i = 0;
  for (; i + kLanes <= n; i += kLanes)
    for (int j = 0; j < kLanes; ++j) acc[j] += x[i + j] * x[i + j];
  for (int j = 0; i < n; ++i, ++j) acc[j] += x[i] * x[i];
  double s = 0.0;
  for (double a : acc) s += a;
  return s;
}

// Residual cube and the periodogram of one sinusoid on it. Axis 0 = fast time (n), 1 = chirps (p),
// 2 = elements (l); indices are centred in the sums (same |u^H r|, better-conditioned moments).
// The sinusoid carries the model's range-migration term kappa (p - p_c)(n - n_c), kappa = migration
// * w_d (tone_map.hpp: the fast-time tone drifts with the chirp), so that overlapping targets do
// not leave each other's migration in the residual. Not in the projected (chirp-mean removed)
// model: there the norm ||P u|| and its derivatives would need the term too, and without them a fit
// started near zero Doppler ran into the degenerate w_d -> 0 (||P u|| -> 0); a single target needs
// no term.
//
// reset() readies it for a cube of another frame; its buffers are kept (a stream of frames
// allocates nothing here once the sizes have been seen).
// Its passes over the rows run on a fixed schedule (parallel_for_static): their per-thread phasor
// rows are sized in the first call on every thread.
class ToneFitter {
 public:
  void reset(int L, int P, int N, bool projected, double migration, int threads) {
    size_[0] = N;
    size_[1] = P;
    size_[2] = L;
    projected_ = projected;
    migration_ = projected ? 0.0 : migration;
    threads_ = threads;
    // add() of an old and a new sinusoid together (a refit): sized before a frame first needs it.
    tone_fast_.reserve(2 * static_cast<std::size_t>(N));
    tone_slow_.reserve(2 * static_cast<std::size_t>(P));
    tone_spatial_.reserve(2 * static_cast<std::size_t>(L));
    tone_kappa_.reserve(2);
  }

  // The migration rate of a sinusoid at w; 0 for one fitted without the term.
  double kappa(const Freq& w, bool migrating) const { return migrating ? migration_ * w[1] : 0.0; }

  int size(int axis) const { return size_[axis]; }
  // Real degrees of freedom of the residual (the projection removes one chirp).
  double dof() const {
    return static_cast<double>(size_[2]) * size_[0] * (projected_ ? size_[1] - 1 : size_[1]);
  }
  bool projected() const { return projected_; }

  // sum_x x^q exp(j d x) over the centred indices of an axis, q = 0, 1, 2.
  std::array<cd, 3> axis_sums(int axis, double d) const {
    std::array<cd, 3> s{cd(0.0), cd(0.0), cd(0.0)};
    for (int t = 0; t < size_[axis]; ++t) {
      const double x = t - centre(axis);
      const cd e = std::polar(1.0, d * x);
      s[0] += e;
      s[1] += x * e;
      s[2] += x * x * e;
    }
    return s;
  }

  double residual_norm() const {
    return squared_norm(reinterpret_cast<const double*>(r.data()), 2 * r.size());
  }
  double centre(int axis) const { return 0.5 * (size_[axis] - 1); }

  // ||P u||^2 = L N (P - |D|^2 / P), D = sum_p exp(j w_d p), and its first two derivatives.
  std::array<double, 3> model_norm(double wd) const {
    const int N = size_[0], P = size_[1], L = size_[2];
    const double LN = static_cast<double>(L) * N;
    if (!projected_) return {LN * P, 0.0, 0.0};
    cd D(0.0), D1(0.0), D2(0.0);
    for (int p = 0; p < P; ++p) {
      const double x = p - centre(1);
      const cd e = std::polar(1.0, wd * x);
      D += e;
      D1 += cd(0.0, x) * e;
      D2 -= x * x * e;
    }
    const double h = std::norm(D), h1 = 2.0 * std::real(std::conj(D) * D1),
                 h2 = 2.0 * std::real(std::conj(D) * D2) + 2.0 * std::norm(D1);
    return {LN * (P - h / P), -LN * h1 / P, -LN * h2 / P};
  }

  // <P u(w_i), P u(w_j)> of two sinusoids as add() writes them (indices from 0, migration centred
  // when `migrating`), in closed form: a Dirichlet kernel per axis, per chirp on fast time when the
  // migration rates differ.
  cd gram(const Tone& i, const Tone& j) const {
    const int N = size_[0], P = size_[1], L = size_[2];
    auto dirichlet = [](double theta, int n) {  // sum_{t<n} exp(j theta t), stable near theta = 0
      theta = std::remainder(theta, 2.0 * kPi);
      const double s = std::sin(0.5 * theta);
      const double ratio = s == 0.0 ? n : std::sin(0.5 * n * theta) / s;
      return std::polar(ratio, 0.5 * (n - 1) * theta);
    };
    const cd spatial = dirichlet(j.w[2] - i.w[2], L);
    const double dk = kappa(j.w, j.migrating) - kappa(i.w, i.migrating);
    cd slow_fast(0.0);
    if (dk == 0.0) {
      slow_fast = dirichlet(j.w[1] - i.w[1], P) * dirichlet(j.w[0] - i.w[0], N);
    } else {
      for (int p = 0; p < P; ++p) {
        const double q = dk * (p - centre(1));
        slow_fast += std::polar(1.0, (j.w[1] - i.w[1]) * p - q * centre(0)) *
                     dirichlet(j.w[0] - i.w[0] + q, N);
      }
    }
    if (projected_)  // - (1/P) conj(sum_p u_i) sum_p u_j on slow time (no migration here)
      slow_fast -= std::conj(dirichlet(i.w[1], P)) * dirichlet(j.w[1], P) / static_cast<double>(P) *
                   dirichlet(j.w[0] - i.w[0], N);
    return std::conj(i.a) * j.a * spatial * slow_fast;
  }

  // <u(w), r> (indices from 0) with the migration term of w: the amplitude numerator.
  cd inner(const Freq& w, bool migrating) const {
    const Moments mo = moments(w, 0, migrating);
    return mo.M[0][0][0] *
           std::polar(1.0, -(w[0] * centre(0) + w[1] * centre(1) + w[2] * centre(2)));
  }

  // M[a][b][c] = sum x_n^a x_p^b x_l^c r exp(-j w.x) over the cube (centred x), a + b + c <= order,
  // with the migration term of w.
  Moments moments(const Freq& w, int order, bool migrating) const {
    return moments_of(r, w, order, kappa(w, migrating));
  }

  // The same sums over `data` with migration rate k.
  Moments moments_of(const std::vector<cd>& data, const Freq& w, int order, double k) const {
    const int N = size_[0], P = size_[1], L = size_[2];
    std::vector<cd>&en = scratch_en_, &fp = scratch_fp_, &gl = scratch_gl_;
    en.resize(N), fp.resize(P), gl.resize(L);
    rotate_row(nullptr, N, -w[0], centre(0), en.data());
    for (int p = 0; p < P; ++p) fp[p] = std::polar(1.0, -w[1] * (p - centre(1)));
    for (int l = 0; l < L; ++l) gl[l] = std::polar(1.0, -w[2] * (l - centre(2)));
    // Stage 1 (fast time): moments sum_n x^a r e per row.
    const std::size_t rows = static_cast<std::size_t>(L) * P;
    std::vector<std::array<cd, 3>>& A = scratch_rows_;
    std::vector<double>& xn = scratch_xn_;
    A.resize(rows);
    xn.resize(N);
    for (int n = 0; n < N; ++n) xn[n] = n - centre(0);
    parallel_for_static(static_cast<std::size_t>(P), threads_, [&](std::size_t p) {
      // Real arithmetic (std::complex products carry NaN checks that block the pipeline).
      thread_local std::vector<cd> rotated;
      rotated.resize(N);  // sized in the first pass on every thread, migrating or not
      const double* e = reinterpret_cast<const double*>(en.data());
      if (k != 0.0) {  // this chirp's fast-time frequency w_r + kappa (p - p_c), for every element
        rotate_row(en.data(), N, -k * (static_cast<double>(p) - centre(1)), centre(0),
                   rotated.data());
        e = reinterpret_cast<const double*>(rotated.data());
      }
      for (int l = 0; l < L; ++l) {
        const std::size_t row = static_cast<std::size_t>(l) * P + p;
        const double* x = reinterpret_cast<const double*>(&data[row * N]);
        double m[6];
        if (order == 0)
          row_moments<0>(x, e, xn.data(), N, m);
        else if (order == 1)
          row_moments<1>(x, e, xn.data(), N, m);
        else
          row_moments<2>(x, e, xn.data(), N, m);
        A[row] = {cd(m[0], m[1]), cd(m[2], m[3]), cd(m[4], m[5])};
      }
    });
    // Stages 2 (chirps) and 3 (elements).
    Moments mo;
    auto& M = mo.M;
    for (int l = 0; l < L; ++l) {
      cd B[3][3] = {};
      for (int p = 0; p < P; ++p) {
        const double xp = p - centre(1);
        const std::array<cd, 3>& a = A[static_cast<std::size_t>(l) * P + p];
        for (int i = 0; i <= order; ++i) {
          double pw = 1.0;
          for (int j = 0; i + j <= order; ++j, pw *= xp) B[i][j] += pw * a[i] * fp[p];
        }
      }
      const double xl = l - centre(2);
      for (int i = 0; i <= order; ++i)
        for (int j = 0; i + j <= order; ++j) {
          double pw = 1.0;
          for (int k = 0; i + j + k <= order; ++k, pw *= xl) M[i][j][k] += pw * B[i][j] * gl[l];
        }
    }
    return mo;
  }

  // The moments at w of the sinusoid t (without the migration term) as add() writes it, in closed
  // form: a_t e^{j w_t.c} prod_axes sum_x x^q e^{j (w_t - w) x}, the slow-time factor projected.
  Moments tone_moments(const Tone& t, const Freq& w, int order) const {
    std::array<cd, 3> F[3];
    for (int ax = 0; ax < 3; ++ax) {
      F[ax] = axis_sums(ax, t.w[ax] - w[ax]);
      const cd phase = std::polar(1.0, t.w[ax] * centre(ax));
      for (cd& v : F[ax]) v *= phase;
    }
    if (projected_) {  // P u: minus the chirp mean D_t / P of the slow-time factor
      const int P = size_[1];
      cd D(0.0);
      for (int p = 0; p < P; ++p) D += std::polar(1.0, t.w[1] * p);
      const std::array<cd, 3> S = axis_sums(1, -w[1]);
      for (int q = 0; q < 3; ++q) F[1][q] -= D / static_cast<double>(P) * S[q];
    }
    Moments mo;
    for (int a = 0; a <= order; ++a)
      for (int b = 0; a + b <= order; ++b)
        for (int c = 0; a + b + c <= order; ++c) mo.M[a][b][c] = t.a * F[0][a] * F[1][b] * F[2][c];
    return mo;
  }

  // The periodogram at w; with `demigrated`, of demigrated_ (the residual with the migration term
  // removed, demigrate()) instead of the residual; with `restored`, of the residual plus
  // that sinusoid (added in closed form: the residual is not touched).
  Eval evaluate(const Freq& w, bool derivatives, bool demigrated = false,
                const Tone* restored = nullptr) const {
    const int order = derivatives ? 2 : 0;
    Moments mo = demigrated ? moments_of(demigrated_, w, order, 0.0) : moments(w, order, false);
    if (restored) {
      const Moments t = tone_moments(*restored, w, order);
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
          for (int c = 0; c < 3; ++c) mo.M[a][b][c] += t.M[a][b][c];
    }
    const auto& M = mo.M;
    Eval e;
    const std::array<double, 3> g = model_norm(w[1]);
    e.g = std::max(g[0], 1e-12 * size_[0] * size_[1] * size_[2]);
    const cd Y = M[0][0][0];
    e.y_raw = Y * std::polar(1.0, -(w[0] * centre(0) + w[1] * centre(1) + w[2] * centre(2)));
    const double y2 = std::max(std::norm(Y), std::numeric_limits<double>::min());
    e.f = std::log(y2) - std::log(e.g);
    if (!derivatives) return e;
    // dY/dw_i = -j M(e_i), d2Y/dw_i dw_j = -M(e_i + e_j).
    auto mom = [&](int i, int j) {
      int idx[3] = {0, 0, 0};
      ++idx[i];
      if (j >= 0) ++idx[j];
      return M[idx[0]][idx[1]][idx[2]];
    };
    cd Yi[3];
    for (int i = 0; i < 3; ++i) Yi[i] = cd(0.0, -1.0) * mom(i, -1);
    for (int i = 0; i < 3; ++i) e.grad[i] = 2.0 * std::real(std::conj(Y) * Yi[i]) / y2;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        e.hess[i][j] = 2.0 * std::real(std::conj(Y) * -mom(i, j) + std::conj(Yi[i]) * Yi[j]) / y2 -
                       e.grad[i] * e.grad[j];
    if (projected_) {  // - log ||P u||^2 depends on w_d only
      const double d1 = g[1] / e.g;
      e.grad[1] -= d1;
      e.hess[1][1] -= g[2] / e.g - d1 * d1;
    }
    return e;
  }

  // r += sum_t a_t P u(w_t), indices from 0, with the migration term centred (never with the
  // projection), in one pass over the residual (rows in parallel); returns ||r||^2 after it when
  // `norm` (per-row sums added in row order: the same bits on any thread count).
  double add(const Tone* tones, int count, bool norm = false) {
    const int N = size_[0], P = size_[1], L = size_[2];
    tone_fast_.resize(static_cast<std::size_t>(count) * N);
    tone_slow_.resize(static_cast<std::size_t>(count) * P);
    tone_kappa_.resize(count);
    tone_spatial_.resize(static_cast<std::size_t>(count) * L);
    for (int t = 0; t < count; ++t) {
      const Tone& tone = tones[t];
      cd* en = &tone_fast_[static_cast<std::size_t>(t) * N];
      cd* fp = &tone_slow_[static_cast<std::size_t>(t) * P];
      rotate_row(nullptr, N, tone.w[0], 0.0, en);
      cd mean(0.0);
      for (int p = 0; p < P; ++p) mean += fp[p] = std::polar(1.0, tone.w[1] * p);
      mean /= static_cast<double>(P);
      for (int p = 0; p < P; ++p) fp[p] = tone.a * (projected_ ? fp[p] - mean : fp[p]);
      tone_kappa_[t] = kappa(tone.w, tone.migrating);
      for (int l = 0; l < L; ++l)
        tone_spatial_[static_cast<std::size_t>(t) * L + l] = std::polar(1.0, tone.w[2] * l);
    }
    row_norm_.assign(static_cast<std::size_t>(L) * P, 0.0);
    parallel_for_static(static_cast<std::size_t>(P), threads_, [&](std::size_t chirp) {
      const int p = static_cast<int>(chirp);
      thread_local std::vector<cd> rotated;
      rotated.resize(N);  // sized in the first pass on every thread, migrating or not
      for (int t = 0; t < count; ++t) {
        const cd* en = &tone_fast_[static_cast<std::size_t>(t) * N];
        const double* e = reinterpret_cast<const double*>(en);
        if (tone_kappa_[t] != 0.0) {  // this chirp's migration, for every element
          rotate_row(en, N, tone_kappa_[t] * (p - centre(1)), centre(0), rotated.data());
          e = reinterpret_cast<const double*>(rotated.data());
        }
        for (int l = 0; l < L; ++l) {
          const cd c = tone_slow_[static_cast<std::size_t>(t) * P + p] *
                       tone_spatial_[static_cast<std::size_t>(t) * L + l];
          double* x = reinterpret_cast<double*>(&r[(static_cast<std::size_t>(l) * P + p) * N]);
          const double cr = c.real(), ci = c.imag();
          for (int n = 0; n < N; ++n) {
            x[2 * n] += cr * e[2 * n] - ci * e[2 * n + 1];
            x[2 * n + 1] += cr * e[2 * n + 1] + ci * e[2 * n];
          }
        }
      }
      if (!norm) return;
      for (int l = 0; l < L; ++l) {
        const std::size_t row = static_cast<std::size_t>(l) * P + p;
        row_norm_[row] = squared_norm(reinterpret_cast<const double*>(&r[row * N]),
                                      2 * static_cast<std::size_t>(N));
      }
    });
    double s = 0.0;
    for (double v : row_norm_) s += v;
    return s;
  }

  // Damped Newton ascent of the log periodogram from w (axes with one sample stay fixed); the step
  // is limited to half a bin per axis and halved until the periodogram does not decrease.
  // The migration rate is held at its value at the start (it moves with w_d by far less than the
  // tolerance within one call; the next RELAX sweep starts from the new w_d), so the residual is
  // de-migrated once per call instead of once per evaluation.
  Eval maximize(Freq& w, int iterations, double tol_bins, bool migrating,
                const Tone* restored = nullptr) {
    const bool demigrated = kappa(w, migrating) != 0.0;
    if (demigrated) demigrate(kappa(w, migrating));
    Eval e = evaluate(w, true, demigrated, restored);
    // At most 3 axes: fixed-capacity matrices (no heap).
    using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3>;
    using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1>;
    int axes[3], k = 0;
    for (int i = 0; i < 3; ++i)
      if (size_[i] >= 2) axes[k++] = i;
    if (k == 0) return e;
    for (int it = 0; it < iterations; ++it) {
      Mat H(k, k);
      Vec G(k);
      for (int a = 0; a < k; ++a) {
        G(a) = e.grad[axes[a]];
        for (int b = 0; b < k; ++b) H(a, b) = -e.hess[axes[a]][axes[b]];
      }
      Eigen::LLT<Mat> llt(H);
      Vec step(k);
      if (llt.info() == Eigen::Success) {
        step = llt.solve(G);
      } else {  // not concave here: gradient step scaled by a tone's curvature 2 var(x)
        for (int a = 0; a < k; ++a) {
          const double n = size_[axes[a]];
          step(a) = G(a) / (2.0 * (n * n - 1.0) / 12.0);
        }
      }
      double scale = 1.0;
      for (int a = 0; a < k; ++a) {
        const double limit = kPi / size_[axes[a]];  // half a bin
        if (std::abs(step(a)) * scale > limit) scale = limit / std::abs(step(a));
      }
      step *= scale;
      // A full step below the tolerance: converged, without evaluating it.
      double proposed = 0.0;
      for (int a = 0; a < k; ++a)
        proposed = std::max(proposed, std::abs(step(a)) * size_[axes[a]] / (2.0 * kPi));
      if (proposed < tol_bins) break;
      bool accepted = false;
      Freq trial = w;
      Eval et;
      for (int halving = 0; halving < 30 && !accepted; ++halving, step *= 0.5) {
        trial = w;
        for (int a = 0; a < k; ++a) trial[axes[a]] += step(a);
        et = evaluate(trial, true, demigrated, restored);
        accepted = et.f >= e.f;
      }
      if (!accepted) break;
      double moved = 0.0;
      for (int a = 0; a < k; ++a)
        moved =
            std::max(moved, std::abs(trial[axes[a]] - w[axes[a]]) * size_[axes[a]] / (2.0 * kPi));
      w = trial;
      e = et;
      if (moved < tol_bins) break;
    }
    return e;
  }

 private:
  // demigrated_ = r exp(-j k (p - p_c)(n - n_c)).
  void demigrate(double k) {
    const int N = size_[0], P = size_[1], L = size_[2];
    demigrated_.resize(r.size());
    parallel_for_static(static_cast<std::size_t>(P), threads_, [&](std::size_t p) {
      thread_local std::vector<cd> phase;
      phase.resize(N);
      rotate_row(nullptr, N, -k * (static_cast<double>(p) - centre(1)), centre(0), phase.data());
      const double* e = reinterpret_cast<const double*>(phase.data());
      for (int l = 0; l < L; ++l) {
        const std::size_t off = (static_cast<std::size_t>(l) * P + p) * N;
        const double* x = reinterpret_cast<const double*>(&r[off]);
        double* y = reinterpret_cast<double*>(&demigrated_[off]);
        for (int n = 0; n < N; ++n) {
          y[2 * n] = x[2 * n] * e[2 * n] - x[2 * n + 1] * e[2 * n + 1];
          y[2 * n + 1] = x[2 * n] * e[2 * n + 1] + x[2 * n + 1] * e[2 * n];
        }
      }
    });
  }

  int size_[3] = {1, 1, 1};
  bool projected_ = false;
  // add(): per tone exp(j w_r n), a P exp(j w_d p), exp(j w_s l)
  std::vector<cd> tone_fast_, tone_slow_, tone_spatial_;
  std::vector<double> tone_kappa_, row_norm_;
  std::vector<cd> demigrated_;
  // moments_of(): per-axis phases, per-row moments, centred fast-time indices
  mutable std::vector<cd> scratch_en_, scratch_fp_, scratch_gl_;
  mutable std::vector<std::array<cd, 3>> scratch_rows_;
  mutable std::vector<double> scratch_xn_;
  double migration_ = 0.0;  // kappa / w_d
  int threads_ = 1;

 public:
  std::vector<cd> r;  // residual [l][p][n]
};

// kappa / w_d of the model (both scale with v): the migration rate per unit slow-time frequency.
double migration_per_doppler(const Waveform& w) {
  Detection t;
  t.radial_velocity_mps = 1.0;
  return migration_cycles(w, t) / tone_of_target(w, t).slow;
}

struct Fit {
  Freq w{0.0, 0.0, 0.0};
  cd a{0.0};
  double g = 0.0;
  bool fitted = false;
  bool migrating = false;  // subtracted with the migration term (fits near another one)
  // RELAX bookkeeping: the step of its last refit and of the last change of its sinusoid in the
  // residual, its refits, and whether it belongs to an extended target (a group of close fits
  // larger than max_joint_group).
  long refit_step = -1, change_step = 0;
  int refits = 0;
  bool extended = false;
  double strength() const { return std::norm(a) * g; }
};

// A fit is refitted in a sweep only where its own sinusoid or that of a fit within this many bins
// (every axis) changed since its last refit: farther fits reach its periodogram through sidelobes
// of the Dirichlet kernel below 1 / (pi kInfluenceBins), -34 dB, so a converged lone target is not
// refitted sweep after sweep while the others converge.
constexpr double kInfluenceBins = 16.0;
constexpr std::size_t kReservedFits = 64;
constexpr double kExtendedLinkBins = 4.0;  // fits linked within this many bins: one object
// A move below this fraction of a fit's standard deviation settles it (refine_one).
constexpr double kSettledFraction = 0.01;

// Joint Levenberg-Marquardt (Gauss-Newton) on all targets at once: frequencies and complex
// amplitudes of r = y - sum_k b_k P u~_k (u~ with centred indices, b_k = a_k exp(j w_k.c)). The
// normal matrix Re(D^H D) has closed-form entries (products over the axes of sums of x^q exp(j d
// x), the slow-time factor projected), Re(D^H r) is the first-order moments of the residual at each
// w_k: one pass per target. Polishes what cyclic RELAX converges to slowly when targets are closer
// than the resolution. `residual`: ||r||^2 before it; returns ||r||^2 after it (tracked: no pass
// over the residual for it).
double joint_refine(ToneFitter& fit, std::vector<Fit>& fits, int iterations, double tol_bins,
                    double residual) {
  const int K = static_cast<int>(fits.size());
  int axes[3], na = 0;
  for (int i = 0; i < 3; ++i)
    if (fit.size(i) >= 2) axes[na++] = i;
  const int per = na + 2, dim = K * per;
  // The calling thread's scratch, kept between calls (no allocation once the sizes were seen).
  thread_local std::vector<Tone> change;
  thread_local std::vector<cd> b, inner;
  thread_local std::vector<std::array<std::array<cd, 3>, 3>> T;
  thread_local std::vector<Fit> trial;
  thread_local Eigen::VectorXd g, step;
  thread_local Eigen::MatrixXd H, A;
  thread_local Eigen::LDLT<Eigen::MatrixXd> ldlt;
  if (K < 2 || na == 0) return residual;
  auto phase_c = [&](const Freq& w) {
    return w[0] * fit.centre(0) + w[1] * fit.centre(1) + w[2] * fit.centre(2);
  };
  change.clear();  // every fit with the migration term: the pairs here overlap
  for (Fit& f : fits)
    if (!f.migrating) {
      change.push_back({f.w, f.a, false});
      change.push_back({f.w, -f.a, true});
      f.migrating = true;
    }
  double cost =
      change.empty() ? residual : fit.add(change.data(), static_cast<int>(change.size()), true);
  const int P = fit.size(1);
  double lambda = 1e-3;
  for (int it = 0; it < iterations; ++it) {
    b.resize(K), inner.resize(K);  // inner: <u_k, r> at the current fits
    for (int k = 0; k < K; ++k) b[k] = fits[k].a * std::polar(1.0, phase_c(fits[k].w));
    // Column j of target k: (coefficient, x-power axis or -1): j b v_{k,a} for w_a, v_k for Re b, j
    // v_k for Im b.
    auto coef = [&](int k, int s) {
      return s < na ? cd(0.0, 1.0) * b[k] : (s == na ? cd(1.0) : cd(0.0, 1.0));
    };
    auto power_axis = [&](int s) { return s < na ? axes[s] : -1; };
    g.resize(dim);
    for (int k = 0; k < K; ++k) {
      const Moments mo = fit.moments(fits[k].w, 1, true);
      inner[k] = mo.M[0][0][0] * std::polar(1.0, -phase_c(fits[k].w));
      for (int s = 0; s < per; ++s) {
        const int ax = power_axis(s);
        int idx[3] = {0, 0, 0};
        if (ax >= 0) ++idx[ax];
        g(k * per + s) = std::real(std::conj(coef(k, s)) * mo.M[idx[0]][idx[1]][idx[2]]);
      }
    }
    // T_q(w) per target and axis (for the projected slow-time factor).
    T.resize(K);
    for (int k = 0; k < K; ++k)
      for (int ax = 0; ax < 3; ++ax) T[k][ax] = fit.axis_sums(ax, fits[k].w[ax]);
    H.resize(dim, dim);
    for (int k = 0; k < K; ++k)
      for (int l = 0; l < K; ++l) {
        // F[ax][q1][q2] = <x^q1 u_k, x^q2 u_l> on axis ax.
        cd F[3][2][2];
        for (int ax = 0; ax < 3; ++ax) {
          const std::array<cd, 3> S = fit.axis_sums(ax, fits[l].w[ax] - fits[k].w[ax]);
          for (int q1 = 0; q1 < 2; ++q1)
            for (int q2 = 0; q2 < 2; ++q2) {
              F[ax][q1][q2] = S[q1 + q2];
              if (ax == 1 && fit.projected())
                F[ax][q1][q2] -= std::conj(T[k][1][q1]) * T[l][1][q2] / double(P);
            }
        }
        for (int s = 0; s < per; ++s)
          for (int t = 0; t < per; ++t) {
            cd v = std::conj(coef(k, s)) * coef(l, t);
            for (int ax = 0; ax < 3; ++ax)
              v *= F[ax][power_axis(s) == ax ? 1 : 0][power_axis(t) == ax ? 1 : 0];
            H(k * per + s, l * per + t) = std::real(v);
          }
      }
    bool accepted = false;
    while (!accepted && lambda < 1e8) {
      A = H;
      A.diagonal() *= 1.0 + lambda;
      ldlt.compute(A);
      step = ldlt.solve(g);
      trial = fits;
      double moved = 0.0;
      for (int k = 0; k < K; ++k) {
        for (int s = 0; s < na; ++s) {
          trial[k].w[axes[s]] += step(k * per + s);
          moved = std::max(moved, std::abs(step(k * per + s)) * fit.size(axes[s]) / (2.0 * kPi));
        }
        const cd nb = b[k] + cd(step(k * per + na), step(k * per + na + 1));
        trial[k].a = nb * std::polar(1.0, -phase_c(trial[k].w));
        trial[k].g = fit.model_norm(trial[k].w[1])[0];
      }
      // The trial's cost ||r + sum_k (a_k u_k - a'_k u'_k)||^2 in closed form: the residual is
      // touched only when the step is taken.
      change.clear();
      for (int k = 0; k < K; ++k) change.push_back({fits[k].w, fits[k].a, true});
      for (int k = 0; k < K; ++k) change.push_back({trial[k].w, -trial[k].a, true});
      double c = cost;
      for (int k = 0; k < 2 * K; ++k) {
        const cd ur = k < K ? inner[k] : fit.inner(change[k].w, true);
        c += 2.0 * std::real(std::conj(change[k].a) * ur);
        for (int m = 0; m < 2 * K; ++m) c += std::real(fit.gram(change[k], change[m]));
      }
      if (c <= cost) {
        accepted = true;
        const double before = cost;
        cost = fit.add(change.data(), static_cast<int>(change.size()), true);
        fits = trial;
        lambda = std::max(lambda / 3.0, 1e-9);
        if (moved < tol_bins || before - cost < kNegligibleNoisePowers * cost / fit.dof())
          return cost;
      } else {
        lambda *= 4.0;
      }
    }
    if (!accepted) return cost;
  }
  return cost;
}

}  // namespace

void check_refine_options(const RefineOptions& o) {
  FMCWNET_REQUIRE(o.max_sweeps >= 1, "refine.max_sweeps must be >= 1, got " << o.max_sweeps);
  FMCWNET_REQUIRE(o.newton_iterations >= 1,
                  "refine.newton_iterations must be >= 1, got " << o.newton_iterations);
  FMCWNET_REQUIRE(std::isfinite(o.tolerance_bins) && o.tolerance_bins > 0.0,
                  "refine.tolerance_bins must be positive, got " << o.tolerance_bins);
  FMCWNET_REQUIRE(std::isfinite(o.merge_bins) && o.merge_bins >= 0.0,
                  "refine.merge_bins must be >= 0, got " << o.merge_bins);
  FMCWNET_REQUIRE(!std::isnan(o.min_snr_db), "refine.min_snr_db must not be NaN");
  FMCWNET_REQUIRE(o.threads >= 0, "refine.threads must be >= 0 (0 = all cores), got " << o.threads);
  FMCWNET_REQUIRE(o.max_joint_group >= 0,
                  "refine.max_joint_group must be >= 0 (0 = no limit), got " << o.max_joint_group);
  FMCWNET_REQUIRE(o.extended_sweeps >= 1,
                  "refine.extended_sweeps must be >= 1, got " << o.extended_sweeps);
}

template <typename T>
void refine(CubeView<T> cube, const Waveform& wf, const std::vector<Detection>& initial,
            const RefineOptions& o, RefineResult& res) {
  check_cube(cube, wf, "refine", o.threads);
  check_refine_options(o);
  for (std::size_t i = 0; i < initial.size(); ++i) {
    const Detection& d = initial[i];
    FMCWNET_REQUIRE(std::isfinite(d.range_m) && std::isfinite(d.radial_velocity_mps) &&
                        std::isfinite(d.azimuth_rad),
                    "refine: initial[" << i << "] has a non-finite range, velocity or azimuth");
  }
  const int L = cube.L, P = cube.P, N = cube.N;
  // The fitter (the residual cube among its buffers) and the fit lists are the calling thread's,
  // kept between calls.
  thread_local ToneFitter fit;
  thread_local std::vector<Fit> fits, members;
  thread_local std::vector<int> group, group_size;
  fit.reset(L, P, N, o.remove_chirp_mean, migration_per_doppler(wf), o.threads);
  // The residual starts as the cube in double, its chirp mean removed on the way where the model
  // is projected (section 6.1); its storage kept between frames.
  std::vector<cd>& start = fit.r;  // the calling thread's: the loops run on the pool's threads
  start.resize(cube.size());
  if (o.remove_chirp_mean) {
    remove_chirp_mean(cube.data, start.data(), L, P, N, o.threads);
  } else {
    parallel_for(static_cast<std::size_t>(L) * P, o.threads, [&](std::size_t row) {
      const std::size_t begin = row * static_cast<std::size_t>(N);
      std::copy(cube.data + begin, cube.data + begin + N, start.begin() + begin);
    });
  }

  fits.clear();
  // The group lists grow with the fits only in frames with more than kReservedFits of them.
  group.reserve(std::max(initial.size(), kReservedFits));
  group_size.reserve(std::max(initial.size(), kReservedFits));
  for (const Detection& d : initial) {
    const NormalizedTone t = tone_of_target(wf, d);
    Fit f;
    f.w = {2.0 * kPi * t.fast, P > 1 ? 2.0 * kPi * t.slow : 0.0,
           L > 1 ? 2.0 * kPi * t.spatial : 0.0};
    fits.push_back(f);
  }
  res.detections.clear();
  res.amplitudes.clear();
  res.tones.clear();
  res.snr_db.clear();
  res.noise_power = 0.0;
  res.sweeps = 0;
  res.extended_fits = 0;
  auto tone = [](const Fit& f) {
    return NormalizedTone{f.w[0] / (2.0 * kPi), f.w[1] / (2.0 * kPi), f.w[2] / (2.0 * kPi)};
  };
  double residual = fit.residual_norm();
  long step = 0;  // refits so far (the RELAX bookkeeping's clock)
  auto refine_one = [&](Fit& f) {
    f.refit_step = ++step;
    ++f.refits;
    // The migration term only where another fit overlaps (within 2 bins): a lone sinusoid's fit is
    // unbiased without it (docs/detection.md, "Signal model").
    const bool was_migrating = f.migrating;
    f.migrating = false;
    for (const Fit& g : fits)
      if (&g != &f && bins_apart(tone(f), tone(g), N, P, L) < 2.0) f.migrating = true;
    const Freq old = f.w;
    const Tone previous{f.w, f.a, was_migrating};
    // A fitted sinusoid without the migration term is put back in closed form while it is refitted
    // (the residual is updated once, old and new together, and not at all when nothing changed);
    // otherwise it is put back into the residual first.
    const bool restore = f.fitted && !was_migrating && !f.migrating;
    if (f.fitted && !restore) fit.add(&previous, 1);
    const Eval e = fit.maximize(f.w, o.newton_iterations, o.tolerance_bins, f.migrating,
                                restore ? &previous : nullptr);
    const cd a = e.y_raw / e.g;
    f.g = e.g;
    f.fitted = true;
    // Converged where it was, with an amplitude change worth less than a negligible likelihood
    // gain |da|^2 ||P u||^2 < kNegligibleNoisePowers s2: the residual stays as it is.
    const bool amplitude_changed =
        std::norm(a - f.a) * e.g >= kNegligibleNoisePowers * residual / fit.dof();
    if (restore && f.w == old && !amplitude_changed) return 0.0;
    f.a = a;
    const Tone change[2] = {previous, {f.w, -f.a, f.migrating}};
    residual = restore ? fit.add(change, 2, true) : fit.add(&change[1], 1, true);
    double moved = 0.0;
    for (int i = 0; i < 3; ++i)
      moved = std::max(moved, std::abs(f.w[i] - old[i]) * fit.size(i) / (2.0 * kPi));
    // Moved by more than a hundredth of its own standard deviation (a lone tone's CRB at its fitted
    // integrated SNR rho, sqrt(6 / rho) / (2 pi) bins) or changed its amplitude by more than a
    // negligible gain: it and the fits near it are refitted in the next sweep. Smaller moves (a far
    // fit's sidelobes changing) leave it where it is, at a bias below 1 % of its spread.
    const double rho = f.strength() / std::max(residual / fit.dof(), 1e-300);
    const double settled =
        std::max(o.tolerance_bins, kSettledFraction * std::sqrt(6.0 / rho) / (2.0 * kPi));
    if (moved > settled || amplitude_changed) f.change_step = step;
    return moved;
  };
  auto drop = [&](std::size_t i) {
    const Tone back{fits[i].w, fits[i].a, fits[i].migrating};
    residual = fit.add(&back, 1, true);
    fits.erase(fits.begin() + static_cast<std::ptrdiff_t>(i));
    ++step;
    for (Fit& f : fits) f.change_step = step;  // the residual changed: every fit is refitted
  };
  // From the tracked ||r||^2 (every change of the residual returns it): no pass over the frame.
  auto noise_power = [&] {
    return std::max(residual / std::max(fit.dof(), 1.0), std::numeric_limits<double>::min());
  };
  auto merge_one = [&] {  // drop the weaker of one pair that converged onto the same target
    for (std::size_t i = 0; i < fits.size(); ++i)
      for (std::size_t j = i + 1; j < fits.size(); ++j)
        if (bins_apart(tone(fits[i]), tone(fits[j]), N, P, L) < o.merge_bins) {
          drop(fits[i].strength() < fits[j].strength() ? i : j);
          return true;
        }
    return false;
  };
  auto drop_weakest = [&] {  // drop the weakest fit below the SNR floor
    const double s2 = noise_power();
    std::size_t weakest = fits.size();
    for (std::size_t i = 0; i < fits.size(); ++i)
      if (10.0 * std::log10(std::max(fits[i].strength() / s2, 1e-300)) < o.min_snr_db &&
          (weakest == fits.size() || fits[i].strength() < fits[weakest].strength()))
        weakest = i;
    if (weakest == fits.size()) return false;
    drop(weakest);
    return true;
  };
  // Targets within 2 bins of each other on every axis interact through their main lobes: RELAX
  // converges slowly there and the joint step is needed; farther apart it converges in a few
  // sweeps.
  auto close_pair = [&] {
    for (std::size_t i = 0; i < fits.size(); ++i)
      for (std::size_t j = i + 1; j < fits.size(); ++j)
        if (bins_apart(tone(fits[i]), tone(fits[j]), N, P, L) < 2.0) return true;
    return false;
  };
  // Groups of fits linked by pairs closer than `link_bins` on every axis: group[i] is the first fit
  // of i's group, group_size[i] its size.
  auto link_groups = [&](double link_bins) {
    group.resize(fits.size());
    group_size.assign(fits.size(), 0);
    for (std::size_t i = 0; i < fits.size(); ++i) group[i] = static_cast<int>(i);
    for (std::size_t i = 0; i < fits.size(); ++i)
      for (std::size_t j = i + 1; j < fits.size(); ++j)
        if (bins_apart(tone(fits[i]), tone(fits[j]), N, P, L) < link_bins) {
          const int from = group[j], to = group[i];
          for (int& g : group)
            if (g == from) g = to;
        }
    for (std::size_t i = 0; i < fits.size(); ++i) ++group_size[static_cast<std::size_t>(group[i])];
  };
  // An extended target: a group of more than max_joint_group fits linked within
  // kExtendedLinkBins (its scatterers spread over a few bins; RELAX converges slowly on a model
  // that does not fit it).
  auto mark_extended = [&] {
    link_groups(kExtendedLinkBins);
    for (std::size_t i = 0; i < fits.size(); ++i)
      fits[i].extended = o.max_joint_group > 0 &&
                         group_size[static_cast<std::size_t>(group[i])] > o.max_joint_group;
  };
  // Whether fit i is refitted in this sweep: it never was, or its own sinusoid or one within
  // kInfluenceBins changed since its last refit; an extended target's fits at most extended_sweeps
  // times.
  auto wants_refit = [&](std::size_t i) {
    const Fit& f = fits[i];
    if (f.extended && f.refits >= o.extended_sweeps) return false;
    if (f.refit_step < 0 || f.change_step >= f.refit_step) return true;
    for (std::size_t j = 0; j < fits.size(); ++j)
      if (j != i && fits[j].change_step > f.refit_step &&
          bins_apart(tone(f), tone(fits[j]), N, P, L) < kInfluenceBins)
        return true;
    return false;
  };
  // Rounds of: RELAX sweeps until nothing moves (after each sweep at most one merge or one drop,
  // then sweep again), the joint Gauss-Newton polish, and a last merge / drop check.
  for (std::size_t round = 0; round <= initial.size(); ++round) {
    for (int s = 0; s < o.max_sweeps && !fits.empty(); ++s) {
      ++res.sweeps;
      mark_extended();
      double moved = 0.0;
      const double before = residual;
      for (std::size_t i = 0; i < fits.size(); ++i)
        if (wants_refit(i)) moved = std::max(moved, refine_one(fits[i]));
      const bool negligible =
          s > 0 && before - residual < kNegligibleNoisePowers * residual / fit.dof();
      if (merge_one() || drop_weakest()) continue;
      // Close pairs: the joint step finishes what RELAX converges to slowly.
      if (negligible ||
          moved < (close_pair() ? std::max(o.tolerance_bins, 1e-2) : o.tolerance_bins))
        break;
    }
    // The joint step per group of fits linked by close pairs (fits farther apart are converged by
    // RELAX): its cost grows with the group, not with the frame; none for an extended target (its
    // few sinusoids do not model it: the step would iterate to its limits).
    mark_extended();
    link_groups(2.0);
    for (std::size_t i = 0; i < fits.size(); ++i) {
      if (group_size[i] < 2 || fits[i].extended) continue;
      members.clear();
      for (std::size_t j = 0; j < fits.size(); ++j)
        if (group[j] == static_cast<int>(i)) members.push_back(fits[j]);
      residual = joint_refine(fit, members, 4 * o.newton_iterations, o.tolerance_bins, residual);
      ++step;
      for (std::size_t j = 0, m = 0; j < fits.size(); ++j)
        if (group[j] == static_cast<int>(i)) {
          fits[j] = members[m++];
          fits[j].change_step = step;
        }
    }
    if (!merge_one() && !drop_weakest()) break;
  }
  while (drop_weakest()) continue;
  mark_extended();
  for (const Fit& f : fits) res.extended_fits += f.extended;
  res.noise_power = noise_power();
  // Strongest first, ties in fit order.
  stable_sort_in_place(fits,
                       [](const Fit& a, const Fit& b) { return std::norm(a.a) > std::norm(b.a); });
  for (const Fit& f : fits) {
    auto centred = [](double c) { return c - std::floor(c + 0.5); };
    const double fast = f.w[0] / (2.0 * kPi);
    NormalizedTone t{fast - std::floor(fast), centred(f.w[1] / (2.0 * kPi)),
                     centred(f.w[2] / (2.0 * kPi))};
    Detection d = target_of_tone(wf, t);
    d.power_db = 10.0 * std::log10(std::max(std::norm(f.a), 1e-300));
    res.detections.push_back(d);
    // The model's value at (0, 0, 0): the migration term is centred (fitted or, for a lone fit, the
    // symmetric part a separable fit leaves out), kappa p_c n_c from the origin.
    res.amplitudes.push_back(f.a *
                             std::polar(1.0, fit.kappa(f.w, true) * fit.centre(1) * fit.centre(0)));
    res.tones.push_back(t);
    res.snr_db.push_back(10.0 * std::log10(std::max(f.strength() / res.noise_power, 1e-300)));
  }
}

template <typename T>
RefineResult refine(CubeView<T> cube, const Waveform& wf, const std::vector<Detection>& initial,
                    const RefineOptions& o) {
  RefineResult res;
  refine(cube, wf, initial, o, res);
  return res;
}

template RefineResult refine<float>(CubeView<float>, const Waveform&, const std::vector<Detection>&,
                                    const RefineOptions&);
template RefineResult refine<double>(CubeView<double>, const Waveform&,
                                     const std::vector<Detection>&, const RefineOptions&);
template void refine<float>(CubeView<float>, const Waveform&, const std::vector<Detection>&,
                            const RefineOptions&, RefineResult&);
template void refine<double>(CubeView<double>, const Waveform&, const std::vector<Detection>&,
                             const RefineOptions&, RefineResult&);

}  // namespace fmcwnet::detection
