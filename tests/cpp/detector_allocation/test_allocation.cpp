// Heap allocations of Detector::process, counted through the replaced C allocator entry points and
// global operator new (this executable only): none per frame for the FFT chain after the first
// frame; the MUSIC and zoom methods' counts are measured and reported (they still allocate per
// frame: docs/detection.md).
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

TEST(DetectorAllocations, FftChainAllocatesNothingPerFrameAfterTheFirst) {
  EXPECT_EQ(allocations_per_frame(DetectionMethod::kFft, 1), 0.0);
  EXPECT_EQ(allocations_per_frame(DetectionMethod::kFft, 2), 0.0);
}

TEST(DetectorAllocations, MusicAndZoomCountsAreReported) {
  const double music = allocations_per_frame(DetectionMethod::kMusic, 2);
  const double zoom = allocations_per_frame(DetectionMethod::kZoom, 2);
  RecordProperty("music_allocations_per_frame", std::to_string(music));
  RecordProperty("zoom_allocations_per_frame", std::to_string(zoom));
  std::printf("allocations per frame: music %.1f, zoom %.1f (measured; not yet zero)\n", music,
              zoom);
}

}  // namespace
}  // namespace fmcwnet::detection
