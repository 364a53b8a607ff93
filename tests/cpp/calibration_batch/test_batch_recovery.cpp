// Batch calibration: recovery of every parameter, noise-free and with noise against the reported
// standard errors, with and without a drone track; bad input.
#include <gtest/gtest.h>

#include <cmath>

#include "batch_test_flights.hpp"
#include "fmcwnet/calibration/batch.hpp"
#include "fmcwnet/calibration/faults.hpp"
#include "fmcwnet/core/error.hpp"

namespace fc = fmcwnet::calibration;
using batch_test::scenario;
using fmcwnet::deg_to_rad;

namespace {

// Clock offsets, range biases and the drone height drawn by the fault model (seeded).
fc::FaultedFlight with_unknowns(const fc::Layout& layout, const fc::SimulatedFlight& clean,
                                std::uint64_t seed, bool height) {
  fc::FaultOptions f;
  f.clock = f.range_bias = true;
  f.height = height;
  fmcwnet::Rng rng(seed);
  return fc::apply_faults(layout, clean, f, rng);
}

fc::BatchOptions estimate_all() {
  fc::BatchOptions o;
  o.estimate_clock_offset = o.estimate_range_bias = o.estimate_height = true;
  return o;
}

}  // namespace

TEST(BatchRecovery, NoiseFreeRecoversEveryParameterExactly) {
  const fc::Layout layout = batch_test::straight_layout();
  const fc::FlightScenario sc = scenario(layout, 1.0, 0.0, 0.0, {12.0, -15.0, 7.5, -3.0});
  const fc::FaultedFlight ff = with_unknowns(layout, fc::simulate_flight(sc, 3), 4, true);
  // Noise-free data with a tiny stated noise: the fit must reach the truth, not a noise floor.
  const auto sites = batch_test::with_sigma(ff.sites, 1e-4, 1e-7);
  const fc::BatchResult r = fc::calibrate_batch(sites, ff.plots, estimate_all());
  ASSERT_TRUE(r.converged);
  // The one straight leg only recedes from R1 and approaches R3: exactly their clock-offset /
  // range-bias separation is warned (BatchRobust.WarnsWhere...), nothing else (noise-free data).
  ASSERT_EQ(r.warnings.size(), 2u);
  EXPECT_EQ(r.warnings[0].rfind("radar R1: the friend was not both approached and receded", 0), 0u)
      << r.warnings[0];
  EXPECT_EQ(r.warnings[1].rfind("radar R3: the friend was not both approached and receded", 0), 0u)
      << r.warnings[1];
  EXPECT_NEAR(r.drone_height_m, ff.drone_height_m, 1e-4);
  for (int i = 0; i < 4; ++i) {
    const fc::RadarCalibration& x = r.radars[i];
    EXPECT_NEAR(x.bias_rad, sc.bias_rad[i], 1e-8) << "radar " << i;
    EXPECT_NEAR(x.correction_rad, -sc.bias_rad[i], 1e-8);
    EXPECT_NEAR(x.clock_offset_s, ff.clock_offset_s(i) - ff.clock_offset_s(0), 1e-6)
        << "radar " << i;
    EXPECT_NEAR(x.range_bias_m, ff.range_bias_m(i), 1e-5) << "radar " << i;
    EXPECT_EQ(x.plots_used, x.plots);
  }
}

TEST(BatchRecovery, ClockOffsetsAndRangeBiasesWithinTheirStandardErrors) {
  const fc::Layout layout = fc::builtin_layout("square");
  const fc::FlightScenario sc = scenario(layout, 1.0, 1.0, 1.0, {-14.0, 9.0, 3.0, 14.5});
  const fc::FaultedFlight ff = with_unknowns(layout, fc::simulate_flight(sc, 21), 22, false);
  const fc::BatchResult r =
      fc::calibrate_batch(ff.sites, ff.plots, estimate_all());  // noise unknown
  ASSERT_TRUE(r.converged);
  for (int i = 0; i < 4; ++i) {
    const fc::RadarCalibration& x = r.radars[i];
    EXPECT_TRUE(x.sigma_estimated);
    // Standard errors within a factor of the physics: sigma_azimuth / sqrt(plots) for the bias.
    EXPECT_GT(x.std_rad, 0.8 * deg_to_rad(1.0) / std::sqrt(x.plots_used));
    EXPECT_LT(x.std_rad, 3.0 * deg_to_rad(1.0) / std::sqrt(x.plots_used));
    EXPECT_LT(std::abs(x.bias_rad - sc.bias_rad[i]), 3.0 * x.std_rad) << "radar " << i;
    EXPECT_LT(std::abs(x.range_bias_m - ff.range_bias_m(i)), 3.0 * x.range_bias_std_m)
        << "radar " << i;
    if (i == 0) {
      EXPECT_EQ(x.clock_offset_s, 0.0);  // the reference clock
      continue;
    }
    const double truth = ff.clock_offset_s(i) - ff.clock_offset_s(0);
    EXPECT_LT(std::abs(x.clock_offset_s - truth), 3.0 * x.clock_offset_std_s) << "radar " << i;
    EXPECT_LT(x.clock_offset_std_s, 0.02);
  }
}

// Reported sites off by 1 m per axis (an uncertain survey): with the site prior the standard
// errors include the site uncertainty, the biases stay within them, and the site offsets are
// recovered within theirs.
TEST(BatchRecovery, SitePriorCoversSiteErrors) {
  const fc::Layout layout = fc::builtin_layout("square");
  const fc::FlightScenario sc = scenario(layout, 1.0, 1.0, 1.0, {-4.0, 9.0, 13.0, -11.5});
  const fc::SimulatedFlight flight = fc::simulate_flight(sc, 41);
  fc::FaultOptions f;
  f.site = true;
  f.site_sigma_m = 1.0;
  fmcwnet::Rng rng(42);
  const fc::FaultedFlight ff = fc::apply_faults(layout, flight, f, rng);
  const auto sites = batch_test::with_sigma(ff.sites, 1.0, deg_to_rad(1.0));
  fc::BatchOptions exact, prior;
  prior.site_sigma_m = 1.0;
  const fc::BatchResult a = fc::calibrate_batch(sites, ff.plots, exact);
  const fc::BatchResult b = fc::calibrate_batch(sites, ff.plots, prior);
  ASSERT_TRUE(b.converged);
  for (int i = 0; i < 4; ++i) {
    const fc::RadarCalibration& x = b.radars[i];
    EXPECT_GT(x.std_rad, a.radars[i].std_rad) << "radar " << i;  // the site uncertainty counts
    EXPECT_LT(std::abs(x.bias_rad - sc.bias_rad[i]), 3.0 * x.std_rad) << "radar " << i;
    const Eigen::Vector2d truth = (layout.sites[i].enu_m - ff.sites[i].enu_m).head<2>();
    for (int axis = 0; axis < 2; ++axis) {
      EXPECT_LT(x.site_offset_std_m(axis), 1.0);  // the data add to the prior
      EXPECT_LT(std::abs(x.site_offset_m(axis) - truth(axis)), 3.0 * x.site_offset_std_m(axis))
          << "radar " << i << " axis " << axis;
    }
  }
  EXPECT_TRUE(a.radars[0].site_offset_std_m.array().isNaN().all());  // not estimated
}

TEST(BatchRecovery, DroneTrackGivesAbsoluteClockOffsets) {
  const fc::Layout layout = fc::builtin_layout("triangle");
  const fc::FlightScenario sc = scenario(layout, 1.5, 0.8, 1.2, {5.0, -11.0, 13.0});
  const fc::FaultedFlight ff = with_unknowns(layout, fc::simulate_flight(sc, 31), 32, false);
  // The drone's GNSS log: 1 Hz, 2 m noise per axis, true time.
  const fc::Route route(layout);
  fmcwnet::Rng rng(33);
  fc::DroneTrack gnss;
  const int samples = static_cast<int>(route.duration_s());
  gnss.time_s.resize(samples);
  gnss.enu_m.resize(samples, 3);
  int seg = 0;
  for (int k = 0; k < samples; ++k) {
    gnss.time_s(k) = k;
    gnss.enu_m.row(k) = route.position(k, seg).transpose();
    for (int a = 0; a < 3; ++a) gnss.enu_m(k, a) += rng.normal(0.0, 2.0);
  }
  const fc::BatchResult r = fc::calibrate_batch(ff.sites, ff.plots, estimate_all(), gnss);
  ASSERT_TRUE(r.converged);
  for (int i = 0; i < 3; ++i) {
    const fc::RadarCalibration& x = r.radars[i];
    EXPECT_LT(std::abs(x.bias_rad - sc.bias_rad[i]), 3.0 * x.std_rad) << "radar " << i;
    EXPECT_LT(std::abs(x.clock_offset_s - ff.clock_offset_s(i)), 3.0 * x.clock_offset_std_s)
        << "radar " << i;
  }
  EXPECT_LT(std::abs(r.drone_height_m - layout.height_m), 3.0 * r.drone_height_std_m);
}

TEST(BatchRecovery, KnownHeightAndAssumedElevationModes) {
  const fc::Layout layout = fc::builtin_layout("square");
  const fc::FlightScenario sc = scenario(layout, 2.0, 1.0, 1.0, {2.0, -6.0, 10.0, -12.0});
  const fc::SimulatedFlight fl = fc::simulate_flight(sc, 41);
  fc::BatchOptions known;
  known.estimate_height = false;
  known.drone_height_m = layout.height_m;
  const fc::BatchResult r = fc::calibrate_batch(layout.sites, fl.plots, known);
  EXPECT_EQ(r.drone_height_m, layout.height_m);
  EXPECT_TRUE(std::isnan(r.drone_height_std_m));
  fc::BatchOptions assumed;  // eq. (5) with the paper's 5 degrees: a small model error at 20 m
  assumed.estimate_height = false;
  const fc::BatchResult e = fc::calibrate_batch(layout.sites, fl.plots, assumed);
  EXPECT_TRUE(std::isnan(e.drone_height_m));
  for (int i = 0; i < 4; ++i) {
    EXPECT_LT(std::abs(r.radars[i].bias_rad - sc.bias_rad[i]), 3.0 * r.radars[i].std_rad);
    EXPECT_LT(std::abs(e.radars[i].bias_rad - sc.bias_rad[i]), deg_to_rad(0.3));
  }
}

TEST(BatchRecovery, BadInputNamesTheField) {
  const fc::Layout layout = fc::builtin_layout("square");
  const fc::SimulatedFlight fl =
      fc::simulate_flight(scenario(layout, 1.0, 1.0, 1.0, {0.0, 0.0, 0.0, 0.0}), 1);
  auto expect_error = [](auto&& call, const std::string& needle) {
    try {
      call();
      ADD_FAILURE() << "no error for " << needle;
    } catch (const fmcwnet::InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  std::vector<fc::RadarSite> one(layout.sites.begin(), layout.sites.begin() + 1);
  expect_error([&] { fc::calibrate_batch(one, fl.plots); }, "at least 2 radars");
  auto bad = fl.plots;
  bad[7].radar = 9;
  expect_error([&] { fc::calibrate_batch(layout.sites, bad); }, "plots: index 7, field 'radar'");
  bad = fl.plots;
  bad[3].range_m = std::nan("");
  expect_error([&] { fc::calibrate_batch(layout.sites, bad); }, "range_m");
  expect_error([&] { fc::calibrate_batch(layout.sites, {}); }, "no plots");
  fc::BatchOptions o;
  o.knot_spacing_s = 0.0;
  expect_error([&] { fc::calibrate_batch(layout.sites, fl.plots, o); }, "knot_spacing_s");
  fc::DroneTrack t;
  t.time_s = Eigen::VectorXd::LinSpaced(3, 0.0, 2.0);
  t.enu_m.setZero(2, 3);
  expect_error([&] { fc::calibrate_batch(layout.sites, fl.plots, {}, t); }, "drone track");
  auto sites = layout.sites;
  sites[1].sigma_range_m = -1.0;
  expect_error([&] { fc::calibrate_batch(sites, fl.plots); }, "sigma_range_m");
  // Two radars that never see the drone at the same time: nothing to initialize from.
  std::vector<fc::Plot> apart;
  for (const auto& p : fl.plots)
    if ((p.radar == 0 && p.time_s < 100) || (p.radar == 1 && p.time_s > 300)) apart.push_back(p);
  expect_error([&] { fc::calibrate_batch(layout.sites, apart); }, "too few epochs");
  // The same plot twice.
  bad = fl.plots;
  bad.push_back(bad[5]);
  expect_error([&] { fc::calibrate_batch(layout.sites, bad); }, "repeats the plot at index 5");
  // A drone track in milliseconds (or of another flight) covers none of the plots' time span.
  const fc::Route route(layout);
  fc::DroneTrack ms;
  ms.time_s = Eigen::VectorXd::LinSpaced(200, 0.0, route.duration_s());
  ms.enu_m.resize(200, 3);
  int seg = 0;
  for (int k = 0; k < 200; ++k) ms.enu_m.row(k) = route.position(ms.time_s(k), seg).transpose();
  ms.time_s *= 1000.0;
  expect_error([&] { fc::calibrate_batch(layout.sites, fl.plots, {}, ms); }, "another time base");
}

// Without a drone track the clock offsets need a reference radar: the first one with plots.
TEST(BatchRecovery, ClockReferenceIsTheFirstRadarWithPlots) {
  const fc::Layout layout = fc::builtin_layout("square");
  const fc::FlightScenario sc = scenario(layout, 1.0, 1.0, 1.0, {-4.0, 9.0, 13.0, -11.5});
  const fc::FaultedFlight ff = with_unknowns(layout, fc::simulate_flight(sc, 51), 52, false);
  std::vector<fc::Plot> without_first;
  for (const fc::Plot& p : ff.plots)
    if (p.radar != 0) without_first.push_back(p);
  fc::BatchOptions o = estimate_all();
  o.estimate_range_bias = false;
  const fc::BatchResult r = fc::calibrate_batch(ff.sites, without_first, o);
  ASSERT_EQ(r.clock_reference, 1);
  EXPECT_EQ(r.radars[1].clock_offset_s, 0.0);
  for (int i = 2; i < 4; ++i) {
    const double truth = ff.clock_offset_s(i) - ff.clock_offset_s(1);
    EXPECT_LT(std::abs(r.radars[i].clock_offset_s - truth), 4.0 * r.radars[i].clock_offset_std_s)
        << "radar " << i;
  }
}
