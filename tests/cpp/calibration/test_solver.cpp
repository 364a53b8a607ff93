// The per-epoch least squares (eqs. (13)-(22), Nowak 2019): the reduced form equals the printed
// 2n x (n+2) system, and it recovers known biases exactly without noise.
#include <gtest/gtest.h>

#include <cmath>

#include "fmcwnet/calibration/epoch_solver.hpp"
#include "calibration/reference_full_system.hpp"
#include "fmcwnet/core/angles.hpp"
#include "fmcwnet/core/random.hpp"

namespace fc = fmcwnet::calibration;
using fmcwnet::deg_to_rad;
using fmcwnet::wrap_angle;

namespace {

struct Epoch {
  Eigen::Matrix2Xd sites;
  Eigen::VectorXd offset, distance, azimuth, bias;
  Eigen::Vector2d drone;
};

// k radars within 2 km, a drone among them, biases within +-max_bias, optional noise.
Epoch random_epoch(fmcwnet::Rng& rng, int k, double max_bias, double sigma_r, double sigma_a) {
  Epoch e;
  e.sites.resize(2, k);
  e.offset.resize(k);
  e.distance.resize(k);
  e.azimuth.resize(k);
  e.bias.resize(k);
  e.drone = Eigen::Vector2d(rng.uniform(-300, 300), rng.uniform(-300, 300));
  for (int i = 0; i < k; ++i) {
    const double ang = 2.0 * fmcwnet::kPi * (i + rng.uniform(-0.2, 0.2)) / k;
    const double r = rng.uniform(500.0, 2000.0);
    e.sites.col(i) << r * std::sin(ang), r * std::cos(ang);
    e.offset[i] = rng.uniform(-1e-3, 1e-3);
    e.bias[i] = rng.uniform(-max_bias, max_bias);
    const Eigen::Vector2d d = e.drone - e.sites.col(i);
    e.distance[i] = d.norm() + sigma_r * rng.normal();
    e.azimuth[i] = wrap_angle(fmcwnet::azimuth_of(d.x(), d.y()) - e.offset[i] + e.bias[i] +
                              sigma_a * rng.normal());
  }
  return e;
}

}  // namespace

// One Gauss-Newton step from the same linearization point: eq. (20) with the 2n x (n+2) matrix
// of eq. (19) and the reduced 2x2 solve give the same update and azimuth errors.
TEST(EpochSolver, ReducedStepEqualsThePrintedFullSystem) {
  fmcwnet::Rng rng(7);
  int compared = 0;
  for (int trial = 0; trial < 500; ++trial) {
    const int k = 2 + trial % 6;
    const Epoch e = random_epoch(rng, k, deg_to_rad(15.0), 1.0, deg_to_rad(1.2));
    Eigen::VectorXd d1(k), r1(k), d2, r2;
    const fc::EpochSolution a =
        fc::solve_epoch(e.sites, e.offset, e.distance, e.azimuth, 1, 1.0, d1, r1);
    const fc::EpochSolution b =
        fc::reference::solve_epoch_full(e.sites, e.offset, e.distance, e.azimuth, 1, 1.0, d2, r2);
    // Beyond usable geometry (HDOP > 10: near-tangent range circles) the explicit inverse of
    // A^T A in the printed form loses digits; the claim is for usable epochs.
    if (!(b.hdop <= 10.0)) continue;
    ++compared;
    EXPECT_EQ(a.start_radar, b.start_radar);
    EXPECT_NEAR((a.last_step_m - b.last_step_m).norm(), 0.0, 1e-12 * (1.0 + b.last_step_m.norm()));
    EXPECT_NEAR(a.hdop, b.hdop, 1e-12 * b.hdop);
    for (int i = 0; i < k; ++i) {
      EXPECT_NEAR(d1[i], d2[i], 1e-12) << "trial " << trial << " radar " << i;
      EXPECT_NEAR(r1[i], r2[i], 1e-12 * (1.0 + std::abs(r2[i]))) << "trial " << trial;
    }
  }
  EXPECT_GT(compared, 450);
}

// Whole iterations (the paper's 1 m rule, a tight rule, and an iteration cap that is hit) for
// networks of 3-7 radars: the same iterations, positions and azimuth errors.
TEST(EpochSolver, ReducedIterationsEqualThePrintedFullSystem) {
  fmcwnet::Rng rng(8);
  for (int trial = 0; trial < 300; ++trial) {
    const int k = 3 + trial % 5;
    const Epoch e = random_epoch(rng, k, deg_to_rad(15.0), 1.0, deg_to_rad(1.2));
    const double tol[] = {1.0, 1e-6, 1e-9};
    const int cap[] = {20, 20, 2};
    for (int c = 0; c < 3; ++c) {
      Eigen::VectorXd d1(k), r1(k), d2, r2;
      const fc::EpochSolution a = fc::solve_epoch(e.sites, e.offset, e.distance, e.azimuth,
                                                  cap[c], tol[c], d1, r1);
      const fc::EpochSolution b = fc::reference::solve_epoch_full(
          e.sites, e.offset, e.distance, e.azimuth, cap[c], tol[c], d2, r2);
      ASSERT_EQ(a.iterations, b.iterations) << "trial " << trial;
      ASSERT_EQ(a.converged, b.converged);
      EXPECT_NEAR((a.position_en_m - b.position_en_m).norm(), 0.0, 1e-9);  // metres
      EXPECT_NEAR(a.hdop, b.hdop, 1e-12 * b.hdop);
      for (int i = 0; i < k; ++i) {
        EXPECT_NEAR(d1[i], d2[i], 1e-12) << "trial " << trial << " radar " << i;
        EXPECT_NEAR(r1[i], r2[i], 1e-9) << "trial " << trial << " radar " << i;
      }
    }
  }
}

TEST(EpochSolver, NoiseFreeRecoversBiasesAndPosition) {
  fmcwnet::Rng rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const int k = 2 + trial % 5;
    const Epoch e = random_epoch(rng, k, deg_to_rad(15.0), 0.0, 0.0);
    Eigen::VectorXd delta(k), res(k);
    const fc::EpochSolution s =
        fc::solve_epoch(e.sites, e.offset, e.distance, e.azimuth, 50, 1e-7, delta, res);
    ASSERT_TRUE(s.converged);
    if (k == 2 && (s.position_en_m - e.drone).norm() > 1.0) continue;  // the mirror point
    EXPECT_LT((s.position_en_m - e.drone).norm(), 1e-6);
    for (int i = 0; i < k; ++i) EXPECT_NEAR(wrap_angle(delta[i] - e.bias[i]), 0.0, 1e-9);
  }
}

TEST(EpochSolver, PaperStoppingRuleTakesAFewIterations) {
  fmcwnet::Rng rng(3);
  int total = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const Epoch e = random_epoch(rng, 3, deg_to_rad(15.0), 1.0, deg_to_rad(1.0));
    Eigen::VectorXd delta(3), res(3);
    const fc::EpochSolution s =
        fc::solve_epoch(e.sites, e.offset, e.distance, e.azimuth, 20, 1.0, delta, res);
    ASSERT_TRUE(s.converged);
    total += s.iterations;
  }
  EXPECT_LE(total, 100 * 6);  // Gauss-Newton on ranges converges quadratically
}

// Azimuths near +-180 deg (drone south of every radar) and biases that push them across: every
// difference is wrapped, so nothing jumps by 2 pi.
TEST(EpochSolver, WrapsAroundPlusMinus180) {
  Epoch e;
  e.sites.resize(2, 3);
  e.sites << 0.0, 1500.0, 3000.0, 0.0, 600.0, 0.0;
  e.offset = Eigen::Vector3d(0.0, 2e-4, -2e-4);
  e.drone = Eigen::Vector2d(1480.0, -1200.0);
  for (const double b : {-15.0, -3.0, 3.0, 15.0}) {
    e.bias = Eigen::Vector3d(deg_to_rad(b), -deg_to_rad(b), deg_to_rad(b - 1.0));
    e.distance.resize(3);
    e.azimuth.resize(3);
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector2d d = e.drone - e.sites.col(i);
      e.distance[i] = d.norm();
      e.azimuth[i] = wrap_angle(fmcwnet::azimuth_of(d.x(), d.y()) - e.offset[i] + e.bias[i]);
    }
    Eigen::VectorXd delta(3), res(3);
    const fc::EpochSolution s =
        fc::solve_epoch(e.sites, e.offset, e.distance, e.azimuth, 50, 1e-7, delta, res);
    ASSERT_TRUE(s.converged) << b;
    EXPECT_LT((s.position_en_m - e.drone).norm(), 1e-6) << b;
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(wrap_angle(delta[i] - e.bias[i]), 0.0, 1e-9) << b;
  }
}

TEST(EpochSolver, ParallelRangeDirectionsGiveInfiniteHdop) {
  Eigen::Matrix2Xd sites(2, 2);
  sites << 0.0, 0.0, 0.0, 1000.0;  // both radars on the north axis
  // Drone on the same axis: both range directions point north.
  const Eigen::Vector2d dist(2000.0, 1000.0), azi(0.0, 0.0), off(0.0, 0.0);
  Eigen::VectorXd delta(2), res(2);
  const fc::EpochSolution s = fc::solve_epoch(sites, off, dist, azi, 20, 1.0, delta, res);
  EXPECT_FALSE(s.hdop < 1e6);
}
