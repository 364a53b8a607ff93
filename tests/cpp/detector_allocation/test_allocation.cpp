// Heap allocations of Detector::process, counted through a replaced global operator new (this
// executable only): none per frame for the FFT chain after the first frame; the MUSIC and zoom
// methods' counts are measured and reported (they still allocate per frame: docs/detection.md).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <new>
#include <vector>

#include "fmcwnet/detection/detector.hpp"
#include "fmcwnet/detection/simulation.hpp"

namespace {
std::atomic<long> allocations{0};
std::atomic<bool> counting{false};
}  // namespace

void* operator new(std::size_t size) {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
// The nothrow forms too (std::get_temporary_buffer uses them): every form allocates with malloc, so
// every delete below may free (a sanitizer build checks the pairing).
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept {
  return operator new(size, tag);
}
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace fmcwnet::detection {
namespace {

Waveform small_waveform() {  // N = 256, P = 32: the tests' small radar
  Waveform w = choi2018_waveform();
  w.samples_per_chirp = 256;
  w.chirp_s = 256 / w.sample_rate_hz;
  w.chirps_per_frame = 32;
  w.required_max_range_m.reset();
  return w;
}

// Allocations per frame over 100 frames (8 distinct frames cycled), after one warm-up frame.
double allocations_per_frame(DetectionMethod method, int threads) {
  const Waveform w = small_waveform();
  std::vector<CubeF> frames;
  for (int f = 0; f < 8; ++f) {
    SimulationOptions o;
    o.targets = {point_target(40.0 + 0.1 * f, 0.1, 3.0, -5.0),
                 point_target(130.0 - 0.1 * f, -0.15, -5.0, -5.0)};
    o.seed = 10 + f;
    frames.push_back(cube_cast<float>(simulate_frame(w, o).cube));
  }
  DetectorOptions o;
  o.method = method;
  o.threads = threads;
  o.estimator.grid = {128, 64, 32};
  Detector detector(w, o);
  std::size_t found = detector.process(frames[0].view()).detections.size();
  allocations = 0;
  counting = true;
  for (int f = 0; f < 100; ++f) found += detector.process(frames[f % 8].view()).detections.size();
  counting = false;
  EXPECT_GE(found, 2u * 101u);  // both targets every frame
  return static_cast<double>(allocations.load()) / 100.0;
}

TEST(DetectorAllocations, FftChainAllocatesNothingPerFrameAfterTheFirst) {
  EXPECT_EQ(allocations_per_frame(DetectionMethod::kFft, 1), 0.0);
  EXPECT_EQ(allocations_per_frame(DetectionMethod::kFft, 2), 0.0);
}

TEST(DetectorAllocations, MusicAndZoomCountsAreReported) {
  const double music = allocations_per_frame(DetectionMethod::kMusic, 2);
  const double zoom = allocations_per_frame(DetectionMethod::kZoom, 2);
  RecordProperty("music_allocations_per_frame", std::to_string(music));
  RecordProperty("zoom_allocations_per_frame", std::to_string(zoom));
  std::printf("allocations per frame: music %.1f, zoom %.1f (measured; not yet zero)\n", music, zoom);
}

}  // namespace
}  // namespace fmcwnet::detection
