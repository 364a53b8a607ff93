#include "fmcwnet/detection/range_doppler.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

#include "core/parallel.hpp"
#include "detection/dft.hpp"
#include "fmcwnet/core/angles.hpp"
#include "fmcwnet/core/error.hpp"

namespace fmcwnet::detection {
namespace {

using cd = std::complex<double>;

double sum(const std::vector<double>& v, bool squares) {
  double s = 0.0;
  for (double x : v) s += squares ? x * x : x;
  return s;
}

// Parabola vertex through (-1, a), (0, b), (1, c), clamped to half a cell.
double vertex(double a, double b, double c) {
  const double den = a - 2.0 * b + c;
  if (!(den < 0.0)) return 0.0;
  return std::clamp(0.5 * (a - c) / den, -0.5, 0.5);
}

// Jacobsen's estimator with Candan's correction over the elements: delta = tan(pi/n)/(pi/n) *
// Re(sum (X[-1] - X[+1]) conj(D)) / sum |D|^2, D = 2 X[0] - X[-1] - X[+1].
template <typename Get>
double jacobsen(int elements, int n, Get get) {
  double num = 0.0, den = 0.0;
  for (int l = 0; l < elements; ++l) {
    const cd xm = get(l, -1), x0 = get(l, 0), xp = get(l, 1);
    const cd d = 2.0 * x0 - xm - xp;
    num += std::real((xm - xp) * std::conj(d));
    den += std::norm(d);
  }
  if (!(den > 0.0)) return 0.0;
  const double u = kPi / n;
  return std::clamp(std::tan(u) / u * num / den, -0.5, 0.5);
}

// Branch-free (vectorised) scan of the exponent bits: all ones is an infinity or a NaN.
template <typename T>
bool all_finite(CubeView<T> cube, int threads) {
  using Bits = std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>;
  constexpr Bits exponent =
      static_cast<Bits>(sizeof(T) == 4 ? 0x7f800000ull : 0x7ff0000000000000ull);
  const std::size_t n = 2 * cube.size();
  const unsigned char* bytes = reinterpret_cast<const unsigned char*>(cube.data);
  // In a fixed number of parts on the pool (nested in a parallel loop: serially), each its own
  // flag.
  constexpr std::size_t kParts = 8;
  Bits bad[kParts] = {};
  parallel_for(kParts, threads, [&](std::size_t part) {
    const std::size_t end = n / kParts * (part + 1) + (part + 1 == kParts ? n % kParts : 0);
    Bits b = 0;
    for (std::size_t i = n / kParts * part; i < end; ++i) {
      Bits v;
      std::memcpy(&v, bytes + i * sizeof(T), sizeof(T));
      b |= static_cast<Bits>((v & exponent) == exponent);
    }
    bad[part] = b;
  });
  Bits any = 0;
  for (Bits b : bad) any |= b;
  return any == 0;
}

}  // namespace

std::vector<double> window_coefficients(Window window, int n) {
  FMCWNET_REQUIRE(n >= 1, "window length must be at least 1, got " << n);
  std::vector<double> w(n, 1.0);
  if (n == 1) return w;
  for (int i = 0; i < n; ++i) {
    const double x = 2.0 * kPi * i / (n - 1);
    switch (window) {
      case Window::kRectangular:
        break;
      case Window::kHann:
        w[i] = 0.5 - 0.5 * std::cos(x);
        break;
      case Window::kHamming:
        w[i] = 0.54 - 0.46 * std::cos(x);
        break;
      case Window::kBlackman:
        w[i] = 0.42 - 0.5 * std::cos(x) + 0.08 * std::cos(2.0 * x);
        break;
    }
  }
  return w;
}

template <typename T>
void check_cube(CubeView<T> cube, const Waveform& w, const char* where, int threads) {
  w.validate();
  FMCWNET_REQUIRE(cube.data != nullptr || cube.size() == 0, where << ": cube has no data");
  FMCWNET_REQUIRE(
      cube.L == w.elements() && cube.P == w.chirps_per_frame && cube.N == w.samples_per_chirp,
      where << ": cube shape (" << cube.L << ", " << cube.P << ", " << cube.N
            << ") does not match the waveform (rx, chirps_per_frame, samples_per_chirp) = ("
            << w.elements() << ", " << w.chirps_per_frame << ", " << w.samples_per_chirp << ")");
  if (all_finite(cube, threads)) return;  // the sample is located only on failure
  for (std::size_t i = 0; i < cube.size(); ++i) {
    const std::complex<T> y = cube.data[i];
    if (!std::isfinite(y.real()) || !std::isfinite(y.imag())) {
      const std::size_t n = i % cube.N, p = (i / cube.N) % cube.P, l = i / (cube.N * cube.P);
      FMCWNET_REQUIRE(
          false, where << ": cube sample (" << l << ", " << p << ", " << n << ") is not finite");
    }
  }
}

void check_range_doppler_options(const RangeDopplerOptions& o) {
  FMCWNET_REQUIRE(o.range_padding >= 1 && o.range_padding <= 64,
                  "range_doppler.range_padding must be in [1, 64], got " << o.range_padding);
  FMCWNET_REQUIRE(o.doppler_padding >= 1 && o.doppler_padding <= 64,
                  "range_doppler.doppler_padding must be in [1, 64], got " << o.doppler_padding);
}

template <typename T>
RangeDopplerMap range_doppler_map(CubeView<T> cube, const Waveform& w,
                                  const RangeDopplerOptions& o) {
  RangeDopplerMap map;
  range_doppler_map(cube, w, o, map);
  return map;
}

template <typename T>
void range_doppler_map(CubeView<T> cube, const Waveform& w, const RangeDopplerOptions& o,
                       RangeDopplerMap& map) {
  check_cube(cube, w, "range_doppler_map");
  check_range_doppler_options(o);
  const int L = cube.L, P = cube.P, N = cube.N;
  const int Nf = N * o.range_padding, Pf = P * o.doppler_padding;
  const std::size_t plane = static_cast<std::size_t>(Pf) * Nf;

  // Windows and gains: made once per layout (a stream reuses them).
  const bool same = map.elements == L && map.doppler_bins == Pf && map.range_bins == Nf &&
                    map.range_window.size() == static_cast<std::size_t>(N) &&
                    map.doppler_window.size() == static_cast<std::size_t>(P) &&
                    map.options.range_window == o.range_window &&
                    map.options.doppler_window == o.doppler_window;
  map.elements = L;
  map.doppler_bins = Pf;
  map.range_bins = Nf;
  map.valid_range_bins = w.sampling == Sampling::kComplex ? Nf : Nf / 2;
  map.options = o;
  if (!same) {
    map.range_window = window_coefficients(o.range_window, N);
    map.doppler_window = window_coefficients(o.doppler_window, P);
    map.coherent_gain = sum(map.range_window, false) * sum(map.doppler_window, false);
    map.noise_gain = sum(map.range_window, true) * sum(map.doppler_window, true);
  }

  // Rows p < P of each element's plane: windowed, zero-padded samples of the cube, with the mean
  // over chirps removed first (section 6.1) when asked; rows written in memory order. fftshift
  // along Doppler (row m <- FFT bin (m - P_fft/2) mod P_fft) is the input times (-1)^p for an even
  // P_fft (folded into the window's sign, exact), else a rotation of the rows.
  // Elements in parallel on the current pool (a Detector's own inside process()).
  map.spectrum.resize(static_cast<std::size_t>(L) * plane);
  map.chirp_mean.resize(static_cast<std::size_t>(L) * N);
  map.windowed.resize(static_cast<std::size_t>(L) * P * Nf);
  const bool modulate = Pf % 2 == 0;
  parallel_for(static_cast<std::size_t>(L), 0, [&](std::size_t element) {
    const int l = static_cast<int>(element);
    cd* base = &map.spectrum[l * plane];
    cd* mean = &map.chirp_mean[l * N];
    cd* rows = &map.windowed[static_cast<std::size_t>(l) * P * Nf];
    std::fill(mean, mean + N, cd(0.0));
    if (o.remove_chirp_mean) {
      for (int p = 0; p < P; ++p) {
        const std::complex<T>* x = &cube(l, p, 0);
        for (int n = 0; n < N; ++n) mean[n] += cd(x[n]);
      }
      for (int n = 0; n < N; ++n) mean[n] /= static_cast<double>(P);
    }
    for (int p = 0; p < P; ++p) {
      const std::complex<T>* x = &cube(l, p, 0);
      cd* row = rows + static_cast<std::size_t>(p) * Nf;
      const double wd = modulate && p % 2 ? -map.doppler_window[p] : map.doppler_window[p];
      for (int n = 0; n < N; ++n) row[n] = (cd(x[n]) - mean[n]) * (wd * map.range_window[n]);
      std::fill(row + N, row + Nf, cd(0.0));
    }
    std::fill(base + static_cast<std::size_t>(P) * Nf, base + plane, cd(0.0));
    // range FFT of the P rows into the plane (out of place: dft.hpp)
    dft_batch(rows, base, Nf, P, 1, Nf, DftDirection::kForward);
    dft_batch(base, Pf, Nf, Nf, 1, DftDirection::kForward);  // Doppler FFT of the N_fft columns
    if (!modulate)
      std::rotate(base, base + static_cast<std::size_t>(Pf - Pf / 2) * Nf, base + plane);
  });
  map.power.resize(plane);
  const double* spectrum = reinterpret_cast<const double*>(map.spectrum.data());
  // |X|^2 summed over the elements, in element order; cells in blocks on the pool (each cell its
  // own sum: the same bits on any thread count).
  constexpr std::size_t kBlock = 4096;
  parallel_for((plane + kBlock - 1) / kBlock, 0, [&](std::size_t b) {
    const std::size_t end = std::min(plane, (b + 1) * kBlock);
    for (std::size_t i = b * kBlock; i < end; ++i) {
      double s = 0.0;
      for (int l = 0; l < L; ++l) {
        const double* x = spectrum + 2 * (l * plane + i);
        s += x[0] * x[0] + x[1] * x[1];
      }
      map.power[i] = s;
    }
  });
}

FractionalCell interpolate_peak(const RangeDopplerMap& map, int m, int k) {
  FMCWNET_REQUIRE(m >= 0 && m < map.doppler_bins && k >= 0 && k < map.valid_range_bins,
                  "interpolate_peak: cell (" << m << ", " << k << ") is outside the map");
  const int Pf = map.doppler_bins;
  auto wrap_m = [Pf](int i) { return ((i % Pf) + Pf) % Pf; };
  FractionalCell c{static_cast<double>(m), static_cast<double>(k)};
  const bool rect_r =
      map.options.range_window == Window::kRectangular && map.options.range_padding == 1;
  const bool rect_d =
      map.options.doppler_window == Window::kRectangular && map.options.doppler_padding == 1;
  const double tiny = std::numeric_limits<double>::min();
  auto lp = [&](int mm, int kk) { return std::log(std::max(map.power_at(wrap_m(mm), kk), tiny)); };
  if (k > 0 && k + 1 < map.valid_range_bins) {
    c.range_index += rect_r ? jacobsen(map.elements, map.range_bins,
                                       [&](int l, int d) { return map.at(l, m, k + d); })
                            : vertex(lp(m, k - 1), lp(m, k), lp(m, k + 1));
  }
  if (Pf >= 3) {
    c.doppler_index += rect_d ? jacobsen(map.elements, Pf,
                                         [&](int l, int d) { return map.at(l, wrap_m(m + d), k); })
                              : vertex(lp(m - 1, k), lp(m, k), lp(m + 1, k));
  }
  return c;
}

double phase_comparison_cycles(const RangeDopplerMap& map, int m, int k) {
  cd acc(0.0);
  for (int l = 0; l + 1 < map.elements; ++l)
    acc += map.at(l + 1, m, k) * std::conj(map.at(l, m, k));
  return acc == cd(0.0) ? 0.0 : std::arg(acc) / (2.0 * kPi);
}

template void check_cube<float>(CubeView<float>, const Waveform&, const char*, int);
template void check_cube<double>(CubeView<double>, const Waveform&, const char*, int);
template RangeDopplerMap range_doppler_map<float>(CubeView<float>, const Waveform&,
                                                  const RangeDopplerOptions&);
template RangeDopplerMap range_doppler_map<double>(CubeView<double>, const Waveform&,
                                                   const RangeDopplerOptions&);
template void range_doppler_map<float>(CubeView<float>, const Waveform&, const RangeDopplerOptions&,
                                       RangeDopplerMap&);
template void range_doppler_map<double>(CubeView<double>, const Waveform&,
                                        const RangeDopplerOptions&, RangeDopplerMap&);

}  // namespace fmcwnet::detection
