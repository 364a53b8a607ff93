#pragma once
// Network north calibration with a friend drone, the method of Nowak et al. 2019, section 2:
// horizontal distances (eq. 5), time alignment to common epochs (eq. 25), per-epoch least squares
// (eqs. (13)-(22), reduced form in epoch_solver.hpp), wrap-safe averaging (eq. 12), corrections
// (eqs. (23), (24)).

#include <Eigen/Core>

#include <string>
#include <vector>

#include "fmcwnet/calibration/types.hpp"
#include "fmcwnet/core/angles.hpp"

namespace fmcwnet::calibration {

struct CalibrationOptions {
  // eq. (5) for plots without a measured elevation: the paper assumes half the 10 deg beam width.
  double assumed_elevation_rad = deg_to_rad(5.0);
  // Known drone height in the sites' vertical datum (RadarSite::height_m, else the up coordinate);
  // NaN = use the elevation. When given it takes precedence over a measured elevation (exact
  // geometry instead of a noisy angle): D_2D = sqrt(D^2 - (h - h_site)^2).
  double drone_height_m = kNaN;
  // Radars needed in one epoch (at least 2; the paper uses all of its 3 or 4).
  int min_radars = 3;
  // Interpolation bracket limit of eq. (25): a radar joins an epoch only if its plots just before
  // and after are at most this far apart (a lost track is not bridged). NaN = per radar
  // max(gap_periods * its median scan period, min_gap_s).
  double max_gap_s = kNaN;
  double gap_periods = 3.0;
  double min_gap_s = 4.0;
  // Gauss-Newton per epoch: stop when |dx| and |dy| <= convergence_m (the paper's 1 m).
  int max_iterations = 20;
  double convergence_m = 1.0;
  // Epochs whose range-only HDOP exceeds this are skipped (poor geometry, e.g. two radars and the
  // drone on one line).
  double max_hdop = 10.0;
  // A radar with fewer epochs gets a warning.
  int min_epochs = 20;
};

// Checks the options (FMCWNET_REQUIRE naming the field) for a network of `radars` radars.
void validate(const CalibrationOptions& options, int radars);

struct CalibrationResult {
  std::vector<RadarCalibration> radars;  // per radar (n): the paper's fields filled
  int epochs = 0;                        // accepted epochs
  int rejected_poor_geometry = 0;        // HDOP > max_hdop
  int rejected_diverged = 0;  // iteration cap, non-finite, or farther than the data allow
  std::vector<std::string> warnings;
  // Per accepted epoch (m), in time order.
  std::vector<double> epoch_time_s;
  std::vector<int> epoch_reference_radar;  // the radar whose plot time defines the epoch
  std::vector<int> epoch_iterations;
  std::vector<double> drone_en_m;      // (m, 2) row-major: eq. (22)
  std::vector<double> epoch_bias_rad;  // (m, n) row-major: eq. (21), NaN where absent
};

// One radar's plots, sorted by time: slant range and azimuth as measured, horizontal distance
// from eq. (5). plot_index refers back to the caller's plot list (for messages); empty if none.
struct Track {
  std::vector<double> time_s, range_m, distance_m, azimuth_rad;
  std::vector<int> plot_index;
  void clear();
  std::size_t size() const { return time_s.size(); }
};

// Common epochs (eq. 25): per epoch its time, the radar whose plot time it is, and every radar's
// horizontal distance and azimuth at that time, (m, n) row-major with NaN where a radar is absent.
struct AlignedEpochs {
  std::vector<double> time_s;
  std::vector<int> reference;
  std::vector<double> distance_m, azimuth_rad;
  std::vector<double> period_s, gap_s;  // per radar: median scan period, interpolation gap limit
  std::size_t size() const { return time_s.size(); }
};

// Reusable buffers of calibrate_tracks(): no allocation once warmed up (Monte Carlo inner loop).
struct CalibrationWorkspace {
  AlignedEpochs epochs;
  std::vector<double> scratch;
  std::vector<int> rank, cursor, order, epoch_order, members, in_epoch;
  Eigen::Matrix2Xd site_en;
  Eigen::VectorXd north_offset_rad, distance_m, azimuth_rad, delta_rad, range_residual_m;
};

// eq. (25) for azimuths, wrap-safe: a0 + w * wrap(a1 - a0), wrapped.
inline double interpolate_azimuth(double a0, double a1, double w) {
  return wrap_angle(a0 + w * wrap_angle(a1 - a0));
}

// eq. (5) for one plot of radar `site`: known drone height, else measured elevation, else the
// assumed elevation. `plot` names the row in error messages (range shorter than the height
// difference).
double horizontal_distance(double range_m, double elevation_rad, const RadarSite& site,
                           const CalibrationOptions& options, int plot);

// eq. (5) for a whole 2D track (no elevations): fills track.distance_m from track.range_m.
void compute_distances(const RadarSite& site, const CalibrationOptions& options, Track& track);

// Groups plots (any order, radars interleaved) into per-radar tracks sorted by time with
// horizontal distances; validates every plot (FMCWNET_REQUIRE naming the field and plot index).
std::vector<Track> make_tracks(const std::vector<RadarSite>& sites, const std::vector<Plot>& plots,
                               const CalibrationOptions& options);

// Time alignment (eq. 25) of sorted tracks (distance_m filled) into workspace.epochs, in time
// order. Epochs sit at the plot times of the slowest participating radar (largest median scan
// period; ties: lower index): the paper brings all radars to common moments, and the slowest
// radar's own plots need no interpolation while every faster radar has a plot on both sides.
// A radar takes part if its plots just before and after are at most its gap limit apart (or one
// falls on the epoch); an epoch needs options.min_radars radars.
void align_epochs(const std::vector<Track>& tracks, const CalibrationOptions& options,
                  CalibrationWorkspace& workspace);

// The method on sorted per-radar tracks (tracks[i] belongs to sites[i]; distance_m filled):
// align_epochs(), then per epoch solve_epoch() (rejecting poor geometry and diverged epochs),
// eq. (12) and eq. (23). Fills `out` (reusing its storage); does not throw when no epoch is found
// (out.epochs == 0, bias NaN, warnings).
void calibrate_tracks(const std::vector<RadarSite>& sites, const std::vector<Track>& tracks,
                      const CalibrationOptions& options, CalibrationWorkspace& workspace,
                      CalibrationResult& out);

// The whole method on raw plots. Throws InvalidInput on bad input (field and plot index named),
// fewer than 2 radars, or no common epoch.
CalibrationResult calibrate(const std::vector<RadarSite>& sites, const std::vector<Plot>& plots,
                            const CalibrationOptions& options = {});

// eq. (24): wrap(azimuth + correction[radar]) for each plot.
Eigen::VectorXd apply_corrections(const Eigen::Ref<const Eigen::VectorXd>& azimuth_rad,
                                  const Eigen::Ref<const Eigen::VectorXi>& radar,
                                  const Eigen::Ref<const Eigen::VectorXd>& correction_rad);

}  // namespace fmcwnet::calibration
