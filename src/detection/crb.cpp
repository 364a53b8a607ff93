#include "fmcwnet/detection/crb.hpp"

#include <Eigen/Eigenvalues>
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

CrbResult crb(const Waveform& w, const Detection& target, double snr_db) {
  w.validate();
  FMCWNET_REQUIRE(std::isfinite(snr_db), "crb: snr_db must be finite, got " << snr_db);
  FMCWNET_REQUIRE(
      std::isfinite(target.azimuth_rad) && std::abs(target.azimuth_rad) < 0.5 * kPi,
      "crb: target azimuth_rad must be inside (-pi/2, pi/2), got " << target.azimuth_rad);
  const auto var =
      frequency_crb(w.samples_per_chirp, w.chirps_per_frame, w.elements(), std::pow(10.0, snr_db / 10.0));
  const auto J = tone_jacobian(w, target);  // cycles per (m, m/s, rad)
  // Fisher information of (R, v, phi): sum over the axes with two or more samples of
  // (2 pi J_i)^T (2 pi J_i) / var_i, normalised to a unit diagonal before the eigen-decomposition.
  Eigen::Matrix3d F = Eigen::Matrix3d::Zero();
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(var[i])) continue;
    Eigen::Vector3d g(J[i][0], J[i][1], J[i][2]);
    g *= 2.0 * kPi;
    F += g * g.transpose() / var[i];
  }
  const double inf = std::numeric_limits<double>::infinity();
  double sigma[3] = {inf, inf, inf};
  Eigen::Vector3d scale;
  for (int j = 0; j < 3; ++j) scale(j) = F(j, j) > 0.0 ? 1.0 / std::sqrt(F(j, j)) : 0.0;
  const Eigen::Matrix3d Fn = scale.asDiagonal() * F * scale.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(Fn);
  for (int j = 0; j < 3; ++j) {
    if (scale(j) == 0.0) continue;  // no information at all
    double v = 0.0, null = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double u = eig.eigenvectors()(j, k), lambda = eig.eigenvalues()(k);
      if (lambda > 1e-12 * eig.eigenvalues().maxCoeff())
        v += u * u / lambda;
      else
        null += u * u;
    }
    if (null < 1e-12) sigma[j] = std::sqrt(v) * scale(j);  // not confounded with a blind direction
  }
  return {sigma[0], sigma[1], sigma[2]};
}

}  // namespace fmcwnet::detection
