// Per-radar tracker: constant-velocity Kalman filters (Bar-Shalom, Li & Kirubarajan 2001,
// ch. 6.3: piecewise-constant white acceleration), chi-square gating, GNN by the Hungarian method
// with a "miss" column per track at the gate's cost, M-of-N confirmation.
#include "fmcwnet/tracking/tracker.hpp"

#include <Eigen/Cholesky>

#include <cmath>
#include <sstream>

#include "fmcwnet/core/angles.hpp"
#include "fmcwnet/core/error.hpp"

namespace fmcwnet::tracking {

namespace {
bool positive(double x) { return std::isfinite(x) && x > 0.0; }
}  // namespace

bool TrackerOptions::IsValid(std::string* why) const {
  std::ostringstream s;
  const auto fail = [&](const char* field, const char* what, double value) {
    s << "tracker." << field << " " << what << ", got " << value;
    if (why) *why = s.str();
    return false;
  };
  if (!positive(range_sigma_m)) return fail("range_sigma_m", "must be positive", range_sigma_m);
  if (!positive(azimuth_sigma_rad)) return fail("azimuth_sigma_rad", "must be positive", azimuth_sigma_rad);
  if (!positive(radial_velocity_sigma_mps))
    return fail("radial_velocity_sigma_mps", "must be positive", radial_velocity_sigma_mps);
  if (!positive(range_acceleration_sigma_mps2))
    return fail("range_acceleration_sigma_mps2", "must be positive", range_acceleration_sigma_mps2);
  if (!positive(azimuth_acceleration_sigma_radps2))
    return fail("azimuth_acceleration_sigma_radps2", "must be positive", azimuth_acceleration_sigma_radps2);
  if (!positive(initial_azimuth_rate_sigma_radps))
    return fail("initial_azimuth_rate_sigma_radps", "must be positive", initial_azimuth_rate_sigma_radps);
  if (!positive(gate_chi2) || gate_chi2 >= kForbiddenCost)
    return fail("gate_chi2", "must be positive (and below 1e12)", gate_chi2);
  if (confirm_window < 1) return fail("confirm_window", "must be >= 1", confirm_window);
  if (confirm_hits < 1 || confirm_hits > confirm_window)
    return fail("confirm_hits", "must be in [1, confirm_window]", confirm_hits);
  if (max_misses < 1) return fail("max_misses", "must be >= 1", max_misses);
  if (max_tracks < 1) return fail("max_tracks", "must be >= 1", max_tracks);
  return true;
}

void TrackerOptions::validate() const {
  std::string why;
  FMCWNET_REQUIRE(IsValid(&why), why);
}

Tracker::Tracker(const TrackerOptions& options) : options_(options) {
  options_.validate();
  R_.setZero();
  R_(0, 0) = options_.range_sigma_m * options_.range_sigma_m;
  R_(1, 1) = options_.azimuth_sigma_rad * options_.azimuth_sigma_rad;
  R_(2, 2) = options_.radial_velocity_sigma_mps * options_.radial_velocity_sigma_mps;
  tracks_.reserve(static_cast<std::size_t>(options_.max_tracks));
  next_.reserve(static_cast<std::size_t>(options_.max_tracks));
  reports_.reserve(static_cast<std::size_t>(options_.max_tracks));
}

void Tracker::reset() {
  tracks_.clear();
  reports_.clear();
  frames_ = 0;
  next_id_ = 1;
  last_time_s_ = 0.0;
}

// State x = (r, r', a, a'); measurement z = (r, a, r') = H x with H picking 0, 2, 1.
void Tracker::predict(Track& t, double dt) const {
  Eigen::Matrix4d F = Eigen::Matrix4d::Identity();
  F(0, 1) = dt;
  F(2, 3) = dt;
  const auto block = [dt](double sigma) {  // piecewise-constant white acceleration, eq. (6.3.2-4)
    Eigen::Matrix2d q;
    const double s2 = sigma * sigma;
    q << dt * dt * dt * dt / 4.0 * s2, dt * dt * dt / 2.0 * s2, dt * dt * dt / 2.0 * s2, dt * dt * s2;
    return q;
  };
  Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();
  Q.block<2, 2>(0, 0) = block(options_.range_acceleration_sigma_mps2);
  Q.block<2, 2>(2, 2) = block(options_.azimuth_acceleration_sigma_radps2);
  t.x = F * t.x;
  t.P = F * t.P * F.transpose() + Q;
}

namespace {
constexpr int kMeasured[3] = {0, 2, 1};  // state index of each measured component

Eigen::Vector3d innovation(const Eigen::Vector4d& x, const Measurement& z) {
  return {z.range_m - x(0), wrap_angle(z.azimuth_rad - x(2)), z.radial_velocity_mps - x(1)};
}

Eigen::Matrix3d innovation_covariance(const Eigen::Matrix4d& P, const Eigen::Matrix3d& R) {
  Eigen::Matrix3d S;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) S(i, j) = P(kMeasured[i], kMeasured[j]) + R(i, j);
  return S;
}
}  // namespace

double Tracker::distance(const Track& t, const Measurement& z) const {
  const Eigen::Vector3d y = innovation(t.x, z);
  return y.dot(innovation_covariance(t.P, R_).ldlt().solve(y));
}

void Tracker::correct(Track& t, const Measurement& z) const {
  const Eigen::Vector3d y = innovation(t.x, z);
  const Eigen::Matrix3d S = innovation_covariance(t.P, R_);
  Eigen::Matrix<double, 4, 3> PHt;  // P H^T
  for (int j = 0; j < 3; ++j) PHt.col(j) = t.P.col(kMeasured[j]);
  const Eigen::Matrix<double, 4, 3> K = S.ldlt().solve(PHt.transpose()).transpose();
  t.x += K * y;
  t.x(2) = wrap_angle(t.x(2));
  // Joseph form keeps P symmetric positive definite: P = (I - KH) P (I - KH)^T + K R K^T.
  Eigen::Matrix4d IKH = Eigen::Matrix4d::Identity();
  for (int j = 0; j < 3; ++j) IKH.col(kMeasured[j]) -= K.col(j);
  t.P = IKH * t.P * IKH.transpose() + K * R_ * K.transpose();
  t.power_db = z.power_db;
}

Tracker::Track Tracker::start(const Measurement& z) const {
  Track t;
  t.x << z.range_m, z.radial_velocity_mps, z.azimuth_rad, 0.0;
  t.P.setZero();
  t.P(0, 0) = R_(0, 0);
  t.P(1, 1) = R_(2, 2);
  t.P(2, 2) = R_(1, 1);
  t.P(3, 3) = options_.initial_azimuth_rate_sigma_radps * options_.initial_azimuth_rate_sigma_radps;
  t.hits = 1;
  t.power_db = z.power_db;
  return t;
}

const std::vector<TrackReport>& Tracker::update(double time_s, const std::vector<Measurement>& detections) {
  FMCWNET_REQUIRE(std::isfinite(time_s), "frame time must be finite, got " << time_s);
  FMCWNET_REQUIRE(frames_ == 0 || time_s > last_time_s_,
                  "frame " << frames_ << ": time " << time_s << " s is not after the previous frame's "
                           << last_time_s_ << " s");
  for (std::size_t k = 0; k < detections.size(); ++k) {
    const Measurement& z = detections[k];
    FMCWNET_REQUIRE(std::isfinite(z.range_m) && z.range_m > 0.0 && std::isfinite(z.azimuth_rad) &&
                        std::isfinite(z.radial_velocity_mps) && std::isfinite(z.power_db),
                    "detection " << k << ": range must be positive and every field finite");
  }
  const double dt = frames_ == 0 ? 0.0 : time_s - last_time_s_;
  for (Track& t : tracks_) predict(t, dt);

  // GNN: tracks x (detections + one "miss" column per track at the gate's cost).
  const int T = static_cast<int>(tracks_.size()), D = static_cast<int>(detections.size());
  used_.assign(static_cast<std::size_t>(D), 0);
  if (T > 0) {
    cost_.resize(T, D + T);
    cost_.setConstant(kForbiddenCost);
    for (int i = 0; i < T; ++i) {
      for (int j = 0; j < D; ++j) {
        const double d2 = distance(tracks_[i], detections[j]);
        if (d2 <= options_.gate_chi2) cost_(i, j) = d2;
      }
      cost_(i, D + i) = options_.gate_chi2;
    }
    const std::vector<int>& assigned = solver_.solve(cost_);
    for (int i = 0; i < T; ++i) {
      Track& t = tracks_[i];
      const int j = assigned[static_cast<std::size_t>(i)];
      t.detection = j < D ? j : -1;
      ++t.age;
      if (t.detection >= 0) {
        correct(t, detections[static_cast<std::size_t>(j)]);
        used_[static_cast<std::size_t>(j)] = 1;
        ++t.hits;
        t.misses = 0;
      } else {
        ++t.misses;
      }
    }
  }
  // Confirm (M of the first N frames) and delete.
  const int M = options_.confirm_hits, N = options_.confirm_window;
  next_.clear();
  for (Track& t : tracks_) {
    if (t.id == 0 && t.hits >= M) t.id = next_id_++;
    const bool keep = t.id != 0 ? t.misses < options_.max_misses : (t.age + 1 - t.hits) <= N - M && t.age + 1 < N;
    if (keep) next_.push_back(t);
  }
  tracks_.swap(next_);
  // Unassigned detections start tentative tracks (age counts this frame as the first).
  for (int j = 0; j < D && static_cast<int>(tracks_.size()) < options_.max_tracks; ++j) {
    if (used_[static_cast<std::size_t>(j)]) continue;
    Track t = start(detections[static_cast<std::size_t>(j)]);
    t.detection = j;
    if (M == 1) t.id = next_id_++;
    tracks_.push_back(t);
  }
  reports_.clear();
  for (const Track& t : tracks_) {
    TrackReport r;
    r.track_id = t.id;
    r.status = t.id != 0 ? TrackStatus::kConfirmed : TrackStatus::kTentative;
    r.updated = t.detection >= 0;
    r.detection = t.detection;
    r.hits = t.hits;
    r.misses = t.misses;
    r.range_m = t.x(0);
    r.radial_velocity_mps = t.x(1);
    r.azimuth_rad = t.x(2);
    r.azimuth_rate_radps = t.x(3);
    r.range_sigma_m = std::sqrt(t.P(0, 0));
    r.radial_velocity_sigma_mps = std::sqrt(t.P(1, 1));
    r.azimuth_sigma_rad = std::sqrt(t.P(2, 2));
    r.power_db = t.power_db;
    reports_.push_back(r);
  }
  last_time_s_ = time_s;
  ++frames_;
  return reports_;
}

}  // namespace fmcwnet::tracking
