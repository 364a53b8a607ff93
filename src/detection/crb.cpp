#include "fmcwnet/detection/crb.hpp"

#include <cmath>
#include <limits>

#include "fmcwnet/core/angles.hpp"
#include "fmcwnet/core/error.hpp"

namespace fmcwnet::detection {

std::array<double, 3> frequency_crb(int N, int P, int L, double snr) {
  FMCWNET_REQUIRE(N >= 1 && P >= 1 && L >= 1, "crb: cube sizes must be >= 1");
  FMCWNET_REQUIRE(std::isfinite(snr) && snr > 0.0,
                  "crb: snr must be positive and finite, got " << snr);
  const double M = static_cast<double>(N) * P * L;
  // Fisher information of w_i after eliminating the phase: 2 SNR M var(x_i), var(x_i) = (N_i^2 - 1)
  // / 12.
  auto bound = [&](int n) {
    return n < 2 ? std::numeric_limits<double>::infinity()
                 : 6.0 / (snr * M * (static_cast<double>(n) * n - 1.0));
  };
  return {bound(N), bound(P), bound(L)};
}

CrbResult crb(const Waveform& w, const Detection& target, double snr_db, bool coupling) {
  w.validate();
  FMCWNET_REQUIRE(std::isfinite(snr_db), "crb: snr_db must be finite, got " << snr_db);
  FMCWNET_REQUIRE(
      std::isfinite(target.azimuth_rad) && std::abs(target.azimuth_rad) < 0.5 * kPi,
      "crb: target azimuth_rad must be inside (-pi/2, pi/2), got " << target.azimuth_rad);
  const auto var =
      frequency_crb(w.samples_per_chirp, w.chirps_per_frame, w.elements(), std::pow(10.0, snr_db / 10.0));
  const double lambda = w.wavelength_m();
  // Jacobian d(w_r, w_d, w_s) / d(R, v, phi): upper triangular.
  const double j_rr = 2.0 * kPi * w.sample_period_s() * 2.0 * w.slope_hz_per_s() / kSpeedOfLight;
  const double j_rv = coupling ? 2.0 * kPi * w.sample_period_s() * 2.0 / lambda : 0.0;
  const double j_vv = 2.0 * kPi * w.chirp_interval_s * 2.0 / lambda;
  const double j_ss = 2.0 * kPi * w.spacing_m() / lambda * std::cos(target.azimuth_rad);
  const double var_v = var[1] / (j_vv * j_vv);  // v = w_d / j_vv
  const double var_r = (var[0] + (j_rv == 0.0 ? 0.0 : j_rv * j_rv * var_v)) /
                       (j_rr * j_rr);  // R = (w_r - j_rv v) / j_rr
  CrbResult r;
  r.range_m = std::sqrt(var_r);
  r.velocity_mps = std::sqrt(var_v);
  r.azimuth_rad = std::sqrt(var[2]) / j_ss;
  return r;
}

}  // namespace fmcwnet::detection
