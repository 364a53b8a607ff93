#pragma once
// Internals of the batch calibration shared by the solver, its initialization and the CRB: the
// parameter layout, the measurement model of one plot with its Jacobian, and the priors.

#include <Eigen/Core>

#include <vector>

#include "calibration/batch_normal_equations.hpp"
#include "fmcwnet/calibration/batch.hpp"

namespace fmcwnet::calibration::batch_detail {

enum class HeightMode { estimated, fixed, elevation };

HeightMode height_mode(const BatchOptions& options);

// Where each unknown sits in the normal equations: 2 * control_points spline parameters (control
// point k, axis a at 2k + a), then the globals (-1: not estimated).
struct ParameterLayout {
  int control_points = 0;
  std::vector<int> bias, clock, range_bias;  // per radar
  std::vector<int>
      site;  // per radar: its east offset (north at + 1), with BatchOptions::site_sigma_m
  int height = -1;
  int globals = 0;
  int spline_params() const { return 2 * control_points; }
  // clock_reference: the radar whose clock is fixed (0) to define the time axis; -1: every clock
  // is free (a drone track fixes the time axis).
  static ParameterLayout make(int radars, int control_points, const BatchOptions& options,
                              int clock_reference);
};

struct State {
  SplineTrajectory trajectory;
  Eigen::VectorXd bias_rad, clock_s, range_bias_m;         // per radar
  Eigen::Matrix<double, Eigen::Dynamic, 2> site_offset_m;  // per radar: true - reported site
  double height_m = 0.0;
  // Clock offsets, range biases and site offsets of `radars` radars at zero.
  void zero_radar_terms(int radars);
  // Adds a step from ArrowNormalEquations::solve.
  void apply(const ParameterLayout& layout, const Eigen::VectorXd& step);
};

struct Model {
  const std::vector<RadarSite>* sites = nullptr;
  HeightMode mode = HeightMode::estimated;
  double assumed_elevation_rad = 0.0;
  // Weak prior on an estimated height, centred on its initial value: keeps the fit regular when
  // the ranges hardly see the height (they depend on it through h^2 / 2R).
  double height_prior_m = 0.0;
  ParameterLayout layout;
};

// Residuals (measured - predicted) of one plot and the Jacobian rows of the predictions.
struct PlotRows {
  double r[2] = {0.0, 0.0};   // range (m), azimuth (rad, wrapped)
  bool azimuth_valid = true;  // false right above the radar, where azimuth is undefined
  int first = 0;              // first spline parameter of both rows (8 consecutive)
  double jb[2][8] = {};
  int gi[2][5] = {};
  double jg[2][5] = {};
  int ng[2] = {0, 0};
  // d(predicted range)/dt at the plot's true time: what a clock offset trades against a range bias
  // (the clock's Jacobian), in every height mode
  double range_rate = 0.0;
};

PlotRows evaluate_plot(const Model& model, const State& state, const Plot& plot);

// Weights of the motion prior's knots: Huber (acceleration_huber_k) at the state's
// accelerations, so that the rare sharp turns of a calibration route cost linearly. Held fixed
// within a Gauss-Newton pass and updated between passes (iteratively reweighted).
std::vector<double> motion_weights(const State& state, const BatchOptions& options);

// Adds the motion prior with `motion_weight` (and, with a drone track, the track prior) to
// `normal` when it is not null; returns their cost (sum of squared normalized residuals).
double add_priors(const Model& model, const State& state, const BatchOptions& options,
                  const DroneTrack& track, const std::vector<double>& motion_weight,
                  ArrowNormalEquations* normal);

// Least-squares spline through 2D points (Huber-weighted with threshold huber_k sigmas when
// huber_k > 0) under the motion prior, on control points covering [t_begin, t_end].
SplineTrajectory fit_spline(const std::vector<double>& time_s,
                            const std::vector<Eigen::Vector2d>& points, double sigma_m,
                            double t_begin, double t_end, const BatchOptions& options,
                            double huber_k);

// Huber weight of a normalized residual.
inline double huber_weight(double z, double k) {
  const double a = z < 0 ? -z : z;
  return (k > 0.0 && a > k) ? k / a : 1.0;
}

// Chi-square quantile at probability 1 - p (Wilson-Hilferty), for the consistency warnings.
double chi2_upper_quantile(double dof, double p);

}  // namespace fmcwnet::calibration::batch_detail
