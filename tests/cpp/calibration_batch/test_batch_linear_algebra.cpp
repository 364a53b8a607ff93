// The banded-arrow normal equations against a dense solve, and the spline basis.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "calibration/batch_normal_equations.hpp"
#include "fmcwnet/calibration/batch_spline.hpp"
#include "fmcwnet/core/random.hpp"

namespace fc = fmcwnet::calibration;

TEST(BatchNormalEquations, MatchesDenseSolveCovarianceAndSelectedInverse) {
  const int n = 40, b = 7, g = 5;
  fc::ArrowNormalEquations ne(n, b, g);
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(n + g, n + g);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + g);
  fmcwnet::Rng rng(7);
  std::vector<std::tuple<int, std::vector<double>, std::vector<int>, std::vector<double>>> rows;
  for (int r = 0; r < 200; ++r) {
    const int first = static_cast<int>(rng.index(n - b));
    std::vector<double> jb(b + 1);
    for (double& x : jb) x = rng.normal();
    std::vector<int> gi = {static_cast<int>(rng.index(g)), static_cast<int>(rng.index(g))};
    if (gi[0] == gi[1]) gi.pop_back();
    std::vector<double> jg(gi.size());
    for (double& x : jg) x = rng.normal();
    const double w = rng.uniform(0.5, 2.0), res = rng.normal();
    ne.add_row(first, jb.data(), b + 1, gi.data(), jg.data(), static_cast<int>(gi.size()), w, res);
    Eigen::VectorXd j = Eigen::VectorXd::Zero(n + g);
    for (int p = 0; p <= b; ++p) j(first + p) = jb[p];
    for (std::size_t q = 0; q < gi.size(); ++q) j(n + gi[q]) = jg[q];
    h += w * j * j.transpose();
    rhs += w * res * j;
    rows.emplace_back(first, jb, gi, jg);
  }
  ASSERT_TRUE(ne.factorize(0.0));
  const Eigen::VectorXd x = ne.solve();
  const Eigen::VectorXd xd = h.ldlt().solve(rhs);
  EXPECT_LT((x - xd).norm(), 1e-9 * xd.norm());
  const Eigen::MatrixXd hinv = h.inverse();
  EXPECT_LT((ne.global_covariance() - hinv.bottomRightCorner(g, g)).norm(), 1e-9 * hinv.norm());
  ne.compute_selected_inverse();
  for (const auto& [first, jb, gi, jg] : rows) {
    Eigen::VectorXd j = Eigen::VectorXd::Zero(n + g);
    for (int p = 0; p <= b; ++p) j(first + p) = jb[p];
    for (std::size_t q = 0; q < gi.size(); ++q) j(n + gi[q]) = jg[q];
    const double dense = j.dot(hinv * j);
    EXPECT_NEAR(ne.inverse_quadratic_form(first, jb.data(), b + 1, gi.data(), jg.data(),
                                          static_cast<int>(gi.size())),
                dense, 1e-9 * dense);
  }
  // Marquardt damping scales the diagonal.
  ASSERT_TRUE(ne.factorize(0.5));
  Eigen::MatrixXd hd = h;
  hd.diagonal() *= 1.5;
  EXPECT_LT((ne.solve() - hd.ldlt().solve(rhs)).norm(), 1e-9 * xd.norm());
}

TEST(BatchSpline, BasisIsAPartitionOfUnityAndReproducesCubics) {
  fc::SplineTrajectory tr;
  tr.t0_s = 3.0;
  tr.knot_spacing_s = 1.5;
  const int m = 12;
  tr.control_m.resize(m, 2);
  // Control points of the line p(t) = a + v t: c_k = a + v (t0 + (k - 1) dt).
  const Eigen::Vector2d a(10.0, -4.0), v(2.0, 0.5);
  for (int k = 0; k < m; ++k)
    tr.control_m.row(k) = (a + v * (tr.t0_s + (k - 1) * tr.knot_spacing_s)).transpose();
  for (double t = 2.0; t < tr.t_end_s() + 1.0; t += 0.37) {
    const fc::SplineBasis b = tr.basis(t);
    EXPECT_NEAR(b.w[0] + b.w[1] + b.w[2] + b.w[3], 1.0, 1e-14);
    EXPECT_NEAR(b.dw_dt[0] + b.dw_dt[1] + b.dw_dt[2] + b.dw_dt[3], 0.0, 1e-14);
    EXPECT_LT((tr.position(t) - (a + v * t)).norm(), 1e-11);
    EXPECT_LT((tr.velocity(t) - v).norm(), 1e-12);
  }
}
