#pragma once
// One measurement epoch of Nowak 2019: Gauss-Newton least squares of eqs. (13)-(22) for the drone
// east/north and one azimuth error per radar, solved in reduced form.
//
// Why reduced: in eq. (19) each azimuth error delta_i appears only in its own azimuth row (a 1 in
// column 2+i). Minimizing over delta_i makes that row's residual zero, so the azimuth rows carry no
// position information: the position update comes from the range rows alone (a 2x2 normal
// system) and delta_i = (A_mi - A_mi^0) - [m_Axi m_Ayi] * [dx dy]^T. This is exactly eq. (20)'s
// solution of the 2n x (n+2) system (reference_full_system.hpp keeps the printed form for the test
// that shows it), at O(n) per iteration and without allocation.

#include <Eigen/Core>

#include <cmath>
#include <limits>

#include "fmcwnet/core/angles.hpp"

namespace fmcwnet::calibration {

struct EpochSolution {
  Eigen::Vector2d start_en_m = Eigen::Vector2d::Zero();     // eq. (14)
  Eigen::Vector2d position_en_m = Eigen::Vector2d::Zero();  // eq. (22), last iteration
  Eigen::Vector2d last_step_m = Eigen::Vector2d::Zero();    // the last (dx, dy) of eq. (21)
  int start_radar = -1;  // the radar whose position fix started the iteration
  int iterations = 0;
  bool converged = false;  // last |dx| and |dy| <= convergence_m
  // Range-only horizontal dilution of precision sqrt(trace((J^T J)^-1)) at the last linearization;
  // +inf when the range directions are parallel.
  double hdop = std::numeric_limits<double>::infinity();
};

// Solves one epoch. Inputs for the k radars of the epoch, in the same order: site_en (2, k) radar
// east/north in the common frame; north_offset_rad (k) azimuth of each site's true north in the
// frame; distance_m (k) horizontal distance (eq. 5); azimuth_rad (k) measured azimuth from the
// radar's own north. Outputs: delta_rad (k) the azimuth errors of eq. (21) from the last iteration
// (wrapped); range_residual_m (k) the range rows' residuals after the last update.
template <typename Sites, typename Offsets, typename Distances, typename Azimuths, typename Out1,
          typename Out2>
EpochSolution solve_epoch(const Eigen::MatrixBase<Sites>& site_en,
                          const Eigen::MatrixBase<Offsets>& north_offset_rad,
                          const Eigen::MatrixBase<Distances>& distance_m,
                          const Eigen::MatrixBase<Azimuths>& azimuth_rad, int max_iterations,
                          double convergence_m, const Eigen::MatrixBase<Out1>& delta_out,
                          const Eigen::MatrixBase<Out2>& range_residual_out) {
  auto& delta = const_cast<Eigen::MatrixBase<Out1>&>(delta_out).derived();
  auto& range_residual = const_cast<Eigen::MatrixBase<Out2>&>(range_residual_out).derived();
  const Eigen::Index k = distance_m.size();
  EpochSolution sol;

  // eq. (14), with sin/cos as in eq. (1) (erratum): the fix of the nearest radar, whose bias moves
  // the start the least (about D * |delta|). Its azimuth is turned from its own north to the frame.
  Eigen::Index s = 0;
  for (Eigen::Index i = 1; i < k; ++i)
    if (distance_m[i] < distance_m[s]) s = i;
  const double a_s = azimuth_rad[s] + north_offset_rad[s];
  double px = site_en(0, s) + distance_m[s] * std::sin(a_s);
  double py = site_en(1, s) + distance_m[s] * std::cos(a_s);
  sol.start_radar = static_cast<int>(s);
  sol.start_en_m = Eigen::Vector2d(px, py);

  for (int it = 1; it <= max_iterations; ++it) {
    // Range rows of eq. (18): m_D = (dx, dy) / D^0, d = D_m2D - D^0 (eq. 16).
    double n00 = 0.0, n01 = 0.0, n11 = 0.0, b0 = 0.0, b1 = 0.0;
    for (Eigen::Index i = 0; i < k; ++i) {
      const double dx = px - site_en(0, i), dy = py - site_en(1, i);
      const double r = std::sqrt(dx * dx + dy * dy);
      const double ux = dx / r, uy = dy / r, dd = distance_m[i] - r;
      n00 += ux * ux;
      n01 += ux * uy;
      n11 += uy * uy;
      b0 += ux * dd;
      b1 += uy * dd;
    }
    const double det = n00 * n11 - n01 * n01;
    const double stepx = (n11 * b0 - n01 * b1) / det;
    const double stepy = (n00 * b1 - n01 * b0) / det;
    sol.hdop = det > 0.0 ? std::sqrt((n00 + n11) / det) : std::numeric_limits<double>::infinity();
    sol.iterations = it;
    // The paper's stopping rule after eq. (22): iterate while |dx| > 1 m or |dy| > 1 m.
    sol.converged = std::abs(stepx) <= convergence_m && std::abs(stepy) <= convergence_m;
    if (sol.converged || it == max_iterations) {
      // Azimuth rows at the same linearization point (eqs. (17), (18)): delta_i of eq. (21).
      for (Eigen::Index i = 0; i < k; ++i) {
        const double dx = px - site_en(0, i), dy = py - site_en(1, i);
        const double r2 = dx * dx + dy * dy, r = std::sqrt(r2);
        const double a0 = azimuth_of(dx, dy) - north_offset_rad[i];
        const double da = wrap_angle(azimuth_rad[i] - a0);
        delta[i] = wrap_angle(da - (dy * stepx - dx * stepy) / r2);
        range_residual[i] = (distance_m[i] - r) - (dx * stepx + dy * stepy) / r;
      }
    }
    px += stepx;
    py += stepy;
    sol.last_step_m = Eigen::Vector2d(stepx, stepy);
    if (sol.converged) break;
  }
  sol.position_en_m = Eigen::Vector2d(px, py);
  return sol;
}

}  // namespace fmcwnet::calibration
