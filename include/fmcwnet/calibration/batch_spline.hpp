#pragma once
// Continuous-time drone trajectory of the batch calibration: a uniform cubic B-spline in east and
// north (docs/calibration-batch.md argues the choice).

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>

namespace fmcwnet::calibration {

// Weights of the four control points that shape the curve at one time, and their time derivatives.
struct SplineBasis {
  int first = 0;                  // index of the first of the four control points
  std::array<double, 4> w{};      // position weights B_j(u)
  std::array<double, 4> dw_dt{};  // velocity weights dB_j/dt
};

// Uniform cubic B-spline basis at time t for `segments` segments of length dt starting at t0.
// Outside [t0, t0 + segments*dt] the end segment's cubic is extended.
inline SplineBasis spline_basis(double t0, double dt, int segments, double t) {
  const double inv_dt = 1.0 / dt, s = (t - t0) * inv_dt;
  const int k = std::clamp(static_cast<int>(std::floor(s)), 0, segments - 1);
  const double u = s - k, u2 = u * u, u3 = u2 * u, v = 1.0 - u;
  constexpr double kSixth = 1.0 / 6.0;
  SplineBasis b;
  b.first = k;
  b.w = {v * v * v * kSixth, (3.0 * u3 - 6.0 * u2 + 4.0) * kSixth,
         (-3.0 * u3 + 3.0 * u2 + 3.0 * u + 1.0) * kSixth, u3 * kSixth};
  b.dw_dt = {-0.5 * v * v * inv_dt, (1.5 * u2 - 2.0 * u) * inv_dt, (-1.5 * u2 + u + 0.5) * inv_dt,
             0.5 * u2 * inv_dt};
  return b;
}

// p(t) = sum_j B_j(u) c_(k+j): east/north of the drone in the common frame (m) against time (s).
struct SplineTrajectory {
  double t0_s = 0.0;
  double knot_spacing_s = 1.0;
  Eigen::Matrix<double, Eigen::Dynamic, 2> control_m;  // (segments + 3) x 2: east, north

  int segments() const { return static_cast<int>(control_m.rows()) - 3; }
  double t_end_s() const { return t0_s + segments() * knot_spacing_s; }
  SplineBasis basis(double t) const { return spline_basis(t0_s, knot_spacing_s, segments(), t); }

  Eigen::Vector2d position(double t) const {
    const SplineBasis b = basis(t);
    Eigen::Vector2d p = Eigen::Vector2d::Zero();
    for (int j = 0; j < 4; ++j) p += b.w[j] * control_m.row(b.first + j).transpose();
    return p;
  }
  Eigen::Vector2d velocity(double t) const {
    const SplineBasis b = basis(t);
    Eigen::Vector2d v = Eigen::Vector2d::Zero();
    for (int j = 0; j < 4; ++j) v += b.dw_dt[j] * control_m.row(b.first + j).transpose();
    return v;
  }
};

}  // namespace fmcwnet::calibration
