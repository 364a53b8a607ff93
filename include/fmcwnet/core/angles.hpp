#pragma once
// Angle helpers. Conventions (docs/conventions.md): radians inside, any azimuth
// difference wrapped to (-pi, pi] before it is used or averaged.

#include <cmath>
#include <complex>

namespace fmcwnet {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kSpeedOfLight = 299792458.0;  // m/s

constexpr double deg_to_rad(double deg) { return deg * (kPi / 180.0); }
constexpr double rad_to_deg(double rad) { return rad * (180.0 / kPi); }

// Wraps an angle to (-pi, pi].
inline double wrap_angle(double a) {
  // Fast paths for |a| <= 3 pi (one exact subtraction, Sterbenz; same value as below).
  if (a > -kPi && a <= kPi) return a;
  if (a > kPi && a <= 3.0 * kPi) return a - 2.0 * kPi;
  if (a <= -kPi && a > -3.0 * kPi) return a + 2.0 * kPi;
  double w = std::remainder(a, 2.0 * kPi);  // in [-pi, pi]
  if (w <= -kPi) w += 2.0 * kPi;
  return w;
}

// Circular mean of angles [first, last) (eq. (12), Nowak 2019, averaged wrap-safe).
template <typename It>
double circular_mean(It first, It last) {
  double s = 0.0, c = 0.0;
  for (; first != last; ++first) {
    s += std::sin(*first);
    c += std::cos(*first);
  }
  return std::atan2(s, c);
}

// Network azimuth, clockwise from north: A = atan2(east, north).
inline double azimuth_of(double east, double north) { return std::atan2(east, north); }

// exp(j 2 pi cycles): a phasor of `cycles` turns.
inline std::complex<double> cis(double cycles) { return std::polar(1.0, 2.0 * kPi * cycles); }

}  // namespace fmcwnet
