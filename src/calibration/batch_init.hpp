#pragma once
// Initialization of the batch calibration, independent of the azimuth biases (any size, any sign):
//  1. epochs on the knot grid; per radar the plots near each epoch (one per range cluster);
//  2. drone positions from ranges only: trilateration where >= 3 radars see it (every
//     combination of candidate plots, consistent ones kept), both circle intersections where
//     only 2 do (the mirror ambiguity);
//  3. each radar's bias = the mode of (measured - computed azimuth) over all candidates: the true
//     positions agree on one value, mirror images and wrong combinations scatter;
//  4. candidates whose azimuths disagree with those biases are dropped (this picks the mirror
//     branch), and the longest chain of candidates reachable at max_speed_mps is the friend track;
//  5. a robust spline through the chain, then the biases again as the mode over all plots.
// With a drone track, its positions replace steps 1-4.

#include <Eigen/Core>

#include <string>
#include <vector>

#include "fmcwnet/calibration/batch.hpp"

namespace fmcwnet::calibration::batch_detail {

struct BatchInitialization {
  SplineTrajectory trajectory;  // spans the friend track
  Eigen::VectorXd bias_rad;     // per radar
  double height_m = 0.0;
  int track_epochs = 0;  // epochs on the chained track (0 with a drone track)
};

BatchInitialization initialize_batch(const std::vector<RadarSite>& sites,
                                     const std::vector<Plot>& plots, const BatchOptions& options,
                                     const DroneTrack& track);

}  // namespace fmcwnet::calibration::batch_detail
