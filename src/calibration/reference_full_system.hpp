#pragma once
// Reference only (tests and benchmark): the per-epoch solve exactly as printed in Nowak 2019,
// eqs. (13)-(22), with the full 2n x (n+2) design matrix of eq. (19) and
// X = (A^T A)^-1 A^T d of eq. (20). The library uses the reduced form in epoch_solver.hpp, which
// gives the same numbers; this file exists to show that.

#include <Eigen/Dense>

#include <cmath>

#include "fmcwnet/calibration/epoch_solver.hpp"

namespace fmcwnet::calibration::reference {

// Same inputs, outputs and start/stop rules as solve_epoch().
inline EpochSolution solve_epoch_full(const Eigen::Matrix2Xd& site_en,
                                      const Eigen::VectorXd& north_offset_rad,
                                      const Eigen::VectorXd& distance_m,
                                      const Eigen::VectorXd& azimuth_rad, int max_iterations,
                                      double convergence_m, Eigen::VectorXd& delta_rad,
                                      Eigen::VectorXd& range_residual_m) {
  const Eigen::Index n = distance_m.size();
  delta_rad.resize(n);
  range_residual_m.resize(n);
  EpochSolution sol;
  Eigen::Index s = 0;
  for (Eigen::Index i = 1; i < n; ++i)
    if (distance_m[i] < distance_m[s]) s = i;
  // eq. (14), sin/cos as in eq. (1) (erratum).
  const double a_s = azimuth_rad[s] + north_offset_rad[s];
  Eigen::Vector2d p(site_en(0, s) + distance_m[s] * std::sin(a_s),
                    site_en(1, s) + distance_m[s] * std::cos(a_s));
  sol.start_radar = static_cast<int>(s);
  sol.start_en_m = p;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * n, n + 2);
  Eigen::VectorXd d(2 * n);
  for (int it = 1; it <= max_iterations; ++it) {
    for (Eigen::Index i = 0; i < n; ++i) {
      const double dx = p.x() - site_en(0, i), dy = p.y() - site_en(1, i);
      const double r2 = dx * dx + dy * dy, r = std::sqrt(r2);
      a(2 * i, 0) = dx / r;  // m_Dx, m_Dy
      a(2 * i, 1) = dy / r;
      a(2 * i + 1, 0) = dy / r2;  // m_Ax, m_Ay of A = atan2(dx, dy)
      a(2 * i + 1, 1) = -dx / r2;
      a(2 * i + 1, 2 + i) = 1.0;
      d[2 * i] = distance_m[i] - r;  // eq. (16)
      // eq. (17) in the radar's own north; the difference wrapped (conventions).
      d[2 * i + 1] = wrap_angle(azimuth_rad[i] - (azimuth_of(dx, dy) - north_offset_rad[i]));
    }
    const Eigen::MatrixXd ata = a.transpose() * a;
    const Eigen::VectorXd x = ata.inverse() * a.transpose() * d;  // eq. (20)
    Eigen::MatrixXd range_rows(n, 2);
    for (Eigen::Index i = 0; i < n; ++i) range_rows.row(i) = a.block(2 * i, 0, 1, 2);
    const Eigen::Matrix2d n2 = range_rows.transpose() * range_rows;
    sol.hdop = std::sqrt(n2.inverse().trace());
    sol.iterations = it;
    sol.converged = std::abs(x[0]) <= convergence_m && std::abs(x[1]) <= convergence_m;
    if (sol.converged || it == max_iterations) {
      const Eigen::VectorXd res = d - a * x;
      for (Eigen::Index i = 0; i < n; ++i) {
        delta_rad[i] = wrap_angle(x[2 + i]);  // eq. (21)
        range_residual_m[i] = res[2 * i];
      }
    }
    p += x.head<2>();  // eq. (22)
    sol.last_step_m = x.head<2>();
    if (sol.converged) break;
  }
  sol.position_en_m = p;
  return sol;
}

}  // namespace fmcwnet::calibration::reference
