#include "fmcwnet/detection/zoom.hpp"

#include <algorithm>
#include <cmath>

#include "fmcwnet/core/angles.hpp"
#include "fmcwnet/core/error.hpp"

namespace fmcwnet::detection {
namespace {

using cd = std::complex<double>;

// Mixed taps h[t] exp(-j 2 pi nu t) and the per-output phase exp(-j 2 pi nu m D).
struct MixedFilter {
  std::vector<cd> taps, phase;
};
void mixed_filter(const std::vector<double>& h, const Decimation& d, double nu, MixedFilter& f) {
  f.taps.clear();
  f.phase.clear();
  for (std::size_t t = 0; t < h.size(); ++t)
    f.taps.push_back(h[t] * std::polar(1.0, -2.0 * kPi * nu * double(t)));
  for (int m = 0; m < d.outputs; ++m) {
    const double c = nu * m * d.factor;
    f.phase.push_back(std::polar(1.0, -2.0 * kPi * (c - std::round(c))));
  }
}

// lowpass_taps(D, A), computed once per (D, A) a thread asks for (a window stream asks for the
// same two filters frame after frame; the Bessel functions are not recomputed).
const std::vector<double>& cached_lowpass_taps(int D, double A) {
  struct Entry {
    int D;
    double A;
    std::vector<double> h;
  };
  thread_local std::vector<Entry> cache;
  for (const Entry& e : cache)
    if (e.D == D && e.A == A) return e.h;
  if (cache.size() >= 8) cache.erase(cache.begin());  // bounded: a few plans per thread
  cache.push_back({D, A, lowpass_taps(D, A)});
  return cache.back().h;
}

}  // namespace

int lowpass_length(int D, double A) {
  FMCWNET_REQUIRE(D >= 1, "zoom decimation must be >= 1, got " << D);
  FMCWNET_REQUIRE(std::isfinite(A) && A >= 21.0 && A <= 150.0,
                  "zoom.stopband_db must be in [21, 150], got " << A);
  if (D == 1) return 1;
  const double df = 0.5 / D;  // Kaiser's estimate for a transition 1/(4D) .. 3/(4D)
  const int T = static_cast<int>(std::ceil((A - 7.95) / (2.285 * 2.0 * kPi * df))) + 1;
  return T % 2 == 0 ? T + 1 : T;
}

std::vector<double> lowpass_taps(int D, double A) {
  const int T = lowpass_length(D, A);
  if (D == 1) return {1.0};
  const double fc = 0.5 / D;  // cut-off between passband 1/(4D) and stopband 3/(4D)
  const double beta =
      A > 50.0 ? 0.1102 * (A - 8.7) : 0.5842 * std::pow(A - 21.0, 0.4) + 0.07886 * (A - 21.0);
  const double c = 0.5 * (T - 1), i0 = std::cyl_bessel_i(0.0, beta);
  std::vector<double> h(T);
  double sum = 0.0;
  for (int t = 0; t < T; ++t) {
    const double x = t - c, r = x / c;
    const double sinc = x == 0.0 ? 1.0 : std::sin(2.0 * kPi * fc * x) / (2.0 * kPi * fc * x);
    sum += h[t] =
        2.0 * fc * sinc * std::cyl_bessel_i(0.0, beta * std::sqrt(std::max(0.0, 1.0 - r * r))) / i0;
  }
  for (double& x : h) x /= sum;
  return h;
}

Decimation decimation(int samples, int D, double A) {
  Decimation d;
  d.factor = D;
  d.taps = lowpass_length(D, A);
  d.outputs = d.taps <= samples ? (samples - d.taps) / D + 1 : 0;
  return d;
}

ZoomPlan plan_zoom(int N, int P, int L, const MusicOptions& e, const ZoomOptions& o) {
  const Subarray& s = e.subarray;
  FMCWNET_REQUIRE(o.range_decimation >= 0 && o.doppler_decimation >= 0,
                  "zoom decimations must be >= 0 (0 = automatic)");
  FMCWNET_REQUIRE(std::isfinite(o.snapshot_ratio) && o.snapshot_ratio > 0.0,
                  "zoom.snapshot_ratio must be positive, got " << o.snapshot_ratio);
  check_subarray(s, L, P, N, "zoom");
  auto checked = [&](int samples, int D, int sub, const char* axis) {
    const Decimation d = decimation(samples, D, o.stopband_db);
    FMCWNET_REQUIRE(d.outputs >= sub,
                    "zoom." << axis << " " << D << " leaves " << d.outputs << " of " << samples
                            << " samples, fewer than the sub-array (" << sub << ")");
    return d;
  };
  if (o.range_decimation > 0 && o.doppler_decimation > 0)
    return {checked(N, o.range_decimation, s.L1, "range_decimation"),
            checked(P, o.doppler_decimation, s.L2, "doppler_decimation")};
  const double need =
      o.snapshot_ratio * s.size() / ((L - s.L3 + 1) * (e.forward_backward ? 2.0 : 1.0));
  ZoomPlan best{decimation(N, 1, o.stopband_db), decimation(P, 1, o.stopband_db)};
  double best_aperture = -1.0;
  const int r_lo = o.range_decimation > 0 ? o.range_decimation : 1;
  const int r_hi = o.range_decimation > 0 ? o.range_decimation : std::max(1, N / s.L1);
  const int d_lo = o.doppler_decimation > 0 ? o.doppler_decimation : 1;
  const int d_hi = o.doppler_decimation > 0 ? o.doppler_decimation : std::max(1, P / s.L2);
  for (int dr = r_lo; dr <= r_hi; ++dr) {
    const Decimation f = decimation(N, dr, o.stopband_db);
    if (f.outputs < s.L1) continue;
    for (int dd = d_lo; dd <= d_hi; ++dd) {
      const Decimation g = decimation(P, dd, o.stopband_db);
      if (g.outputs < s.L2) continue;
      const double snapshots = static_cast<double>(f.outputs - s.L1 + 1) * (g.outputs - s.L2 + 1);
      const double aperture =
          (static_cast<double>(s.L1) * dr / N) * (static_cast<double>(s.L2) * dd / P);
      if (snapshots >= need && aperture > best_aperture) {
        best = {f, g};
        best_aperture = aperture;
      }
    }
  }
  if (o.range_decimation > 0) best.fast = checked(N, o.range_decimation, s.L1, "range_decimation");
  if (o.doppler_decimation > 0)
    best.slow = checked(P, o.doppler_decimation, s.L2, "doppler_decimation");
  return best;
}

template <typename T>
ZoomWindow zoom_window(CubeView<T> cube, const NormalizedTone& centre, const Decimation& fd,
                       const Decimation& sd, double A) {
  ZoomWindow w;
  zoom_window(cube, centre, fd, sd, A, w);
  return w;
}

template <typename T>
void zoom_window(CubeView<T> cube, const NormalizedTone& centre, const Decimation& fd,
                 const Decimation& sd, double A, ZoomWindow& w) {
  FMCWNET_REQUIRE(cube.data != nullptr, "zoom_window: empty cube");
  FMCWNET_REQUIRE(
      fd.outputs >= 1 && (fd.outputs - 1) * fd.factor + fd.taps <= cube.N,
      "zoom_window: the fast-time decimation does not fit the " << cube.N << " samples");
  FMCWNET_REQUIRE(sd.outputs >= 1 && (sd.outputs - 1) * sd.factor + sd.taps <= cube.P,
                  "zoom_window: the chirp decimation does not fit the " << cube.P << " chirps");
  const int L = cube.L, P = cube.P, N1 = fd.outputs, P1 = sd.outputs;
  const int span = (N1 - 1) * fd.factor + fd.taps;  // the fast-time samples the outputs read
  // The filters, the mixer and the intermediate (L, P, N1) array: this thread's scratch, kept.
  thread_local MixedFilter sf;
  thread_local std::vector<T> taps2, mixer, mixed;
  thread_local std::vector<cd> tmp;
  mixed_filter(cached_lowpass_taps(sd.factor, A), sd, centre.slow, sf);
  // (after the chirps' taps: a cache entry's reference lasts until the cache next grows)
  const std::vector<double>& h = cached_lowpass_taps(fd.factor, A);
  FMCWNET_REQUIRE(
      static_cast<int>(h.size()) == fd.taps && static_cast<int>(sf.taps.size()) == sd.taps,
      "zoom_window: decimation plans do not match stopband_db");
  // Fast time: (L, P, N) -> (L, P, N1), in the frame's precision T (float frames: float mixer, taps
  // and sums, rounding 1e-4 below the window's own noise; the zoom accuracy study on complex64
  // frames, docs/detection-accuracy.md section 6, is the check). Each row is mixed down to the
  // object, y[n] = x[n] exp(-j 2 pi nu n), then low-pass filtered and decimated by the real taps:
  // out[m] = sum_t h[t] y[mD + t]: the mixed taps' sum, h[t] exp(-j 2 pi nu t) x[mD + t] times
  // exp(-j 2 pi nu mD), at half the multiplications.
  mixer.resize(2 * static_cast<std::size_t>(span));
  {
    // exp(-j 2 pi nu n) in blocks: a polar per block start and per in-block offset (the phase of
    // nu n reduced to a turn first: exact for any row length).
    constexpr int kBlock = 64;
    cd step[kBlock];
    for (int k = 0; k < kBlock; ++k) step[k] = std::polar(1.0, -2.0 * kPi * centre.fast * k);
    for (int n0 = 0; n0 < span; n0 += kBlock) {
      const double c = centre.fast * n0;
      const cd base = std::polar(1.0, -2.0 * kPi * (c - std::round(c)));
      for (int k = 0; k < kBlock && n0 + k < span; ++k) {
        const cd e = base * step[k];
        mixer[2 * (n0 + k)] = static_cast<T>(e.real());
        mixer[2 * (n0 + k) + 1] = static_cast<T>(e.imag());
      }
    }
  }
  taps2.resize(2 * static_cast<std::size_t>(fd.taps));  // h[t] for the real and imaginary parts
  for (int t = 0; t < fd.taps; ++t) taps2[2 * t] = taps2[2 * t + 1] = static_cast<T>(h[t]);
  mixed.resize(2 * static_cast<std::size_t>(span));
  tmp.resize(static_cast<std::size_t>(L) * P * N1);
  for (int l = 0; l < L; ++l)
    for (int p = 0; p < P; ++p) {
      // Real arithmetic (no NaN checks in the products).
      const T* x = reinterpret_cast<const T*>(&cube(l, p, 0));
      const T* e = mixer.data();
      T* y = mixed.data();
      for (int n = 0; n < span; ++n) {
        y[2 * n] = x[2 * n] * e[2 * n] - x[2 * n + 1] * e[2 * n + 1];
        y[2 * n + 1] = x[2 * n] * e[2 * n + 1] + x[2 * n + 1] * e[2 * n];
      }
      cd* out = &tmp[(static_cast<std::size_t>(l) * P + p) * N1];
      const int len = 2 * fd.taps;
      for (int m = 0; m < N1; ++m) {
        const T* ym = y + 2 * static_cast<std::size_t>(m) * fd.factor;
        const T* hh = taps2.data();
        // kLanes independent partial sums added in lane order (the loop vectorises without
        // reassociation; the same sum on any thread count): even lanes hold the real part. 64
        // bytes of lanes: one AVX-512 register (two AVX2 ones); fewer let the compiler vectorise
        // across iterations and add the halves lane by lane.
        constexpr int kLanes = 64 / sizeof(T);
        T sum[kLanes] = {};
        int u = 0;
        for (; u + kLanes <= len; u += kLanes)
          for (int j = 0; j < kLanes; ++j) sum[j] += hh[u + j] * ym[u + j];
        for (int j = 0; u < len; ++u, ++j) sum[j] += hh[u] * ym[u];
        double re = 0.0, im = 0.0;
        for (int j = 0; j < kLanes; j += 2) {
          re += static_cast<double>(sum[j]);
          im += static_cast<double>(sum[j + 1]);
        }
        out[m] = cd(re, im);
      }
    }
  // Chirps: (L, P, N1) -> (L, P1, N1).
  w.cube.L = L;
  w.cube.P = P1;
  w.cube.N = N1;
  w.cube.data.assign(static_cast<std::size_t>(L) * P1 * N1, cd(0.0));
  for (int l = 0; l < L; ++l)
    for (int m = 0; m < P1; ++m) {
      cd* out = &w.cube(l, m, 0);
      for (int t = 0; t < sd.taps; ++t) {
        const cd c = sf.taps[t] * sf.phase[m];
        const cd* in = &tmp[(static_cast<std::size_t>(l) * P + m * sd.factor + t) * N1];
        for (int n = 0; n < N1; ++n) out[n] += c * in[n];
      }
    }
  w.map.offset = {centre.fast, centre.slow, 0.0};
  w.map.scale = {1.0 / fd.factor, 1.0 / sd.factor, 1.0};
  w.fast_passband = fd.factor > 1 ? 0.25 : 0.5;
  w.slow_passband = sd.factor > 1 ? 0.25 : 0.5;
}

#define FMCWNET_ZOOM_INSTANTIATE(T)                                                      \
  template ZoomWindow zoom_window(CubeView<T>, const NormalizedTone&, const Decimation&, \
                                  const Decimation&, double);                            \
  template void zoom_window(CubeView<T>, const NormalizedTone&, const Decimation&,       \
                            const Decimation&, double, ZoomWindow&);
FMCWNET_ZOOM_INSTANTIATE(float)
FMCWNET_ZOOM_INSTANTIATE(double)
#undef FMCWNET_ZOOM_INSTANTIATE

}  // namespace fmcwnet::detection
