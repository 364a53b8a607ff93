// The method end to end on simulated flights: time alignment (eq. 25), gap limit, epoch
// placement, exact recovery without noise, and the sigma / sqrt(m) error with noise.
#include <Eigen/LU>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "fmcwnet/calibration/calibrate.hpp"
#include "fmcwnet/calibration/simulate.hpp"
#include "fmcwnet/core/angles.hpp"
#include "fmcwnet/core/error.hpp"
#include "fmcwnet/core/random.hpp"

namespace fc = fmcwnet::calibration;
using fmcwnet::deg_to_rad;
using fmcwnet::wrap_angle;

namespace {

fc::FlightScenario scenario(const std::string& layout, double rate_hz, double sigma_r,
                            double sigma_a_deg, Eigen::VectorXd bias, double phase = 0.0) {
  fc::FlightScenario s;
  s.layout = fc::builtin_layout(layout);
  const auto n = static_cast<Eigen::Index>(s.layout.sites.size());
  s.scan_rate_hz.setConstant(n, rate_hz);
  s.sigma_range_m.setConstant(n, sigma_r);
  s.sigma_azimuth_rad.setConstant(n, deg_to_rad(sigma_a_deg));
  s.bias_rad = std::move(bias);
  s.scan_phase_s.setConstant(n, phase);
  return s;
}

Eigen::VectorXd degrees(std::initializer_list<double> d) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(d.size()));
  Eigen::Index i = 0;
  for (const double x : d) v[i++] = deg_to_rad(x);
  return v;
}

// Drone height known (eq. 5 exact) and a tight stopping rule: no approximation left.
fc::CalibrationOptions exact_options() {
  fc::CalibrationOptions o;
  o.drone_height_m = 20.0;
  o.convergence_m = 1e-7;
  o.max_iterations = 50;
  return o;
}

}  // namespace

TEST(Alignment, InterpolatesAzimuthAcrossPlusMinus180) {
  EXPECT_NEAR(fc::interpolate_azimuth(deg_to_rad(179.0), deg_to_rad(-179.0), 0.5), fmcwnet::kPi,
              1e-12);
  EXPECT_NEAR(fc::interpolate_azimuth(deg_to_rad(179.0), deg_to_rad(-177.0), 0.75),
              deg_to_rad(-178.0), 1e-12);
  EXPECT_NEAR(fc::interpolate_azimuth(deg_to_rad(-170.0), deg_to_rad(170.0), 0.25),
              deg_to_rad(-175.0), 1e-12);
  EXPECT_NEAR(fc::interpolate_azimuth(0.2, 0.4, 0.5), 0.3, 1e-15);
}

// Three radars at 0.5, 1 and 2 Hz: epochs at the 0.5 Hz radar's plots; the others interpolated
// linearly in time, wrap-safe, between their plots just before and after.
TEST(Alignment, EpochsAtTheSlowestRadarsPlotsWithLinearInterpolation) {
  const auto n = 3;
  std::vector<fc::Track> tracks(n);
  const double rate[] = {1.0, 0.5, 2.0};
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k * (1.0 / rate[i]) <= 60.0; ++k) {
      const double t = 0.3 * i + k / rate[i];
      tracks[i].time_s.push_back(t);
      tracks[i].range_m.push_back(1000.0 + 3.0 * t);
      tracks[i].distance_m.push_back(1000.0 + 3.0 * t);
      // Azimuth linear in time, crossing +-180 deg at t = 30 s.
      tracks[i].azimuth_rad.push_back(wrap_angle(fmcwnet::kPi + deg_to_rad(0.5) * (t - 30.0)));
    }
  }
  fc::CalibrationWorkspace ws;
  fc::align_epochs(tracks, fc::CalibrationOptions{}, ws);
  const fc::AlignedEpochs& ep = ws.epochs;
  ASSERT_GT(ep.size(), 25u);
  for (std::size_t e = 0; e < ep.size(); ++e) {
    EXPECT_EQ(ep.reference[e], 1);
    EXPECT_TRUE(std::find(tracks[1].time_s.begin(), tracks[1].time_s.end(), ep.time_s[e]) !=
                tracks[1].time_s.end());
    const double t = ep.time_s[e];
    for (int i = 0; i < n; ++i) {
      EXPECT_NEAR(ep.distance_m[e * n + i], 1000.0 + 3.0 * t, 1e-9);
      EXPECT_NEAR(wrap_angle(ep.azimuth_rad[e * n + i] -
                             (fmcwnet::kPi + deg_to_rad(0.5) * (t - 30.0))),
                  0.0, 1e-12);
    }
  }
  EXPECT_DOUBLE_EQ(ep.period_s[1], 2.0);
  EXPECT_DOUBLE_EQ(ep.gap_s[1], 6.0);  // 3 scan periods
  EXPECT_DOUBLE_EQ(ep.gap_s[2], 4.0);  // at least min_gap_s
}

// A lost track is not bridged: radar 0 loses the drone for 20 s; with min_radars = 2 the epochs
// there use the other two radars only, and with 3 there are none.
TEST(Alignment, GapLimitDropsARadarWithALostTrack) {
  const fc::FlightScenario s =
      scenario("triangle", 1.0, 0.0, 0.0, degrees({1.0, 2.0, 3.0}), 0.0);
  const fc::Route route(s.layout);
  fmcwnet::Rng rng(1);
  std::vector<fc::Track> tracks;
  fc::simulate_tracks(s, route, rng, tracks);
  fc::Track kept;
  for (std::size_t k = 0; k < tracks[0].size(); ++k) {
    if (tracks[0].time_s[k] > 100.0 && tracks[0].time_s[k] < 120.0) continue;
    kept.time_s.push_back(tracks[0].time_s[k]);
    kept.range_m.push_back(tracks[0].range_m[k]);
    kept.azimuth_rad.push_back(tracks[0].azimuth_rad[k]);
  }
  tracks[0] = kept;
  for (int min_radars : {2, 3}) {
    fc::CalibrationOptions o;
    o.min_radars = min_radars;
    for (std::size_t i = 0; i < tracks.size(); ++i)
      fc::compute_distances(s.layout.sites[i], o, tracks[i]);
    fc::CalibrationWorkspace ws;
    fc::align_epochs(tracks, o, ws);
    int inside = 0;
    for (std::size_t e = 0; e < ws.epochs.size(); ++e) {
      const double t = ws.epochs.time_s[e];
      const bool radar0 = !std::isnan(ws.epochs.distance_m[e * 3]);
      if (t > 100.0 && t < 120.0) {
        ++inside;
        EXPECT_FALSE(radar0) << t;
      } else {
        EXPECT_TRUE(radar0) << t;
      }
    }
    EXPECT_EQ(inside, min_radars == 2 ? 19 : 0);  // plots at 101..119 s
  }
}

// When the slowest radar loses the drone, the next slowest one's plots become the epochs.
TEST(Alignment, NextSlowestRadarTakesOverWhereTheSlowestIsAbsent) {
  std::vector<fc::Track> tracks(3);
  const double period[] = {2.0, 1.0, 0.5};
  for (int i = 0; i < 3; ++i)
    for (double t = 0.1 * i; t <= 100.0; t += period[i]) {
      if (i == 0 && t > 40.0 && t < 60.0) continue;
      tracks[i].time_s.push_back(t);
      tracks[i].distance_m.push_back(1000.0);
      tracks[i].range_m.push_back(1000.0);
      tracks[i].azimuth_rad.push_back(0.0);
    }
  fc::CalibrationOptions o;
  o.min_radars = 2;
  fc::CalibrationWorkspace ws;
  fc::align_epochs(tracks, o, ws);
  int from1 = 0;
  for (std::size_t e = 0; e < ws.epochs.size(); ++e) {
    if (e > 0) {
      EXPECT_GT(ws.epochs.time_s[e], ws.epochs.time_s[e - 1]);
    }
    if (ws.epochs.reference[e] == 1) {
      ++from1;
      EXPECT_GT(ws.epochs.time_s[e], 40.0);
      EXPECT_LT(ws.epochs.time_s[e], 60.0);
    } else {
      EXPECT_EQ(ws.epochs.reference[e], 0);
    }
  }
  EXPECT_GT(from1, 10);
}

// Same scan rate and phase: every radar has a plot at each epoch, nothing is interpolated, and the
// biases come back exactly (the per-epoch solve is exact without noise).
TEST(Calibrate, NoiseFreeSynchronousPlotsGiveExactBiases) {
  for (const std::string layout : {"triangle", "square"}) {
    const Eigen::VectorXd bias = layout == "triangle" ? degrees({12.0, -7.5, 3.25})
                                                      : degrees({-14.9, 0.0, 6.0, 14.0});
    const fc::FlightScenario s = scenario(layout, 1.0, 0.0, 0.0, bias);
    const fc::SimulatedFlight f = fc::simulate_flight(s, 5);
    const fc::CalibrationResult r = fc::calibrate(s.layout.sites, f.plots, exact_options());
    EXPECT_GE(r.epochs, 639);
    EXPECT_TRUE(r.warnings.empty());
    for (Eigen::Index i = 0; i < bias.size(); ++i) {
      EXPECT_NEAR(r.radars[std::size_t(i)].bias_rad, bias[i], 1e-9) << layout << " radar " << i;
      EXPECT_NEAR(r.radars[std::size_t(i)].correction_rad, -bias[i], 1e-9);
      EXPECT_LT(r.radars[std::size_t(i)].residual_rms_azimuth_rad, 1e-9);
      EXPECT_LT(r.radars[std::size_t(i)].residual_rms_range_m, 1e-6);
    }
  }
}

// Different rates and phases, no noise: the only error left is linear interpolation (eq. 25) of a
// curved range/azimuth history, largest at the 180-degree turns (position error up to v*dt/2 =
// 10 m at dt = 2 s, for a few epochs out of hundreds): bounded by 1e-3 rad.
TEST(Calibrate, NoiseFreeInterpolationErrorIsSmall) {
  fc::FlightScenario s = scenario("triangle", 1.0, 0.0, 0.0, degrees({-10.0, 4.0, 14.0}));
  s.scan_rate_hz << 0.5, 2.0, 1.5;
  s.scan_phase_s << 0.37, 0.11, 0.52;
  const fc::SimulatedFlight f = fc::simulate_flight(s, 5);
  const fc::CalibrationResult r = fc::calibrate(s.layout.sites, f.plots, exact_options());
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.radars[std::size_t(i)].bias_rad, s.bias_rad[i], 1e-3);
  for (const int ref : r.epoch_reference_radar) EXPECT_EQ(ref, 0);  // the 0.5 Hz radar
  EXPECT_NEAR(r.epochs, 335, 1);
}

// With noise and synchronous plots, epoch j's error for radar i is the azimuth noise plus the
// bearing error of the range-only position fix: var_ij = sa^2 + sr^2 g^T (J^T J)^-1 g, with J the
// range directions and g = (dy, -dx) / r^2 the bearing gradient at the true drone position. The
// epochs use disjoint plots, so the error of the eq. (12) mean has sigma_i = sqrt(sum_j var_ij)/m.
TEST(Calibrate, NoisyErrorWithinThreeSigmaOfTheDerivedStandardError) {
  const double sr = 1.0, sa = deg_to_rad(1.0);
  for (const std::string layout : {"triangle", "square"}) {
    fc::FlightScenario s = scenario(layout, 1.0, sr, 1.0, Eigen::VectorXd());
    const auto n = static_cast<Eigen::Index>(s.layout.sites.size());
    s.bias_rad = Eigen::VectorXd::LinSpaced(n, deg_to_rad(-13.0), deg_to_rad(11.0));
    for (std::uint64_t seed : {21u, 22u, 23u}) {
      const fc::SimulatedFlight f = fc::simulate_flight(s, seed);
      const fc::CalibrationResult r = fc::calibrate(s.layout.sites, f.plots, exact_options());
      // Derived sigma per radar from the true geometry at the epoch times.
      Eigen::VectorXd var = Eigen::VectorXd::Zero(n);
      const fc::Route route(s.layout);
      int seg = 0;
      for (const double t : r.epoch_time_s) {
        const Eigen::Vector3d p = route.position(t, seg);
        Eigen::Matrix2d jtj = Eigen::Matrix2d::Zero();
        for (Eigen::Index i = 0; i < n; ++i) {
          const Eigen::Vector2d u =
              (p - s.layout.sites[std::size_t(i)].enu_m).head<2>().normalized();
          jtj += u * u.transpose();
        }
        const Eigen::Matrix2d cov = jtj.inverse();
        for (Eigen::Index i = 0; i < n; ++i) {
          const Eigen::Vector2d d = (p - s.layout.sites[std::size_t(i)].enu_m).head<2>();
          const Eigen::Vector2d g = Eigen::Vector2d(d.y(), -d.x()) / d.squaredNorm();
          var[i] += sa * sa + sr * sr * g.dot(cov * g);
        }
      }
      const double m = static_cast<double>(r.epochs);
      ASSERT_GE(m, 639);
      for (Eigen::Index i = 0; i < n; ++i) {
        const double sigma = std::sqrt(var[i]) / m;
        EXPECT_LT(std::abs(wrap_angle(r.radars[std::size_t(i)].bias_rad - s.bias_rad[i])),
                  3.0 * sigma)
            << layout << " seed " << seed << " radar " << i;
        // The reported standard error estimates the same sigma.
        EXPECT_NEAR(r.radars[std::size_t(i)].std_rad, sigma, 0.15 * sigma);
      }
    }
  }
}

TEST(Calibrate, RowOrderDoesNotMatter) {
  fc::FlightScenario s = scenario("square", 1.0, 0.8, 1.1, degrees({5.0, -5.0, 9.0, -12.0}));
  s.scan_rate_hz << 2.0, 0.5, 1.5, 1.0;
  s.scan_phase_s.setConstant(4, fc::kNaN);
  const fc::SimulatedFlight f = fc::simulate_flight(s, 9);
  std::vector<fc::Plot> shuffled = f.plots;
  fmcwnet::Rng rng(4);
  for (std::size_t k = shuffled.size() - 1; k > 0; --k)
    std::swap(shuffled[k], shuffled[static_cast<std::size_t>(rng.index(k + 1))]);
  const fc::CalibrationResult a = fc::calibrate(s.layout.sites, f.plots);
  const fc::CalibrationResult b = fc::calibrate(s.layout.sites, shuffled);
  EXPECT_EQ(a.epochs, b.epochs);
  for (int i = 0; i < 4; ++i)
    EXPECT_EQ(a.radars[std::size_t(i)].bias_rad, b.radars[std::size_t(i)].bias_rad);
}

// A route south of every radar: all azimuths cross +-180 deg, and the biases push them across;
// every difference is wrapped (interpolation, linearization, averaging), so nothing jumps.
TEST(Calibrate, AzimuthsAcrossPlusMinus180) {
  fc::FlightScenario s;
  s.layout.name = "south";
  s.layout.sites.resize(3);
  s.layout.sites[0].enu_m << 0.0, 0.0, 0.0;
  s.layout.sites[1].enu_m << 1500.0, 600.0, 0.0;
  s.layout.sites[2].enu_m << 3000.0, 0.0, 0.0;
  s.layout.waypoints_en_m.resize(2, 3);
  s.layout.waypoints_en_m << 300.0, 2700.0, 1500.0, -1200.0, -1300.0, -600.0;
  s.scan_rate_hz = Eigen::Vector3d(1.0, 0.5, 2.0);
  s.sigma_range_m.setZero(3);
  s.sigma_azimuth_rad.setZero(3);
  s.scan_phase_s = Eigen::Vector3d(0.0, 0.3, 0.1);
  for (const double b : {-14.0, 3.0, 14.0}) {
    s.bias_rad = degrees({b, -b, 0.5 * b});
    const fc::SimulatedFlight f = fc::simulate_flight(s, 1);
    int crossings = 0;
    for (std::size_t p = 1; p < f.plots.size(); ++p)
      crossings += std::abs(f.plots[p].azimuth_rad) > 3.0 && std::abs(f.true_azimuth_rad[p]) < 3.0;
    EXPECT_GT(crossings, 0);
    const fc::CalibrationResult r = fc::calibrate(s.layout.sites, f.plots, exact_options());
    EXPECT_GT(r.epochs, 100);  // the 0.5 Hz radar over 380 s, part of it beyond 2.5 km
    for (int i = 0; i < 3; ++i)  // interpolation error only (see the test above)
      EXPECT_NEAR(wrap_angle(r.radars[std::size_t(i)].bias_rad - s.bias_rad[i]), 0.0, 1e-3)
          << b << " radar " << i;
  }
}

// Biases near +-180 deg themselves: the per-epoch errors straddle +-pi and eq. (12) averages them
// as angles.
TEST(Calibrate, BiasesNearPlusMinus180) {
  for (const double b : {179.0, 179.99, -179.5}) {
    const fc::FlightScenario s =
        scenario("triangle", 1.0, 0.5, 0.5, degrees({b, -b, b > 0 ? b - 1.0 : b + 1.0}));
    const fc::SimulatedFlight f = fc::simulate_flight(s, 1);
    const fc::CalibrationResult r = fc::calibrate(s.layout.sites, f.plots, exact_options());
    EXPECT_GE(r.epochs, 600) << b;
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(wrap_angle(r.radars[std::size_t(i)].bias_rad - s.bias_rad[i]), 0.0,
                  deg_to_rad(0.1))
          << b;
  }
}

TEST(Calibrate, ApplyCorrectionsWraps) {
  const Eigen::Vector3d az(deg_to_rad(179.0), deg_to_rad(-179.0), 0.5);
  const Eigen::Vector3i radar(0, 1, 1);
  const Eigen::Vector2d corr(deg_to_rad(3.0), deg_to_rad(-2.0));
  const Eigen::VectorXd out = fc::apply_corrections(az, radar, corr);
  EXPECT_NEAR(out[0], deg_to_rad(-178.0), 1e-12);
  EXPECT_NEAR(out[1], deg_to_rad(179.0), 1e-12);
  EXPECT_NEAR(out[2], 0.5 - deg_to_rad(2.0), 1e-12);
}

TEST(Calibrate, HorizontalDistanceEq5) {
  fc::RadarSite site;
  site.enu_m << 0.0, 0.0, 5.0;
  fc::CalibrationOptions o;
  EXPECT_NEAR(fc::horizontal_distance(1000.0, fc::kNaN, site, o, 0),
              1000.0 * std::cos(deg_to_rad(5.0)), 1e-9);
  EXPECT_NEAR(fc::horizontal_distance(1000.0, deg_to_rad(2.0), site, o, 0),
              1000.0 * std::cos(deg_to_rad(2.0)), 1e-9);
  o.drone_height_m = 65.0;  // 60 m above the site's up coordinate
  EXPECT_NEAR(fc::horizontal_distance(100.0, deg_to_rad(2.0), site, o, 0), 80.0, 1e-12);
  site.height_m = 25.0;  // a datum of its own: 40 m below the drone
  EXPECT_NEAR(fc::horizontal_distance(50.0, fc::kNaN, site, o, 0), 30.0, 1e-12);
}

// Two radars only (min_radars = 2): the method still works where the geometry allows.
TEST(Calibrate, TwoRadars) {
  fc::FlightScenario s = scenario("triangle", 1.0, 0.0, 0.0, degrees({8.0, -6.0, 0.0}));
  s.layout.sites.pop_back();
  s.scan_rate_hz.conservativeResize(2);
  s.sigma_range_m.conservativeResize(2);
  s.sigma_azimuth_rad.conservativeResize(2);
  s.bias_rad.conservativeResize(2);
  s.scan_phase_s.conservativeResize(2);
  const fc::SimulatedFlight f = fc::simulate_flight(s, 2);
  fc::CalibrationOptions o = exact_options();
  o.min_radars = 2;
  const fc::CalibrationResult r = fc::calibrate(s.layout.sites, f.plots, o);
  EXPECT_GT(r.epochs, 600);
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(r.radars[std::size_t(i)].bias_rad, s.bias_rad[i], 1e-9);
}

// Rejected epochs are counted and reported, never averaged in.
TEST(Calibrate, WarnsAboutPoorGeometryDivergenceAndFewEpochs) {
  // Two radars and a route across their baseline: near the line the range circles are tangent.
  fc::FlightScenario s = scenario("triangle", 1.0, 0.5, 0.5, degrees({8.0, -6.0}));
  s.layout.sites.pop_back();
  s.layout.waypoints_en_m.resize(2, 2);
  s.layout.waypoints_en_m << 1000.0, 1000.0, 900.0, -900.0;
  for (Eigen::VectorXd* v : {&s.scan_rate_hz, &s.sigma_range_m, &s.sigma_azimuth_rad,
                             &s.scan_phase_s})
    v->conservativeResize(2);
  const fc::SimulatedFlight f = fc::simulate_flight(s, 2);
  fc::CalibrationOptions o;
  o.min_radars = 2;
  const fc::CalibrationResult r = fc::calibrate(s.layout.sites, f.plots, o);
  EXPECT_GT(r.rejected_poor_geometry, 0);
  EXPECT_EQ(r.epochs + r.rejected_poor_geometry + r.rejected_diverged, 181);
  bool warned = false;
  for (const std::string& w : r.warnings) warned = warned || w.find("poor geometry") != w.npos;
  EXPECT_TRUE(warned);

  // An iteration cap the paper's 1 m rule cannot meet: every epoch diverges -> an error.
  const fc::FlightScenario t = scenario("triangle", 1.0, 1.0, 1.0, degrees({12.0, -7.5, 3.25}));
  const fc::SimulatedFlight g = fc::simulate_flight(t, 3);
  o = {};
  o.max_iterations = 1;
  try {
    fc::calibrate(t.layout.sites, g.plots, o);
    ADD_FAILURE();
  } catch (const fmcwnet::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("no usable epochs"), std::string::npos) << e.what();
  }
  o.max_iterations = 2;  // some epochs need a third iteration
  const fc::CalibrationResult d = fc::calibrate(t.layout.sites, g.plots, o);
  EXPECT_GT(d.rejected_diverged, 0);
  EXPECT_GT(d.epochs, 0);
  warned = false;
  for (const std::string& w : d.warnings) warned = warned || w.find("diverged") != w.npos;
  EXPECT_TRUE(warned);

  // A short flight: fewer epochs than min_epochs.
  std::vector<fc::Plot> few;
  for (const fc::Plot& p : g.plots)
    if (p.time_s < 10.0) few.push_back(p);
  const fc::CalibrationResult e = fc::calibrate(t.layout.sites, few);
  ASSERT_EQ(e.warnings.size(), 3u);
  EXPECT_NE(e.warnings[0].find("radar R1: only 10 epochs"), std::string::npos) << e.warnings[0];
}
