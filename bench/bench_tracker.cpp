// The per-radar Tracker, scan after scan, as detect-stream runs it: time per scan (median and 99th
// percentile over 2,000 consecutive update() calls) and its ratio to the frame period of the
// detect-stream scenario (50 ms, docs/tracking.md; frame_ratio < 1: keeps up), with accuracy
// counters beside the time.
//
// Scene (seeded, drawn before timing): N targets on constant-velocity tracks in the radar's own
// coordinates (range 100-1,800 m, range rate +-10 m/s, azimuth +-30 deg drifting up to +-1 deg/s),
// detected with probability 0.98 and measured with the tracker's own sigmas; clutter: a Poisson
// number of false plots per scan (mean given), uniform over 0-2,000 m, +-60 deg, +-12.5 m/s.
// Arguments: targets, false plots per scan.
// Accuracy: truths_tracked = targets whose plots in confirmed tracks are >= 90 % in one track (an
// unbroken track), of `targets`; false_tracks = confirmed tracks holding mostly clutter.
#include <benchmark/benchmark.h>

#include <fmcwnet/tracking.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <random>
#include <vector>

namespace fmcwnet::tracking {
namespace {

constexpr double kFramePeriodS = 0.05;
constexpr int kScans = 2000;
constexpr double kPi = 3.14159265358979323846;

struct Scene {
  std::vector<std::vector<Measurement>> scans;
  std::vector<std::vector<int>> truth_of;  // per scan and plot: target index, or -1 for clutter
};

Scene make_scene(int targets, double clutter_per_scan, const TrackerOptions& o) {
  std::mt19937 gen(20261216u + static_cast<unsigned>(targets) * 131u +
                   static_cast<unsigned>(clutter_per_scan * 7.0));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  std::poisson_distribution<int> clutter(clutter_per_scan);
  struct Truth {
    double r0, v, a0, a_rate;
  };
  std::vector<Truth> truth;
  for (int i = 0; i < targets; ++i)
    truth.push_back({100.0 + 1700.0 * u(gen), -10.0 + 20.0 * u(gen), (-30.0 + 60.0 * u(gen)) * kPi / 180.0,
                     (-1.0 + 2.0 * u(gen)) * kPi / 180.0});
  Scene s;
  for (int k = 0; k < kScans; ++k) {
    const double t = k * kFramePeriodS;
    std::vector<Measurement> z;
    std::vector<int> of;
    for (int i = 0; i < targets; ++i) {
      if (u(gen) > 0.98) continue;
      const Truth& m = truth[static_cast<std::size_t>(i)];
      const double r = m.r0 + m.v * t;
      if (r < 5.0) continue;
      z.push_back({r + o.range_sigma_m * n(gen), m.a0 + m.a_rate * t + o.azimuth_sigma_rad * n(gen),
                   m.v + o.radial_velocity_sigma_mps * n(gen), 20.0});
      of.push_back(i);
    }
    for (int j = clutter(gen); j > 0; --j) {
      z.push_back({2000.0 * u(gen), (-60.0 + 120.0 * u(gen)) * kPi / 180.0, -12.5 + 25.0 * u(gen), 10.0});
      of.push_back(-1);
    }
    s.scans.push_back(std::move(z));
    s.truth_of.push_back(std::move(of));
  }
  return s;
}

void BM_Tracker(benchmark::State& state) {
  const int targets = static_cast<int>(state.range(0));
  const double clutter = static_cast<double>(state.range(1));
  const TrackerOptions options;
  const Scene s = make_scene(targets, clutter, options);
  std::vector<double> seconds;
  seconds.reserve(static_cast<std::size_t>(kScans));
  std::map<std::int64_t, std::map<int, int>> hits;  // confirmed id -> target (-1 clutter) -> plots
  double total_s = 0.0;
  for (auto _ : state) {
    Tracker tracker(options);
    seconds.clear();
    hits.clear();
    for (int k = 0; k < kScans; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      const std::vector<TrackReport>& reports = tracker.update(k * kFramePeriodS, s.scans[k]);
      seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      for (const TrackReport& r : reports)  // accuracy bookkeeping: outside the per-scan times
        if (r.status == TrackStatus::kConfirmed && r.updated)
          ++hits[r.track_id][s.truth_of[k][static_cast<std::size_t>(r.detection)]];
    }
    for (double x : seconds) total_s += x;
    benchmark::DoNotOptimize(tracker.confirmed_count());
  }
  // Accuracy of the last run: each confirmed track belongs to the target holding most of its plots.
  std::map<int, int> best_track_plots, target_plots;
  int false_tracks = 0;
  for (const auto& [id, by_target] : hits) {
    const auto top = std::max_element(by_target.begin(), by_target.end(),
                                      [](const auto& a, const auto& b) { return a.second < b.second; });
    if (top->first < 0) {
      ++false_tracks;
      continue;
    }
    best_track_plots[top->first] = std::max(best_track_plots[top->first], top->second);
    target_plots[top->first] += top->second;
  }
  int tracked = 0;
  for (const auto& [target, plots] : target_plots) tracked += best_track_plots[target] >= 0.9 * plots;
  std::sort(seconds.begin(), seconds.end());
  const double median = seconds[seconds.size() / 2];
  const double p99 = seconds[std::min(seconds.size() - 1, seconds.size() * 99 / 100)];
  const double mean = total_s / (static_cast<double>(state.iterations()) * kScans);
  state.counters["mean_us"] = mean * 1e6;
  state.counters["median_us"] = median * 1e6;
  state.counters["p99_us"] = p99 * 1e6;
  state.counters["mean_frame_ratio"] = mean / kFramePeriodS;
  state.counters["p99_frame_ratio"] = p99 / kFramePeriodS;
  state.counters["truths_tracked"] = tracked;
  state.counters["targets"] = targets;
  state.counters["false_tracks"] = false_tracks;
}

BENCHMARK(BM_Tracker)
    ->ArgNames({"targets", "clutter"})
    ->Args({1, 0})
    ->Args({1, 5})
    ->Args({10, 5})
    ->Args({50, 5})
    ->Args({50, 20})
    ->Iterations(3)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace fmcwnet::tracking

BENCHMARK_MAIN();
