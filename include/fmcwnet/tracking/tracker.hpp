#pragma once
// A per-radar tracker in the radar's own coordinates: one constant-velocity Kalman filter per
// track on the state (range, range rate, azimuth, azimuth rate), measured (range, azimuth, range
// rate); chi-square gating, global-nearest-neighbour assignment (Hungarian, assignment.hpp),
// M-of-N confirmation and deletion after consecutive misses. docs/tracking.md.
//
// Thread safety: a Tracker is not safe for concurrent calls; use one per radar (trackers of
// different radars are independent). update() allocates nothing once the largest frame (tracks x
// detections) has been seen.

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

#include "fmcwnet/detection/cube.hpp"
#include "fmcwnet/tracking/assignment.hpp"

namespace fmcwnet::tracking {

// One detection of one frame, in the radar's coordinates (azimuth from boresight, positive toward
// element 0; range rate positive receding; docs/conventions.md): what the Detector returns.
using Measurement = detection::Detection;

struct TrackerOptions {
  // Measurement noise (1 sigma): at least the estimator's CRB at the weakest SNR to be tracked.
  double range_sigma_m = 0.3;
  double azimuth_sigma_rad = 0.02;
  double radial_velocity_sigma_mps = 0.1;
  // Process noise: white acceleration along range (m/s^2) and in azimuth (rad/s^2), 1 sigma.
  double range_acceleration_sigma_mps2 = 2.0;
  double azimuth_acceleration_sigma_radps2 = 0.2;
  // A new track's azimuth rate is unknown: its prior sigma (rad/s).
  double initial_azimuth_rate_sigma_radps = 0.5;
  // Gate: squared Mahalanobis distance of the innovation (3 degrees of freedom); 16.27 = 99.9 %.
  double gate_chi2 = 16.27;
  // M-of-N confirmation: a tentative track is confirmed after `confirm_hits` updates within its
  // first `confirm_window` frames, and dropped as soon as it can no longer reach that.
  int confirm_hits = 3;
  int confirm_window = 5;
  // A confirmed track is deleted after this many consecutive frames without a detection.
  int max_misses = 5;
  // Upper bound on live tracks (tentative + confirmed); extra detections start no track.
  int max_tracks = 256;

  // True when every field is in range; otherwise false and, given `why`, the first bad field.
  bool IsValid(std::string* why = nullptr) const;
  // Throws InvalidInput (naming the field) unless IsValid().
  void validate() const;
};

enum class TrackStatus { kTentative, kConfirmed };

// One live track after a frame's update.
struct TrackReport {
  std::int64_t track_id = 0;  // > 0 once confirmed (1, 2, ... in order of confirmation); 0 tentative
  TrackStatus status = TrackStatus::kTentative;
  bool updated = false;       // a detection was assigned this frame (else the track coasted)
  int detection = -1;         // index of that detection in the frame's measurements, or -1
  int hits = 0;               // frames with a detection so far
  int misses = 0;             // consecutive frames without one
  // Filtered state at the frame time and its 1-sigma uncertainties.
  double range_m = 0.0, radial_velocity_mps = 0.0, azimuth_rad = 0.0, azimuth_rate_radps = 0.0;
  double range_sigma_m = 0.0, radial_velocity_sigma_mps = 0.0, azimuth_sigma_rad = 0.0;
  double power_db = 0.0;      // of the assigned detection (last one when coasting)
};

class Tracker {
 public:
  explicit Tracker(const TrackerOptions& options = {});  // validates the options

  // Process one frame taken at radar time `time_s` (strictly after the previous frame's):
  // predict, gate, assign, update, confirm, delete, start tracks on unassigned detections.
  // Returns every live track (tentative ones too), valid until the next call.
  const std::vector<TrackReport>& update(double time_s, const std::vector<Measurement>& detections);

  const TrackerOptions& options() const { return options_; }
  int frames() const { return frames_; }
  std::int64_t confirmed_count() const { return next_id_ - 1; }  // tracks ever confirmed
  void reset();

 private:
  struct Track {
    Eigen::Vector4d x;      // range, range rate, azimuth, azimuth rate
    Eigen::Matrix4d P;
    std::int64_t id = 0;
    int age = 0;  // frames since the first detection (that frame not counted)
    int hits = 0, misses = 0, detection = -1;
    double power_db = 0.0;
  };
  void predict(Track& t, double dt) const;
  void correct(Track& t, const Measurement& z) const;
  double distance(const Track& t, const Measurement& z) const;  // squared Mahalanobis
  Track start(const Measurement& z) const;

  TrackerOptions options_;
  Eigen::Matrix3d R_;
  std::vector<Track> tracks_, next_;
  std::vector<TrackReport> reports_;
  std::vector<char> used_;
  Eigen::MatrixXd cost_;
  AssignmentSolver solver_;
  double last_time_s_ = 0.0;
  int frames_ = 0;
  std::int64_t next_id_ = 1;
};

}  // namespace fmcwnet::tracking
