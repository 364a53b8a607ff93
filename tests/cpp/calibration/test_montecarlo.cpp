// The Monte Carlo of section 3: deterministic on any thread count, and accurate.
#include <gtest/gtest.h>

#include <cmath>

#include "fmcwnet/calibration/montecarlo.hpp"
#include "fmcwnet/core/angles.hpp"
#include "fmcwnet/core/error.hpp"

namespace fc = fmcwnet::calibration;
using fmcwnet::deg_to_rad;

TEST(MonteCarlo, SameNumbersOnOneAndTwoThreads) {
  fc::MonteCarloOptions o;
  o.runs = 150;  // more than two parallel tasks
  o.seed = 42;
  o.threads = 1;
  const fc::MonteCarloResult a = fc::montecarlo(fc::builtin_layout("triangle"), o);
  o.threads = 2;
  const fc::MonteCarloResult b = fc::montecarlo(fc::builtin_layout("triangle"), o);
  EXPECT_TRUE(a.before_rad == b.before_rad);
  EXPECT_TRUE(a.after_rad == b.after_rad);
  EXPECT_TRUE(a.scan_rate_hz == b.scan_rate_hz);
  EXPECT_TRUE(a.epochs == b.epochs);
  EXPECT_GT(a.elapsed_s, 0.0);
  // A chunk of the study (runs 100..149, as a cluster worker computes it) gives the same rows.
  o.runs = 50;
  o.first_run = 100;
  const fc::MonteCarloResult c = fc::montecarlo(fc::builtin_layout("triangle"), o);
  EXPECT_EQ(c.first_run, 100);
  EXPECT_TRUE(c.before_rad == a.before_rad.bottomRows(50));
  EXPECT_TRUE(c.after_rad == a.after_rad.bottomRows(50));
}

// One run as a flight (what `fmcwnet simulate-flight --seed r` writes) is the run the Monte Carlo
// solves: the same settings, and the paper's method on its plots gives the same error after.
TEST(MonteCarlo, OneRunAsAFlightIsThatRun) {
  const fc::Layout layout = fc::builtin_layout("square");
  fc::MonteCarloOptions o;
  o.runs = 8;
  o.seed = 7;
  const fc::MonteCarloResult mc = fc::montecarlo(layout, o);
  for (std::uint64_t run : {0u, 5u}) {
    const fc::FlightScenario sc = fc::run_settings(layout, o, run);
    const auto r = static_cast<Eigen::Index>(run);
    EXPECT_TRUE(sc.bias_rad.transpose() == mc.before_rad.row(r));
    EXPECT_TRUE(sc.sigma_range_m.transpose() == mc.sigma_range_m.row(r));
    EXPECT_TRUE(sc.sigma_azimuth_rad.transpose() == mc.sigma_azimuth_rad.row(r));
    EXPECT_TRUE(sc.scan_rate_hz.transpose() == mc.scan_rate_hz.row(r));
    const fc::SimulatedFlight flight = fc::simulate_run(sc, o, run);
    const fc::CalibrationResult cal = fc::calibrate(layout.sites, flight.plots, o.calibration);
    EXPECT_EQ(cal.epochs, mc.epochs[r]);
    for (Eigen::Index i = 0; i < sc.bias_rad.size(); ++i)
      EXPECT_NEAR(fmcwnet::wrap_angle(sc.bias_rad[i] + cal.radars[std::size_t(i)].correction_rad),
                  mc.after_rad(r, i), 1e-12);
  }
}

// The paper's error model draws: sets of section 3 and biases within +-15 deg.
TEST(MonteCarlo, DrawsFollowSection3) {
  fc::MonteCarloOptions o;
  o.runs = 200;
  const fc::MonteCarloResult r = fc::montecarlo(fc::builtin_layout("square"), o);
  ASSERT_EQ(r.before_rad.rows(), 200);
  ASSERT_EQ(r.before_rad.cols(), 4);
  EXPECT_LE(r.before_rad.cwiseAbs().maxCoeff(), deg_to_rad(15.0));
  EXPECT_GT(r.before_rad.cwiseAbs().maxCoeff(), deg_to_rad(14.0));
  for (Eigen::Index k = 0; k < r.scan_rate_hz.size(); ++k) {
    const double f = r.scan_rate_hz.data()[k], s = r.sigma_range_m.data()[k];
    const double a = fmcwnet::rad_to_deg(r.sigma_azimuth_rad.data()[k]);
    EXPECT_TRUE(f == 2.0 || f == 1.0 || f == 1.5 || f == 0.5) << f;
    EXPECT_TRUE(s == 0.6 || s == 0.8 || s == 1.0 || s == 1.2) << s;
    EXPECT_TRUE(std::abs(a - 0.8) < 1e-12 || std::abs(a - 1.0) < 1e-12 ||
                std::abs(a - 1.2) < 1e-12 || std::abs(a - 1.4) < 1e-12)
        << a;
  }
}

// The paper's own method under its own error model: per-radar after-calibration error std <= 0.1
// deg (sigma_az / sqrt(m) with sigma_az <= 1.4 deg and m >= 335 epochs gives <= 0.077 deg; the
// paper printed 3.4 deg), no radar worse than before except where the initial error was tiny.
TEST(MonteCarlo, AfterCalibrationStdAtMostATenthOfADegree) {
  for (const std::string name : {"triangle", "square"}) {
    fc::MonteCarloOptions o;
    o.runs = 200;
    o.seed = 2019;
    const fc::MonteCarloResult r = fc::montecarlo(fc::builtin_layout(name), o);
    const std::vector<fc::RadarSummary> s = fc::summarize(r);
    for (std::size_t i = 0; i < s.size(); ++i) {
      EXPECT_EQ(s[i].failed_runs, 0);
      EXPECT_LE(s[i].after.std_rad, deg_to_rad(0.1)) << name << " radar " << i;
      EXPECT_LE(std::abs(s[i].after.mean_rad), deg_to_rad(0.02)) << name << " radar " << i;
      EXPECT_LE(s[i].after.worst_rad, deg_to_rad(0.4)) << name << " radar " << i;
      EXPECT_EQ(s[i].after.above_6deg_fraction, 0.0);
      EXPECT_GT(s[i].before.above_6deg_fraction, 0.4);  // uniform +-15: 60 %
      EXPECT_LE(s[i].worse_fraction, 0.05);
    }
    EXPECT_GE(r.epochs.minCoeff(), 300);
  }
}

TEST(MonteCarlo, SummaryStatistics) {
  fc::MonteCarloResult r;
  r.before_rad.resize(4, 1);
  r.after_rad.resize(4, 1);
  r.before_rad << deg_to_rad(10.0), deg_to_rad(-8.0), deg_to_rad(1.0), deg_to_rad(3.0);
  r.after_rad << deg_to_rad(0.5), deg_to_rad(-7.0), deg_to_rad(-2.0), fc::kNaN;
  const fc::RadarSummary s = fc::summarize(r)[0];
  EXPECT_EQ(s.failed_runs, 1);
  EXPECT_NEAR(s.after.mean_rad, deg_to_rad(-8.5 / 3.0), 1e-12);
  EXPECT_NEAR(s.after.best_rad, deg_to_rad(0.5), 1e-12);
  EXPECT_NEAR(s.after.worst_rad, deg_to_rad(7.0), 1e-12);
  EXPECT_NEAR(s.after.above_6deg_fraction, 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(s.before.above_6deg_fraction, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(s.worse_fraction, 1.0 / 3.0, 1e-12);
  const double m = deg_to_rad(-8.5 / 3.0);
  const double var = (std::pow(deg_to_rad(0.5) - m, 2) + std::pow(deg_to_rad(-7.0) - m, 2) +
                      std::pow(deg_to_rad(-2.0) - m, 2)) / 2.0;
  EXPECT_NEAR(s.after.std_rad, std::sqrt(var), 1e-12);
}

TEST(MonteCarlo, BadOptionsNameTheField) {
  fc::MonteCarloOptions o;
  o.runs = 0;
  EXPECT_THROW(fc::montecarlo(fc::builtin_layout("triangle"), o), fmcwnet::InvalidInput);
  o.runs = 10;
  o.scan_rate_set_hz = {1.0, 0.0};
  try {
    fc::montecarlo(fc::builtin_layout("triangle"), o);
    FAIL();
  } catch (const fmcwnet::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("scan_rate_set_hz"), std::string::npos);
  }
}
