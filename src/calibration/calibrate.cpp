#include "fmcwnet/calibration/calibrate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include "fmcwnet/calibration/checks.hpp"
#include "fmcwnet/calibration/epoch_solver.hpp"
#include "fmcwnet/core/error.hpp"

namespace fmcwnet::calibration {
namespace {

std::string radar_label(const std::vector<RadarSite>& sites, std::size_t i) {
  return sites[i].id.empty() ? std::to_string(i) : sites[i].id;
}

// Median spacing of sorted times (NaN with fewer than 2 plots).
double median_period(const std::vector<double>& t, std::vector<double>& scratch) {
  if (t.size() < 2) return kNaN;
  scratch.resize(t.size() - 1);
  for (std::size_t k = 1; k < t.size(); ++k) scratch[k - 1] = t[k] - t[k - 1];
  const auto mid = scratch.begin() + static_cast<std::ptrdiff_t>(scratch.size() / 2);
  std::nth_element(scratch.begin(), mid, scratch.end());
  return *mid;
}

}  // namespace

void validate(const CalibrationOptions& o, int radars) {
  FMCWNET_REQUIRE_AT(radars >= 2, "sites", InvalidInput::kNoIndex, "radar",
                     "at least 2 radars are needed, got " << radars);
  FMCWNET_REQUIRE_AT(std::isfinite(o.assumed_elevation_rad) && o.assumed_elevation_rad >= 0.0 &&
                      o.assumed_elevation_rad < kPi / 2, "options", InvalidInput::kNoIndex, "assumed_elevation_rad",
                     "must be in [0, 90) deg, got " << rad_to_deg(o.assumed_elevation_rad) << " deg");
  FMCWNET_REQUIRE_AT(std::isnan(o.drone_height_m) || std::isfinite(o.drone_height_m), "options", InvalidInput::kNoIndex, "drone_height_m",
                     "must be finite or NaN, got " << o.drone_height_m);
  FMCWNET_REQUIRE_AT(o.min_radars >= 2 && o.min_radars <= radars, "options", InvalidInput::kNoIndex, "min_radars",
                     "must be in [2, " << radars << "] (the number of radars), got "
                                               << o.min_radars);
  FMCWNET_REQUIRE_AT(std::isnan(o.max_gap_s) || (std::isfinite(o.max_gap_s) && o.max_gap_s > 0.0), "options", InvalidInput::kNoIndex, "max_gap_s",
                     "must be positive or NaN (automatic), got " << o.max_gap_s);
  FMCWNET_REQUIRE_AT(std::isfinite(o.gap_periods) && o.gap_periods > 0.0, "options", InvalidInput::kNoIndex, "gap_periods",
                     "must be positive, got " << o.gap_periods);
  FMCWNET_REQUIRE_AT(std::isfinite(o.min_gap_s) && o.min_gap_s >= 0.0, "options", InvalidInput::kNoIndex, "min_gap_s",
                     "must be non-negative, got " << o.min_gap_s);
  FMCWNET_REQUIRE_AT(o.max_iterations >= 1 && o.max_iterations <= 10000, "options", InvalidInput::kNoIndex, "max_iterations",
                     "must be in [1, 10000], got " << o.max_iterations);
  FMCWNET_REQUIRE_AT(std::isfinite(o.convergence_m) && o.convergence_m > 0.0, "options", InvalidInput::kNoIndex, "convergence_m",
                     "must be positive, got " << o.convergence_m);
  FMCWNET_REQUIRE_AT(o.max_hdop > 0.0, "options", InvalidInput::kNoIndex, "max_hdop",
                     "must be positive, got " << o.max_hdop);
  FMCWNET_REQUIRE_AT(o.min_epochs >= 0, "options", InvalidInput::kNoIndex, "min_epochs",
                     "must be non-negative, got " << o.min_epochs);
}

void Track::clear() {
  time_s.clear();
  range_m.clear();
  distance_m.clear();
  azimuth_rad.clear();
  plot_index.clear();
}

double horizontal_distance(double range_m, double elevation_rad, const RadarSite& site,
                           const CalibrationOptions& options, int plot) {
  if (std::isfinite(options.drone_height_m)) {
    // eq. (5) with the elevation given by the known height: D_2D = sqrt(D^2 - dh^2).
    const double site_height = std::isfinite(site.height_m) ? site.height_m : site.enu_m.z();
    const double dh = std::abs(options.drone_height_m - site_height);
    FMCWNET_REQUIRE_AT(range_m >= dh, "plots", plot >= 0 ? plot : InvalidInput::kNoIndex,
                       "range_m", range_m
                                       << " is shorter than the height difference " << dh
                                       << " m between the drone (drone_height_m) and its radar");
    return std::sqrt((range_m - dh) * (range_m + dh));
  }
  const double e = std::isfinite(elevation_rad) ? elevation_rad : options.assumed_elevation_rad;
  return range_m * std::cos(e);  // eq. (5)
}

void compute_distances(const RadarSite& site, const CalibrationOptions& options, Track& track) {
  track.distance_m.resize(track.size());
  if (std::isfinite(options.drone_height_m)) {
    for (std::size_t k = 0; k < track.size(); ++k)
      track.distance_m[k] =
          horizontal_distance(track.range_m[k], kNaN, site, options,
                              track.plot_index.empty() ? -1 : track.plot_index[k]);
    return;
  }
  const double c = std::cos(options.assumed_elevation_rad);  // eq. (5), once per track
  for (std::size_t k = 0; k < track.size(); ++k) track.distance_m[k] = track.range_m[k] * c;
}

std::vector<Track> make_tracks(const std::vector<RadarSite>& sites, const std::vector<Plot>& plots,
                               const CalibrationOptions& options) {
  check_sites(sites);
  validate(options, static_cast<int>(sites.size()));
  const int n = static_cast<int>(sites.size());
  std::vector<std::vector<int>> rows(sites.size());
  check_plots(plots, n);
  for (std::size_t p = 0; p < plots.size(); ++p) {
    const Plot& q = plots[p];
    rows[static_cast<std::size_t>(q.radar)].push_back(static_cast<int>(p));
  }
  std::vector<Track> tracks(sites.size());
  for (std::size_t i = 0; i < sites.size(); ++i) {
    auto& idx = rows[i];
    std::stable_sort(idx.begin(), idx.end(),
                     [&](int a, int b) { return plots[a].time_s < plots[b].time_s; });
    Track& t = tracks[i];
    for (std::size_t k = 0; k < idx.size(); ++k) {
      const Plot& q = plots[static_cast<std::size_t>(idx[k])];
      if (k > 0)
        FMCWNET_REQUIRE_AT(q.time_s > t.time_s.back(), "plots", idx[k], "time_s",
                           q.time_s << " s repeats the time of an earlier measurement of radar "
                                    << radar_label(sites, i));
      t.time_s.push_back(q.time_s);
      t.range_m.push_back(q.range_m);
      t.distance_m.push_back(horizontal_distance(q.range_m, q.elevation_rad, sites[i], options,
                                                 idx[k]));
      t.azimuth_rad.push_back(q.azimuth_rad);
      t.plot_index.push_back(idx[k]);
    }
  }
  return tracks;
}

void align_epochs(const std::vector<Track>& tracks, const CalibrationOptions& options,
                  CalibrationWorkspace& ws) {
  const std::size_t n = tracks.size();
  AlignedEpochs& ep = ws.epochs;
  // Gap limits (eq. 25 must not bridge a lost track) and the slowness order of the radars.
  ep.period_s.resize(n);
  ep.gap_s.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    ep.period_s[i] = median_period(tracks[i].time_s, ws.scratch);
    ep.gap_s[i] = std::isfinite(options.max_gap_s) ? options.max_gap_s
                  : std::isfinite(ep.period_s[i])
                      ? std::max(options.gap_periods * ep.period_s[i], options.min_gap_s)
                      : options.min_gap_s;
  }
  ws.order.resize(n);
  std::iota(ws.order.begin(), ws.order.end(), 0);
  auto period_key = [&](int i) {
    const double p = ep.period_s[static_cast<std::size_t>(i)];
    return std::isfinite(p) ? p : 0.0;
  };
  std::stable_sort(ws.order.begin(), ws.order.end(),
                   [&](int a, int b) { return period_key(a) > period_key(b); });
  ws.rank.resize(n);
  for (std::size_t k = 0; k < n; ++k) ws.rank[static_cast<std::size_t>(ws.order[k])] = int(k);

  // A plot of radar r is an epoch if no slower radar takes part at that time and at least
  // min_radars radars do; every other radar is brought to it by eq. (25). Radars are checked
  // slowest first, so a plot of a faster radar is dismissed at once.
  ep.time_s.clear();
  ep.reference.clear();
  ep.distance_m.clear();
  ep.azimuth_rad.clear();
  ws.cursor.resize(n);
  ws.members.resize(n);  // bracket index per radar; -1 = not in the epoch
  for (std::size_t r = 0; r < n; ++r) {
    const Track& tr = tracks[r];
    std::fill(ws.cursor.begin(), ws.cursor.end(), 0);
    for (std::size_t k = 0; k < tr.size(); ++k) {
      const double te = tr.time_s[k];
      int count = 1;
      bool own = true;
      for (std::size_t q = 0; q < n && own; ++q) {
        const auto j = static_cast<std::size_t>(ws.order[q]);
        ws.members[j] = -1;
        const Track& tj = tracks[j];
        if (j == r || tj.size() == 0) continue;
        std::size_t c = static_cast<std::size_t>(ws.cursor[j]);
        while (c + 1 < tj.size() && tj.time_s[c + 1] <= te) ++c;
        ws.cursor[j] = static_cast<int>(c);
        const double t0 = tj.time_s[c];
        if (t0 > te || (t0 < te && (c + 1 >= tj.size() || tj.time_s[c + 1] - t0 > ep.gap_s[j])))
          continue;
        ws.members[j] = static_cast<int>(c);
        own = ws.rank[j] > ws.rank[r];  // a slower radar sees the drone: its times are the epochs
        ++count;
      }
      if (!own || count < options.min_radars) continue;
      ep.time_s.push_back(te);
      ep.reference.push_back(static_cast<int>(r));
      for (std::size_t j = 0; j < n; ++j) {
        double d = kNaN, a = kNaN;
        if (j == r) {
          d = tr.distance_m[k];
          a = tr.azimuth_rad[k];
        } else if (ws.members[j] >= 0) {
          const Track& tj = tracks[j];
          const auto c = static_cast<std::size_t>(ws.members[j]);
          d = tj.distance_m[c];
          a = tj.azimuth_rad[c];
          if (tj.time_s[c] < te) {  // eq. (25)
            const double w = (te - tj.time_s[c]) / (tj.time_s[c + 1] - tj.time_s[c]);
            d += w * (tj.distance_m[c + 1] - d);
            a = interpolate_azimuth(a, tj.azimuth_rad[c + 1], w);
          }
        }
        ep.distance_m.push_back(d);
        ep.azimuth_rad.push_back(a);
      }
    }
  }
  // Epochs of several reference radars (parts of a wide network) interleave: sort by time.
  if (std::is_sorted(ep.time_s.begin(), ep.time_s.end())) return;
  const std::size_t m = ep.time_s.size();
  ws.epoch_order.resize(m);
  std::iota(ws.epoch_order.begin(), ws.epoch_order.end(), 0);
  std::stable_sort(ws.epoch_order.begin(), ws.epoch_order.end(), [&](int a, int b) {
    return ep.time_s[std::size_t(a)] < ep.time_s[std::size_t(b)];
  });
  AlignedEpochs sorted;
  for (const int c : ws.epoch_order) {
    const auto row = static_cast<std::size_t>(c);
    sorted.time_s.push_back(ep.time_s[row]);
    sorted.reference.push_back(ep.reference[row]);
    sorted.distance_m.insert(sorted.distance_m.end(), ep.distance_m.begin() + row * n,
                             ep.distance_m.begin() + (row + 1) * n);
    sorted.azimuth_rad.insert(sorted.azimuth_rad.end(), ep.azimuth_rad.begin() + row * n,
                              ep.azimuth_rad.begin() + (row + 1) * n);
  }
  ep.time_s.swap(sorted.time_s);
  ep.reference.swap(sorted.reference);
  ep.distance_m.swap(sorted.distance_m);
  ep.azimuth_rad.swap(sorted.azimuth_rad);
}

void calibrate_tracks(const std::vector<RadarSite>& sites, const std::vector<Track>& tracks,
                      const CalibrationOptions& options, CalibrationWorkspace& ws,
                      CalibrationResult& out) {
  const std::size_t n = sites.size();
  validate(options, static_cast<int>(n));
  FMCWNET_REQUIRE(tracks.size() == n,
                  "tracks: one per site expected, got " << tracks.size() << " for " << n);
  align_epochs(tracks, options, ws);
  const AlignedEpochs& ep = ws.epochs;

  // Per-epoch least squares (eqs. (13)-(22)).
  out.epochs = out.rejected_poor_geometry = out.rejected_diverged = 0;
  out.warnings.clear();
  out.epoch_time_s.clear();
  out.epoch_reference_radar.clear();
  out.epoch_iterations.clear();
  out.drone_en_m.clear();
  out.epoch_bias_rad.clear();
  out.radars.assign(n, RadarCalibration{});
  for (RadarCalibration& r : out.radars) r.residual_rms_range_m = 0.0;  // sums until eq. (12)
  const auto ni = static_cast<Eigen::Index>(n);
  ws.site_en.resize(2, ni);
  ws.north_offset_rad.resize(ni);
  ws.distance_m.resize(ni);
  ws.azimuth_rad.resize(ni);
  ws.delta_rad.resize(ni);
  ws.range_residual_m.resize(ni);
  for (std::size_t c = 0; c < ep.size(); ++c) {
    const double* dist = ep.distance_m.data() + c * n;
    const double* azi = ep.azimuth_rad.data() + c * n;
    ws.in_epoch.clear();
    for (std::size_t i = 0; i < n; ++i) {
      if (std::isnan(dist[i])) continue;
      const auto k = static_cast<Eigen::Index>(ws.in_epoch.size());
      ws.site_en.col(k) = sites[i].enu_m.head<2>();
      ws.north_offset_rad[k] = sites[i].north_offset_rad;
      ws.distance_m[k] = dist[i];
      ws.azimuth_rad[k] = azi[i];
      ws.in_epoch.push_back(static_cast<int>(i));
    }
    const auto k = static_cast<Eigen::Index>(ws.in_epoch.size());
    const EpochSolution sol = solve_epoch(
        ws.site_en.leftCols(k), ws.north_offset_rad.head(k), ws.distance_m.head(k),
        ws.azimuth_rad.head(k), options.max_iterations, options.convergence_m,
        ws.delta_rad.head(k), ws.range_residual_m.head(k));
    if (!(sol.hdop <= options.max_hdop)) {
      ++out.rejected_poor_geometry;
      continue;
    }
    // The start fix lies within D_s of its radar and so does the drone: a solution that moved
    // farther than 2 D_s (+ 100 m of noise margin) from it is not the drone.
    const double reach = 2.0 * ws.distance_m[sol.start_radar] + 100.0;
    const bool finite = sol.position_en_m.allFinite() && ws.delta_rad.head(k).allFinite();
    if (!sol.converged || !finite || (sol.position_en_m - sol.start_en_m).norm() > reach) {
      ++out.rejected_diverged;
      continue;
    }
    ++out.epochs;
    out.epoch_time_s.push_back(ep.time_s[c]);
    out.epoch_reference_radar.push_back(ep.reference[c]);
    out.epoch_iterations.push_back(sol.iterations);
    out.drone_en_m.push_back(sol.position_en_m.x());
    out.drone_en_m.push_back(sol.position_en_m.y());
    const std::size_t row = out.epoch_bias_rad.size();
    out.epoch_bias_rad.resize(row + n, kNaN);
    for (Eigen::Index q = 0; q < k; ++q) {
      const auto i = static_cast<std::size_t>(ws.in_epoch[std::size_t(q)]);
      out.epoch_bias_rad[row + i] = ws.delta_rad[q];
      out.radars[i].residual_rms_range_m += ws.range_residual_m[q] * ws.range_residual_m[q];
      ++out.radars[i].epochs_used;
    }
  }

  // eq. (12) wrap-safe, eq. (23), and the spread of the per-epoch errors.
  for (std::size_t i = 0; i < n; ++i) {
    RadarCalibration& r = out.radars[i];
    ws.scratch.clear();
    for (std::size_t row = i; row < out.epoch_bias_rad.size(); row += n)
      if (!std::isnan(out.epoch_bias_rad[row])) ws.scratch.push_back(out.epoch_bias_rad[row]);
    const double m = static_cast<double>(ws.scratch.size());
    if (ws.scratch.empty()) {
      r.bias_rad = r.correction_rad = r.std_rad = kNaN;
      r.residual_rms_azimuth_rad = r.residual_rms_range_m = kNaN;
      out.warnings.push_back("radar " + radar_label(sites, i) +
                             ": no epoch; not calibrated (bias NaN)");
      continue;
    }
    const double bias = circular_mean(ws.scratch.begin(), ws.scratch.end());
    double ss = 0.0;
    for (const double d : ws.scratch) ss += wrap_angle(d - bias) * wrap_angle(d - bias);
    r.bias_rad = bias;
    r.correction_rad = -bias;
    r.residual_rms_azimuth_rad = std::sqrt(ss / m);
    // Treats the epochs as independent (adjacent epochs can share an interpolated plot).
    r.std_rad = m >= 2 ? std::sqrt(ss / (m - 1.0) / m) : kNaN;
    r.residual_rms_range_m = std::sqrt(r.residual_rms_range_m / m);
    if (r.epochs_used < options.min_epochs)
      out.warnings.push_back("radar " + radar_label(sites, i) + ": only " +
                             std::to_string(r.epochs_used) + " epochs (min_epochs " +
                             std::to_string(options.min_epochs) + "); the correction is uncertain");
  }
  if (out.rejected_poor_geometry > 0) {
    std::ostringstream s;
    s << out.rejected_poor_geometry << " epochs skipped for poor geometry (HDOP > "
      << options.max_hdop << ")";
    out.warnings.push_back(s.str());
  }
  if (out.rejected_diverged > 0)
    out.warnings.push_back(std::to_string(out.rejected_diverged) +
                           " epochs skipped as diverged (iteration cap " +
                           std::to_string(options.max_iterations) +
                           ", non-finite, or an implausible position)");
}

namespace {

// The method's assumptions (Nowak 2019, section 2): three or more radars per epoch, so that an
// epoch's position is over-determined, and sites far enough apart for the range circles to cross
// at a usable angle. Where they fail the biases absorb the assumed elevation's error (eq. 5)
// unseen: said in the warnings.
constexpr std::size_t kMinRedundantRadars = 3;
constexpr double kMinBaselineFraction = 0.05;  // closest pair of sites vs the median range

void assumption_warnings(const std::vector<RadarSite>& sites, const std::vector<Plot>& plots,
                         std::vector<std::string>& warnings) {
  if (sites.size() < kMinRedundantRadars)
    warnings.push_back("the paper's method with " + std::to_string(sites.size()) +
                       " radars: each epoch's position has no redundancy, so an error of the "
                       "assumed elevation goes into the biases unseen (use 3 or more radars, a "
                       "known drone height, or the batch method)");
  std::vector<double> ranges;
  ranges.reserve(plots.size());
  for (const Plot& p : plots) ranges.push_back(p.range_m);
  if (ranges.empty() || sites.size() < 2) return;
  const auto mid = ranges.begin() + static_cast<std::ptrdiff_t>(ranges.size() / 2);
  std::nth_element(ranges.begin(), mid, ranges.end());
  const double median_range = *mid;
  double closest = std::numeric_limits<double>::infinity();
  std::size_t a = 0, b = 1;
  for (std::size_t i = 0; i < sites.size(); ++i)
    for (std::size_t j = i + 1; j < sites.size(); ++j) {
      const double d = (sites[i].enu_m - sites[j].enu_m).head<2>().norm();
      if (d < closest) closest = d, a = i, b = j;
    }
  if (closest < kMinBaselineFraction * median_range) {
    std::ostringstream w;
    w << "radars " << radar_label(sites, a) << " and " << radar_label(sites, b) << " are "
      << closest << " m apart, under " << 100 * kMinBaselineFraction << " % of the median range "
      << median_range << " m: the paper's method needs sites spread across the network (their "
      << "biases and the assumed elevation's error are not separable)";
    warnings.push_back(w.str());
  }
}

}  // namespace

CalibrationResult calibrate(const std::vector<RadarSite>& sites, const std::vector<Plot>& plots,
                            const CalibrationOptions& options) {
  const std::vector<Track> tracks = make_tracks(sites, plots, options);
  CalibrationWorkspace ws;
  CalibrationResult out;
  calibrate_tracks(sites, tracks, options, ws, out);
  assumption_warnings(sites, plots, out.warnings);
  const int candidates = out.epochs + out.rejected_poor_geometry + out.rejected_diverged;
  FMCWNET_REQUIRE_AT(candidates > 0, "plots", InvalidInput::kNoIndex, "",
                     "no common epochs: at no plot time do at least "
                                      << options.min_radars
                                      << " radars have plots within the gap limit");
  FMCWNET_REQUIRE_AT(out.epochs > 0, "plots", InvalidInput::kNoIndex, "", "no usable epochs: all "
                                      << candidates << " common epochs were rejected ("
                                      << out.rejected_poor_geometry << " poor geometry, "
                                      << out.rejected_diverged << " diverged)");
  return out;
}

Eigen::VectorXd apply_corrections(const Eigen::Ref<const Eigen::VectorXd>& azimuth_rad,
                                  const Eigen::Ref<const Eigen::VectorXi>& radar,
                                  const Eigen::Ref<const Eigen::VectorXd>& correction_rad) {
  FMCWNET_REQUIRE(radar.size() == azimuth_rad.size(),
                  "radar: one index per azimuth expected, got " << radar.size() << " for "
                                                                << azimuth_rad.size());
  Eigen::VectorXd out(azimuth_rad.size());
  for (Eigen::Index p = 0; p < azimuth_rad.size(); ++p) {
    FMCWNET_REQUIRE_AT(radar[p] >= 0 && radar[p] < correction_rad.size(), "plots", p, "radar",
                       "radar " << radar[p] << " has no correction (" << correction_rad.size()
                                << " radars)");
    FMCWNET_REQUIRE_AT(std::isfinite(azimuth_rad[p]), "plots", p, "azimuth_rad",
                       "must be finite");
    FMCWNET_REQUIRE(std::isfinite(correction_rad[radar[p]]),
                    "correction_rad " << radar[p] << " must be finite");
    out[p] = wrap_angle(azimuth_rad[p] + correction_rad[radar[p]]);  // eq. (24)
  }
  return out;
}

}  // namespace fmcwnet::calibration
