#include "calibration/batch_init.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "calibration/batch_model.hpp"
#include "fmcwnet/core/angles.hpp"
#include "fmcwnet/core/error.hpp"

namespace fmcwnet::calibration::batch_detail {
namespace {

constexpr double kPositionTol = 30.0;            // m: candidate consistency and linking
constexpr double kAzimuthTol = deg_to_rad(6.0);  // candidate azimuth consistency
constexpr double kVoteBin = deg_to_rad(0.25);
constexpr int kVoteHalfWidthBins = 12;  // 3 degrees
constexpr double kMaxGap = 60.0;        // s: longest gap bridged by the chain
constexpr int kMaxCandidatesPerRadar = 3;
constexpr int kMaxCombinations = 256;
constexpr double kMinVoteDistance = 10.0;  // m: azimuth is too uncertain closer in

struct Candidate {
  Eigen::Vector2d p;
  std::vector<int> plots;  // one plot index per radar used
};

// Histogram of wrapped angles with a triangular kernel; its mode refined by a circular mean.
class AngleVote {
 public:
  AngleVote() : hist_(static_cast<std::size_t>(std::lround(2.0 * kPi / kVoteBin)), 0.0) {}
  void add(double a) {
    samples_.push_back(wrap_angle(a));
    const int nb = static_cast<int>(hist_.size());
    const int idx = static_cast<int>(std::floor((samples_.back() + kPi) / kVoteBin)) % nb;
    for (int k = -kVoteHalfWidthBins; k <= kVoteHalfWidthBins; ++k)
      hist_[(idx + k + nb) % nb] += 1.0 - std::abs(k) / (kVoteHalfWidthBins + 1.0);
  }
  bool empty() const { return samples_.empty(); }
  double mode() const {
    const auto it = std::max_element(hist_.begin(), hist_.end());
    const double coarse = -kPi + (static_cast<double>(it - hist_.begin()) + 0.5) * kVoteBin;
    double s = 0.0, c = 0.0;
    for (double a : samples_) {
      const double d = wrap_angle(a - coarse);
      if (std::abs(d) <= kVoteHalfWidthBins * kVoteBin) {
        s += std::sin(d);
        c += std::cos(d);
      }
    }
    return wrap_angle(coarse + std::atan2(s, c));
  }

 private:
  std::vector<double> hist_;
  std::vector<double> samples_;
};

double median(std::vector<double> v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// Horizontal distance of a plot for the initialization (the height is not known yet).
double horizontal_distance(const Plot& plot, const RadarSite& site, HeightMode mode, double height,
                           double assumed_elevation) {
  if (mode == HeightMode::elevation) {
    const double e = std::isfinite(plot.elevation_rad) ? plot.elevation_rad : assumed_elevation;
    return plot.range_m * std::cos(e);  // eq. (5)
  }
  const double dz = height - site.enu_m(2);
  return std::sqrt(std::max(plot.range_m * plot.range_m - dz * dz, 0.0));
}

// Least-squares 2D position from >= 3 horizontal distances; false when ill-conditioned or
// inconsistent by more than kPositionTol.
bool trilaterate(const std::vector<Eigen::Vector2d>& s, const std::vector<double>& d,
                 Eigen::Vector2d& p) {
  const int n = static_cast<int>(s.size());
  Eigen::Vector2d sm = Eigen::Vector2d::Zero();
  double d2m = 0.0, s2m = 0.0;
  for (int i = 0; i < n; ++i) {
    sm += s[i] / n;
    d2m += d[i] * d[i] / n;
    s2m += s[i].squaredNorm() / n;
  }
  // |p - s_i|^2 = d_i^2 minus its mean over i is linear in p.
  Eigen::Matrix2d ata = Eigen::Matrix2d::Zero();
  Eigen::Vector2d atb = Eigen::Vector2d::Zero();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d a = -2.0 * (s[i] - sm);
    const double b = (d[i] * d[i] - d2m) - (s[i].squaredNorm() - s2m);
    ata += a * a.transpose();
    atb += a * b;
  }
  if (ata.determinant() <= 1e-6 * ata.trace() * ata.trace()) return false;
  p = ata.ldlt().solve(atb);
  double worst = 0.0;
  for (int it = 0; it < 6; ++it) {
    Eigen::Matrix2d jtj = Eigen::Matrix2d::Zero();
    Eigen::Vector2d jtr = Eigen::Vector2d::Zero();
    worst = 0.0;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d u = p - s[i];
      const double r = u.norm();
      if (r < 1e-6) continue;
      const Eigen::Vector2d j = u / r;
      jtj += j * j.transpose();
      jtr += j * (d[i] - r);
      worst = std::max(worst, std::abs(d[i] - r));
    }
    if (jtj.determinant() <= 1e-9) return false;
    p += jtj.ldlt().solve(jtr);
  }
  return worst <= kPositionTol;
}

// Intersections of two horizontal range circles: the true position and its mirror image about
// the baseline (one point where the circles only touch within kPositionTol).
int intersect(const Eigen::Vector2d& sa, double da, const Eigen::Vector2d& sb, double db,
              Eigen::Vector2d out[2]) {
  const Eigen::Vector2d ab = sb - sa;
  const double l = ab.norm();
  if (l < 1.0) return 0;
  const Eigen::Vector2d u = ab / l, v(-u(1), u(0));
  const double x = (da * da - db * db + l * l) / (2.0 * l);
  const double y2 = da * da - x * x;
  if (y2 >= 0.0) {
    const double y = std::sqrt(y2);
    out[0] = sa + x * u + y * v;
    out[1] = sa + x * u - y * v;
    return y > 0.0 ? 2 : 1;
  }
  out[0] = sa + x * u;
  const bool ok = std::abs((out[0] - sa).norm() - da) <= kPositionTol &&
                  std::abs((out[0] - sb).norm() - db) <= kPositionTol;
  return ok ? 1 : 0;
}

class Initializer {
 public:
  Initializer(const std::vector<RadarSite>& sites, const std::vector<Plot>& plots,
              const BatchOptions& options)
      : sites_(sites), plots_(plots), options_(options), mode_(height_mode(options)) {}

  double initial_height(const DroneTrack& track) const {
    if (std::isfinite(options_.drone_height_m)) return options_.drone_height_m;
    if (mode_ == HeightMode::elevation) return 0.0;
    if (!track.empty()) return track.enu_m.col(2).mean();
    std::vector<double> h;
    for (const Plot& pl : plots_)
      if (std::isfinite(pl.elevation_rad))
        h.push_back(sites_[pl.radar].enu_m(2) + pl.range_m * std::sin(pl.elevation_rad));
    if (!h.empty()) return median(h);
    double up = 0.0;
    for (const RadarSite& s : sites_) up += s.enu_m(2) / static_cast<double>(sites_.size());
    return up + 50.0;  // a typical calibration height; the solve refines it
  }

  // Steps 1-4: the friend track as (time, position) from the plots alone.
  void chain_from_plots(double height, std::vector<double>& times,
                        std::vector<Eigen::Vector2d>& points, int& epochs) const {
    const int nr = static_cast<int>(sites_.size());
    const double dt = options_.knot_spacing_s;
    std::vector<std::vector<int>> by_radar(nr);
    for (int k = 0; k < static_cast<int>(plots_.size()); ++k)
      by_radar[plots_[k].radar].push_back(k);
    std::vector<std::vector<double>> t_of(nr);
    std::vector<double> window(nr, 0.5 * dt), dist(plots_.size());
    double t_min = plots_.front().time_s, t_max = t_min;
    for (int k = 0; k < static_cast<int>(plots_.size()); ++k) {
      dist[k] = horizontal_distance(plots_[k], sites_[plots_[k].radar], mode_, height,
                                    options_.assumed_elevation_rad);
      t_min = std::min(t_min, plots_[k].time_s);
      t_max = std::max(t_max, plots_[k].time_s);
    }
    for (int i = 0; i < nr; ++i) {
      auto& idx = by_radar[i];
      std::sort(idx.begin(), idx.end(),
                [&](int a, int b) { return plots_[a].time_s < plots_[b].time_s; });
      for (int k : idx) t_of[i].push_back(plots_[k].time_s);
      std::vector<double> gaps;
      for (std::size_t k = 1; k < t_of[i].size(); ++k)
        if (t_of[i][k] > t_of[i][k - 1]) gaps.push_back(t_of[i][k] - t_of[i][k - 1]);
      if (!gaps.empty()) window[i] = std::max(window[i], 0.5 * median(gaps));
    }
    const int ne = static_cast<int>(std::floor((t_max - t_min) / dt)) + 1;
    std::vector<std::vector<Candidate>> cands(ne);
    std::vector<std::vector<int>> alone(ne);  // plots of epochs without a multi-radar candidate
    for (int e = 0; e < ne; ++e) {
      const double te = t_min + e * dt;
      std::vector<std::vector<int>> near(nr);
      for (int i = 0; i < nr; ++i) {
        auto lo = std::lower_bound(t_of[i].begin(), t_of[i].end(), te - window[i]);
        auto hi = std::upper_bound(t_of[i].begin(), t_of[i].end(), te + window[i]);
        std::vector<int> c;
        for (auto it = lo; it != hi; ++it) c.push_back(by_radar[i][it - t_of[i].begin()]);
        std::sort(c.begin(), c.end(), [&](int a, int b) {
          return std::abs(plots_[a].time_s - te) < std::abs(plots_[b].time_s - te);
        });
        for (int k : c) {  // one plot per range cluster, the nearest in time
          const bool dup = std::any_of(near[i].begin(), near[i].end(), [&](int q) {
            return std::abs(dist[q] - dist[k]) <= kPositionTol;
          });
          if (!dup && static_cast<int>(near[i].size()) < kMaxCandidatesPerRadar)
            near[i].push_back(k);
        }
      }
      std::vector<int> seen;
      for (int i = 0; i < nr; ++i)
        if (!near[i].empty()) seen.push_back(i);
      if (seen.size() >= 3) {
        trilaterate_epoch(seen, near, dist, cands[e]);
        if (cands[e].empty() && seen.size() >= 4)
          for (std::size_t drop = 0; drop < seen.size(); ++drop) {
            std::vector<int> sub = seen;
            sub.erase(sub.begin() + static_cast<std::ptrdiff_t>(drop));
            trilaterate_epoch(sub, near, dist, cands[e]);
          }
      } else if (seen.size() == 2) {
        const int a = seen[0], b = seen[1];
        for (int ka : near[a])
          for (int kb : near[b]) {
            Eigen::Vector2d x[2];
            const int n = intersect(sites_[a].enu_m.head<2>(), dist[ka], sites_[b].enu_m.head<2>(),
                                    dist[kb], x);
            for (int q = 0; q < n; ++q) cands[e].push_back({x[q], {ka, kb}});
          }
      }
      if (cands[e].empty())
        for (int i : seen) alone[e].insert(alone[e].end(), near[i].begin(), near[i].end());
    }

    // Step 3: biases as the mode of the azimuth residuals over all candidates.
    std::vector<AngleVote> vote(nr);
    for (const auto& ce : cands) {
      std::vector<std::vector<double>> rho(nr);
      for (const Candidate& c : ce)
        for (int k : c.plots) {
          const int i = plots_[k].radar;
          if ((c.p - sites_[i].enu_m.head<2>()).norm() < kMinVoteDistance) continue;
          const double r = residual(c.p, k);
          const bool dup = std::any_of(rho[i].begin(), rho[i].end(), [&](double q) {
            return std::abs(wrap_angle(q - r)) <= kVoteHalfWidthBins * kVoteBin;
          });
          if (!dup) rho[i].push_back(r);  // one vote per epoch and branch
        }
      for (int i = 0; i < nr; ++i)
        for (double r : rho[i]) vote[i].add(r);
    }
    std::vector<double> bias(nr, kNaN);
    for (int i = 0; i < nr; ++i)
      if (!vote[i].empty()) bias[i] = vote[i].mode();

    // Partial coverage: where fewer than two radars agree on a position, one radar's range and
    // bias-corrected azimuth place the drone, so that the chain (and the trajectory) carries on
    // through the stretches only one radar sees.
    for (int e = 0; e < ne; ++e)
      for (int k : alone[e]) {
        const int i = plots_[k].radar;
        if (!std::isfinite(bias[i])) continue;
        const double az = plots_[k].azimuth_rad - bias[i] + sites_[i].north_offset_rad;
        const Eigen::Vector2d p =
            sites_[i].enu_m.head<2>() + dist[k] * Eigen::Vector2d(std::sin(az), std::cos(az));
        cands[e].push_back({p, {k}});
      }

    // Step 4: keep azimuth-consistent candidates (branch selection), then the longest chain.
    struct Node {
      int epoch;
      Eigen::Vector2d p;
      int length = 1, prev = -1;
    };
    std::vector<Node> nodes;
    std::vector<int> first_node(ne + 1, 0);
    for (int e = 0; e < ne; ++e) {
      first_node[e] = static_cast<int>(nodes.size());
      for (const Candidate& c : cands[e]) {
        bool ok = true;
        for (int k : c.plots) {
          const int i = plots_[k].radar;
          const double d = (c.p - sites_[i].enu_m.head<2>()).norm();
          if (!std::isfinite(bias[i]) || d < kMinVoteDistance) continue;
          const double err = std::abs(wrap_angle(residual(c.p, k) - bias[i]));
          if (err > std::max(kAzimuthTol, kPositionTol / d)) ok = false;
        }
        if (ok) nodes.push_back({e, c.p});
      }
    }
    first_node[ne] = static_cast<int>(nodes.size());
    const int gap_epochs = static_cast<int>(std::ceil(kMaxGap / dt));
    int best = -1;
    for (int n = 0; n < static_cast<int>(nodes.size()); ++n) {
      Node& node = nodes[n];
      for (int e = node.epoch - 1; e >= std::max(0, node.epoch - gap_epochs); --e)
        for (int q = first_node[e]; q < first_node[e + 1]; ++q) {
          const double reach = options_.max_speed_mps * (node.epoch - e) * dt + kPositionTol;
          if ((nodes[q].p - node.p).norm() <= reach && nodes[q].length + 1 > node.length) {
            node.length = nodes[q].length + 1;
            node.prev = q;
          }
        }
      if (best < 0 || node.length > nodes[best].length) best = n;
    }
    for (int n = best; n >= 0; n = nodes[n].prev) {
      times.push_back(t_min + nodes[n].epoch * dt);
      points.push_back(nodes[n].p);
    }
    std::reverse(times.begin(), times.end());
    std::reverse(points.begin(), points.end());
    epochs = static_cast<int>(times.size());
  }

  // Step 5 (second part): each radar's bias as the mode over all its plots against `trajectory`.
  Eigen::VectorXd vote_biases(const SplineTrajectory& trajectory) const {
    const int nr = static_cast<int>(sites_.size());
    std::vector<AngleVote> vote(nr);
    for (int k = 0; k < static_cast<int>(plots_.size()); ++k) {
      const double t = plots_[k].time_s;
      if (t < trajectory.t0_s || t > trajectory.t_end_s()) continue;
      const Eigen::Vector2d p = trajectory.position(t);
      if ((p - sites_[plots_[k].radar].enu_m.head<2>()).norm() < kMinVoteDistance) continue;
      vote[plots_[k].radar].add(residual(p, k));
    }
    Eigen::VectorXd bias = Eigen::VectorXd::Zero(nr);
    for (int i = 0; i < nr; ++i)
      if (!vote[i].empty()) bias(i) = vote[i].mode();
    return bias;
  }

 private:
  // Measured minus computed azimuth of plot k for a drone at p: the bias if p is right.
  double residual(const Eigen::Vector2d& p, int k) const {
    const RadarSite& s = sites_[plots_[k].radar];
    const double az = azimuth_of(p(0) - s.enu_m(0), p(1) - s.enu_m(1)) - s.north_offset_rad;
    return wrap_angle(plots_[k].azimuth_rad - az);
  }

  // Every combination of the candidate plots of `radars`, kept where the ranges agree.
  void trilaterate_epoch(const std::vector<int>& radars, const std::vector<std::vector<int>>& near,
                         const std::vector<double>& dist, std::vector<Candidate>& out) const {
    std::vector<int> count;
    long long total = 1;
    for (int i : radars) {
      count.push_back(static_cast<int>(near[i].size()));
      total *= count.back();
    }
    if (total > kMaxCombinations) {  // rare crowded epoch: the nearest plot of each radar
      std::fill(count.begin(), count.end(), 1);
      total = 1;
    }
    std::vector<int> digit(radars.size(), 0);
    std::vector<Eigen::Vector2d> s(radars.size());
    std::vector<double> d(radars.size());
    for (long long c = 0; c < total; ++c) {
      Candidate cand;
      for (std::size_t r = 0; r < radars.size(); ++r) {
        const int k = near[radars[r]][digit[r]];
        s[r] = sites_[radars[r]].enu_m.head<2>();
        d[r] = dist[k];
        cand.plots.push_back(k);
      }
      if (trilaterate(s, d, cand.p)) out.push_back(cand);
      for (std::size_t r = 0; r < radars.size(); ++r) {  // next combination (mixed radix)
        if (++digit[r] < count[r]) break;
        digit[r] = 0;
      }
    }
  }

  const std::vector<RadarSite>& sites_;
  const std::vector<Plot>& plots_;
  const BatchOptions& options_;
  HeightMode mode_;
};

}  // namespace

BatchInitialization initialize_batch(const std::vector<RadarSite>& sites,
                                     const std::vector<Plot>& plots, const BatchOptions& options,
                                     const DroneTrack& track) {
  Initializer init(sites, plots, options);
  BatchInitialization out;
  out.height_m = init.initial_height(track);
  std::vector<double> times;
  std::vector<Eigen::Vector2d> points;
  double sigma = kPositionTol / 3.0;
  if (track.empty()) {
    init.chain_from_plots(out.height_m, times, points, out.track_epochs);
    FMCWNET_REQUIRE_AT(out.track_epochs >= 3, "plots", InvalidInput::kNoIndex, "",
                       "too few epochs where two or more radars see one target ("
                        << out.track_epochs << "); cannot calibrate");
  } else {
    for (Eigen::Index k = 0; k < track.time_s.size(); ++k) {
      times.push_back(track.time_s(k));
      points.emplace_back(track.enu_m(k, 0), track.enu_m(k, 1));
    }
    sigma = options.track_sigma_m;
  }
  const double pad = 2.0 * options.knot_spacing_s;
  const auto [t_lo, t_hi] = std::minmax_element(times.begin(), times.end());
  out.trajectory = fit_spline(times, points, sigma, *t_lo - pad, *t_hi + pad, options, 2.0);
  out.bias_rad = init.vote_biases(out.trajectory);
  return out;
}

}  // namespace fmcwnet::calibration::batch_detail
