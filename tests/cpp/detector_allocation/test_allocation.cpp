// Heap allocations of Detector::process, counted through the replaced C allocator entry points and
// global operator new (this executable only): none per frame, for every method, on 1 and 2
// threads, once the first frames have sized the scratch (the Detector's own and its threads':
// docs/detection.md, "Allocation").
#include <gtest/gtest.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <string>
#include <vector>

#include "fmcwnet/detection/detector.hpp"
#include "fmcwnet/detection/simulation.hpp"

namespace {
std::atomic<long> allocations{0};
std::atomic<bool> counting{false};
void count() {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

// Every heap allocation is counted where it reaches the C allocator: operator new (below) and
// Eigen's and FFTW's allocations alike call malloc / posix_memalign. glibc's own entry points
// (__libc_*) do the work. A sanitizer build keeps its allocator: there only operator new counts.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define FMCWNET_COUNT_IN_NEW 1
#else
#define FMCWNET_COUNT_IN_NEW 0
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void* malloc(std::size_t size) {
  count();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  count();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  count();
  return __libc_realloc(p, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  count();
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  count();
  return __libc_memalign(alignment, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  count();
  return __libc_memalign(alignment, size);
}
}
#endif

void* operator new(std::size_t size) {
  if (FMCWNET_COUNT_IN_NEW) count();
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  return operator new(size);
}
// The nothrow forms too (std::get_temporary_buffer uses them): every form allocates with malloc, so
// every delete below may free (a sanitizer build checks the pairing).
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  if (FMCWNET_COUNT_IN_NEW) count();
  return std::malloc(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept {
  return operator new(size, tag);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}

namespace fmcwnet::detection {
namespace {

Waveform small_waveform() {  // N = 256, P = 32: the tests' small radar (no clutter mitigation)
  Waveform w = choi2018_waveform();
  w.samples_per_chirp = 256;
  w.chirp_s = 256 / w.sample_rate_hz;
  w.chirps_per_frame = 32;
  w.required_max_range_m.reset();
  return w;
}

// Allocations per frame over `count` frames (8 distinct frames cycled) after the warm-up: frames
// until one allocates nothing (the first sizes the Detector's scratch; a pool thread that took
// no zoom window in it sizes its own in the next), at most 4.
double allocations_per_frame(const Waveform& w, DetectorOptions o, int threads, int count) {
  std::vector<CubeF> frames;
  for (int f = 0; f < 8; ++f) {
    SimulationOptions so;
    so.targets = {point_target(40.0 + 0.1 * f, 0.1, 3.0, -5.0),
                  point_target(130.0 - 0.1 * f, -0.15, -5.0, -5.0)};
    so.seed = 10 + f;
    frames.push_back(cube_cast<float>(simulate_frame(w, so).cube));
  }
  o.threads = threads;
  Detector detector(w, o);
  std::size_t found = 0;
  for (int f = 0; f < 4; ++f) {
    allocations = 0;
    counting = true;
    found += detector.process(frames[f % 8].view()).detections.size();
    counting = false;
    if (f > 0 && allocations.load() == 0) break;
  }
  EXPECT_EQ(allocations.load(), 0) << "still allocating after 4 warm-up frames";
  found = 0;
  allocations = 0;
  counting = true;
  for (int f = 0; f < count; ++f) found += detector.process(frames[f % 8].view()).detections.size();
  counting = false;
  EXPECT_GE(found, 2u * count);  // both targets every frame
  return static_cast<double>(allocations.load()) / count;
}

double small_radar(DetectionMethod method, int threads) {
  DetectorOptions o;
  o.method = method;
  o.estimator.grid = {128, 64, 32};
  return allocations_per_frame(small_waveform(), o, threads, 100);
}

TEST(DetectorAllocations, TheCounterSeesOperatorNewAndTheCAllocator) {
  allocations = 0;
  counting = true;
  std::vector<double>* v = new std::vector<double>(100);
  void* p = std::malloc(64);
  counting = false;
  // new and the vector's storage; malloc too where the C allocator is counted (not under ASan)
  EXPECT_GE(allocations.load(), FMCWNET_COUNT_IN_NEW ? 2 : 3);
  std::free(p);
  delete v;
}

TEST(DetectorAllocations, FftChainAllocatesNothingPerFrame) {
  EXPECT_EQ(small_radar(DetectionMethod::kFft, 1), 0.0);
  EXPECT_EQ(small_radar(DetectionMethod::kFft, 2), 0.0);
}

// Ordered-statistic CFAR: its per-cell training lists are the running thread's, kept.
TEST(DetectorAllocations, FftChainWithOrderedStatisticCfarAllocatesNothingPerFrame) {
  for (int threads : {1, 2}) {
    DetectorOptions o;
    o.method = DetectionMethod::kFft;
    o.fft.cfar.kind = CfarKind::kOrderedStatistic;
    EXPECT_EQ(allocations_per_frame(small_waveform(), o, threads, 20), 0.0)
        << threads << " threads";
  }
}

TEST(DetectorAllocations, PaperMethodAllocatesNothingPerFrame) {
  EXPECT_EQ(small_radar(DetectionMethod::kMusic, 1), 0.0);
  EXPECT_EQ(small_radar(DetectionMethod::kMusic, 2), 0.0);
}

TEST(DetectorAllocations, ZoomAllocatesNothingPerFrame) {
  EXPECT_EQ(small_radar(DetectionMethod::kZoom, 1), 0.0);
  EXPECT_EQ(small_radar(DetectionMethod::kZoom, 2), 0.0);
}

// The preset radar (N = 2560: FFTW's buffered in-place plans; subspace clutter mitigation: Eigen's
// products above its stack limit), zoom, 20 frames (2560 x 64 x 2 each).
TEST(DetectorAllocations, PresetZoomWithClutterMitigationAllocatesNothingPerFrame) {
  DetectorOptions o;
  o.method = DetectionMethod::kZoom;
  o.estimator = choi2018_estimator();
  o.fft.map.remove_chirp_mean = true;
  ASSERT_EQ(o.estimator.clutter, ClutterMitigation::kSubspace);
  EXPECT_EQ(allocations_per_frame(choi2018_waveform(), o, 2, 20), 0.0);
}

}  // namespace
}  // namespace fmcwnet::detection
