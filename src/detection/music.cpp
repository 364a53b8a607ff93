#include "fmcwnet/detection/music.hpp"

#include <algorithm>
#include <cmath>

#include "fmcwnet/core/angles.hpp"
#include "fmcwnet/core/error.hpp"
#include "fmcwnet/core/limits.hpp"

namespace fmcwnet::detection {
namespace {

using cd = std::complex<double>;

// sum_{i < n} exp(j 2 pi delta i)
cd dirichlet(double delta, int n) {
  cd s = 0.0;
  for (int i = 0; i < n; ++i) s += cis(delta * i);
  return s;
}

template <typename T>
Cube<T> copy_cube(CubeView<T> v) {
  Cube<T> c(v.L, v.P, v.N);
  std::copy(v.data, v.data + v.size(), c.data.begin());
  return c;
}

}  // namespace

namespace {

// a = (A^H A)^+ A^H y into `out`. Matrices of up to kSmall tones have a fixed capacity (no heap);
// more go through dynamic ones (the calling thread's, kept).
template <typename Mat, typename Vec, typename T>
void solve_tone_amplitudes(CubeView<T> cube, const std::vector<NormalizedTone>& tones, Mat& G,
                           Vec& h, std::vector<cd>& out) {
  const int K = static_cast<int>(tones.size());
  G.resize(K, K);  // A^H A from the separable Dirichlet kernels
  h.resize(K);     // A^H y
  for (int j = 0; j < K; ++j)
    for (int k = 0; k < K; ++k)
      G(j, k) = dirichlet(tones[k].fast - tones[j].fast, cube.N) *
                dirichlet(tones[k].slow - tones[j].slow, cube.P) *
                dirichlet(tones[k].spatial - tones[j].spatial, cube.L);
  thread_local std::vector<cd> e;
  e.resize(cube.N);
  for (int k = 0; k < K; ++k) {
    for (int n = 0; n < cube.N; ++n) e[n] = cis(-tones[k].fast * n);
    cd acc = 0.0;
    for (int l = 0; l < cube.L; ++l)
      for (int p = 0; p < cube.P; ++p) {
        const std::complex<T>* row = &cube(l, p, 0);
        double re = 0.0, im = 0.0;  // sum e[n] y[n], written out (no complex-multiply calls)
        for (int n = 0; n < cube.N; ++n) {
          const double yr = row[n].real(), yi = row[n].imag();
          re += e[n].real() * yr - e[n].imag() * yi;
          im += e[n].real() * yi + e[n].imag() * yr;
        }
        const cd s(re, im);
        acc += s * cis(-(tones[k].slow * p + tones[k].spatial * l));
      }
    h(k) = acc;
  }
  thread_local Eigen::CompleteOrthogonalDecomposition<Mat> cod;  // pseudo-inverse if collinear
  cod.compute(G);
  const Vec a = cod.solve(h);
  out.assign(a.data(), a.data() + K);
}

template <typename T>
void tone_amplitudes(CubeView<T> cube, const std::vector<NormalizedTone>& tones,
                     std::vector<cd>& out) {
  constexpr int kSmall = 8;
  out.clear();
  if (tones.empty()) return;
  if (tones.size() <= kSmall) {
    Eigen::Matrix<cd, Eigen::Dynamic, Eigen::Dynamic, 0, kSmall, kSmall> G;
    Eigen::Matrix<cd, Eigen::Dynamic, 1, 0, kSmall, 1> h;
    solve_tone_amplitudes(cube, tones, G, h, out);
  } else {
    thread_local Eigen::MatrixXcd G;
    thread_local Eigen::VectorXcd h;
    solve_tone_amplitudes(cube, tones, G, h, out);
  }
}

}  // namespace

template <typename T>
std::vector<cd> tone_amplitudes(CubeView<T> cube, const std::vector<NormalizedTone>& tones) {
  std::vector<cd> out;
  tone_amplitudes(cube, tones, out);
  return out;
}

template <typename T>
MusicPeaksResult music_spectrum_peaks(CubeView<T> cube, const MusicWindowOptions& o) {
  MusicPeaksResult r;
  music_spectrum_peaks(cube, o, r);
  return r;
}

template <typename T>
void music_spectrum_peaks(CubeView<T> cube, const MusicWindowOptions& o, MusicPeaksResult& r) {
  FMCWNET_REQUIRE(cube.data != nullptr, "music_spectrum_peaks: empty cube");
  check_subarray(o.subarray, cube.L, cube.P, cube.N, "music_spectrum_peaks");
  check_music_grid(o.subarray, o.grid, "music_spectrum_peaks");
  FMCWNET_REQUIRE(o.max_peaks >= 0,
                  "music_spectrum_peaks: max_peaks must be >= 0, got " << o.max_peaks);

  AutocorrelationOptions ao;
  ao.subarray = o.subarray;
  ao.forward_backward = o.forward_backward;
  ao.threads = o.threads;
  // The autocorrelation, its eigensystem and the subspace in the calling thread's scratch, kept
  // between calls (a stream of frames or windows allocates nothing for them once sized).
  thread_local AutocorrelationResult ac;
  thread_local HermitianEigensystem eig;
  thread_local Eigen::MatrixXcd subspace;  // m x m: Us is its leading K columns
  thread_local std::vector<NormalizedTone> tones;
  thread_local std::vector<SpectrumPeak> peaks;
  thread_local std::vector<cd> amp;
  smoothed_autocorrelation(cube, ao, ac);  // eqs. (16)-(17)
  eig.compute(ac.R);                       // eq. (18)
  r.peaks.clear();
  // at most K < m peaks: room for every K, so that a stream of frames does not grow them
  const std::size_t room = static_cast<std::size_t>(o.subarray.size());
  r.peaks.reserve(room);
  tones.reserve(room);
  amp.reserve(room);
  r.eigenvalues = eig.values();
  r.effective_snapshots = ac.effective_snapshots;
  r.model_order = model_order(eig.values(), ac.effective_snapshots, o.model_order);
  if (o.max_model_order > 0) r.model_order = std::min(r.model_order, o.max_model_order);
  if (r.model_order == 0) return;
  const int m = o.subarray.size();
  if (subspace.rows() != m) subspace.resize(m, m);
  eig.leading_vectors(r.model_order,
                      Eigen::Ref<Eigen::MatrixXcd>(subspace.leftCols(r.model_order)));
  const SubspaceRef Us(subspace.leftCols(r.model_order));
  int count = o.real_sampling ? (r.model_order + 1) / 2 : r.model_order;  // I only: mirrored pairs
  if (o.max_peaks > 0) count = std::min(count, o.max_peaks);
  const int q_end = o.real_sampling && !o.grid.fast_centered ? (o.grid.Q + 1) / 2 : 0;
  // eqs. (20) corrected and (21): the K largest maxima, without storing the spectrum.
  music_peaks(Us, o.subarray, o.grid, count, q_end, o.threads, peaks);

  tones.clear();
  for (const auto& p : peaks) tones.push_back(p.tone);
  tone_amplitudes(cube, tones, amp);
  for (std::size_t i = 0; i < peaks.size(); ++i) {
    MusicPeak mp;
    mp.window_tone = peaks[i].tone;
    mp.tone = o.map.apply(peaks[i].tone);
    mp.spectrum = peaks[i].value;
    mp.amplitude =
        o.real_sampling ? 2.0 * amp[i] : amp[i];  // I = Re(a e^{j...}): half in each mirror
    r.peaks.push_back(mp);
  }
}

void check_music_grid(const Subarray& s, const Grid& grid, const char* where) {
  check_grid(grid, where);
  FMCWNET_REQUIRE(s.L1 > 1 || grid.Q == 1,
                  where << ": grid.Q must be 1 when subarray.L1 is 1 (no range aperture)");
  FMCWNET_REQUIRE(s.L2 > 1 || grid.G == 1,
                  where << ": grid.G must be 1 when subarray.L2 is 1 (no Doppler aperture)");
  FMCWNET_REQUIRE(s.L3 > 1 || grid.W == 1,
                  where << ": grid.W must be 1 when subarray.L3 is 1 (no azimuth aperture)");
  // The EVD of the (L1 L2 L3)^2 autocorrelation matrix costs (L1 L2 L3)^3: bounded here.
  FMCWNET_REQUIRE_AT(double(s.L1) * double(s.L2) * double(s.L3) <= kMaxSubarraySamples, "estimator",
                     InvalidInput::kNoIndex, "subarray",
                     "L1 * L2 * L3 = " << double(s.L1) * double(s.L2) * double(s.L3)
                                       << " exceeds the limit of " << kMaxSubarraySamples);
  FMCWNET_REQUIRE(s.size() >= 2, where << ": the sub-array L1*L2*L3 must hold at least 2 samples");
}

MusicOptions choi2018_estimator() {
  MusicOptions o;
  o.subarray = {8, 8, 2};
  o.grid = {512, 128, 64};
  o.clutter = ClutterMitigation::kSubspace;
  return o;
}

void check_music_options(const Waveform& w, const MusicOptions& o) {
  w.validate();
  check_subarray(o.subarray, w.elements(), w.chirps_per_frame, w.samples_per_chirp, "estimator");
  check_music_grid(o.subarray, o.grid, "estimator");
  FMCWNET_REQUIRE(o.model_order.rule != OrderRule::kFixed ||
                      (o.model_order.fixed >= 1 && o.model_order.fixed < o.subarray.size()),
                  "estimator.model_order: a fixed K must be in [1, L1*L2*L3 - 1 = "
                      << o.subarray.size() - 1 << "], got " << o.model_order.fixed);
  FMCWNET_REQUIRE(o.clutter == ClutterMitigation::kNone || w.chirps_per_frame >= 2,
                  "estimator.clutter needs at least 2 chirps per frame");
  FMCWNET_REQUIRE(o.threads >= 0,
                  "estimator.threads must be >= 0 (0 = all cores), got " << o.threads);
}

template <typename T>
void check_music_input(CubeView<T> cube, const Waveform& w, const MusicOptions& o) {
  check_music_options(w, o);
  FMCWNET_REQUIRE(cube.data != nullptr, "cube is empty");
  FMCWNET_REQUIRE(
      cube.L == w.elements() && cube.P == w.chirps_per_frame && cube.N == w.samples_per_chirp,
      "cube shape (" << cube.L << ", " << cube.P << ", " << cube.N
                     << ") does not match the waveform (rx, "
                     << "chirps_per_frame, samples_per_chirp) = (" << w.elements() << ", "
                     << w.chirps_per_frame << ", " << w.samples_per_chirp << ")");
  for (std::size_t i = 0; i < cube.size(); ++i)
    FMCWNET_REQUIRE(std::isfinite(cube.data[i].real()) && std::isfinite(cube.data[i].imag()),
                    "cube has a non-finite sample at flat index " << i);
}

template <typename T>
MusicSpectrumResult music_frame_spectrum(CubeView<T> cube, const Waveform& w, const MusicOptions& o,
                                         bool direct) {
  check_music_input(cube, w, o);
  const Cube<T> data = o.clutter == ClutterMitigation::kNone
                           ? copy_cube(cube)
                           : mitigate_clutter(cube, ClutterOptions{o.clutter, 0.0, o.threads}).cube;
  AutocorrelationOptions ao;
  ao.subarray = o.subarray;
  ao.forward_backward = o.forward_backward;
  ao.threads = o.threads;
  const AutocorrelationResult ac = smoothed_autocorrelation(data.view(), ao);
  const HermitianEigensystem eig(ac.R);
  MusicSpectrumResult r;
  r.eigenvalues = eig.values();
  r.model_order = model_order(eig.values(), ac.effective_snapshots, o.model_order);
  r.signal_subspace = eig.leading_vectors(r.model_order);
  Grid grid = o.grid;
  grid.fast_centered = false;
  r.spectrum = direct ? music_spectrum_direct(r.signal_subspace, o.subarray, grid, o.threads)
                      : music_spectrum(r.signal_subspace, o.subarray, grid, o.threads);
  return r;
}

#define FMCWNET_MUSIC_INSTANTIATE(T)                                                             \
  template std::vector<cd> tone_amplitudes(CubeView<T>, const std::vector<NormalizedTone>&);     \
  template MusicPeaksResult music_spectrum_peaks(CubeView<T>, const MusicWindowOptions&);        \
  template void music_spectrum_peaks(CubeView<T>, const MusicWindowOptions&, MusicPeaksResult&); \
  template void check_music_input(CubeView<T>, const Waveform&, const MusicOptions&);            \
  template MusicSpectrumResult music_frame_spectrum(CubeView<T>, const Waveform&,                \
                                                    const MusicOptions&, bool);
FMCWNET_MUSIC_INSTANTIATE(float)
FMCWNET_MUSIC_INSTANTIATE(double)
#undef FMCWNET_MUSIC_INSTANTIATE

}  // namespace fmcwnet::detection
