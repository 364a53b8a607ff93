#include "fmcwnet/calibration/batch.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "calibration/batch_init.hpp"
#include "calibration/batch_model.hpp"
#include "fmcwnet/calibration/checks.hpp"
#include "fmcwnet/core/error.hpp"

namespace fmcwnet::calibration {
namespace {

using namespace batch_detail;

constexpr double kMadToSigma = 1.482602218505602;  // sigma = 1.4826 * median(|r|) (Gaussian)
constexpr double kMinSigmaRange = 1e-6;            // m: floors for noise-free data
constexpr double kMinSigmaAzimuth = 1e-9;          // rad
constexpr double kMaxRejectedFraction = 0.2;       // warn above this share of gated plots
constexpr int kMinUsedPlots = 10;
constexpr double kMinRedundancy = 0.05;  // 1 - leverage floor when studentizing residuals
// Inner convergence: an undamped step would lower the cost (a chi-square) by less than this, i.e.
// it moves the parameters by about sqrt(2 * this) standard errors (Gauss-Newton then converges
// linearly at a small rate, so the remaining distance is a few hundredths of that).
constexpr double kLooseDecrease = 1.0;
constexpr double kTightDecrease = 1e-2;
constexpr double kStallDecrease = 1e-5;   // relative decrease of an accepted damped step
constexpr double kSigmaSettled = 0.02;    // outer convergence: relative change of the noise
constexpr std::size_t kSettledFlips = 2;  // ... and plots changing gate status (or 0.1 %)

}  // namespace

void validate(const BatchOptions& o) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  FMCWNET_REQUIRE_AT(positive(o.knot_spacing_s), "options", InvalidInput::kNoIndex,
                     "knot_spacing_s", "must be positive");
  FMCWNET_REQUIRE_AT(positive(o.acceleration_sigma_mps2), "options", InvalidInput::kNoIndex,
                     "acceleration_sigma_mps2", "must be positive");
  FMCWNET_REQUIRE_AT(positive(o.max_speed_mps), "options", InvalidInput::kNoIndex, "max_speed_mps",
                     "must be positive");
  FMCWNET_REQUIRE_AT(std::isfinite(o.site_sigma_m) && o.site_sigma_m >= 0, "options",
                     InvalidInput::kNoIndex, "site_sigma_m", "must be finite and >= 0");
  FMCWNET_REQUIRE_AT(std::isfinite(o.huber_k) && o.huber_k >= 0, "options", InvalidInput::kNoIndex,
                     "huber_k", "must be >= 0 (0 = least squares)");
  FMCWNET_REQUIRE_AT(std::isfinite(o.acceleration_huber_k) && o.acceleration_huber_k >= 0,
                     "options", InvalidInput::kNoIndex, "acceleration_huber_k",
                     "must be >= 0 (0 = Gaussian)");
  FMCWNET_REQUIRE_AT(positive(o.gate_sigma), "options", InvalidInput::kNoIndex, "gate_sigma",
                     "must be positive");
  // A GNSS fix's accuracy: from RTK's millimetres to a poor fix's kilometres (1/sigma^2 weights
  // stay finite).
  auto gnss_sigma = [](double s) { return std::isfinite(s) && s >= 1e-3 && s <= 1e4; };
  FMCWNET_REQUIRE_AT(gnss_sigma(o.track_sigma_m), "options", InvalidInput::kNoIndex,
                     "track_sigma_m", "must be in [0.001, 10000] m");
  FMCWNET_REQUIRE_AT(gnss_sigma(o.track_sigma_up_m), "options", InvalidInput::kNoIndex,
                     "track_sigma_up_m", "must be in [0.001, 10000] m");
  FMCWNET_REQUIRE_AT(o.warn_probability > 0 && o.warn_probability < 1, "options",
                     InvalidInput::kNoIndex, "warn_probability", "must be in (0, 1)");
  FMCWNET_REQUIRE_AT(positive(o.separation_radial_speed_mps), "options", InvalidInput::kNoIndex,
                     "separation_radial_speed_mps", "must be positive");
  FMCWNET_REQUIRE_AT(o.consistency_segments >= 2, "options", InvalidInput::kNoIndex,
                     "consistency_segments", "must be >= 2");
  FMCWNET_REQUIRE(o.max_iterations >= 1 && o.max_outer_iterations >= 1,
                  "options: max_iterations and max_outer_iterations must be >= 1");
  FMCWNET_REQUIRE_AT(std::isnan(o.drone_height_m) || std::isfinite(o.drone_height_m), "options",
                     InvalidInput::kNoIndex, "drone_height_m", "must be finite or NaN");
  FMCWNET_REQUIRE_AT(
      std::isfinite(o.assumed_elevation_rad) &&
          std::abs(o.assumed_elevation_rad) < deg_to_rad(89.0),
      "options", InvalidInput::kNoIndex, "assumed_elevation_rad",
      "must be below 89 deg in magnitude, got " << rad_to_deg(o.assumed_elevation_rad) << " deg");
}

namespace {

// measured = false: the plots are a schedule (times and radars) of a bound, not measurements.
void validate(const std::vector<RadarSite>& sites, const std::vector<Plot>& plots,
              const BatchOptions& o, const DroneTrack& track, bool measured = true) {
  check_sites(sites);
  FMCWNET_REQUIRE_AT(!plots.empty(), "plots", InvalidInput::kNoIndex, "", "no plots");
  check_plots(plots, static_cast<int>(sites.size()), measured);
  validate(o);
  const auto [lo, hi] = std::minmax_element(
      plots.begin(), plots.end(), [](const Plot& a, const Plot& b) { return a.time_s < b.time_s; });
  FMCWNET_REQUIRE_AT(
      (hi->time_s - lo->time_s) / o.knot_spacing_s < 2e6, "plots", InvalidInput::kNoIndex, "time_s",
      "the plots span " << hi->time_s - lo->time_s << " s, more than the batch solve's limit of "
                        << 2e6 * o.knot_spacing_s << " s (2e6 trajectory knots)");
  FMCWNET_REQUIRE_AT(track.enu_m.rows() == track.time_s.size(), "drone track",
                     InvalidInput::kNoIndex, "enu_m",
                     track.time_s.size() << " times but " << track.enu_m.rows() << " positions");
  FMCWNET_REQUIRE_AT(track.time_s.allFinite() && track.enu_m.allFinite(), "drone track",
                     InvalidInput::kNoIndex, "", "values must be finite");
  FMCWNET_REQUIRE_AT(track.empty() || track.time_s.size() >= 2, "drone track",
                     InvalidInput::kNoIndex, "time_s", "at least 2 samples are needed");
  // The same plot twice would count twice (a second target at the same time differs in range or
  // azimuth and is gated instead).
  std::vector<std::size_t> order(plots.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  auto key = [&plots](std::size_t k) {
    const Plot& p = plots[k];
    return std::make_tuple(p.radar, p.time_s, p.range_m, p.azimuth_rad);
  };
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return key(a) < key(b) || (key(a) == key(b) && a < b);
  });
  for (std::size_t k = 1; k < order.size(); ++k)
    FMCWNET_REQUIRE_AT(
        key(order[k]) != key(order[k - 1]), "plots", order[k], "",
        "repeats the plot at index " << order[k - 1] << " (same radar, time, range and azimuth)");
}

// The part of a drone track that can matter: within kTrackMargin of the plots' time span (clock
// offsets are far smaller). A track that does not cover half of that span is in another time
// base or unit, or of another flight.
constexpr double kTrackMargin = 60.0;  // s
DroneTrack within_flight(const DroneTrack& track, const std::vector<Plot>& plots) {
  if (track.empty()) return track;
  const auto [lo, hi] = std::minmax_element(
      plots.begin(), plots.end(), [](const Plot& a, const Plot& b) { return a.time_s < b.time_s; });
  const double t0 = lo->time_s, t1 = hi->time_s;
  std::vector<Eigen::Index> keep;
  for (Eigen::Index k = 0; k < track.time_s.size(); ++k)
    if (track.time_s(k) >= t0 - kTrackMargin && track.time_s(k) <= t1 + kTrackMargin)
      keep.push_back(k);
  DroneTrack out;
  out.time_s.resize(static_cast<Eigen::Index>(keep.size()));
  out.enu_m.resize(static_cast<Eigen::Index>(keep.size()), 3);
  for (std::size_t j = 0; j < keep.size(); ++j) {
    out.time_s(Eigen::Index(j)) = track.time_s(keep[j]);
    out.enu_m.row(Eigen::Index(j)) = track.enu_m.row(keep[j]);
  }
  const double covered =
      keep.size() < 2 ? 0.0
                      : std::min(out.time_s.maxCoeff(), t1) - std::max(out.time_s.minCoeff(), t0);
  FMCWNET_REQUIRE_AT(covered >= 0.5 * (t1 - t0), "drone track", InvalidInput::kNoIndex, "time_s",
                     "covers " << std::max(covered, 0.0) << " s of the plots' " << t1 - t0 << " s ("
                               << t0 << " to " << t1 << " s); the track spans "
                               << track.time_s.minCoeff() << " to " << track.time_s.maxCoeff()
                               << " s: another time base, unit or flight?");
  return out;
}

double median_abs(std::vector<double> v) {
  if (v.empty()) return kNaN;
  for (double& x : v) x = std::abs(x);
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

std::string radar_name(const std::vector<RadarSite>& sites, int i) {
  return sites[i].id.empty() ? "radar " + std::to_string(i) : "radar " + sites[i].id;
}

class Solver {
 public:
  Solver(const std::vector<RadarSite>& sites, const std::vector<Plot>& plots,
         const BatchOptions& options, const DroneTrack& track)
      : sites_(sites),
        plots_(plots),
        opt_(options),
        track_(track),
        nr_(static_cast<int>(sites.size())) {
    order_.resize(plots_.size());
    for (std::size_t n = 0; n < order_.size(); ++n) order_[n] = n;
    std::stable_sort(order_.begin(), order_.end(), [&](std::size_t a, std::size_t b) {
      return plots_[a].time_s < plots_[b].time_s;
    });
    model_.sites = &sites_;
    model_.mode = height_mode(opt_);
    model_.assumed_elevation_rad = opt_.assumed_elevation_rad;
    if (opt_.estimate_clock_offset && track_.empty()) {
      std::vector<int> count(static_cast<std::size_t>(nr_), 0);
      for (const Plot& p : plots_) ++count[std::size_t(p.radar)];
      clock_ref_ = 0;
      for (int i = nr_ - 1; i >= 0; --i)
        if (count[std::size_t(i)] >= kMinUsedPlots) clock_ref_ = i;
    }
  }

  // Only the Fisher-information path (crb): a given state, all plots used with unit weights.
  Solver& with_state(const State& state) {
    state_ = state;
    model_.height_prior_m = state.height_m;
    model_.layout = ParameterLayout::make(nr_, static_cast<int>(state.trajectory.control_m.rows()),
                                          opt_, clock_ref_);
    status_.assign(plots_.size(), PlotStatus::used);
    motion_w_ = motion_weights(state_, opt_);
    sigma_r_.resize(nr_);
    sigma_a_.resize(nr_);
    for (int i = 0; i < nr_; ++i) {
      sigma_r_(i) = sites_[i].sigma_range_m;
      sigma_a_(i) = sites_[i].sigma_azimuth_rad;
    }
    return *this;
  }

  Eigen::MatrixXd fisher_covariance() {
    ArrowNormalEquations normal = make_normal();
    build(state_, false, &normal);
    FMCWNET_REQUIRE(normal.factorize(0.0), "crb: the Fisher information is singular");
    return normal.global_covariance();
  }
  const ParameterLayout& layout() const { return model_.layout; }

  BatchResult run() {
    const BatchInitialization init = initialize_batch(sites_, plots_, opt_, track_);
    state_.trajectory = init.trajectory;
    state_.bias_rad = init.bias_rad;
    state_.zero_radar_terms(nr_);
    state_.height_m = init.height_m;
    model_.height_prior_m = init.height_m;
    model_.layout = ParameterLayout::make(nr_, static_cast<int>(init.trajectory.control_m.rows()),
                                          opt_, clock_ref_);

    // Plots outside the friend track's time span are not the friend drone's.
    status_.assign(plots_.size(), PlotStatus::used);
    const double t0 = state_.trajectory.t0_s, t1 = state_.trajectory.t_end_s();
    for (std::size_t k = 0; k < plots_.size(); ++k)
      if (plots_[k].time_s < t0 || plots_[k].time_s > t1) status_[k] = PlotStatus::outside_track;

    // Noise: given by the sites, else a robust scale of the residuals (first from the
    // initialization, then from each fit).
    sigma_r_.resize(nr_);
    sigma_a_.resize(nr_);
    given_r_.resize(nr_);
    given_a_.resize(nr_);
    for (int i = 0; i < nr_; ++i) {
      given_r_[i] = std::isfinite(sites_[i].sigma_range_m);
      given_a_[i] = std::isfinite(sites_[i].sigma_azimuth_rad);
      sigma_r_(i) = given_r_[i] ? sites_[i].sigma_range_m : kNaN;
      sigma_a_(i) = given_a_[i] ? sites_[i].sigma_azimuth_rad : kNaN;
    }
    motion_w_ = motion_weights(state_, opt_);
    normal_ = make_normal();
    trial_ = make_normal();
    std::vector<double> leverage(2 * plots_.size(), 0.0);
    compute_residuals(nullptr);
    estimate_sigma(leverage, true);
    gate();

    // Outer passes: fit (loosely), then re-estimate the noise, re-gate and reweight the motion
    // prior, until noise and gating settle; then fit tightly.
    BatchResult result;
    bool settled = false;
    for (int outer = 0; outer < opt_.max_outer_iterations && !settled; ++outer) {
      gauss_newton(result.iterations, kLooseDecrease);
      compute_residuals(&leverage);
      const Eigen::VectorXd old_r = sigma_r_, old_a = sigma_a_;
      estimate_sigma(leverage, false);
      motion_w_ = motion_weights(state_, opt_);
      const bool same_set = gate() <= std::max<std::size_t>(kSettledFlips, plots_.size() / 1000);
      const double change = std::max(((sigma_r_ - old_r).array() / old_r.array()).abs().maxCoeff(),
                                     ((sigma_a_ - old_a).array() / old_a.array()).abs().maxCoeff());
      settled = same_set && change < kSigmaSettled;
    }
    result.converged = gauss_newton(result.iterations, kTightDecrease);
    result.settled = settled;
    compute_residuals(&leverage);
    finish(result, leverage);
    return result;
  }

 private:
  ArrowNormalEquations make_normal() const {
    return ArrowNormalEquations(model_.layout.spline_params(), 7, model_.layout.globals);
  }

  // Huber cost (or Gaussian) of the used plots plus the priors; adds the normal equations.
  double build(const State& state, bool huber, ArrowNormalEquations* normal) const {
    if (normal) normal->set_zero();
    double cost = 0.0;
    const double k = huber ? opt_.huber_k : 0.0;
    for (const std::size_t n : order_) {  // time order: consecutive rows share spline blocks
      if (status_[n] != PlotStatus::used) continue;
      const Plot& pl = plots_[n];
      const PlotRows rows = evaluate_plot(model_, state, pl);
      const double sig[2] = {sigma_r_(pl.radar), sigma_a_(pl.radar)};
      for (int m = 0; m < (rows.azimuth_valid ? 2 : 1); ++m) {
        const double z = rows.r[m] / sig[m], a = std::abs(z);
        cost += (k > 0.0 && a > k) ? 2.0 * k * a - k * k : z * z;
        if (normal)
          normal->add_row(rows.first, rows.jb[m], 8, rows.gi[m], rows.jg[m], rows.ng[m],
                          huber_weight(z, k) / (sig[m] * sig[m]), rows.r[m]);
      }
    }
    return cost + add_priors(model_, state, opt_, track_, motion_w_, normal);
  }

  // Levenberg-Marquardt on the Huber cost (iteratively reweighted Gauss-Newton steps). Converged
  // when the model predicts an undamped step to lower the cost by less than min_decrease (that
  // last step is taken without evaluating it), or no step lowers it at all. Leaves normal_ built
  // at the last evaluated state.
  bool gauss_newton(int& iterations, double min_decrease) {
    double lambda = 1e-6;
    double cost = build(state_, true, &normal_);
    for (int it = 0; it < opt_.max_iterations; ++it) {
      ++iterations;
      bool accepted = false, stalled = false;
      while (!accepted && lambda <= 1e6) {
        if (normal_.factorize(lambda)) {
          const Eigen::VectorXd step = normal_.solve();
          State trial = state_;
          trial.apply(model_.layout, step);
          if (lambda <= 1e-2 && step.dot(normal_.rhs()) <= min_decrease) {
            state_ = std::move(trial);
            return true;
          }
          const double trial_cost = build(trial, true, &trial_);
          if (trial_cost <= cost) {
            // A damped zig-zag (the height near the radars' plane, where dR/dh = 0) that no
            // longer lowers the cost measurably has converged too.
            if (cost - trial_cost <= kStallDecrease * cost) stalled = true;
            cost = trial_cost;
            state_ = std::move(trial);
            std::swap(normal_, trial_);
            accepted = true;
          }
        }
        if (!accepted) lambda *= 10.0;
      }
      if (!accepted || stalled) return true;  // at the numerical floor, or stalled
      lambda = std::max(lambda / 10.0, 1e-9);
    }
    return false;
  }

  // Residuals of every plot in the track span at the state (azimuth NaN where undefined) and,
  // given `leverage`, the leverage (hat-matrix diagonal) of every used residual from normal_
  // (built at the state by gauss_newton), for the noise's degrees of freedom.
  void compute_residuals(std::vector<double>* leverage) {
    res_r_.assign(plots_.size(), kNaN);
    res_a_.assign(plots_.size(), kNaN);
    const bool lev = leverage && normal_.factorize(0.0);
    if (leverage) std::fill(leverage->begin(), leverage->end(), 0.0);
    if (lev) normal_.compute_selected_inverse();
    for (const std::size_t n : order_) {
      if (status_[n] == PlotStatus::outside_track) continue;
      const Plot& pl = plots_[n];
      const PlotRows rows = evaluate_plot(model_, state_, pl);
      res_r_[n] = rows.r[0];
      if (rows.azimuth_valid) res_a_[n] = rows.r[1];
      if (!lev || status_[n] != PlotStatus::used) continue;
      const double sig[2] = {sigma_r_(pl.radar), sigma_a_(pl.radar)};
      for (int m = 0; m < (rows.azimuth_valid ? 2 : 1); ++m) {
        const double w = huber_weight(rows.r[m] / sig[m], opt_.huber_k) / (sig[m] * sig[m]);
        (*leverage)[2 * n + m] =
            w * normal_.inverse_quadratic_form(rows.first, rows.jb[m], 8, rows.gi[m], rows.jg[m],
                                               rows.ng[m]);
      }
    }
  }

  // Unknown noise: sigma = 1.4826 * MAD of the used residuals, each studentized by its leverage
  // h (r / sqrt(1 - h) has the noise's variance): variance component estimation with a robust
  // scale. `initial`: from the initialization (no leverage yet), over all plots in the span.
  void estimate_sigma(const std::vector<double>& leverage, bool initial) {
    std::vector<std::vector<double>> res_r(nr_), res_a(nr_);
    for (std::size_t n = 0; n < plots_.size(); ++n) {
      if (status_[n] != PlotStatus::used) continue;
      const int i = plots_[n].radar;
      res_r[i].push_back(res_r_[n] / std::sqrt(std::max(1.0 - leverage[2 * n], kMinRedundancy)));
      if (std::isfinite(res_a_[n]))
        res_a[i].push_back(res_a_[n] /
                           std::sqrt(std::max(1.0 - leverage[2 * n + 1], kMinRedundancy)));
    }
    auto scale = [&](const std::vector<double>& r, double floor, double fallback) {
      return r.size() < 3 ? fallback : std::max(kMadToSigma * median_abs(r), floor);
    };
    // The initialization's residuals include its track errors: the first pass weights and gates
    // with at least their scale, given noise or not.
    for (int i = 0; i < nr_; ++i) {
      const double er = scale(res_r[i], kMinSigmaRange, initial ? 10.0 : sigma_r_(i));
      const double ea = scale(res_a[i], kMinSigmaAzimuth, initial ? deg_to_rad(2.0) : sigma_a_(i));
      const double gr = sites_[i].sigma_range_m, ga = sites_[i].sigma_azimuth_rad;
      sigma_r_(i) = given_r_[i] ? (initial ? std::max(gr, er) : gr) : er;
      sigma_a_(i) = given_a_[i] ? (initial ? std::max(ga, ea) : ga) : ea;
    }
  }

  // Gate every plot of the track span against the current fit; returns how many changed status.
  std::size_t gate() {
    std::size_t changed = 0;
    for (std::size_t n = 0; n < plots_.size(); ++n) {
      if (status_[n] == PlotStatus::outside_track) continue;
      const int i = plots_[n].radar;
      const double zr = res_r_[n] / sigma_r_(i);
      const double za = std::isfinite(res_a_[n]) ? res_a_[n] / sigma_a_(i) : 0.0;
      const PlotStatus s = zr * zr + za * za <= opt_.gate_sigma * opt_.gate_sigma
                               ? PlotStatus::used
                               : PlotStatus::gate;
      changed += s != status_[n] ? 1 : 0;
      status_[n] = s;
    }
    return changed;
  }

  void finish(BatchResult& res, const std::vector<double>& leverage) {
    const ParameterLayout& l = model_.layout;
    // normal_: built at the final state and factorized undamped by compute_residuals.
    const bool ok = normal_.factorize(0.0);
    const Eigen::MatrixXd cov = ok ? normal_.global_covariance() : Eigen::MatrixXd();
    Eigen::MatrixXd fisher_cov;
    build(state_, false, &trial_);
    if (trial_.factorize(0.0)) fisher_cov = trial_.global_covariance();
    auto sd = [](const Eigen::MatrixXd& c, int g) {
      return (g >= 0 && c.size() > 0) ? std::sqrt(c(g, g)) : kNaN;
    };

    res.trajectory = state_.trajectory;
    res.plot_status = status_;
    res.drone_height_m = model_.mode == HeightMode::elevation ? kNaN : state_.height_m;
    res.drone_height_std_m = sd(cov, l.height);
    res.radars.assign(nr_, RadarCalibration{});
    std::vector<double> lev(nr_, 0.0);
    std::vector<std::vector<double>> zr(nr_), za(nr_);  // normalized residuals in time order
    for (const std::size_t n : order_) {
      const Plot& pl = plots_[n];
      RadarCalibration& r = res.radars[pl.radar];
      ++r.plots;
      if (status_[n] == PlotStatus::gate) ++r.rejected_gate;
      if (status_[n] == PlotStatus::outside_track) ++r.rejected_outside_track;
      if (status_[n] != PlotStatus::used) continue;
      ++r.plots_used;
      // The range rate of the fitted trajectory at the plot, as the model predicts it (eq. (5) mode
      // and site offsets included).
      const double rate = evaluate_plot(model_, state_, pl).range_rate;
      r.min_radial_speed_mps =
          std::isnan(r.min_radial_speed_mps) ? rate : std::min(r.min_radial_speed_mps, rate);
      r.max_radial_speed_mps =
          std::isnan(r.max_radial_speed_mps) ? rate : std::max(r.max_radial_speed_mps, rate);
      zr[pl.radar].push_back(res_r_[n] / sigma_r_(pl.radar));
      za[pl.radar].push_back(res_a_[n] / sigma_a_(pl.radar));
      lev[pl.radar] += leverage[2 * n] + leverage[2 * n + 1];
    }
    double chi2 = 0.0, dof = 0.0;
    for (int i = 0; i < nr_; ++i) {
      RadarCalibration& r = res.radars[i];
      const std::string name = radar_name(sites_, i);
      r.bias_rad = state_.bias_rad(i);
      r.correction_rad = -r.bias_rad;  // eq. (23)
      r.std_rad = sd(cov, l.bias[i]);
      r.crb_rad = sd(fisher_cov, l.bias[i]);
      r.clock_offset_s = state_.clock_s(i);
      r.clock_offset_std_s =
          l.clock[i] >= 0 ? sd(cov, l.clock[i]) : (opt_.estimate_clock_offset ? 0.0 : kNaN);
      r.range_bias_m = state_.range_bias_m(i);
      r.range_bias_std_m = sd(cov, l.range_bias[i]);
      if (l.site[i] >= 0) {
        r.site_offset_m = state_.site_offset_m.row(i).transpose();
        r.site_offset_std_m << sd(cov, l.site[i]), sd(cov, l.site[i] + 1);
      }
      r.sigma_range_m = sigma_r_(i);
      r.sigma_azimuth_rad = sigma_a_(i);
      r.sigma_estimated = !given_r_[i] || !given_a_[i];
      double srr = 0.0, saa = 0.0, c2 = 0.0;
      int na = 0;
      for (std::size_t k = 0; k < zr[i].size(); ++k) {
        srr += zr[i][k] * zr[i][k];
        if (std::isfinite(za[i][k])) {
          saa += za[i][k] * za[i][k];
          ++na;
        }
      }
      c2 = srr + saa;
      const double nrows = static_cast<double>(zr[i].size() + na);
      if (!zr[i].empty()) r.residual_rms_range_m = sigma_r_(i) * std::sqrt(srr / zr[i].size());
      if (na > 0) r.residual_rms_azimuth_rad = sigma_a_(i) * std::sqrt(saa / na);
      r.residual_chi2 = c2;
      r.residual_chi2_dof = std::max(nrows - lev[i], 1.0);
      chi2 += c2;
      dof += r.residual_chi2_dof;
      drift_test(zr[i], za[i], r);

      std::ostringstream w;
      if (r.plots_used < kMinUsedPlots) {
        w << name << ": only " << r.plots_used
          << " plots fit the friend track; its bias is unreliable";
      } else if (r.residual_chi2 >
                 chi2_upper_quantile(r.residual_chi2_dof, opt_.warn_probability)) {
        w << name << ": residuals exceed the noise model (chi2 " << r.residual_chi2 << " on "
          << r.residual_chi2_dof << " dof)";
      } else if (r.drift_dof > 0 &&
                 r.drift_chi2 > chi2_upper_quantile(r.drift_dof, opt_.warn_probability)) {
        w << name << ": residuals drift during the flight (segment chi2 " << r.drift_chi2 << " on "
          << r.drift_dof << " dof): the radar may have moved, or its bias or clock changed";
      }
      if (!w.str().empty()) res.warnings.push_back(w.str());
      if (opt_.estimate_clock_offset && opt_.estimate_range_bias && r.plots_used > 0 &&
          !(r.min_radial_speed_mps <= -opt_.separation_radial_speed_mps &&
            r.max_radial_speed_mps >= opt_.separation_radial_speed_mps)) {
        std::ostringstream t;
        t << std::fixed << std::setprecision(1) << name
          << ": the friend was not both approached and receded from at "
          << opt_.separation_radial_speed_mps << " m/s (radial speed " << r.min_radial_speed_mps
          << " .. " << r.max_radial_speed_mps
          << " m/s): its clock offset and range bias are barely separable on this flight, and they "
             "and its bias may be off by more than their std (fly toward and away from it, or fit "
             "the clock alone)";
        res.warnings.push_back(t.str());
      }
      const int span = r.plots - r.rejected_outside_track;
      if (span > 0 && r.rejected_gate > kMaxRejectedFraction * span)
        res.warnings.push_back(
            name + ": " + std::to_string(r.rejected_gate) + " of " + std::to_string(span) +
            " plots rejected by the gate (not the friend drone or not explained by the fit)");
    }
    res.chi2 = chi2;
    res.chi2_dof = dof;
    if (chi2 > chi2_upper_quantile(dof, opt_.warn_probability)) {
      std::ostringstream w;
      w << "the fit does not explain the data: chi2 " << chi2 << " on " << dof << " dof";
      res.warnings.push_back(w.str());
    }
    if (!res.converged) res.warnings.push_back("the solve did not converge within max_iterations");
    res.clock_reference = clock_ref_;
    if (clock_ref_ >= 0 && res.radars[clock_ref_].plots_used < kMinUsedPlots)
      res.warnings.push_back("clock offsets are relative to " + radar_name(sites_, clock_ref_) +
                             ", which has too few plots");
  }

  // Means of the normalized residuals over time segments: a radar that moved, or whose bias or
  // clock changed, shifts them; under the noise model each scaled mean is N(0, 1).
  void drift_test(const std::vector<double>& zr, const std::vector<double>& za,
                  RadarCalibration& r) const {
    const int n = static_cast<int>(zr.size());
    const int segments = std::min(opt_.consistency_segments, n / 20);
    if (segments < 2) return;
    double chi2 = 0.0;
    for (int s = 0; s < segments; ++s) {
      const int a = s * n / segments, b = (s + 1) * n / segments;
      double sr = 0.0, sa = 0.0;
      int na = 0;
      for (int k = a; k < b; ++k) {
        sr += zr[k];
        if (std::isfinite(za[k])) {
          sa += za[k];
          ++na;
        }
      }
      chi2 += sr * sr / (b - a) + (na > 0 ? sa * sa / na : 0.0);
    }
    r.drift_chi2 = chi2;
    // Constant offsets are absorbed by the azimuth bias (and the range bias).
    r.drift_dof = 2 * segments - 1 - (opt_.estimate_range_bias ? 1 : 0);
  }

  const std::vector<RadarSite>& sites_;
  const std::vector<Plot>& plots_;
  const BatchOptions& opt_;
  const DroneTrack& track_;
  const int nr_;
  Model model_;
  State state_;
  int clock_ref_ = -1;  // ParameterLayout::make's clock_reference
  std::vector<PlotStatus> status_;
  std::vector<double> motion_w_;       // motion prior weights, updated between passes
  std::vector<std::size_t> order_;     // plot indices by time
  std::vector<double> res_r_, res_a_;  // residuals at the state, per plot
  ArrowNormalEquations normal_{0, 7, 0}, trial_{0, 7, 0};  // at the state; scratch
  Eigen::VectorXd sigma_r_, sigma_a_;
  std::vector<bool> given_r_, given_a_;
};

}  // namespace

BatchResult calibrate_batch(const std::vector<RadarSite>& sites, const std::vector<Plot>& plots,
                            const BatchOptions& options, const DroneTrack& track) {
  validate(sites, plots, options, track);
  return Solver(sites, plots, options, within_flight(track, plots)).run();
}

BatchCrb batch_crb(const std::vector<RadarSite>& sites, const std::vector<Plot>& plots,
                   const DroneTrack& truth, const BatchOptions& options, const DroneTrack& gnss) {
  validate(sites, plots, options, gnss, false);
  FMCWNET_REQUIRE(truth.time_s.size() >= 2 && truth.enu_m.rows() == truth.time_s.size() &&
                      truth.time_s.allFinite() && truth.enu_m.allFinite(),
                  "crb: the true track needs >= 2 finite samples");
  for (std::size_t i = 0; i < sites.size(); ++i)
    FMCWNET_REQUIRE_AT(
        std::isfinite(sites[i].sigma_range_m) && std::isfinite(sites[i].sigma_azimuth_rad), "sites",
        i, "sigma_range_m", "the bound needs sigma_range_m and sigma_azimuth");
  const int nr = static_cast<int>(sites.size());
  std::vector<double> times(truth.time_s.data(), truth.time_s.data() + truth.time_s.size());
  std::vector<Eigen::Vector2d> points;
  for (Eigen::Index k = 0; k < truth.time_s.size(); ++k)
    points.emplace_back(truth.enu_m(k, 0), truth.enu_m(k, 1));
  double t_lo = truth.time_s.minCoeff(), t_hi = truth.time_s.maxCoeff();
  for (const Plot& p : plots) {
    t_lo = std::min(t_lo, p.time_s);
    t_hi = std::max(t_hi, p.time_s);
  }
  batch_detail::State state;
  state.trajectory = batch_detail::fit_spline(times, points, 0.01, t_lo, t_hi, options, 0.0);
  state.bias_rad = Eigen::VectorXd::Zero(nr);
  state.zero_radar_terms(nr);
  state.height_m = truth.enu_m.col(2).mean();
  const DroneTrack prior = within_flight(gnss, plots);  // the Solver keeps a reference
  Solver solver(sites, plots, options, prior);
  const Eigen::MatrixXd cov = solver.with_state(state).fisher_covariance();
  const batch_detail::ParameterLayout& l = solver.layout();
  auto sd = [&](int g) { return g >= 0 ? std::sqrt(cov(g, g)) : kNaN; };
  BatchCrb out;
  for (int i = 0; i < nr; ++i) {
    out.bias_rad.push_back(sd(l.bias[i]));
    out.clock_offset_s.push_back(sd(l.clock[i]));
    out.range_bias_m.push_back(sd(l.range_bias[i]));
  }
  out.drone_height_m = sd(l.height);
  return out;
}

}  // namespace fmcwnet::calibration
