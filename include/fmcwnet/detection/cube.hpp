#pragma once
// A frame of beat samples, layout [rx antenna l][chirp p][fast-time sample n], C order
// (numpy shape (L, P, N)); see docs/conventions.md.

#include <complex>
#include <cstddef>
#include <vector>

#include "fmcwnet/core/error.hpp"

namespace fmcwnet::detection {

template <typename T>
struct CubeView {  // non-owning, e.g. over a numpy array
  const std::complex<T>* data = nullptr;
  int L = 0, P = 0, N = 0;
  const std::complex<T>& operator()(int l, int p, int n) const {
    return data[(static_cast<std::size_t>(l) * P + p) * N + n];
  }
  std::size_t size() const { return static_cast<std::size_t>(L) * P * N; }
};

template <typename T>
struct Cube {  // owning
  int L = 0, P = 0, N = 0;
  std::vector<std::complex<T>> data;
  Cube() = default;
  Cube(int l, int p, int n) : L(l), P(p), N(n), data(static_cast<std::size_t>(l) * p * n) {
    FMCWNET_REQUIRE(l > 0 && p > 0 && n > 0,
                    "cube shape must be positive, got (" << l << ", " << p << ", " << n << ")");
  }
  std::complex<T>& operator()(int l, int p, int n) {
    return data[(static_cast<std::size_t>(l) * P + p) * N + n];
  }
  const std::complex<T>& operator()(int l, int p, int n) const {
    return data[(static_cast<std::size_t>(l) * P + p) * N + n];
  }
  CubeView<T> view() const { return {data.data(), L, P, N}; }
  operator CubeView<T>() const { return view(); }
};

using CubeD = Cube<double>;
using CubeF = Cube<float>;

// One detected target, SI units; azimuth positive toward the side of element 0.
struct Detection {
  double range_m = 0.0;
  double azimuth_rad = 0.0;
  double radial_velocity_mps = 0.0;  // positive = receding
  double power_db = 0.0;
};

// What every detector returns (MUSIC paper/zoom modes and the FFT + CFAR chain).
struct DetectionResult {
  int model_order = 0;                // K (MDL/AIC or given); the FFT chain: number of detections
  std::vector<Detection> detections;  // strongest first
  int objects = 0;                    // zoom: objects (grouped CFAR clusters) found in the frame
  int windows_dropped = 0;  // zoom: objects beyond max_windows, not zoomed (weakest first)
  int extended_fits = 0;    // zoom: detections of extended targets (RefineOptions::max_joint_group)
};

}  // namespace fmcwnet::detection
