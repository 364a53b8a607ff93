// The streaming Detector, frame after frame, as a radar host runs it: every figure is printed as a
// ratio to the frame's duration P T_PRI (frame_ratio < 1: keeps up), with the median and the 99th
// percentile over 1,000 consecutive process() calls and accuracy counters beside the time.
// The pre-change free functions are timed by bench_detection_fft (BM_DetectZoom, BM_DetectFft) of
// the same build or of an older build, run in the same session (docs/detection.md, "Streaming").
//
// Scenes (complex64 frames, a ring of 4 seeded frames cycled over the 1,000 calls):
//  - preset: choi2018_waveform (N = 2560, P = 64, L = 2), experiment 3's two drones (339 m /
//    8.8 deg / +3.1 m/s, 247 m / -11.5 deg / -3.0 m/s) at -20 dB per sample, three stationary
//    clutter returns at +10 dB and Tx->Rx leakage at 30 dB;
//  - small: data/radars/small.json (N = 256, P = 64), the same drones' angles and velocities at
//    60 m and 140 m, 0 dB;
//  - dense: the preset with one extended target (32 scatterers over 2 m at 150 m, walking speed)
//    and four drones (300, 520, 800, 1100 m) at -20 dB; counter drones_found of 4.
// Estimators: "json" = the radar file's estimator (choi2018.json: grid (512, 128, 64), subspace
// clutter mitigation; small.json: the same grid, none); "grid128" = the (128, 64, 32) window grid
// of bench_detection_fft, no clutter mitigation.
// Argument: threads.
#include <benchmark/benchmark.h>

#include <fmcwnet/detection.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

namespace fmcwnet::detection {
namespace {

struct Scene {
  Waveform waveform;
  std::vector<Scatterer> drones;
  std::vector<CubeF> frames;
};

Waveform small_waveform() {  // data/radars/small.json
  Waveform w = choi2018_waveform();
  w.chirp_s = 20.48e-6;
  w.chirp_interval_s = 100e-6;
  w.samples_per_chirp = 256;
  w.chirps_per_frame = 64;
  w.element_spacing_m = 0.012478;
  w.stated_field_of_view_rad.reset();
  w.required_max_range_m.reset();
  return w;
}

Scene make_scene(const char* name) {
  Scene s;
  const std::string n = name;
  SimulationOptions o;
  s.waveform = n == "small" ? small_waveform() : choi2018_waveform();
  if (n == "small") {
    s.drones = {point_target(60.0, deg_to_rad(8.8), 3.1, 0.0),
                point_target(140.0, deg_to_rad(-11.5), -3.0, 0.0)};
  } else if (n == "preset") {
    s.drones = {point_target(339.0, deg_to_rad(8.8), 3.1, -20.0),
                point_target(247.0, deg_to_rad(-11.5), -3.0, -20.0)};
    for (double r : {55.0, 130.0, 610.0}) o.clutter.push_back(point_target(r, 0.1, 0.0, 10.0));
    o.leakage_snr_db = 30.0;
  } else {  // dense
    s.drones = {point_target(300.0, deg_to_rad(5.0), 4.0, -20.0),
                point_target(520.0, deg_to_rad(-12.0), -6.0, -20.0),
                point_target(800.0, deg_to_rad(15.0), 2.5, -20.0),
                point_target(1100.0, deg_to_rad(-4.0), -3.5, -20.0)};
    for (int k = 0; k < 32; ++k)  // an extended target: a walking group / a car, 2 m deep
      o.clutter.push_back(
          point_target(150.0 + 2.0 * k / 31.0, deg_to_rad(-3.0 + 0.2 * k), 1.2 + 0.02 * k, -15.0));
  }
  o.targets = s.drones;
  if (n == "dense") {  // the extended target moves: simulate it as targets, not clutter
    o.targets.insert(o.targets.end(), o.clutter.begin(), o.clutter.end());
    o.clutter.clear();
  }
  for (int f = 0; f < 4; ++f) {
    o.seed = 2024 + f;
    s.frames.push_back(cube_cast<float>(simulate_frame(s.waveform, o).cube));
  }
  return s;
}

const Scene& scene(const char* name) {  // each simulated on first use only
  const std::string n = name;
  if (n == "preset") {
    static const Scene preset = make_scene("preset");
    return preset;
  }
  if (n == "small") {
    static const Scene small = make_scene("small");
    return small;
  }
  static const Scene dense = make_scene("dense");
  return dense;
}

enum class Estimator { kPresetJson, kSmallJson, kGrid128 };

DetectorOptions options(DetectionMethod method, Estimator e, int threads) {
  DetectorOptions o;
  o.method = method;
  o.estimator = choi2018_estimator();
  if (e != Estimator::kPresetJson) o.estimator.clutter = ClutterMitigation::kNone;  // small.json
  if (e == Estimator::kGrid128) o.estimator.grid = {128, 64, 32};
  o.fft.map.remove_chirp_mean = o.estimator.clutter != ClutterMitigation::kNone;
  o.threads = threads;
  return o;
}

// Worst error over the drones in CRB standard deviations (nearest detection in range) and the
// drones found within 3 m and 1 m/s.
void accuracy(benchmark::State& state, const Scene& s, const DetectionResult& r) {
  double er = 0.0, ev = 0.0, ea = 0.0;
  int found = 0;
  for (const Scatterer& t : s.drones) {
    Detection truth;
    truth.azimuth_rad = t.azimuth_rad;
    const CrbResult b = crb(s.waveform, truth, t.snr_db);
    const Detection* best = nullptr;
    for (const Detection& d : r.detections)
      if (!best || std::abs(d.range_m - t.range_m) < std::abs(best->range_m - t.range_m)) best = &d;
    if (!best) continue;
    found += std::abs(best->range_m - t.range_m) < 3.0 &&
             std::abs(best->radial_velocity_mps - t.radial_velocity_mps) < 1.0;
    er = std::max(er, std::abs(best->range_m - t.range_m) / b.range_m);
    ev = std::max(ev, std::abs(best->radial_velocity_mps - t.radial_velocity_mps) / b.velocity_mps);
    ea = std::max(ea, std::abs(best->azimuth_rad - t.azimuth_rad) / b.azimuth_rad);
  }
  state.counters["drones_found"] = found;
  state.counters["of"] = static_cast<double>(s.drones.size());
  state.counters["range_err_crb"] = er;
  state.counters["velocity_err_crb"] = ev;
  state.counters["azimuth_err_crb"] = ea;
  state.counters["detections"] = static_cast<double>(r.detections.size());
  state.counters["windows_dropped"] = r.windows_dropped;
}

// 1,000 consecutive frames; median and p99 of the per-frame wall time, as ratios to the frame.
void BM_Detector(benchmark::State& state, const char* scene_name, DetectionMethod method,
                 Estimator estimator) {
  const Scene& s = scene(scene_name);
  Detector detector(s.waveform, options(method, estimator, static_cast<int>(state.range(0))));
  std::vector<double> seconds;
  seconds.reserve(static_cast<std::size_t>(state.max_iterations));
  DetectionResult last;
  std::size_t f = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const DetectionResult& r = detector.process(s.frames[f++ % s.frames.size()].view());
    seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    benchmark::DoNotOptimize(r.detections.data());
    if (f == 1) last = r;
  }
  std::sort(seconds.begin(), seconds.end());
  const double frame = s.waveform.frame_duration_s();
  const double median = seconds[seconds.size() / 2];
  const double p99 = seconds[std::min(seconds.size() - 1, seconds.size() * 99 / 100)];
  state.counters["median_ms"] = median * 1e3;
  state.counters["p99_ms"] = p99 * 1e3;
  state.counters["median_frame_ratio"] = median / frame;
  state.counters["p99_frame_ratio"] = p99 / frame;
  accuracy(state, s, last);
}

#define FMCWNET_BENCH_DETECTOR(name, scene, method, estimator, frames) \
  BENCHMARK_CAPTURE(BM_Detector, name, scene, method, estimator)       \
      ->Arg(1)                                                         \
      ->Arg(2)                                                         \
      ->Iterations(frames)                                             \
      ->UseRealTime()                                                  \
      ->Unit(benchmark::kMillisecond)

FMCWNET_BENCH_DETECTOR(zoom_preset_json, "preset", DetectionMethod::kZoom, Estimator::kPresetJson,
                       1000);
FMCWNET_BENCH_DETECTOR(zoom_preset_grid128, "preset", DetectionMethod::kZoom, Estimator::kGrid128,
                       1000);
FMCWNET_BENCH_DETECTOR(fft_preset, "preset", DetectionMethod::kFft, Estimator::kPresetJson, 1000);
FMCWNET_BENCH_DETECTOR(zoom_dense_json, "dense", DetectionMethod::kZoom, Estimator::kPresetJson,
                       200);
FMCWNET_BENCH_DETECTOR(music_small, "small", DetectionMethod::kMusic, Estimator::kSmallJson, 1000);
FMCWNET_BENCH_DETECTOR(zoom_small, "small", DetectionMethod::kZoom, Estimator::kGrid128, 1000);

}  // namespace
}  // namespace fmcwnet::detection

BENCHMARK_MAIN();
