// The realistic-fault transform of a clean simulated flight: each fault alone, all together.
#include <gtest/gtest.h>

#include <cmath>

#include "batch_test_flights.hpp"
#include "fmcwnet/calibration/faults.hpp"
#include "fmcwnet/core/error.hpp"

namespace fc = fmcwnet::calibration;
using batch_test::scenario;

namespace {

struct Fixture {
  fc::Layout layout = fc::builtin_layout("square");
  fc::SimulatedFlight clean =
      fc::simulate_flight(scenario(layout, 1.0, 1.0, 1.0, {1.0, 2.0, 3.0, 4.0}), 81);
  fc::FaultedFlight apply(const std::string& faults) const {
    fmcwnet::Rng rng(82);
    return fc::apply_faults(layout, clean, fc::parse_faults(faults), rng);
  }
};

}  // namespace

TEST(Faults, ParseAndNames) {
  const fc::FaultOptions all = fc::parse_faults("realistic");
  EXPECT_TRUE(all.clock && all.missed && all.false_plots && all.height && all.site &&
              all.range_bias);
  EXPECT_EQ(fc::fault_names(all), "clock,missed,false,height,site,range-bias");
  const fc::FaultOptions two = fc::parse_faults(" clock , range-bias");
  EXPECT_EQ(fc::fault_names(two), "clock,range-bias");
  EXPECT_FALSE(fc::parse_faults("none").any());
  EXPECT_THROW(fc::parse_faults(""), fmcwnet::InvalidInput);
  EXPECT_THROW(fc::parse_faults("clock,,missed"), fmcwnet::InvalidInput);
  EXPECT_THROW(fc::parse_faults("realistic,none"), fmcwnet::InvalidInput);
  EXPECT_THROW(fc::parse_faults("none,clock"), fmcwnet::InvalidInput);
  EXPECT_THROW(fc::parse_faults("clock,wind"), fmcwnet::InvalidInput);
}

TEST(Faults, NoneIsTheCleanFlight) {
  Fixture f;
  const fc::FaultedFlight ff = f.apply("none");
  ASSERT_EQ(ff.plots.size(), f.clean.plots.size());
  for (std::size_t k = 0; k < ff.plots.size(); ++k) {
    EXPECT_EQ(ff.plots[k].time_s, f.clean.plots[k].time_s);
    EXPECT_EQ(ff.plots[k].range_m, f.clean.plots[k].range_m);
    EXPECT_FALSE(ff.false_plot[k]);
  }
  EXPECT_EQ(ff.drone_height_m, f.layout.height_m);
}

TEST(Faults, ClockAndRangeBiasShiftTimesAndRanges) {
  Fixture f;
  const fc::FaultedFlight ff = f.apply("clock,range-bias");
  ASSERT_EQ(ff.plots.size(), f.clean.plots.size());
  for (int i = 0; i < 4; ++i) {
    EXPECT_LE(std::abs(ff.clock_offset_s(i)), 0.5);
    EXPECT_LE(std::abs(ff.range_bias_m(i)), 2.0);
    EXPECT_NE(ff.clock_offset_s(i), 0.0);
  }
  // Radar time = true time - offset; plots re-sorted by radar time, so match by true time.
  for (std::size_t k = 0; k < ff.plots.size(); ++k) {
    const fc::Plot& p = ff.plots[k];
    EXPECT_NEAR(ff.true_time_s[k], p.time_s + ff.clock_offset_s(p.radar), 1e-12);
  }
  double sum_range = 0.0, sum_clean = 0.0;
  for (std::size_t k = 0; k < ff.plots.size(); ++k) {
    sum_range += ff.plots[k].range_m - ff.range_bias_m(ff.plots[k].radar);
    sum_clean += f.clean.plots[k].range_m;
  }
  EXPECT_NEAR(sum_range, sum_clean, 1e-6 * sum_clean);
  // The same draws whatever else is switched on.
  const fc::FaultedFlight all = f.apply("realistic");
  EXPECT_EQ(all.clock_offset_s, ff.clock_offset_s);
  EXPECT_EQ(all.range_bias_m, ff.range_bias_m);
}

TEST(Faults, MissedFalseHeightAndSite) {
  Fixture f;
  const double n = static_cast<double>(f.clean.plots.size());
  const fc::FaultedFlight missed = f.apply("missed");
  const double kept = static_cast<double>(missed.plots.size()) / n;
  EXPECT_GT(kept, 1.0 - 0.30 - 3 * 20.0 / 640.0 - 0.02);  // 10-30 % missed, 3 drops of 5-20 s
  EXPECT_LT(kept, 1.0 - 0.10 + 0.02);

  const fc::FaultedFlight fp = f.apply("false");
  int flagged = 0;
  for (std::size_t k = 0; k < fp.plots.size(); ++k)
    if (fp.false_plot[k]) {
      ++flagged;
      EXPECT_LE(fp.plots[k].range_m, f.layout.detection_range_m);
    }
  EXPECT_EQ(static_cast<std::size_t>(flagged), fp.plots.size() - f.clean.plots.size());
  EXPECT_NEAR(flagged, 0.02 * n, 3.0);

  const fc::FaultedFlight h = f.apply("height");
  EXPECT_GE(h.drone_height_m, 20.0);
  EXPECT_LE(h.drone_height_m, 120.0);
  ASSERT_EQ(h.plots.size(), f.clean.plots.size());  // within the detection range here
  for (std::size_t k = 0; k < h.plots.size(); k += 37) {
    Eigen::Vector3d q = f.clean.drone_enu_m.row(Eigen::Index(k)).transpose();
    const Eigen::Vector3d s = f.layout.sites[h.plots[k].radar].enu_m;
    const double noise = f.clean.plots[k].range_m - (q - s).norm();
    q(2) = h.drone_height_m;
    EXPECT_NEAR(h.plots[k].range_m, (q - s).norm() + noise, 1e-9);
  }

  const fc::FaultedFlight site = f.apply("site");
  double ss = 0.0;
  for (int i = 0; i < 4; ++i) ss += (site.sites[i].enu_m - f.layout.sites[i].enu_m).squaredNorm();
  EXPECT_GT(ss, 0.0);
  EXPECT_LT(std::sqrt(ss / 12.0), 0.5 * 2.5);  // sigma 0.5 m per axis
}
