// MUSIC engine speed on the reference configuration (docs/detection.md): the preset radar with
// N = 256 samples per chirp (the first 20.48 us of the ramp at 12.5 MHz: 7.5 m bins, 1.9 km), P =
// 64 chirps, L = 2 elements; sub-array L1 = L2 = 8, L3 = 2 (m = 128); grid 512 x 128 x 64;
// complex64 cube; two targets (300 m / 10 deg / +4 m/s, 700 m / -15 deg / -6 m/s) at 0 dB per
// sample. Counters report accuracy beside the time; the frame is compared with its own duration P
// T_PRI.
#include <benchmark/benchmark.h>

#include <fmcwnet/detection.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace fmcwnet::detection {
namespace {

Waveform reference_waveform() {
  Waveform w = choi2018_waveform();
  w.samples_per_chirp = 256;
  w.required_max_range_m.reset();
  return w;
}

std::vector<Scatterer> reference_targets() {
  Scatterer a, b;
  a.range_m = 300.0;
  a.azimuth_rad = deg_to_rad(10.0);
  a.radial_velocity_mps = 4.0;
  a.snr_db = 0.0;
  b.range_m = 700.0;
  b.azimuth_rad = deg_to_rad(-15.0);
  b.radial_velocity_mps = -6.0;
  b.snr_db = 0.0;
  return {a, b};
}

const CubeF& reference_cube() {
  static const CubeF cube = [] {
    SimulationOptions o;
    o.targets = reference_targets();
    o.seed = 2024;
    return cube_cast<float>(simulate_frame(reference_waveform(), o).cube);
  }();
  return cube;
}

MusicOptions reference_options(int threads) {  // the preset's estimator without clutter mitigation
  MusicOptions o = choi2018_estimator();
  o.clutter = ClutterMitigation::kNone;
  o.threads = threads;
  return o;
}

const Eigen::MatrixXcd& reference_subspace() {
  static const Eigen::MatrixXcd Us = [] {
    AutocorrelationOptions ao;
    ao.subarray = reference_options(0).subarray;
    return hermitian_eig(smoothed_autocorrelation(reference_cube().view(), ao).R)
        .vectors.leftCols(2)
        .eval();
  }();
  return Us;
}

// range(0): threads; range(1): 0 = kStructured (default), 1 = kHermitianProduct (rankUpdate).
void BM_Autocorrelation(benchmark::State& state) {
  AutocorrelationOptions ao;
  ao.subarray = reference_options(0).subarray;
  ao.threads = static_cast<int>(state.range(0));
  ao.method = state.range(1) == 0 ? AutocorrelationMethod::kStructured
                                  : AutocorrelationMethod::kHermitianProduct;
  std::int64_t snapshots = 0;
  for (auto _ : state) {
    const AutocorrelationResult r = smoothed_autocorrelation(reference_cube().view(), ao);
    snapshots = r.snapshots;
    benchmark::DoNotOptimize(r.R.data());
  }
  state.counters["snapshots"] = static_cast<double>(snapshots);
  state.counters["m"] = ao.subarray.size();
}
BENCHMARK(BM_Autocorrelation)
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->ArgNames({"threads", "hermitian_product"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The pipeline's EVD: tridiagonalization, eigenvalues, MDL, the K leading eigenvectors.
void BM_Eig(benchmark::State& state) {
  AutocorrelationOptions ao;
  ao.subarray = reference_options(0).subarray;
  const AutocorrelationResult ac = smoothed_autocorrelation(reference_cube().view(), ao);
  int K = 0;
  for (auto _ : state) {
    const HermitianEigensystem e(ac.R);
    K = mdl_order(e.values(), ac.effective_snapshots);
    const Eigen::MatrixXcd Us = e.leading_vectors(K);
    benchmark::DoNotOptimize(Us.data());
  }
  state.counters["mdl_K"] = K;
}
BENCHMARK(BM_Eig)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_SpectrumFast(benchmark::State& state) {
  const MusicOptions o = reference_options(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    const Spectrum s = music_spectrum(reference_subspace(), o.subarray, o.grid, o.threads);
    benchmark::DoNotOptimize(s.values.data());
  }
  state.counters["grid_points"] = static_cast<double>(o.grid.size());
}
BENCHMARK(BM_SpectrumFast)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// The reference evaluation; counters: the largest relative difference from the fast one over the
// grid and the speed ratio direct / fast (the fast one timed in the same run, best of 5).
void BM_SpectrumDirect(benchmark::State& state) {
  const MusicOptions o = reference_options(static_cast<int>(state.range(0)));
  double worst = 0.0, direct_s = 0.0, fast_s = 1e300;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const Spectrum s = music_spectrum_direct(reference_subspace(), o.subarray, o.grid, o.threads);
    direct_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    benchmark::DoNotOptimize(s.values.data());
    state.PauseTiming();
    for (int rep = 0; rep < 5; ++rep) {
      const auto t1 = std::chrono::steady_clock::now();
      const Spectrum f = music_spectrum(reference_subspace(), o.subarray, o.grid, o.threads);
      fast_s = std::min(
          fast_s, std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count());
      if (rep == 0)
        for (std::size_t i = 0; i < s.values.size(); ++i)
          worst = std::max(worst, std::abs(f.values[i] - s.values[i]) / s.values[i]);
    }
    state.ResumeTiming();
  }
  state.counters["fast_vs_direct_max_rel"] = worst;
  state.counters["direct_over_fast"] = direct_s / fast_s;
}
BENCHMARK(BM_SpectrumDirect)->Arg(2)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

// One whole frame: autocorrelation, EVD + MDL, fast spectrum, peaks, refinement, LS amplitudes.
void BM_Frame(benchmark::State& state) {
  const Waveform w = reference_waveform();
  const MusicOptions o = reference_options(static_cast<int>(state.range(0)));
  DetectionResult r;
  for (auto _ : state) {
    r = detect_music(reference_cube().view(), w, o);
    benchmark::DoNotOptimize(r.detections.data());
  }
  double dr = 0.0, dv = 0.0, da = 0.0;
  for (const Scatterer& t : reference_targets()) {  // the detection nearest in range, per target
    const Detection* best = nullptr;
    for (const Detection& d : r.detections)
      if (!best || std::abs(d.range_m - t.range_m) < std::abs(best->range_m - t.range_m)) best = &d;
    if (!best) continue;
    dr = std::max(dr, std::abs(best->range_m - t.range_m));
    dv = std::max(dv, std::abs(best->radial_velocity_mps - t.radial_velocity_mps));
    da = std::max(da, std::abs(rad_to_deg(best->azimuth_rad - t.azimuth_rad)));
  }
  state.counters["K"] = r.model_order;
  state.counters["max_range_err_m"] = dr;
  state.counters["max_velocity_err_mps"] = dv;
  state.counters["max_azimuth_err_deg"] = da;
  state.counters["frame_duration_ms"] = 1e3 * w.frame_duration_s();
}
BENCHMARK(BM_Frame)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace fmcwnet::detection

BENCHMARK_MAIN();
