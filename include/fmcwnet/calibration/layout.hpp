#pragma once
// Radar layouts and calibration routes for the flight simulator (Nowak 2019, section 3): sites in
// ENU (true north = frame north) and a polyline flown at constant speed and height.

#include <Eigen/Core>

#include <algorithm>
#include <string>
#include <vector>

#include "fmcwnet/calibration/types.hpp"

namespace fmcwnet::calibration {

struct Layout {
  std::string name;
  std::vector<RadarSite> sites;
  Eigen::Matrix2Xd waypoints_en_m;  // (2, k) east/north, flown in order
  double speed_mps = 10.0;
  double height_m = 20.0;  // drone up coordinate (same frame as the sites)
  double detection_range_m = 2500.0;
};

// Checks a layout (FMCWNET_REQUIRE naming the field).
void validate(const Layout& layout);

// The route's flight time (its length / speed_mps), without building a Route.
double route_duration_s(const Layout& layout);

// The built-in layouts: "triangle" (3 radars, equilateral, 2 km side, 6.7 km route) and "square"
// (4 radars, 2 km side, 6.4 km route). Identical to data/layouts/<name>.json (a test checks it).
Layout builtin_layout(const std::string& name);
std::vector<std::string> builtin_layout_names();

// The route of a layout as a function of time (constant speed, constant height).
class Route {
 public:
  explicit Route(const Layout& layout);
  double length_m() const { return start_time_s_.back() * speed_; }
  double duration_s() const { return start_time_s_.back(); }
  // Drone ENU position at time t, clamped to [0, duration]. `segment` is a search hint: keep one
  // per sequence of calls with increasing t (start with 0).
  Eigen::Vector3d position(double t, int& segment) const {
    const int last = static_cast<int>(start_time_s_.size()) - 2;
    while (segment < last && t > start_time_s_[std::size_t(segment) + 1]) ++segment;
    while (segment > 0 && t < start_time_s_[std::size_t(segment)]) --segment;
    const double s = std::min(std::max(t - start_time_s_[std::size_t(segment)], 0.0),
                              start_time_s_[std::size_t(segment) + 1] -
                                  start_time_s_[std::size_t(segment)]) *
                     speed_;
    const Eigen::Vector2d p = waypoints_.col(segment) + s * direction_.col(segment);
    return Eigen::Vector3d(p.x(), p.y(), height_);
  }
  // Velocity on the segment holding t (at a waypoint: the segment that ends there).
  Eigen::Vector3d velocity(double t, int& segment) const {
    position(t, segment);
    const Eigen::Vector2d v = speed_ * direction_.col(segment);
    return Eigen::Vector3d(v.x(), v.y(), 0.0);
  }
  // Time at which waypoint k is reached.
  double waypoint_time_s(int k) const { return start_time_s_[std::size_t(k)]; }
  int waypoints() const { return static_cast<int>(waypoints_.cols()); }

 private:
  Eigen::Matrix2Xd waypoints_, direction_;  // direction_: unit vector of each segment
  std::vector<double> start_time_s_;        // time at each waypoint
  double speed_ = 0.0, height_ = 0.0;
};

// The paper's route criteria measured on a route (section 3, points 1-5).
struct RouteReport {
  double length_m = 0.0, duration_s = 0.0;
  // Per radar: slant distance range over the route (point 1: common coverage within the detection
  // range), the smallest |radial speed| outside the turn windows (point 2), and the fastest
  // approach (most negative) and recession (most positive) radial speeds (point 4).
  Eigen::VectorXd min_distance_m, max_distance_m, min_abs_radial_speed_mps;
  Eigen::VectorXd min_radial_speed_mps, max_radial_speed_mps;
  // Every sample (step_s apart): its time, whether it lies within the turn window, and per radar
  // (columns) the slant distance, the radial speed and the true azimuth of the drone (from north,
  // clockwise), for the stretches that break a criterion.
  Eigen::VectorXd sample_time_s;
  Eigen::VectorXi sample_near_turn;  // 1 within turn_window_s of an inner waypoint
  Eigen::MatrixXd sample_distance_m, sample_radial_speed_mps, sample_azimuth_rad;
};

// Samples the route every step_s; radial speeds within turn_window_s of an inner waypoint are
// excluded from min_abs_radial_speed_mps (a turn passes through low radial speed).
RouteReport check_route(const Layout& layout, double step_s = 0.1, double turn_window_s = 5.0);

}  // namespace fmcwnet::calibration
