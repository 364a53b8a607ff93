// The tracker against known simulated tracks: constant-velocity truth, Gaussian measurement noise
// of known sigma, false alarms uniform over the cover, missed detections.
#include <fmcwnet/core/angles.hpp>
#include <fmcwnet/core/error.hpp>
#include <fmcwnet/tracking/tracker.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <set>
#include <vector>

namespace {

using namespace fmcwnet::tracking;

struct Truth {
  double r0, v, a0, a_rate;
  Measurement at(double t) const { return {r0 + v * t, a0 + a_rate * t, v, 20.0}; }
};

struct TrackingRun {
  std::map<std::int64_t, int> updates;  // confirmed id -> frames with an assigned detection
  std::map<int, std::set<std::int64_t>> ids_of_truth;  // truth index -> confirmed ids it was assigned to
  double max_range_error_m = 0.0, max_azimuth_error_rad = 0.0;
  int frames_confirmed[2] = {0, 0};
};

TrackingRun simulate(const std::vector<Truth>& truths, const TrackerOptions& o, int frames, double period_s,
             double p_detect, double false_alarms_per_frame, unsigned seed) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::poisson_distribution<int> fa(false_alarms_per_frame);
  Tracker tracker(o);
  TrackingRun run;
  for (int k = 0; k < frames; ++k) {
    const double t = k * period_s;
    std::vector<Measurement> z;
    std::vector<int> truth_of;  // per detection: truth index or -1
    for (std::size_t i = 0; i < truths.size(); ++i) {
      if (u(gen) > p_detect) continue;
      Measurement m = truths[i].at(t);
      m.range_m += o.range_sigma_m * n(gen);
      m.azimuth_rad += o.azimuth_sigma_rad * n(gen);
      m.radial_velocity_mps += o.radial_velocity_sigma_mps * n(gen);
      z.push_back(m);
      truth_of.push_back(static_cast<int>(i));
    }
    for (int j = fa(gen); j > 0; --j) {
      z.push_back({5.0 + 180.0 * u(gen), fmcwnet::deg_to_rad(-60.0 + 120.0 * u(gen)), -30.0 + 60.0 * u(gen), 10.0});
      truth_of.push_back(-1);
    }
    for (const TrackReport& r : tracker.update(t, z)) {
      if (r.status != TrackStatus::kConfirmed || !r.updated) continue;
      ++run.updates[r.track_id];
      const int i = truth_of[static_cast<std::size_t>(r.detection)];
      if (i < 0) continue;
      run.ids_of_truth[i].insert(r.track_id);
      if (i < 2) ++run.frames_confirmed[i];
      const Measurement truth = truths[static_cast<std::size_t>(i)].at(t);
      run.max_range_error_m = std::max(run.max_range_error_m, std::abs(r.range_m - truth.range_m));
      run.max_azimuth_error_rad = std::max(run.max_azimuth_error_rad, std::abs(r.azimuth_rad - truth.azimuth_rad));
    }
  }
  return run;
}

TEST(Tracker, TwoCrossingTargetsGetOneUnbrokenTrackEach) {
  // Two drones crossing in range (they meet at 75 m at t = 22.5 s) at azimuths 25 deg apart, 0.98
  // detection probability, 0.5 false alarms per frame, 2,000 frames at 20 ms.
  TrackerOptions o;
  const std::vector<Truth> truths = {{30.0, 2.0, fmcwnet::deg_to_rad(-10.0), 0.0},
                                     {120.0, -2.0, fmcwnet::deg_to_rad(15.0), 0.0}};
  const TrackingRun run = simulate(truths, o, 2000, 0.02, 0.98, 0.5, 11);
  ASSERT_EQ(run.ids_of_truth.size(), 2u);
  EXPECT_EQ(run.ids_of_truth.at(0).size(), 1u) << "truth 0 split into several tracks";
  EXPECT_EQ(run.ids_of_truth.at(1).size(), 1u) << "truth 1 split into several tracks";
  EXPECT_NE(*run.ids_of_truth.at(0).begin(), *run.ids_of_truth.at(1).begin());
  // Confirmed after M = 3 hits, then updated in nearly every detected frame (0.98 * 2000 ~ 1960).
  EXPECT_GT(run.frames_confirmed[0], 1900);
  EXPECT_GT(run.frames_confirmed[1], 1900);
  // Filtered state: within 5 sigma of the single-measurement noise (the filter only averages it down).
  EXPECT_LT(run.max_range_error_m, 5.0 * o.range_sigma_m);
  EXPECT_LT(run.max_azimuth_error_rad, 5.0 * o.azimuth_sigma_rad);
}

TEST(Tracker, TargetsCrossingInAzimuthKeepTheirIdentities) {
  // Same range rate sign differs, azimuth rates cross at t = 2 s at equal range: the range rate
  // (measured) keeps the tracks apart through the crossing.
  TrackerOptions o;
  const std::vector<Truth> truths = {{60.0, 3.0, fmcwnet::deg_to_rad(-10.0), fmcwnet::deg_to_rad(5.0)},
                                     {72.0, -3.0, fmcwnet::deg_to_rad(10.0), fmcwnet::deg_to_rad(-5.0)}};
  const TrackingRun run = simulate(truths, o, 200, 0.02, 1.0, 0.0, 3);
  ASSERT_EQ(run.ids_of_truth.size(), 2u);
  EXPECT_EQ(run.ids_of_truth.at(0).size(), 1u);
  EXPECT_EQ(run.ids_of_truth.at(1).size(), 1u);
}

TEST(Tracker, ConfirmsAfterMOfNAndDeletesAfterMisses) {
  TrackerOptions o;
  o.confirm_hits = 3;
  o.confirm_window = 5;
  o.max_misses = 4;
  Tracker tracker(o);
  const Truth truth{50.0, 1.0, 0.0, 0.0};
  const std::vector<bool> seen = {true, false, true, true, false, false, false, false, false};
  std::vector<int> confirmed;
  for (std::size_t k = 0; k < seen.size(); ++k) {
    const double t = 0.1 * static_cast<double>(k);
    std::vector<Measurement> z;
    if (seen[k]) z.push_back(truth.at(t));
    int c = 0;
    for (const TrackReport& r : tracker.update(t, z)) c += r.status == TrackStatus::kConfirmed;
    confirmed.push_back(c);
  }
  // Third hit in frame 3 (within the first 5): confirmed; four misses (frames 4-7) delete it.
  EXPECT_EQ(confirmed, (std::vector<int>{0, 0, 0, 1, 1, 1, 1, 0, 0}));
  EXPECT_EQ(tracker.confirmed_count(), 1);
}

TEST(Tracker, TentativeTrackDroppedWhenMOfNIsOutOfReach) {
  TrackerOptions o;  // 3 of 5
  Tracker tracker(o);
  tracker.update(0.0, {{50.0, 0.0, 0.0, 0.0}});
  EXPECT_EQ(tracker.update(0.1, {}).size(), 1u);  // 1 hit, 1 miss: 3 of 5 still possible
  EXPECT_EQ(tracker.update(0.2, {}).size(), 1u);  // 1 hit, 2 misses: still possible (3 hits in 5)
  EXPECT_EQ(tracker.update(0.3, {}).size(), 0u);  // 3 misses: out of reach
}

TEST(Tracker, OptionsAndFramesAreValidated) {
  TrackerOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why));
  o.confirm_hits = 6;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("tracker.confirm_hits"), std::string::npos) << why;
  EXPECT_THROW(Tracker{o}, fmcwnet::InvalidInput);
  o = TrackerOptions{};
  o.range_sigma_m = -1.0;
  EXPECT_FALSE(o.IsValid());
  Tracker tracker;
  tracker.update(1.0, {});
  EXPECT_THROW(tracker.update(1.0, {}), fmcwnet::InvalidInput);
  EXPECT_THROW(tracker.update(2.0, {{std::nan(""), 0.0, 0.0, 0.0}}), fmcwnet::InvalidInput);
}

}  // namespace
