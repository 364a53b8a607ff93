#include "fmcwnet/detection/detector.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <type_traits>
#include <vector>

#include "core/parallel.hpp"
#include "core/stable_sort.hpp"
#include "fmcwnet/core/error.hpp"
#include "fmcwnet/detection/cfar.hpp"
#include "fmcwnet/detection/clutter.hpp"
#include "fmcwnet/detection/range_doppler.hpp"
#include "fmcwnet/detection/refine.hpp"
#include "fmcwnet/detection/tone_map.hpp"

namespace fmcwnet::detection {
namespace {

void check_fft_options(const Waveform& w, const FftOptions& o) {
  check_range_doppler_options(o.map);
  check_cfar_options(o.cfar, w.chirps_per_frame * o.map.doppler_padding);
  FMCWNET_REQUIRE(o.max_detections >= 0,
                  "fft.max_detections must be >= 0, got " << o.max_detections);
}

void check_zoom_options(const Waveform& w, const MusicOptions& e, const ZoomOptions& o) {
  FMCWNET_REQUIRE(o.max_windows >= 1, "zoom.max_windows must be >= 1, got " << o.max_windows);
  FMCWNET_REQUIRE(o.max_peaks_per_window >= 1,
                  "zoom.max_peaks_per_window must be >= 1, got " << o.max_peaks_per_window);
  FMCWNET_REQUIRE(o.max_model_order >= 1,
                  "zoom.max_model_order must be >= 1, got " << o.max_model_order);
  check_music_grid(e.subarray, o.grid, "zoom");
  lowpass_length(1, o.stopband_db);  // zoom.stopband_db range
  // decimations, snapshot_ratio
  plan_zoom(w.samples_per_chirp, w.chirps_per_frame, w.elements(), e, o);
  check_refine_options(o.refine);
}

// A window of the frame around `centre` covers the frame tones within its passband of it.
struct Passband {
  double range_bins = 0.0, doppler_bins = 0.0;
};

// Circular distance of two Doppler rows.
double doppler_apart(double a, double b, int rows) {
  const double d = std::fmod(std::abs(a - b), static_cast<double>(rows));
  return std::min(d, rows - d);
}

}  // namespace

void DetectorOptions::validate(const Waveform& w) const {
  w.validate();
  FMCWNET_REQUIRE(threads >= 0, "threads must be >= 0 (0 = all cores), got " << threads);
  switch (method) {
    case DetectionMethod::kMusic:
      check_music_options(w, estimator);
      break;
    case DetectionMethod::kZoom:
      check_music_options(w, estimator);
      check_fft_options(w, fft);
      check_zoom_options(w, estimator, zoom);
      break;
    case DetectionMethod::kFft:
      check_fft_options(w, fft);
      break;
  }
}

constexpr std::size_t kReservedDetections = 256;

struct Detector::Impl {
  Waveform waveform;
  DetectorOptions options;
  std::optional<WorkerPool> pool;  // threads - 1 workers (none for one thread: all on the caller)
  ZoomPlan plan;                   // kZoom
  CubeF converted;                 // int16 frames as float
  RangeDopplerMap map;             // kFft, kZoom: reused frame after frame
  CfarWorkspace cfar_workspace;
  CfarResult coarse;
  DetectionResult result;
  // Per-frame intermediate products, kept (no allocation per frame once sized): the mitigated
  // frame of each precision, the paper method's peaks, the zoom method's objects, window tones and
  // initial targets, the refinement's result.
  ClutterResult<float> clutter_f;
  ClutterResult<double> clutter_d;
  MusicPeaksResult peaks;
  std::vector<std::size_t> objects;
  std::vector<std::vector<NormalizedTone>> found;
  std::vector<NormalizedTone> tones;
  std::vector<Detection> initial;
  RefineResult refined;

  template <typename T>
  ClutterResult<T>& clutter_scratch() {
    if constexpr (std::is_same_v<T, float>)
      return clutter_f;
    else
      return clutter_d;
  }

  Impl(const Waveform& w, const DetectorOptions& o) : waveform(w), options(o) {
    options.validate(waveform);
    const int threads = resolve_threads(options.threads);
    options.threads = options.estimator.threads = options.fft.cfar.threads =
        options.zoom.refine.threads = threads;
    pool.emplace(threads);
    // Room for the detections and CFAR clusters of a busy frame: no reallocation per frame below
    // this many.
    result.detections.reserve(kReservedDetections);
    coarse.peaks.reserve(kReservedDetections);
    objects.reserve(kReservedDetections);
    tones.reserve(kReservedDetections);
    initial.reserve(kReservedDetections);
    refined.detections.reserve(kReservedDetections);
    refined.amplitudes.reserve(kReservedDetections);
    refined.tones.reserve(kReservedDetections);
    refined.snr_db.reserve(kReservedDetections);
    if (options.method == DetectionMethod::kZoom) {
      plan = plan_zoom(w.samples_per_chirp, w.chirps_per_frame, w.elements(), options.estimator,
                       options.zoom);
      found.resize(
          std::min(static_cast<std::size_t>(options.zoom.max_windows), kReservedDetections));
      // a window's peaks (at most its model order, below the sub-array size) or its coarse peak
      const int peaks =
          std::min(options.zoom.max_peaks_per_window, options.estimator.subarray.size());
      for (auto& window : found) window.reserve(static_cast<std::size_t>(peaks) + 1);
    }
  }

  template <typename T>
  const DetectionResult& process(CubeView<T> frame) {
    const PoolScope scope(*pool);  // every stage's loops on this Detector's threads, no others
    check_cube(frame, waveform, "frame");
    result.detections.clear();
    result.model_order = result.objects = result.windows_dropped = result.extended_fits = 0;
    switch (options.method) {
      case DetectionMethod::kMusic:
        music(frame);
        break;
      case DetectionMethod::kZoom:
        zoom(frame);
        break;
      case DetectionMethod::kFft:
        fft(frame);
        break;
    }
    return result;
  }

  // The paper's method on the whole band (eqs. (16)-(22), corrected).
  template <typename T>
  void music(CubeView<T> cube) {
    const MusicOptions& o = options.estimator;
    MusicWindowOptions wo;
    wo.subarray = o.subarray;
    wo.grid = o.grid;
    wo.grid.fast_centered = false;  // the whole band: f_b in [0, f_s)
    wo.model_order = o.model_order;
    wo.forward_backward = o.forward_backward;
    wo.real_sampling = waveform.sampling == Sampling::kReal;
    wo.threads = o.threads;
    if (o.clutter == ClutterMitigation::kNone) {
      music_spectrum_peaks(cube, wo, peaks);
    } else {
      ClutterResult<T>& clean = clutter_scratch<T>();
      mitigate_clutter(cube, ClutterOptions{o.clutter, 0.0, o.threads}, clean);  // 6.1
      music_spectrum_peaks(clean.cube.view(), wo, peaks);
    }
    result.model_order = peaks.model_order;
    for (const MusicPeak& p : peaks.peaks) {
      Detection d = target_of_tone(waveform, p.tone);  // eq. (22) corrected, the model of w.model
      d.power_db = 10.0 * std::log10(std::max(std::norm(p.amplitude), 1e-300));
      result.detections.push_back(d);
    }
    stable_sort_in_place(result.detections, [](const Detection& a, const Detection& b) {
      return a.power_db > b.power_db;  // strongest first, ties in order
    });
  }

  template <typename T>
  void fft(CubeView<T> cube) {
    const FftOptions& o = options.fft;
    range_doppler_map(cube, waveform, o.map, map);
    cfar(map, o.cfar, cfar_workspace, coarse);
    for (const CfarPeak& p : coarse.peaks) {
      if (o.max_detections > 0 && static_cast<int>(result.detections.size()) >= o.max_detections)
        break;
      result.detections.push_back(detection_of_peak(map, p, waveform));
    }
    result.model_order = static_cast<int>(result.detections.size());
  }

  template <typename T>
  void zoom(CubeView<T> cube) {
    const MusicOptions& e = options.estimator;
    const ZoomOptions& o = options.zoom;

    // Clutter mitigation of the whole frame (section 6.1), then the coarse range-Doppler CFAR.
    ClutterResult<T>& mitigated = clutter_scratch<T>();
    if (e.clutter != ClutterMitigation::kNone)
      mitigate_clutter(cube, ClutterOptions{e.clutter, 0.0, e.threads}, mitigated);
    const CubeView<T> data = e.clutter != ClutterMitigation::kNone ? mitigated.cube.view() : cube;
    range_doppler_map(data, waveform, options.fft.map, map);
    cfar(map, options.fft.cfar, cfar_workspace, coarse);

    // Objects: CFAR clusters (strongest first) within the passband of a stronger cluster's window
    // belong to that window (its MUSIC resolves them); one window per object.
    const Passband pass{(plan.fast.factor > 1 ? 0.25 / plan.fast.factor : 0.5) * map.range_bins,
                        (plan.slow.factor > 1 ? 0.25 / plan.slow.factor : 0.5) * map.doppler_bins};
    objects.clear();  // index of each object's strongest peak
    for (std::size_t i = 0; i < coarse.peaks.size(); ++i) {
      const CfarPeak& p = coarse.peaks[i];
      bool grouped = false;
      for (std::size_t j : objects) {
        const CfarPeak& q = coarse.peaks[j];
        grouped |=
            std::abs(p.range_index - q.range_index) <= pass.range_bins &&
            doppler_apart(p.doppler_index, q.doppler_index, map.doppler_bins) <= pass.doppler_bins;
      }
      if (!grouped) objects.push_back(i);
    }
    result.objects = static_cast<int>(objects.size());
    const std::size_t windows =
        std::min<std::size_t>(objects.size(), static_cast<std::size_t>(o.max_windows));
    result.windows_dropped = static_cast<int>(objects.size() - windows);

    // Per window: MUSIC, passband peaks (or the coarse peak when MUSIC keeps none).
    if (found.size() < windows) found.resize(windows);
    for (std::size_t i = 0; i < windows; ++i) found[i].clear();
    // A fixed schedule (window i on thread i mod T): each thread's window scratch is sized in the
    // first frame with as many windows as threads, not when the dynamic schedule first gives it
    // one.
    parallel_for_static(windows, e.threads, [&](std::size_t i) {
      const CfarPeak& peak = coarse.peaks[objects[i]];
      const NormalizedTone centre{map.fast_cycles(peak.range_index),
                                  map.slow_cycles(peak.doppler_index), 0.0};
      // The window and its MUSIC result: the running thread's, kept between windows and frames.
      thread_local ZoomWindow win;
      thread_local MusicPeaksResult r;
      zoom_window(data, centre, plan.fast, plan.slow, o.stopband_db, win);
      MusicWindowOptions wo;
      wo.subarray = e.subarray;
      wo.grid = o.grid;
      wo.grid.fast_centered = true;  // the window is mixed down to the object
      wo.model_order = e.model_order;
      wo.forward_backward = e.forward_backward;
      wo.map = win.map;
      wo.max_peaks = o.max_peaks_per_window;
      wo.max_model_order = o.max_model_order;
      wo.threads = 1;  // windows run in parallel
      music_spectrum_peaks(win.cube.view(), wo, r);
      for (const MusicPeak& p : r.peaks)
        if (std::abs(p.window_tone.fast) <= win.fast_passband &&
            std::abs(p.window_tone.slow) <= win.slow_passband)
          found[i].push_back(p.tone);
      if (found[i].empty()) {
        const Detection d = detection_of_peak(map, peak, waveform);
        found[i].push_back(tone_of_target(waveform, d));
      }
    });

    // Initial targets, strongest window first, duplicates (same target from two windows) dropped.
    RefineOptions ro = o.refine;
    ro.remove_chirp_mean = ro.remove_chirp_mean || e.clutter != ClutterMitigation::kNone ||
                           options.fft.map.remove_chirp_mean;
    tones.clear();
    for (std::size_t i = 0; i < windows; ++i)
      for (const NormalizedTone& t : found[i]) {
        bool duplicate = false;
        for (const NormalizedTone& u : tones)
          duplicate |= bins_apart(t, u, cube.N, cube.P, cube.L) < ro.merge_bins;
        if (!duplicate) tones.push_back(t);
      }
    initial.clear();
    for (const NormalizedTone& t : tones) initial.push_back(target_of_tone(waveform, t));
    refine(data, waveform, initial, ro, refined);
    result.detections = refined.detections;
    result.extended_fits = refined.extended_fits;
    result.model_order = static_cast<int>(result.detections.size());
  }
};

Detector::Detector(const Waveform& w, const DetectorOptions& o)
    : impl_(std::make_unique<Impl>(w, o)) {}
Detector::~Detector() = default;
Detector::Detector(Detector&&) noexcept = default;
Detector& Detector::operator=(Detector&&) noexcept = default;

const DetectionResult& Detector::process(CubeView<float> frame) {
  return impl_->process(frame);
}
const DetectionResult& Detector::process(CubeView<double> frame) {
  return impl_->process(frame);
}

const DetectionResult& Detector::process(Int16CubeView frame) {
  const Waveform& w = impl_->waveform;
  FMCWNET_REQUIRE(frame.data != nullptr, "frame has no data");
  FMCWNET_REQUIRE(
      frame.L == w.elements() && frame.P == w.chirps_per_frame && frame.N == w.samples_per_chirp,
      "frame shape (" << frame.L << ", " << frame.P << ", " << frame.N
                      << ", 2) does not match the waveform (rx, chirps_per_frame, "
                         "samples_per_chirp, 2) = ("
                      << w.elements() << ", " << w.chirps_per_frame << ", " << w.samples_per_chirp
                      << ", 2)");
  CubeF& c = impl_->converted;
  if (c.data.size() != frame.size()) c = CubeF(frame.L, frame.P, frame.N);
  for (std::size_t i = 0; i < frame.size(); ++i)
    c.data[i] = {static_cast<float>(frame.data[2 * i]), static_cast<float>(frame.data[2 * i + 1])};
  return impl_->process(c.view());
}

const Waveform& Detector::waveform() const {
  return impl_->waveform;
}
const DetectorOptions& Detector::options() const {
  return impl_->options;
}

template <typename T>
DetectionResult detect_music(CubeView<T> cube, const Waveform& w, const MusicOptions& o) {
  DetectorOptions d;
  d.method = DetectionMethod::kMusic;
  d.estimator = o;
  d.threads = o.threads;
  return Detector(w, d).process(cube);
}

template <typename T>
DetectionResult detect_zoom(CubeView<T> cube, const Waveform& w, const MusicOptions& e,
                            const ZoomOptions& z, const FftOptions& coarse) {
  DetectorOptions d;
  d.method = DetectionMethod::kZoom;
  d.estimator = e;
  d.zoom = z;
  d.fft = coarse;
  d.threads = e.threads;
  return Detector(w, d).process(cube);
}

template <typename T>
DetectionResult detect_fft(CubeView<T> cube, const Waveform& w, const FftOptions& o) {
  DetectorOptions d;
  d.method = DetectionMethod::kFft;
  d.fft = o;
  d.threads = o.cfar.threads;
  return Detector(w, d).process(cube);
}

#define FMCWNET_DETECTOR_INSTANTIATE(T)                                                     \
  template DetectionResult detect_music(CubeView<T>, const Waveform&, const MusicOptions&); \
  template DetectionResult detect_zoom(CubeView<T>, const Waveform&, const MusicOptions&,   \
                                       const ZoomOptions&, const FftOptions&);              \
  template DetectionResult detect_fft(CubeView<T>, const Waveform&, const FftOptions&);
FMCWNET_DETECTOR_INSTANTIATE(float)
FMCWNET_DETECTOR_INSTANTIATE(double)
#undef FMCWNET_DETECTOR_INSTANTIATE

}  // namespace fmcwnet::detection
