// The Hungarian solver against brute force over every assignment.
#include <fmcwnet/core/error.hpp>
#include <fmcwnet/tracking/assignment.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

namespace {

using fmcwnet::tracking::kForbiddenCost;
using fmcwnet::tracking::solve_assignment;

// Minimum cost over all injective maps of the smaller side into the larger (brute force);
// forbidden pairs count as unassigned at cost 0 but the solver must first maximise assignments.
double brute_force(const Eigen::MatrixXd& c) {
  const bool flip = c.rows() > c.cols();
  const Eigen::MatrixXd a = flip ? Eigen::MatrixXd(c.transpose()) : c;
  std::vector<int> cols(static_cast<std::size_t>(a.cols()));
  std::iota(cols.begin(), cols.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {
    double total = 0.0;
    for (int i = 0; i < a.rows(); ++i) total += a(i, cols[static_cast<std::size_t>(i)]);
    best = std::min(best, total);
  } while (std::next_permutation(cols.begin(), cols.end()));
  return best;
}

double cost_of(const Eigen::MatrixXd& c, const std::vector<int>& rows) {
  double total = 0.0;
  for (int i = 0; i < c.rows(); ++i)
    if (rows[static_cast<std::size_t>(i)] >= 0) total += c(i, rows[static_cast<std::size_t>(i)]);
  return total;
}

TEST(Assignment, MatchesBruteForceOnRandomRectangularProblems) {
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(0.0, 10.0);
  std::uniform_int_distribution<int> size(1, 6);
  for (int trial = 0; trial < 300; ++trial) {
    const int r = size(gen), c = size(gen);
    Eigen::MatrixXd m(r, c);
    for (int i = 0; i < r; ++i)
      for (int j = 0; j < c; ++j) m(i, j) = u(gen);
    const std::vector<int> a = solve_assignment(m);
    ASSERT_EQ(static_cast<int>(a.size()), r);
    std::vector<int> seen;
    for (int j : a)
      if (j >= 0) seen.push_back(j);
    ASSERT_EQ(static_cast<int>(seen.size()), std::min(r, c)) << "every row of the smaller side assigned";
    std::sort(seen.begin(), seen.end());
    ASSERT_TRUE(std::adjacent_find(seen.begin(), seen.end()) == seen.end()) << "columns distinct";
    EXPECT_NEAR(cost_of(m, a), brute_force(m), 1e-9) << "trial " << trial;
  }
}

TEST(Assignment, KnownThreeByThree) {
  Eigen::MatrixXd m(3, 3);
  m << 4, 1, 3, 2, 0, 5, 3, 2, 2;  // optimum 1 + 2 + 2 = 5: rows -> 1, 0, 2
  EXPECT_EQ(solve_assignment(m), (std::vector<int>{1, 0, 2}));
}

TEST(Assignment, ForbiddenPairsStayUnassigned) {
  Eigen::MatrixXd m(2, 2);
  m << 1.0, kForbiddenCost, kForbiddenCost, kForbiddenCost;
  EXPECT_EQ(solve_assignment(m), (std::vector<int>{0, -1}));
}

TEST(Assignment, EmptyAndNonFinite) {
  EXPECT_TRUE(solve_assignment(Eigen::MatrixXd(0, 3)).empty());
  EXPECT_EQ(solve_assignment(Eigen::MatrixXd(2, 0)), (std::vector<int>{-1, -1}));
  Eigen::MatrixXd m(1, 1);
  m(0, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(solve_assignment(m), fmcwnet::InvalidInput);
}

}  // namespace
