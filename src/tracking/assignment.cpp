// Hungarian method, shortest augmenting paths with potentials (Kuhn 1955; Munkres 1957; the
// O(n^2 m) form of Jonker & Volgenant 1987 without their initialisation heuristics).
#include "fmcwnet/tracking/assignment.hpp"

#include <cmath>
#include <limits>

#include "fmcwnet/core/error.hpp"

namespace fmcwnet::tracking {

const std::vector<int>& AssignmentSolver::solve(const Eigen::Ref<const Eigen::MatrixXd>& cost) {
  const int rows = static_cast<int>(cost.rows()), cols = static_cast<int>(cost.cols());
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i)
      FMCWNET_REQUIRE(std::isfinite(cost(i, j)),
                      "assignment cost [" << i << ", " << j << "] must be finite, got " << cost(i, j));
  result_.assign(static_cast<std::size_t>(rows), -1);
  if (rows == 0 || cols == 0) return result_;
  const bool flip = rows > cols;  // the method wants n <= m: solve the transpose
  if (flip) transposed_ = cost.transpose();
  const auto a = [&](int i, int j) { return flip ? transposed_(i, j) : cost(i, j); };
  const int n = flip ? cols : rows, m = flip ? rows : cols;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  u_.assign(static_cast<std::size_t>(n) + 1, 0.0);
  v_.assign(static_cast<std::size_t>(m) + 1, 0.0);
  p_.assign(static_cast<std::size_t>(m) + 1, 0);  // p_[j]: row (1-based) assigned to column j
  way_.assign(static_cast<std::size_t>(m) + 1, 0);
  for (int i = 1; i <= n; ++i) {
    p_[0] = i;
    int j0 = 0;
    minv_.assign(static_cast<std::size_t>(m) + 1, kInf);
    used_.assign(static_cast<std::size_t>(m) + 1, 0);
    do {
      used_[j0] = 1;
      const int i0 = p_[j0];
      double delta = kInf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used_[j]) continue;
        const double reduced = a(i0 - 1, j - 1) - u_[i0] - v_[j];
        if (reduced < minv_[j]) {
          minv_[j] = reduced;
          way_[j] = j0;
        }
        if (minv_[j] < delta) {
          delta = minv_[j];
          j1 = j;
        }
      }
      for (int j = 0; j <= m; ++j) {
        if (used_[j]) {
          u_[p_[j]] += delta;
          v_[j] -= delta;
        } else {
          minv_[j] -= delta;
        }
      }
      j0 = j1;
    } while (p_[j0] != 0);
    do {  // augment along the path
      const int j1 = way_[j0];
      p_[j0] = p_[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  for (int j = 1; j <= m; ++j) {
    if (p_[j] == 0) continue;
    const int row = flip ? j - 1 : p_[j] - 1, col = flip ? p_[j] - 1 : j - 1;
    if (cost(row, col) < kForbiddenCost) result_[static_cast<std::size_t>(row)] = col;
  }
  return result_;
}

std::vector<int> solve_assignment(const Eigen::Ref<const Eigen::MatrixXd>& cost) {
  AssignmentSolver solver;
  return solver.solve(cost);
}

}  // namespace fmcwnet::tracking
