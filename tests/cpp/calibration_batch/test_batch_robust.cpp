// Batch calibration under what is not the friend drone: gross outliers, track jumps, a second
// target, plots outside the flight; the mirror ambiguity of two radars; the consistency check.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "batch_test_flights.hpp"
#include "fmcwnet/calibration/batch.hpp"
#include "fmcwnet/core/error.hpp"
#include "fmcwnet/core/random.hpp"

namespace fc = fmcwnet::calibration;
using batch_test::scenario;
using fmcwnet::deg_to_rad;

namespace {

bool mentions(const std::vector<std::string>& warnings, const std::string& what) {
  return std::any_of(warnings.begin(), warnings.end(),
                     [&](const std::string& w) { return w.find(what) != std::string::npos; });
}

}  // namespace

TEST(BatchRobust, OutliersJumpsAndASecondTargetDoNotMoveTheResult) {
  const fc::Layout layout = fc::builtin_layout("square");
  const fc::FlightScenario sc = scenario(layout, 1.0, 1.0, 1.0, {-8.0, 15.0, -15.0, 4.0});
  const fc::SimulatedFlight fl = fc::simulate_flight(sc, 51);
  const fc::BatchResult clean = fc::calibrate_batch(layout.sites, fl.plots);
  EXPECT_TRUE(clean.warnings.empty()) << clean.warnings.front();

  std::vector<fc::Plot> log = fl.plots;
  fmcwnet::Rng rng(52);
  int injected = 0;
  // 3 % gross outliers anywhere in the coverage, at any time of the flight.
  for (std::size_t k = 0; k < fl.plots.size() * 3 / 100; ++k, ++injected) {
    fc::Plot p;
    p.radar = static_cast<int>(rng.index(4));
    p.time_s = rng.uniform(0.0, fl.plots.back().time_s);
    p.range_m = rng.uniform(50.0, 2500.0);
    p.azimuth_rad = rng.uniform(-fmcwnet::kPi, fmcwnet::kPi);
    log.push_back(p);
  }
  // A track jump: radar 3 follows something 150 m farther for 20 s.
  for (auto& p : log)
    if (p.radar == 2 && p.time_s > 200.0 && p.time_s < 220.0) p.range_m += 150.0;
  // A second target (a bird crossing at 12 m/s, seen by every radar) from t = 150 s.
  fc::Layout other = layout;
  other.waypoints_en_m.resize(2, 2);
  other.waypoints_en_m << 300.0, 1700.0, 1800.0, 1100.0;
  other.speed_mps = 12.0;
  for (fc::Plot p :
       fc::simulate_flight(scenario(other, 1.0, 1.0, 1.0, {-8.0, 15.0, -15.0, 4.0}), 53).plots) {
    p.time_s += 150.0;
    log.push_back(p);
    ++injected;
  }
  // Plots long before the calibration flight (the drone on the ground, a car, ...).
  for (int k = 0; k < 40; ++k, ++injected) {
    fc::Plot p;
    p.radar = k % 4;
    p.time_s = -300.0 + k;
    p.range_m = 900.0;
    p.azimuth_rad = 0.3;
    log.push_back(p);
  }
  std::reverse(log.begin(), log.end());  // any order
  const fc::BatchResult dirty = fc::calibrate_batch(layout.sites, log);
  int gate = 0, outside = 0;
  for (int i = 0; i < 4; ++i) {
    const fc::RadarCalibration &a = clean.radars[i], &b = dirty.radars[i];
    EXPECT_LT(std::abs(b.bias_rad - a.bias_rad), a.std_rad) << "radar " << i;
    EXPECT_LT(std::abs(b.bias_rad - sc.bias_rad[i]), 3.0 * a.std_rad) << "radar " << i;
    gate += b.rejected_gate;
    outside += b.rejected_outside_track;
  }
  EXPECT_EQ(outside, 40);
  // Nearly everything injected is rejected (second-target plots at the crossing may fit), and
  // hardly any good plot.
  EXPECT_GE(gate + outside, 0.9 * injected);
  EXPECT_LE(gate + outside, injected + 0.01 * fl.plots.size() + 20);
  int status_rejected = 0;
  for (fc::PlotStatus s : dirty.plot_status) status_rejected += s != fc::PlotStatus::used;
  EXPECT_EQ(status_rejected, gate + outside);
}

// Two radars: where the range circles cross twice, only the azimuths pick the branch, and the
// biases (here up to 15 degrees) are unknown.
TEST(BatchRobust, MirrorAmbiguityWithTwoRadars) {
  fc::Layout two = fc::builtin_layout("square");
  two.sites.resize(2);  // (0, 0) and (2000, 0)
  for (const bool crossing : {false, true}) {
    two.waypoints_en_m.resize(2, 5);
    if (crossing)  // back and forth across the baseline
      two.waypoints_en_m << 300.0, 1700.0, 1700.0, 300.0, 300.0, -700.0, 700.0, -700.0, 700.0,
          -700.0;
    else  // a loop on one side
      two.waypoints_en_m << 400.0, 1600.0, 1600.0, 400.0, 400.0, 300.0, 300.0, 1300.0, 1300.0,
          300.0;
    for (const std::vector<double>& bias : {std::vector<double>{14.0, -13.0}, {-15.0, -15.0}}) {
      const fc::FlightScenario sc = scenario(two, 1.0, 1.0, 1.0, bias);
      const fc::BatchResult r = fc::calibrate_batch(two.sites, fc::simulate_flight(sc, 61).plots);
      for (int i = 0; i < 2; ++i)
        EXPECT_LT(std::abs(r.radars[i].bias_rad - sc.bias_rad[i]), 4.0 * r.radars[i].std_rad)
            << "crossing " << crossing << " radar " << i << " bias " << bias[i];
    }
  }
}

TEST(BatchRobust, ChiSquareFlagsARadarThatMovedMidFlight) {
  const fc::Layout layout = fc::builtin_layout("square");
  const fc::FlightScenario sc = scenario(layout, 1.0, 1.0, 1.0, {3.0, -7.0, 11.0, -2.0});
  fc::FlightScenario moved = sc;
  moved.layout.sites[1].enu_m += Eigen::Vector3d(20.0, -15.0, 0.0);  // R2 drives 25 m away
  const fc::SimulatedFlight a = fc::simulate_flight(sc, 71), b = fc::simulate_flight(moved, 71);
  const double half = 0.5 * a.plots.back().time_s;
  std::vector<fc::Plot> log;
  for (const fc::Plot& p : a.plots)
    if (p.radar != 1 || p.time_s < half) log.push_back(p);
  for (const fc::Plot& p : b.plots)
    if (p.radar == 1 && p.time_s >= half) log.push_back(p);
  for (const bool noise_known : {false, true}) {
    const auto sites =
        noise_known ? batch_test::with_sigma(layout.sites, 1.0, deg_to_rad(1.0)) : layout.sites;
    const fc::BatchResult r = fc::calibrate_batch(sites, log);
    EXPECT_TRUE(mentions(r.warnings, "radar R2")) << "noise known " << noise_known;
    for (const char* other : {"radar R1", "radar R3", "radar R4"})
      EXPECT_FALSE(mentions(r.warnings, other)) << other;
    const fc::BatchResult ok = fc::calibrate_batch(sites, a.plots);
    EXPECT_TRUE(ok.warnings.empty()) << ok.warnings.front();
  }
}

// Clock offset and range bias trade against each other (range + radial speed * clock) on a flight
// whose radial speed toward a radar barely changes: one straight leg across the square passes two
// of its radars (approached, then receded from) and only recedes from or approaches the other two,
// and exactly those are warned, as the leg's radial speeds computed here from its waypoints say;
// the square's own route, designed to approach and recede from every radar (Nowak 2019, section 3,
// point 4), warns none.
TEST(BatchRobust, WarnsWhereClockOffsetAndRangeBiasAreNotSeparable) {
  fc::BatchOptions o;
  o.estimate_clock_offset = true;
  o.estimate_range_bias = true;
  const fc::Layout straight = batch_test::straight_layout();
  const fc::SimulatedFlight leg =
      fc::simulate_flight(scenario(straight, 1.0, 1.0, 1.0, {3.0, -7.0, 11.0, -2.0}), 5);
  const fc::BatchResult r = fc::calibrate_batch(straight.sites, leg.plots, o);
  const Eigen::Vector2d a = straight.waypoints_en_m.col(0), b = straight.waypoints_en_m.col(1);
  const Eigen::Vector2d v = (b - a).normalized() * straight.speed_mps;
  int warned = 0;
  for (std::size_t i = 0; i < straight.sites.size(); ++i) {
    const fc::RadarSite& s = straight.sites[i];
    // the true range rate at each used plot's time (constant speed from the leg's start)
    double lo = 1e9, hi = -1e9;
    for (std::size_t k = 0; k < leg.plots.size(); ++k) {
      const fc::Plot& pl = leg.plots[k];
      if (pl.radar != static_cast<int>(i) || r.plot_status[k] != fc::PlotStatus::used) continue;
      const Eigen::Vector2d p = a + v * pl.time_s;
      const Eigen::Vector3d d(p.x() - s.enu_m.x(), p.y() - s.enu_m.y(),
                              straight.height_m - s.enu_m.z());
      const double rate = d.head<2>().dot(v) / d.norm();
      lo = std::min(lo, rate);
      hi = std::max(hi, rate);
    }
    const fc::RadarCalibration& c = r.radars[i];
    // The fitted trajectory's extremes: they fall at the leg's ends, where the spline's velocity
    // rests on one side's plots (1 m, 1 deg at 1 Hz, 1 s knots): measured 0.16-0.42 m/s off.
    EXPECT_NEAR(c.min_radial_speed_mps, lo, 0.5) << s.id;
    EXPECT_NEAR(c.max_radial_speed_mps, hi, 0.5) << s.id;
    const double sep = o.separation_radial_speed_mps;
    const bool separable = lo <= -sep && hi >= sep;
    warned += !separable;
    EXPECT_EQ(mentions(r.warnings, s.id + ": the friend was not both approached and receded"),
              !separable)
        << s.id << " radial speed " << lo << " .. " << hi;
  }
  EXPECT_EQ(warned, 2);
  const fc::Layout square = fc::builtin_layout("square");
  const fc::SimulatedFlight full =
      fc::simulate_flight(scenario(square, 1.0, 1.0, 1.0, {3.0, -7.0, 11.0, -2.0}), 5);
  const fc::BatchResult ok = fc::calibrate_batch(square.sites, full.plots, o);
  EXPECT_FALSE(mentions(ok.warnings, "not both approached and receded"));
  for (const fc::RadarCalibration& c : ok.radars) {
    EXPECT_LE(c.min_radial_speed_mps, -o.separation_radial_speed_mps);
    EXPECT_GE(c.max_radial_speed_mps, o.separation_radial_speed_mps);
  }
  o.separation_radial_speed_mps = 0.0;
  EXPECT_THROW(fc::calibrate_batch(square.sites, full.plots, o), fmcwnet::InvalidInput);
}
