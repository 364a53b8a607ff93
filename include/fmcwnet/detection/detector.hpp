#pragma once
// The streaming detector a radar host links: constructed once from a Waveform and DetectorOptions
// (validated, planned), then process(frame) on one frame after another.
//
// Methods (DetectionMethod):
//  - kMusic: the paper's (Choi 2018, sections 4 + 6.1): clutter mitigation, smoothed 3D
//    autocorrelation, EVD + MDL, MUSIC on the whole band, the K strongest peaks (music.hpp);
//  - kZoom: coarse range-Doppler CFAR, detected cells grouped into objects, one band-passed
//    decimated window per object (at most zoom.max_windows, strongest first; the rest counted in
//    DetectionResult::windows_dropped), MUSIC with a bounded model order per window, joint
//    full-data refinement (zoom.hpp, refine.hpp);
//  - kFft: range/Doppler FFTs, CFAR, phase-comparison azimuth (fft_chain.hpp).
// This is the one dispatch point: the free functions detect_music / detect_zoom / detect_fft
// below construct a Detector and process one frame.
//
// Frames: CubeView<float>, CubeView<double> (I + jQ, (L, P, N) C order) or Int16CubeView (raw ADC
// I/Q pairs, (L, P, N, 2) C order; each pair is the sample I + jQ, exactly as the float path sees
// it after conversion).
//
// Thread-safety contract:
//  - one Detector processes one frame at a time: process() on the same Detector from two threads
//    at once is not allowed; different Detectors may run concurrently on different threads;
//  - each Detector owns a persistent pool of `threads - 1` workers (started in the constructor,
//    joined in the destructor), and every stage of process() runs on that pool only (threads = 1:
//    on the calling thread alone); results are bit-identical for any thread count;
//  - FFTW planning: plans are made through one process-wide cache guarded by a mutex (dft.cpp,
//    FFTW_ESTIMATE, never touching the arrays) and executed with the thread-safe new-array
//    execute; every FFTW call of the library goes through that cache, so several Detectors may
//    plan at once. A host program that calls FFTW's planner itself from other threads must
//    serialize its own planning with the library's: call fftw_make_planner_thread_safe() once at
//    start-up (FFTW >= 3.3.5), or construct its Detectors before starting its own FFTW threads.
//
// Memory: no heap allocation per frame once the first frames have sized the scratch (counted in
// tests/cpp/detector_allocation for every method, 1 and 2 threads, the preset with clutter
// mitigation). The scratch lives in the Detector (its intermediate products) and, for the
// estimator stages that run on the pool (zoom windows, autocorrelation, EVD, refinement), in the
// threads that run them (thread_local, reused by every Detector on that thread, freed when the
// thread ends): a host thread calling process() keeps a frame-sized residual and a window's
// buffers after its Detector is gone. The loops that keep such scratch run on a fixed schedule
// (window i on thread i mod T), so every pool thread sizes its scratch in the first frame with
// as many windows as threads. Exceptions: a frame whose sizes exceed every one
// before (more CFAR peaks than 256, a larger model order than seen), and the joint refinement of
// targets closer than 2 bins, whose normal matrices follow the size of the group.

#include <cstdint>
#include <memory>

#include "fmcwnet/detection/cube.hpp"
#include "fmcwnet/detection/fft_chain.hpp"
#include "fmcwnet/detection/music.hpp"
#include "fmcwnet/detection/waveform.hpp"
#include "fmcwnet/detection/zoom.hpp"

namespace fmcwnet::detection {

enum class DetectionMethod { kMusic, kZoom, kFft };

// Every setting of RADAR.json, 1:1: "estimator" -> estimator (method from estimator.mode: "paper"
// = kMusic, "zoom" = kZoom), "fft" -> fft (the kFft chain and the zoom method's coarse stage),
// zoom-only settings -> zoom. DetectorOptions::threads replaces the nested `threads` fields.
struct DetectorOptions {
  DetectionMethod method = DetectionMethod::kZoom;
  MusicOptions estimator;
  FftOptions fft;
  ZoomOptions zoom;
  int threads = 0;  // 0 = all cores

  // Throws InvalidInput naming the field unless every setting the method uses fits the waveform.
  void validate(const Waveform& waveform) const;
};

// Raw ADC samples: interleaved int16 I, Q pairs, layout [l][p][n][I, Q].
struct Int16CubeView {
  const std::int16_t* data = nullptr;
  int L = 0, P = 0, N = 0;
  std::size_t size() const { return static_cast<std::size_t>(L) * P * N; }  // pairs
};

class Detector {
 public:
  // Validates (DetectorOptions::validate), plans the zoom decimation, starts the worker pool.
  Detector(const Waveform& waveform, const DetectorOptions& options);
  ~Detector();
  Detector(Detector&&) noexcept;
  Detector& operator=(Detector&&) noexcept;

  // The frame's detections, strongest first; the reference stays valid until the next process()
  // or the Detector's destruction. InvalidInput if the frame's shape is not the waveform's
  // (L, P, N) = (rx, chirps_per_frame, samples_per_chirp) or a sample is not finite.
  const DetectionResult& process(CubeView<float> frame);
  const DetectionResult& process(CubeView<double> frame);
  const DetectionResult& process(Int16CubeView frame);

  const Waveform& waveform() const;
  const DetectorOptions& options() const;  // as validated; threads resolved (0 -> all cores)

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One-shot wrappers (a Detector per call: for a stream, construct one Detector instead).
// detect_music: method kMusic, threads = options.threads.
template <typename T>
DetectionResult detect_music(CubeView<T> cube, const Waveform& waveform,
                             const MusicOptions& options);
// detect_zoom: method kZoom with the windows' estimator, zoom settings and coarse stage;
// threads = estimator.threads.
template <typename T>
DetectionResult detect_zoom(CubeView<T> cube, const Waveform& waveform,
                            const MusicOptions& estimator, const ZoomOptions& zoom = {},
                            const FftOptions& coarse = {});
// detect_fft: method kFft, threads = options.cfar.threads.
template <typename T>
DetectionResult detect_fft(CubeView<T> cube, const Waveform& waveform,
                           const FftOptions& options = {});

}  // namespace fmcwnet::detection
