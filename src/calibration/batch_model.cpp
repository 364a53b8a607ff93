#include "calibration/batch_model.hpp"

#include <algorithm>
#include <cmath>

#include "fmcwnet/core/angles.hpp"

namespace fmcwnet::calibration::batch_detail {

HeightMode height_mode(const BatchOptions& options) {
  if (options.estimate_height) return HeightMode::estimated;
  return std::isfinite(options.drone_height_m) ? HeightMode::fixed : HeightMode::elevation;
}

ParameterLayout ParameterLayout::make(int radars, int control_points, const BatchOptions& options,
                                      int clock_reference) {
  ParameterLayout l;
  l.control_points = control_points;
  l.bias.assign(radars, -1);
  l.clock.assign(radars, -1);
  l.range_bias.assign(radars, -1);
  l.site.assign(radars, -1);
  for (int i = 0; i < radars; ++i) l.bias[i] = l.globals++;
  if (options.estimate_clock_offset)
    for (int i = 0; i < radars; ++i)
      if (i != clock_reference) l.clock[i] = l.globals++;
  if (options.estimate_range_bias)
    for (int i = 0; i < radars; ++i) l.range_bias[i] = l.globals++;
  if (options.site_sigma_m > 0.0)
    for (int i = 0; i < radars; ++i, l.globals += 2) l.site[i] = l.globals;
  if (height_mode(options) == HeightMode::estimated) l.height = l.globals++;
  return l;
}

void State::apply(const ParameterLayout& layout, const Eigen::VectorXd& step) {
  for (int k = 0; k < layout.control_points; ++k) {
    trajectory.control_m(k, 0) += step(2 * k);
    trajectory.control_m(k, 1) += step(2 * k + 1);
  }
  const int n = layout.spline_params();
  for (std::size_t i = 0; i < layout.bias.size(); ++i) {
    bias_rad(i) = wrap_angle(bias_rad(i) + step(n + layout.bias[i]));
    if (layout.clock[i] >= 0) clock_s(i) += step(n + layout.clock[i]);
    if (layout.range_bias[i] >= 0) range_bias_m(i) += step(n + layout.range_bias[i]);
    if (layout.site[i] >= 0)
      for (int a = 0; a < 2; ++a) site_offset_m(Eigen::Index(i), a) += step(n + layout.site[i] + a);
  }
  if (layout.height >= 0) height_m += step(n + layout.height);
}

void State::zero_radar_terms(int radars) {
  clock_s = Eigen::VectorXd::Zero(radars);
  range_bias_m = Eigen::VectorXd::Zero(radars);
  site_offset_m = Eigen::Matrix<double, Eigen::Dynamic, 2>::Zero(radars, 2);
}

PlotRows evaluate_plot(const Model& model, const State& state, const Plot& plot) {
  const RadarSite& site = (*model.sites)[plot.radar];
  const ParameterLayout& l = model.layout;
  const int i = plot.radar;
  const SplineBasis b = state.trajectory.basis(plot.time_s + state.clock_s(i));
  Eigen::Vector2d p = Eigen::Vector2d::Zero(), v = Eigen::Vector2d::Zero();
  for (int j = 0; j < 4; ++j) {
    const auto c = state.trajectory.control_m.row(b.first + j).transpose();
    p += b.w[j] * c;
    v += b.dw_dt[j] * c;
  }
  const Eigen::Vector2d s = site.enu_m.head<2>() + state.site_offset_m.row(i).transpose();
  const double de = p(0) - s(0), dn = p(1) - s(1);
  const double d2 = de * de + dn * dn, d = std::sqrt(d2);

  PlotRows rows;
  rows.first = 2 * b.first;
  // Range row. Predicted range and its gradient with respect to the horizontal position.
  double range = 0.0, dr_de = 0.0, dr_dn = 0.0, dr_dh = 0.0;
  if (model.mode == HeightMode::elevation) {
    // Eq. (5) inverted: slant = horizontal / cos(E), E measured or assumed.
    const double e =
        std::isfinite(plot.elevation_rad) ? plot.elevation_rad : model.assumed_elevation_rad;
    const double ce = std::cos(e);
    range = d / ce;
    if (d > 0.0) {
      dr_de = de / (d * ce);
      dr_dn = dn / (d * ce);
    }
  } else {
    const double dz = state.height_m - site.enu_m(2);
    range = std::sqrt(d2 + dz * dz);
    if (range > 0.0) {
      dr_de = de / range;
      dr_dn = dn / range;
      dr_dh = dz / range;
    }
  }
  range += state.range_bias_m(i);
  rows.r[0] = plot.range_m - range;
  rows.range_rate = dr_de * v(0) + dr_dn * v(1);
  for (int j = 0; j < 4; ++j) {
    rows.jb[0][2 * j] = dr_de * b.w[j];
    rows.jb[0][2 * j + 1] = dr_dn * b.w[j];
  }
  int& n0 = rows.ng[0];
  if (l.clock[i] >= 0) {
    rows.gi[0][n0] = l.clock[i];
    rows.jg[0][n0++] = dr_de * v(0) + dr_dn * v(1);
  }
  if (l.range_bias[i] >= 0) {
    rows.gi[0][n0] = l.range_bias[i];
    rows.jg[0][n0++] = 1.0;
  }
  if (l.height >= 0) {
    rows.gi[0][n0] = l.height;
    rows.jg[0][n0++] = dr_dh;
  }
  if (l.site[i] >= 0) {  // moving the site moves the line of sight the other way
    rows.gi[0][n0] = l.site[i];
    rows.jg[0][n0++] = -dr_de;
    rows.gi[0][n0] = l.site[i] + 1;
    rows.jg[0][n0++] = -dr_dn;
  }

  // Azimuth row: measured = atan2(de, dn) - north offset + bias (eq. (3) with meridian
  // convergence).
  constexpr double kMinHorizontal = 1.0;  // m
  rows.azimuth_valid = d > kMinHorizontal;
  if (rows.azimuth_valid) {
    const double az = azimuth_of(de, dn) - site.north_offset_rad + state.bias_rad(i);
    rows.r[1] = wrap_angle(plot.azimuth_rad - az);
    const double da_de = dn / d2, da_dn = -de / d2;
    for (int j = 0; j < 4; ++j) {
      rows.jb[1][2 * j] = da_de * b.w[j];
      rows.jb[1][2 * j + 1] = da_dn * b.w[j];
    }
    int& n1 = rows.ng[1];
    rows.gi[1][n1] = l.bias[i];
    rows.jg[1][n1++] = 1.0;
    if (l.clock[i] >= 0) {
      rows.gi[1][n1] = l.clock[i];
      rows.jg[1][n1++] = da_de * v(0) + da_dn * v(1);
    }
    if (l.site[i] >= 0) {
      rows.gi[1][n1] = l.site[i];
      rows.jg[1][n1++] = -da_de;
      rows.gi[1][n1] = l.site[i] + 1;
      rows.jg[1][n1++] = -da_dn;
    }
  }
  return rows;
}

std::vector<double> motion_weights(const State& state, const BatchOptions& options) {
  const SplineTrajectory& tr = state.trajectory;
  const int m = static_cast<int>(tr.control_m.rows());
  const double s = 1.0 / (tr.knot_spacing_s * tr.knot_spacing_s * options.acceleration_sigma_mps2);
  std::vector<double> w(std::max(m - 2, 0));
  for (int k = 1; k + 1 < m; ++k) {
    const double z =
        s * (tr.control_m.row(k - 1) - 2.0 * tr.control_m.row(k) + tr.control_m.row(k + 1)).norm();
    w[k - 1] = huber_weight(z, options.acceleration_huber_k);
  }
  return w;
}

double add_priors(const Model& model, const State& state, const BatchOptions& options,
                  const DroneTrack& track, const std::vector<double>& motion_weight,
                  ArrowNormalEquations* normal) {
  const SplineTrajectory& tr = state.trajectory;
  const int m = static_cast<int>(tr.control_m.rows());
  double cost = 0.0;
  // Motion prior: acceleration at knot k ~ (c_{k-1} - 2 c_k + c_{k+1}) / dt^2, weighted.
  const double s = 1.0 / (tr.knot_spacing_s * tr.knot_spacing_s * options.acceleration_sigma_mps2);
  for (int k = 1; k + 1 < m; ++k) {
    const double w = motion_weight[k - 1];
    for (int a = 0; a < 2; ++a) {
      const double r =
          -s * (tr.control_m(k - 1, a) - 2.0 * tr.control_m(k, a) + tr.control_m(k + 1, a));
      cost += w * r * r;
      if (normal) {
        const double jb[5] = {s, 0.0, -2.0 * s, 0.0, s};
        normal->add_row(2 * (k - 1) + a, jb, 5, nullptr, nullptr, 0, w, r);
      }
    }
  }
  const ParameterLayout& l = model.layout;
  if (l.height >= 0) {
    constexpr double kHeightPriorSigma = 100.0;  // m
    const double w = 1.0 / (kHeightPriorSigma * kHeightPriorSigma), jg = 1.0;
    const double r = model.height_prior_m - state.height_m;
    cost += w * r * r;
    if (normal) normal->add_row(0, nullptr, 0, &l.height, &jg, 1, w, r);
  }
  // Site prior: each reported site within site_sigma_m of the true one per axis.
  for (std::size_t i = 0; i < l.site.size(); ++i) {
    if (l.site[i] < 0) continue;
    const double w = 1.0 / (options.site_sigma_m * options.site_sigma_m), jg = 1.0;
    for (int a = 0; a < 2; ++a) {
      const int g = l.site[i] + a;
      const double r = -state.site_offset_m(Eigen::Index(i), a);
      cost += w * r * r;
      if (normal) normal->add_row(0, nullptr, 0, &g, &jg, 1, w, r);
    }
  }
  // Drone track prior: the GNSS positions at true time (the frame's time axis).
  for (Eigen::Index k = 0; k < track.time_s.size(); ++k) {
    const SplineBasis b = tr.basis(track.time_s(k));
    Eigen::Vector2d p = Eigen::Vector2d::Zero();
    for (int j = 0; j < 4; ++j) p += b.w[j] * tr.control_m.row(b.first + j).transpose();
    for (int a = 0; a < 2; ++a) {
      const double w = 1.0 / (options.track_sigma_m * options.track_sigma_m);
      const double r = track.enu_m(k, a) - p(a);
      cost += w * r * r;
      if (normal) {
        double jb[8] = {};
        for (int j = 0; j < 4; ++j) jb[2 * j + a] = b.w[j];
        normal->add_row(2 * b.first, jb, 8, nullptr, nullptr, 0, w, r);
      }
    }
    if (l.height >= 0) {
      const double w = 1.0 / (options.track_sigma_up_m * options.track_sigma_up_m);
      const double r = track.enu_m(k, 2) - state.height_m;
      cost += w * r * r;
      if (normal) {
        const double jg = 1.0;
        normal->add_row(0, nullptr, 0, &l.height, &jg, 1, w, r);
      }
    }
  }
  return cost;
}

SplineTrajectory fit_spline(const std::vector<double>& time_s,
                            const std::vector<Eigen::Vector2d>& points, double sigma_m,
                            double t_begin, double t_end, const BatchOptions& options,
                            double huber_k) {
  SplineTrajectory tr;
  tr.t0_s = t_begin;
  tr.knot_spacing_s = options.knot_spacing_s;
  const int segments =
      std::max(1, static_cast<int>(std::ceil((t_end - t_begin) / options.knot_spacing_s - 1e-9)));
  tr.control_m.setZero(segments + 3, 2);
  Model model;  // no globals: only the spline and the motion prior
  model.layout.control_points = segments + 3;
  State state;
  state.trajectory = tr;
  ArrowNormalEquations normal(2 * (segments + 3), 7, 0);
  const double w0 = 1.0 / (sigma_m * sigma_m);
  std::vector<double> weight(points.size(), w0);
  for (int pass = 0; pass < (huber_k > 0.0 ? 4 : 1); ++pass) {
    normal.set_zero();
    for (std::size_t k = 0; k < points.size(); ++k) {
      const SplineBasis b = state.trajectory.basis(time_s[k]);
      for (int a = 0; a < 2; ++a) {
        double jb[8] = {};
        for (int j = 0; j < 4; ++j) jb[2 * j + a] = b.w[j];
        const double r = points[k](a) - state.trajectory.position(time_s[k])(a);
        normal.add_row(2 * b.first, jb, 8, nullptr, nullptr, 0, weight[k], r);
      }
    }
    add_priors(model, state, options, DroneTrack{}, motion_weights(state, options), &normal);
    if (!normal.factorize(0.0)) break;
    state.apply(model.layout, normal.solve());
    for (std::size_t k = 0; k < points.size(); ++k) {
      const double z = (points[k] - state.trajectory.position(time_s[k])).norm() / sigma_m;
      weight[k] = w0 * huber_weight(z, huber_k);
    }
  }
  return state.trajectory;
}

double chi2_upper_quantile(double dof, double p) {
  // Standard normal upper quantile by bisection on erfc, then Wilson-Hilferty.
  double lo = -10.0, hi = 10.0;
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    (0.5 * std::erfc(mid / std::sqrt(2.0)) > p ? lo : hi) = mid;
  }
  const double z = 0.5 * (lo + hi), a = 2.0 / (9.0 * dof);
  const double c = 1.0 - a + z * std::sqrt(a);
  return dof * c * c * c;
}

}  // namespace fmcwnet::calibration::batch_detail
