// Layouts, routes (the paper's five criteria) and the flight simulator's measurement model.
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "fmcwnet/calibration/layout.hpp"
#include "fmcwnet/calibration/simulate.hpp"
#include "fmcwnet/core/angles.hpp"
#include "fmcwnet/core/error.hpp"

namespace fc = fmcwnet::calibration;
using fmcwnet::deg_to_rad;

namespace {

// Just enough JSON for data/layouts/*.json: objects, arrays, numbers, strings (no escapes).
struct Json {
  double number = 0.0;
  std::string text;
  std::vector<Json> items;
  std::map<std::string, Json> fields;
  const Json& operator[](const std::string& k) const { return fields.at(k); }
};

Json parse(std::istream& in) {
  in >> std::ws;
  Json j;
  const int c = in.peek();
  if (c == '{' || c == '[') {
    const char close = c == '{' ? '}' : ']';
    in.get();
    for (in >> std::ws; in.peek() != close;) {
      if (close == '}') {
        const Json key = parse(in);
        in >> std::ws;
        in.get();  // ':'
        j.fields[key.text] = parse(in);
      } else {
        j.items.push_back(parse(in));
      }
      in >> std::ws;
      if (in.peek() == ',') in.get();
      in >> std::ws;
    }
    in.get();
  } else if (c == '"') {
    in.get();
    std::getline(in, j.text, '"');
  } else {
    in >> j.number;
  }
  return j;
}

Json read_layout_json(const std::string& name) {
  std::ifstream f(std::string(FMCWNET_DATA_DIR) + "/layouts/" + name + ".json");
  EXPECT_TRUE(f.good()) << name;
  return parse(f);
}

}  // namespace

TEST(Layouts, BuiltinsAreIdenticalToTheJsonFiles) {
  for (const std::string& name : fc::builtin_layout_names()) {
    const fc::Layout l = fc::builtin_layout(name);
    const Json j = read_layout_json(name);
    EXPECT_EQ(j["name"].text, name);
    ASSERT_EQ(j["radars"].items.size(), l.sites.size());
    for (std::size_t i = 0; i < l.sites.size(); ++i) {
      const Json& r = j["radars"].items[i];
      EXPECT_EQ(r["radar"].text, l.sites[i].id);
      EXPECT_EQ(r["east_m"].number, l.sites[i].enu_m.x());
      EXPECT_EQ(r["north_m"].number, l.sites[i].enu_m.y());
      EXPECT_EQ(r["up_m"].number, l.sites[i].enu_m.z());
    }
    const Json& route = j["route"];
    ASSERT_EQ(route["waypoints_en_m"].items.size(), std::size_t(l.waypoints_en_m.cols()));
    for (Eigen::Index k = 0; k < l.waypoints_en_m.cols(); ++k) {
      const Json& w = route["waypoints_en_m"].items[std::size_t(k)];
      EXPECT_EQ(w.items[0].number, l.waypoints_en_m(0, k));
      EXPECT_EQ(w.items[1].number, l.waypoints_en_m(1, k));
    }
    EXPECT_EQ(route["speed_mps"].number, l.speed_mps);
    EXPECT_EQ(route["height_m"].number, l.height_m);
    EXPECT_EQ(j["detection_range_m"].number, l.detection_range_m);
  }
}

TEST(Layouts, GeometryIsThePapers) {
  const fc::Layout t = fc::builtin_layout("triangle");
  ASSERT_EQ(t.sites.size(), 3u);
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR((t.sites[i].enu_m - t.sites[(i + 1) % 3].enu_m).norm(), 2000.0, 1e-9);
  const fc::Layout s = fc::builtin_layout("square");
  ASSERT_EQ(s.sites.size(), 4u);
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR((s.sites[i].enu_m - s.sites[(i + 1) % 4].enu_m).norm(), 2000.0, 1e-9);
  EXPECT_NEAR((s.sites[0].enu_m - s.sites[2].enu_m).norm(), 2000.0 * std::sqrt(2.0), 1e-9);
  EXPECT_THROW(fc::builtin_layout("hexagon"), fmcwnet::InvalidInput);
}

// Section 3: (1) the route lies in the common coverage of all radars (within 2.5 km);
// (2) no low radial speed toward any radar (>= 2 m/s except within 5 s of a turn);
// (3) 20 m height; (4) each radar is approached and receded from; (5) length 6.7 / 6.4 km, i.e.
// 11 min 10 s / 10 min 40 s at 10 m/s.
TEST(Layouts, RoutesMeetThePapersFiveCriteria) {
  const std::pair<std::string, double> expected[] = {{"triangle", 670.0}, {"square", 640.0}};
  for (const auto& [name, duration] : expected) {
    const fc::Layout l = fc::builtin_layout(name);
    const fc::RouteReport rep = fc::check_route(l, 0.05, 5.0);
    EXPECT_NEAR(rep.duration_s, duration, 1.0) << name;
    EXPECT_NEAR(rep.length_m, 10.0 * duration, 10.0) << name;
    EXPECT_EQ(l.speed_mps, 10.0);
    EXPECT_EQ(l.height_m, 20.0);
    EXPECT_EQ(l.detection_range_m, 2500.0);
    for (std::size_t i = 0; i < l.sites.size(); ++i) {
      const auto e = static_cast<Eigen::Index>(i);
      EXPECT_LE(rep.max_distance_m[e], 2500.0) << name << " radar " << i;
      EXPECT_GE(rep.min_distance_m[e], 250.0) << name << " radar " << i;  // never overhead
      EXPECT_GE(rep.min_abs_radial_speed_mps[e], 2.0) << name << " radar " << i;
      EXPECT_LE(rep.min_radial_speed_mps[e], -9.9) << name << " radar " << i;  // approach
      EXPECT_GE(rep.max_radial_speed_mps[e], 9.9) << name << " radar " << i;   // recede
    }
  }
}

TEST(Route, PositionIsPiecewiseLinearAtConstantSpeed) {
  const fc::Layout l = fc::builtin_layout("square");
  const fc::Route r(l);
  int seg = 0;
  const Eigen::Vector3d p0 = r.position(0.0, seg);
  EXPECT_NEAR((p0.head<2>() - l.waypoints_en_m.col(0)).norm(), 0.0, 1e-12);
  EXPECT_EQ(p0.z(), 20.0);
  for (int k = 1; k < r.waypoints(); ++k) {
    const Eigen::Vector3d p = r.position(r.waypoint_time_s(k), seg);
    EXPECT_NEAR((p.head<2>() - l.waypoints_en_m.col(k)).norm(), 0.0, 1e-9);
  }
  seg = 0;
  Eigen::Vector3d prev = r.position(0.0, seg);
  for (double t = 0.1; t < r.duration_s(); t += 0.1) {
    const Eigen::Vector3d p = r.position(t, seg);
    EXPECT_LE((p - prev).norm(), 1.0 + 1e-9);  // 10 m/s * 0.1 s, shorter across a turn
    prev = p;
  }
}

TEST(Simulator, NoiseFreePlotsFollowTheGeometry) {
  fc::FlightScenario s;
  s.layout = fc::builtin_layout("triangle");
  s.layout.sites[1].north_offset_rad = 0.01;  // the radar's own north turned in the frame
  s.layout.sites[2].enu_m.z() = 7.0;
  s.scan_rate_hz = Eigen::Vector3d(2.0, 1.0, 0.5);
  s.sigma_range_m.setZero(3);
  s.sigma_azimuth_rad.setZero(3);
  s.bias_rad = Eigen::Vector3d(deg_to_rad(179.0), -0.1, 0.2);
  s.scan_phase_s = Eigen::Vector3d(0.25, fc::kNaN, 1.5);
  const fc::SimulatedFlight f = fc::simulate_flight(s, 3);
  const fc::Route route(s.layout);
  int counts[3] = {0, 0, 0};
  int seg = 0;
  for (std::size_t p = 0; p < f.plots.size(); ++p) {
    const fc::Plot& q = f.plots[p];
    if (p > 0) {
      EXPECT_GE(q.time_s, f.plots[p - 1].time_s);
    }
    ++counts[q.radar];
    const fc::RadarSite& site = s.layout.sites[std::size_t(q.radar)];
    const Eigen::Vector3d d = route.position(q.time_s, seg) - site.enu_m;
    EXPECT_NEAR(q.range_m, d.norm(), 1e-9);
    const double az =
        fmcwnet::azimuth_of(d.x(), d.y()) - site.north_offset_rad + s.bias_rad[q.radar];
    EXPECT_NEAR(fmcwnet::wrap_angle(q.azimuth_rad - az), 0.0, 1e-12);
    EXPECT_GT(q.azimuth_rad, -fmcwnet::kPi);
    EXPECT_LE(q.azimuth_rad, fmcwnet::kPi);
    EXPECT_TRUE(std::isnan(q.elevation_rad));  // 2D radars
    EXPECT_NEAR(f.true_range_m[p], d.norm(), 1e-9);
  }
  const double duration = route.duration_s();
  EXPECT_EQ(counts[0], int(std::floor((duration - 0.25) * 2.0)) + 1);
  EXPECT_EQ(counts[2], int(std::floor((duration - 1.5) * 0.5)) + 1);
  EXPECT_GE(f.scan_phase_s[1], 0.0);
  EXPECT_LT(f.scan_phase_s[1], 1.0);
}

TEST(Simulator, NoiseHasTheRequestedSpread) {
  fc::FlightScenario s;
  s.layout = fc::builtin_layout("square");
  s.scan_rate_hz.setConstant(4, 2.0);
  s.sigma_range_m.setConstant(4, 1.2);
  s.sigma_azimuth_rad.setConstant(4, deg_to_rad(1.4));
  s.bias_rad.setConstant(4, deg_to_rad(10.0));
  s.scan_phase_s.setConstant(4, fc::kNaN);
  const fc::SimulatedFlight f = fc::simulate_flight(s, 8);
  double sr = 0.0, sa = 0.0, ma = 0.0;
  for (std::size_t p = 0; p < f.plots.size(); ++p) {
    const double er = f.plots[p].range_m - f.true_range_m[p];
    const double ea = fmcwnet::wrap_angle(f.plots[p].azimuth_rad - f.true_azimuth_rad[p]);
    sr += er * er;
    sa += (ea - s.bias_rad[0]) * (ea - s.bias_rad[0]);
    ma += ea;
  }
  const double m = static_cast<double>(f.plots.size());
  // Relative standard error of a sample std over m draws: 1 / sqrt(2 m) ~ 0.8 %; 4 sigma.
  EXPECT_NEAR(std::sqrt(sr / m), 1.2, 1.2 * 4.0 / std::sqrt(2.0 * m));
  EXPECT_NEAR(std::sqrt(sa / m), deg_to_rad(1.4), deg_to_rad(1.4) * 4.0 / std::sqrt(2.0 * m));
  EXPECT_NEAR(ma / m, deg_to_rad(10.0), 4.0 * deg_to_rad(1.4) / std::sqrt(m));
  // Same seed, same flight.
  const fc::SimulatedFlight g = fc::simulate_flight(s, 8);
  ASSERT_EQ(g.plots.size(), f.plots.size());
  for (std::size_t p = 0; p < f.plots.size(); ++p)
    EXPECT_EQ(g.plots[p].azimuth_rad, f.plots[p].azimuth_rad);
}

TEST(Simulator, NoPlotBeyondTheDetectionRange) {
  fc::FlightScenario s;
  s.layout = fc::builtin_layout("triangle");
  s.layout.sites[2].enu_m << 1000.0, 3200.0, 0.0;  // far from the start of the route
  s.scan_rate_hz.setConstant(3, 1.0);
  s.sigma_range_m.setZero(3);
  s.sigma_azimuth_rad.setZero(3);
  s.bias_rad.setZero(3);
  s.scan_phase_s.setZero(3);
  const fc::SimulatedFlight f = fc::simulate_flight(s, 1);
  int far = 0;
  for (const fc::Plot& q : f.plots) {
    EXPECT_LE(q.range_m, 2500.0);
    far += q.radar == 2;
  }
  EXPECT_GT(far, 0);
  EXPECT_LT(far, 670);
}

TEST(Simulator, BadScenarioNamesTheField) {
  fc::FlightScenario s;
  s.layout = fc::builtin_layout("triangle");
  s.scan_rate_hz.setConstant(3, 1.0);
  s.sigma_range_m.setConstant(3, 1.0);
  s.sigma_azimuth_rad.setConstant(3, 0.01);
  s.bias_rad.setZero(2);
  s.scan_phase_s.setZero(3);
  try {
    fc::simulate_flight(s, 1);
    FAIL();
  } catch (const fmcwnet::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("bias_rad"), std::string::npos) << e.what();
  }
  s.bias_rad.setZero(3);
  s.scan_rate_hz[1] = 0.0;
  try {
    fc::simulate_flight(s, 1);
    FAIL();
  } catch (const fmcwnet::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("radar 1: scan_rate_hz"), std::string::npos) << e.what();
  }
  s.scan_rate_hz[1] = 1.0;
  s.layout.waypoints_en_m.col(1) = s.layout.waypoints_en_m.col(0);
  EXPECT_THROW(fc::simulate_flight(s, 1), fmcwnet::InvalidInput);
}
