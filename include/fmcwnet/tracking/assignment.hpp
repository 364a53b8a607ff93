#pragma once
// Optimal linear assignment (the Hungarian method, Kuhn 1955 / Munkres 1957, in the O(n^2 m)
// shortest-augmenting-path form with row and column potentials).

#include <Eigen/Core>

#include <vector>

namespace fmcwnet::tracking {

// Cost of a pair that must not be assigned (outside the gate). Finite, so potentials stay exact.
inline constexpr double kForbiddenCost = 1e12;

// Reusable workspace: construct once, call solve() per frame; no allocation once the largest
// problem size has been seen.
class AssignmentSolver {
 public:
  // Minimum-total-cost assignment of the rows of `cost` (r x c, any shape) to distinct columns.
  // Returns, per row, the assigned column or -1 (rows beyond the column count, and pairs whose
  // cost is >= kForbiddenCost, stay unassigned). Costs must be finite (InvalidInput otherwise).
  const std::vector<int>& solve(const Eigen::Ref<const Eigen::MatrixXd>& cost);

 private:
  std::vector<double> u_, v_, minv_;
  std::vector<int> p_, way_, result_;
  std::vector<char> used_;
  Eigen::MatrixXd transposed_;
};

// One-shot form of AssignmentSolver::solve.
std::vector<int> solve_assignment(const Eigen::Ref<const Eigen::MatrixXd>& cost);

}  // namespace fmcwnet::tracking
