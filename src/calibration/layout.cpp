#include "fmcwnet/calibration/layout.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "fmcwnet/core/angles.hpp"
#include "fmcwnet/core/error.hpp"
#include "fmcwnet/core/limits.hpp"

namespace fmcwnet::calibration {
namespace {

RadarSite site(const char* id, double east, double north) {
  RadarSite s;
  s.id = id;
  s.enu_m = Eigen::Vector3d(east, north, 0.0);
  return s;
}

Layout make_layout(const char* name, std::vector<RadarSite> sites,
                   const std::vector<std::pair<double, double>>& waypoints) {
  Layout l;
  l.name = name;
  l.sites = std::move(sites);
  l.waypoints_en_m.resize(2, static_cast<Eigen::Index>(waypoints.size()));
  for (std::size_t k = 0; k < waypoints.size(); ++k)
    l.waypoints_en_m.col(Eigen::Index(k)) << waypoints[k].first, waypoints[k].second;
  return l;
}

// The routes are designed in data/layouts/*.json ("design"); the numbers here are the same.
Layout triangle() {
  return make_layout(
      "triangle",
      {site("R1", 0.0, 0.0), site("R2", 2000.0, 0.0), site("R3", 1000.0, 1000.0 * std::sqrt(3.0))},
      {{1000.0, 577.4}, {1216.5, 702.4}, {249.4, 144.0}, {1000.0, 577.4}, {783.5, 702.4},
       {1750.6, 144.0}, {1000.0, 577.4}, {1000.0, 327.4}, {1000.0, 1444.0}, {1000.0, 577.4}});
}

Layout square() {
  return make_layout(
      "square",
      {site("R1", 0.0, 0.0), site("R2", 2000.0, 0.0), site("R3", 2000.0, 2000.0),
       site("R4", 0.0, 2000.0)},
      {{717.2, 717.2}, {351.5, 351.5}, {717.2, 717.2}, {1282.8, 717.2}, {1648.5, 351.5},
       {1282.8, 717.2}, {1282.8, 1282.8}, {1648.5, 1648.5}, {1282.8, 1282.8}, {717.2, 1282.8},
       {351.5, 1648.5}, {717.2, 1282.8}, {717.2, 717.2}});
}

}  // namespace

void validate(const Layout& l) {
  FMCWNET_REQUIRE_AT(l.sites.size() >= 2, "layout", InvalidInput::kNoIndex, "radars",
                     "at least 2 radars are needed, got " << l.sites.size());
  for (std::size_t i = 0; i < l.sites.size(); ++i) {
    FMCWNET_REQUIRE_AT(l.sites[i].enu_m.allFinite() && l.sites[i].enu_m.norm() <= kMaxExtentM,
                       "layout radars", i, "enu_m",
                       "must be finite and within " << kMaxExtentM / 1000 << " km of the origin");
    FMCWNET_REQUIRE_AT(std::isfinite(l.sites[i].north_offset_rad), "layout radars", i,
                       "north_offset_rad", "must be finite");
  }
  FMCWNET_REQUIRE_AT(l.waypoints_en_m.cols() >= 2, "layout", InvalidInput::kNoIndex, "waypoints",
                     "the route needs at least 2 waypoints, got " << l.waypoints_en_m.cols());
  double length_m = 0.0;
  for (Eigen::Index k = 0; k < l.waypoints_en_m.cols(); ++k) {
    FMCWNET_REQUIRE_AT(
        l.waypoints_en_m.col(k).allFinite() && l.waypoints_en_m.col(k).norm() <= kMaxExtentM,
        "layout waypoints", k, "east_m",
        "east/north must be finite and within " << kMaxExtentM / 1000 << " km of the origin");
    if (k > 0) {
      const double leg = (l.waypoints_en_m.col(k) - l.waypoints_en_m.col(k - 1)).norm();
      FMCWNET_REQUIRE_AT(leg > 0.0, "layout waypoints", k, "east_m",
                         "repeats waypoint " << k - 1);
      length_m += leg;
    }
  }
  FMCWNET_REQUIRE_AT(std::isfinite(l.speed_mps) && l.speed_mps > 0.0, "layout",
                     InvalidInput::kNoIndex, "speed_mps", "must be positive, got " << l.speed_mps);
  // Work bounded by construction: every loop over the flight's time is at most this long.
  FMCWNET_REQUIRE_AT(length_m / l.speed_mps <= kMaxFlightDurationS, "layout",
                     InvalidInput::kNoIndex, "speed_mps",
                     "the route of " << length_m << " m at " << l.speed_mps << " m/s takes "
                                     << length_m / l.speed_mps << " s, more than the limit of "
                                     << kMaxFlightDurationS << " s");
  FMCWNET_REQUIRE_AT(std::isfinite(l.height_m) && std::abs(l.height_m) <= kMaxExtentM, "layout",
                     InvalidInput::kNoIndex, "height_m", "must be finite, got " << l.height_m);
  FMCWNET_REQUIRE_AT(std::isfinite(l.detection_range_m) && l.detection_range_m > 0.0, "layout",
                     InvalidInput::kNoIndex, "detection_range_m",
                     "must be positive, got " << l.detection_range_m);
}

double route_duration_s(const Layout& l) {
  double length_m = 0.0;
  for (Eigen::Index k = 1; k < l.waypoints_en_m.cols(); ++k)
    length_m += (l.waypoints_en_m.col(k) - l.waypoints_en_m.col(k - 1)).norm();
  return length_m / l.speed_mps;
}

Layout builtin_layout(const std::string& name) {
  if (name == "triangle") return triangle();
  if (name == "square") return square();
  FMCWNET_REQUIRE(false, "layout: unknown built-in layout '" << name
                                                             << "' (known: triangle, square)");
  return {};
}

std::vector<std::string> builtin_layout_names() { return {"triangle", "square"}; }

Route::Route(const Layout& layout)
    : waypoints_(layout.waypoints_en_m), speed_(layout.speed_mps), height_(layout.height_m) {
  validate(layout);
  const Eigen::Index k = waypoints_.cols();
  direction_.resize(2, k);
  start_time_s_.assign(std::size_t(k), 0.0);
  for (Eigen::Index j = 0; j + 1 < k; ++j) {
    const Eigen::Vector2d d = waypoints_.col(j + 1) - waypoints_.col(j);
    direction_.col(j) = d / d.norm();
    start_time_s_[std::size_t(j) + 1] = start_time_s_[std::size_t(j)] + d.norm() / speed_;
  }
  direction_.col(k - 1) = direction_.col(k - 2);
}

RouteReport check_route(const Layout& layout, double step_s, double turn_window_s) {
  FMCWNET_REQUIRE_AT(std::isfinite(step_s) && step_s > 0.0, "options", InvalidInput::kNoIndex,
                     "step_s", "must be positive, got " << step_s);
  FMCWNET_REQUIRE_AT(std::isfinite(turn_window_s) && turn_window_s >= 0.0, "options",
                     InvalidInput::kNoIndex, "turn_window_s",
                     "must be non-negative, got " << turn_window_s);
  const Route route(layout);
  FMCWNET_REQUIRE_AT(route.duration_s() / step_s <= kMaxRouteSteps, "options",
                     InvalidInput::kNoIndex, "step_s",
                     step_s << " s over a flight of " << route.duration_s() << " s is more than "
                            << kMaxRouteSteps << " steps");
  const auto n = static_cast<Eigen::Index>(layout.sites.size());
  const double inf = std::numeric_limits<double>::infinity();
  RouteReport rep;
  rep.length_m = route.length_m();
  rep.duration_s = route.duration_s();
  rep.min_distance_m.setConstant(n, inf);
  rep.max_distance_m.setConstant(n, 0.0);
  rep.min_abs_radial_speed_mps.setConstant(n, inf);
  rep.min_radial_speed_mps.setConstant(n, inf);
  rep.max_radial_speed_mps.setConstant(n, -inf);
  const auto steps = static_cast<long>(std::ceil(rep.duration_s / step_s));
  rep.sample_time_s.resize(steps + 1);
  rep.sample_near_turn.resize(steps + 1);
  rep.sample_distance_m.resize(steps + 1, n);
  rep.sample_radial_speed_mps.resize(steps + 1, n);
  rep.sample_azimuth_rad.resize(steps + 1, n);
  int seg = 0;
  for (long s = 0; s <= steps; ++s) {
    const double t = std::min(double(s) * step_s, rep.duration_s);
    const Eigen::Vector3d p = route.position(t, seg);
    const Eigen::Vector3d v = route.velocity(t, seg);
    bool near_turn = false;
    for (int w = 1; w + 1 < route.waypoints(); ++w)
      near_turn = near_turn || std::abs(t - route.waypoint_time_s(w)) < turn_window_s;
    rep.sample_time_s[s] = t;
    rep.sample_near_turn[s] = near_turn ? 1 : 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::Vector3d los = p - layout.sites[std::size_t(i)].enu_m;
      const double d = los.norm(), vr = los.dot(v) / d;
      rep.sample_distance_m(s, i) = d;
      rep.sample_radial_speed_mps(s, i) = vr;
      rep.sample_azimuth_rad(s, i) = azimuth_of(los.x(), los.y());
      rep.min_distance_m[i] = std::min(rep.min_distance_m[i], d);
      rep.max_distance_m[i] = std::max(rep.max_distance_m[i], d);
      rep.min_radial_speed_mps[i] = std::min(rep.min_radial_speed_mps[i], vr);
      rep.max_radial_speed_mps[i] = std::max(rep.max_radial_speed_mps[i], vr);
      if (!near_turn)
        rep.min_abs_radial_speed_mps[i] = std::min(rep.min_abs_radial_speed_mps[i], std::abs(vr));
    }
  }
  return rep;
}

}  // namespace fmcwnet::calibration
