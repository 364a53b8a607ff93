// Bad input to calibrate(): one-line InvalidInput naming the field and the plot (0-based).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "fmcwnet/calibration/calibrate.hpp"
#include "fmcwnet/calibration/simulate.hpp"
#include "fmcwnet/core/error.hpp"

namespace fc = fmcwnet::calibration;

namespace {

void expect_error(const std::function<void()>& f, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "no error; expected: " << part;
  } catch (const fmcwnet::InvalidInput& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(part), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

struct Flight {
  std::vector<fc::RadarSite> sites;
  std::vector<fc::Plot> plots;
};

Flight flight() {
  fc::FlightScenario s;
  s.layout = fc::builtin_layout("triangle");
  s.scan_rate_hz.setConstant(3, 1.0);
  s.sigma_range_m.setConstant(3, 1.0);
  s.sigma_azimuth_rad.setConstant(3, 0.01);
  s.bias_rad.setConstant(3, 0.1);
  s.scan_phase_s.setZero(3);
  return {s.layout.sites, fc::simulate_flight(s, 1).plots};
}

}  // namespace

TEST(BadInput, PlotFields) {
  const Flight f = flight();
  auto with = [&](std::size_t row, const std::function<void(fc::Plot&)>& edit) {
    Flight g = f;
    edit(g.plots[row]);
    return [g]() { fc::calibrate(g.sites, g.plots); };
  };
  expect_error(with(17, [](fc::Plot& p) { p.range_m = -3.0; }),
               "plots: index 17, field 'range_m': must be finite and > 0");
  expect_error(with(5, [](fc::Plot& p) { p.range_m = std::nan(""); }), "index 5, field 'range_m'");
  expect_error(with(3, [](fc::Plot& p) { p.time_s = INFINITY; }), "index 3, field 'time_s': must be finite");
  expect_error(with(8, [](fc::Plot& p) { p.azimuth_rad = std::nan(""); }), "index 8, field 'azimuth_rad'");
  expect_error(with(9, [](fc::Plot& p) { p.radar = 3; }), "index 9, field 'radar': radar index 3 is not a site");
  expect_error(with(9, [](fc::Plot& p) { p.radar = -1; }), "index 9, field 'radar': radar index -1");
  expect_error(with(4, [](fc::Plot& p) { p.elevation_rad = 2.0; }), "index 4, field 'elevation_rad'");
  expect_error(with(4, [](fc::Plot& p) { p.elevation_rad = INFINITY; }), "index 4, field 'elevation_rad'");
}

TEST(BadInput, DuplicateTimeOfOneRadar) {
  Flight g = flight();
  g.plots.push_back(g.plots[6]);
  expect_error([&] { fc::calibrate(g.sites, g.plots); },
               "index " + std::to_string(g.plots.size() - 1) + ", field 'time_s'");
}

TEST(BadInput, SitesAndOptions) {
  const Flight f = flight();
  expect_error([&] { fc::calibrate({f.sites[0]}, f.plots); }, "at least 2 radars");
  Flight g = f;
  g.sites[1].enu_m.x() = std::nan("");
  expect_error([&] { fc::calibrate(g.sites, g.plots); }, "sites: index 1, field 'enu_m'");
  g = f;
  g.sites[2].id = g.sites[0].id;
  expect_error([&] { fc::calibrate(g.sites, g.plots); }, "sites: index 2, field 'radar': duplicate radar id 'R1'");
  fc::CalibrationOptions o;
  o.min_radars = 4;
  expect_error([&] { fc::calibrate(f.sites, f.plots, o); }, "min_radars");
  o = {};
  o.min_radars = 1;
  expect_error([&] { fc::calibrate(f.sites, f.plots, o); }, "min_radars");
  o = {};
  o.convergence_m = 0.0;
  expect_error([&] { fc::calibrate(f.sites, f.plots, o); }, "convergence_m");
  o = {};
  o.max_gap_s = -1.0;
  expect_error([&] { fc::calibrate(f.sites, f.plots, o); }, "max_gap_s");
  o = {};
  o.assumed_elevation_rad = 2.0;
  expect_error([&] { fc::calibrate(f.sites, f.plots, o); }, "assumed_elevation_rad");
  o = {};
  o.max_iterations = 0;
  expect_error([&] { fc::calibrate(f.sites, f.plots, o); }, "max_iterations");
}

TEST(BadInput, RangeShorterThanTheHeightDifference) {
  Flight g = flight();
  g.plots[12].range_m = 15.0;
  fc::CalibrationOptions o;
  o.drone_height_m = 20.0;
  expect_error([&] { fc::calibrate(g.sites, g.plots, o); },
               "plots: index 12, field 'range_m': 15 is shorter than the height difference 20");
}

TEST(BadInput, NoCommonEpochs) {
  Flight g = flight();
  std::vector<fc::Plot> two;  // radar 2 never sees the drone
  for (const fc::Plot& p : g.plots)
    if (p.radar != 2) two.push_back(p);
  expect_error([&] { fc::calibrate(g.sites, two); }, "no common epochs");
  expect_error([&] { fc::calibrate(g.sites, {}); }, "no common epochs");
  // Tracks that never overlap in time.
  std::vector<fc::Plot> apart = g.plots;
  for (fc::Plot& p : apart) p.time_s += 1000.0 * p.radar;
  expect_error([&] { fc::calibrate(g.sites, apart); }, "no common epochs");
}

// A radar without epochs is reported, not silently given a number.
TEST(BadInput, RadarWithoutEpochsIsNaNWithAWarning) {
  Flight g = flight();
  std::vector<fc::Plot> two;
  for (const fc::Plot& p : g.plots)
    if (p.radar != 2) two.push_back(p);
  fc::CalibrationOptions o;
  o.min_radars = 2;
  const fc::CalibrationResult r = fc::calibrate(g.sites, two, o);
  EXPECT_TRUE(std::isnan(r.radars[2].bias_rad));
  EXPECT_EQ(r.radars[2].epochs_used, 0);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings[0].find("radar R3: no epoch"), std::string::npos) << r.warnings[0];
  EXPECT_TRUE(std::isfinite(r.radars[0].bias_rad));
}

TEST(BadInput, ApplyCorrections) {
  const Eigen::Vector2d az(0.1, 0.2);
  const Eigen::Vector2i radar(0, 2);
  const Eigen::Vector2d corr(0.01, 0.02);
  expect_error([&] { fc::apply_corrections(az, radar, corr); }, "plots: index 1, field 'radar': radar 2");
}

// The method's assumptions failing is said, not left to the numbers: fewer than 3 radars, or
// sites too close for the range circles to cross at a usable angle.
bool warned(const fc::CalibrationResult& r, const std::string& part) {
  for (const std::string& w : r.warnings)
    if (w.find(part) != std::string::npos) return true;
  return false;
}

TEST(AssumptionWarnings, TwoRadarsAndSitesTooClose) {
  const Flight f = flight();
  EXPECT_FALSE(warned(fc::calibrate(f.sites, f.plots), "no redundancy"));
  EXPECT_FALSE(warned(fc::calibrate(f.sites, f.plots), "apart"));

  std::vector<fc::Plot> two;
  for (const fc::Plot& p : f.plots)
    if (p.radar != 2) two.push_back(p);
  fc::CalibrationOptions o;
  o.min_radars = 2;
  const std::vector<fc::RadarSite> sites2(f.sites.begin(), f.sites.begin() + 2);
  EXPECT_TRUE(warned(fc::calibrate(sites2, two, o), "no redundancy"));

  Flight g = f;  // radar 2 on radar 1's site (0.5 m away): their plots are those of one site
  g.sites[1].enu_m = g.sites[0].enu_m + Eigen::Vector3d(0.5, 0.0, 0.0);
  fc::FlightScenario s;
  s.layout = fc::builtin_layout("triangle");
  s.layout.sites = g.sites;
  s.scan_rate_hz.setConstant(3, 1.0);
  s.sigma_range_m.setConstant(3, 1.0);
  s.sigma_azimuth_rad.setConstant(3, 0.01);
  s.bias_rad.setConstant(3, 0.1);
  s.scan_phase_s.setZero(3);
  try {
    EXPECT_TRUE(warned(fc::calibrate(g.sites, fc::simulate_flight(s, 1).plots), "apart"));
  } catch (const fmcwnet::InvalidInput& e) {
    ADD_FAILURE() << "calibrate failed instead of warning: " << e.what();
  }
}
