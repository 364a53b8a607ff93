// Speed of the conventional chain, CFAR, the full-data refinement and the zoom mode, with accuracy
// counters beside the time (errors in CRB standard deviations, worst target; detections found).
// Two configurations:
//  - preset: the paper's radar (choi2018_waveform: N = 2560, P = 64, L = 2), experiment 3's two
//    drones (339 m / 8.8 deg / +3.1 m/s, 247 m / -11.5 deg / -3.0 m/s) at -20 dB per sample;
//  - reference: the MUSIC reference configuration of docs/detection.md (N = 256, P = 64, L = 2,
//    targets 300 m / 10 deg / +4 m/s and 700 m / -15 deg / -6 m/s at 0 dB per sample).
// complex64 cubes; zoom windows use a (128, 64, 32) grid and the (8, 8, 2) sub-array; frame_ratio
// = wall time per frame / the frame's duration P T_PRI. Argument: threads (wall time throughout).
// Frames follow the full moving-target model (docs/detection.md, "Signal model"); the zoom mode's
// preset_separable runs the same frame with every model term off (the separable path, without the
// refinement's migration term), for the cost of the model.
#include <benchmark/benchmark.h>

#include <fmcwnet/detection.hpp>

#include <algorithm>
#include <cmath>

namespace fmcwnet::detection {
namespace {

struct Config {
  Waveform waveform;
  std::vector<Scatterer> targets;
  CubeF cube;
};

Config make_config(bool preset, bool separable = false) {
  Config c;
  c.waveform = choi2018_waveform();
  if (separable) c.waveform.model = SignalModel{false, false, false};
  if (preset) {
    c.targets = {point_target(339.0, deg_to_rad(8.8), 3.1, -20.0),
                 point_target(247.0, deg_to_rad(-11.5), -3.0, -20.0)};
  } else {
    c.waveform.samples_per_chirp = 256;
    c.waveform.required_max_range_m.reset();
    c.targets = {point_target(300.0, deg_to_rad(10.0), 4.0, 0.0),
                 point_target(700.0, deg_to_rad(-15.0), -6.0, 0.0)};
  }
  SimulationOptions o;
  o.targets = c.targets;
  o.seed = 2024;
  c.cube = cube_cast<float>(simulate_frame(c.waveform, o).cube);
  return c;
}

const Config& config(bool preset) {
  static const Config p = make_config(true), r = make_config(false);
  return preset ? p : r;
}

const Config& separable_preset() {
  static const Config p = make_config(true, true);
  return p;
}

// Worst error over the targets in CRB standard deviations (nearest detection in range); NaN-free:
// a missing target reports 1e9.
void accuracy(benchmark::State& state, const Config& c, const std::vector<Detection>& found) {
  double er = 0.0, ev = 0.0, ea = 0.0;
  for (const Scatterer& s : c.targets) {
    Detection t;
    t.azimuth_rad = s.azimuth_rad;
    const CrbResult b = crb(c.waveform, t, s.snr_db);
    const Detection* best = nullptr;
    for (const Detection& d : found)
      if (!best || std::abs(d.range_m - s.range_m) < std::abs(best->range_m - s.range_m)) best = &d;
    if (!best) {
      er = ev = ea = 1e9;
      break;
    }
    er = std::max(er, std::abs(best->range_m - s.range_m) / b.range_m);
    ev = std::max(ev, std::abs(best->radial_velocity_mps - s.radial_velocity_mps) / b.velocity_mps);
    ea = std::max(ea, std::abs(best->azimuth_rad - s.azimuth_rad) / b.azimuth_rad);
  }
  state.counters["detections"] = static_cast<double>(found.size());
  state.counters["range_err_crb"] = er;
  state.counters["velocity_err_crb"] = ev;
  state.counters["azimuth_err_crb"] = ea;
}

void frame_ratio(benchmark::State& state, const Config& c) {
  // seconds / (iterations * frame duration): the time per frame over the frame's duration.
  state.counters["frame_ratio"] = benchmark::Counter(
      c.waveform.frame_duration_s(),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_RangeDopplerMap(benchmark::State& state, bool preset) {
  const Config& c = config(preset);
  for (auto _ : state) benchmark::DoNotOptimize(range_doppler_map(c.cube.view(), c.waveform));
  frame_ratio(state, c);
}

void BM_Cfar(benchmark::State& state, bool preset, CfarKind kind) {
  const Config& c = config(preset);
  const RangeDopplerMap map = range_doppler_map(c.cube.view(), c.waveform);
  CfarOptions o;
  o.kind = kind;
  o.threads = static_cast<int>(state.range(0));
  std::size_t peaks = 0;
  for (auto _ : state) peaks = cfar(map, o).peaks.size();
  state.counters["peaks"] = static_cast<double>(peaks);
}

// The stages as a Detector runs them: the map's and CFAR's storage reused frame after frame (the
// value forms above allocate and fault in their arrays on every call).
void BM_RangeDopplerMapReused(benchmark::State& state, bool preset) {
  const Config& c = config(preset);
  RangeDopplerMap map;
  range_doppler_map(c.cube.view(), c.waveform, RangeDopplerOptions{}, map);
  for (auto _ : state) {
    range_doppler_map(c.cube.view(), c.waveform, RangeDopplerOptions{}, map);
    benchmark::DoNotOptimize(map.power.data());
  }
  frame_ratio(state, c);
}

void BM_CfarReused(benchmark::State& state, bool preset) {
  const Config& c = config(preset);
  const RangeDopplerMap map = range_doppler_map(c.cube.view(), c.waveform);
  CfarOptions o;
  o.threads = static_cast<int>(state.range(0));
  CfarWorkspace ws;
  CfarResult r;
  cfar(map, o, ws, r);
  for (auto _ : state) cfar(map, o, ws, r);
  state.counters["peaks"] = static_cast<double>(r.peaks.size());
}

void BM_DetectFft(benchmark::State& state, bool preset) {
  const Config& c = config(preset);
  FftOptions o;
  o.cfar.threads = static_cast<int>(state.range(0));
  DetectionResult r;
  for (auto _ : state) r = detect_fft(c.cube.view(), c.waveform, o);
  accuracy(state, c, r.detections);
  frame_ratio(state, c);
}

void BM_Refine(benchmark::State& state, bool preset) {
  const Config& c = config(preset);
  const DetectionResult coarse = detect_fft(c.cube.view(), c.waveform);
  RefineOptions o;
  o.threads = static_cast<int>(state.range(0));
  RefineResult r;
  for (auto _ : state) r = refine(c.cube.view(), c.waveform, coarse.detections, o);
  accuracy(state, c, r.detections);
  state.counters["sweeps"] = r.sweeps;
}

void BM_DetectZoom(benchmark::State& state, bool preset, bool separable = false) {
  const Config& c = separable ? separable_preset() : config(preset);
  MusicOptions o;
  o.grid = {128, 64, 32};
  o.threads = static_cast<int>(state.range(0));
  DetectionResult r;
  for (auto _ : state) r = detect_zoom(c.cube.view(), c.waveform, o);
  accuracy(state, c, r.detections);
  frame_ratio(state, c);
}

BENCHMARK_CAPTURE(BM_RangeDopplerMap, preset, true)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RangeDopplerMap, reference, false)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RangeDopplerMapReused, preset, true)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_CfarReused, ca_preset, true)
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Cfar, ca_preset, true, CfarKind::kCellAveraging)
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Cfar, os_preset, true, CfarKind::kOrderedStatistic)
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Cfar, ca_reference, false, CfarKind::kCellAveraging)
    ->Arg(1)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DetectFft, preset, true)
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DetectFft, reference, false)
    ->Arg(1)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Refine, preset, true)
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Refine, reference, false)
    ->Arg(1)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DetectZoom, preset, true)
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DetectZoom, preset_separable, true, true)
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DetectZoom, reference, false)
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace fmcwnet::detection

BENCHMARK_MAIN();
