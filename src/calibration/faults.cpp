#include "fmcwnet/calibration/faults.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "fmcwnet/core/angles.hpp"
#include "fmcwnet/core/error.hpp"

namespace fmcwnet::calibration {

FaultOptions parse_faults(const std::string& list) {
  FaultOptions f;
  std::stringstream ss(list);
  std::string name;
  int names = 0, alone = 0;  // "none" and "realistic" stand alone
  while (std::getline(ss, name, ',')) {
    name.erase(0, name.find_first_not_of(" \t"));
    name.erase(name.find_last_not_of(" \t") + 1);
    FMCWNET_REQUIRE(!name.empty(), "faults: empty name in '" << list << "'");
    ++names;
    if (name == "none") {
      ++alone;
    } else if (name == "realistic") {
      ++alone;
      f.clock = f.missed = f.false_plots = f.height = f.site = f.range_bias = true;
    } else if (name == "clock") {
      f.clock = true;
    } else if (name == "missed") {
      f.missed = true;
    } else if (name == "false") {
      f.false_plots = true;
    } else if (name == "height") {
      f.height = true;
    } else if (name == "site") {
      f.site = true;
    } else if (name == "range-bias") {
      f.range_bias = true;
    } else {
      FMCWNET_REQUIRE(false, "faults: unknown fault '" << name
                                                       << "' (known: clock, missed, false, height, "
                                                          "site, range-bias, realistic, none)");
    }
  }
  FMCWNET_REQUIRE(names > 0, "faults: no fault named (use 'none' for the paper's error model)");
  FMCWNET_REQUIRE(alone == 0 || names == 1,
                  "faults: 'none' and 'realistic' stand alone, got '" << list << "'");
  return f;
}

std::string fault_names(const FaultOptions& f) {
  std::string s;
  auto add = [&s](bool on, const char* n) {
    if (on) s += (s.empty() ? "" : ",") + std::string(n);
  };
  add(f.clock, "clock");
  add(f.missed, "missed");
  add(f.false_plots, "false");
  add(f.height, "height");
  add(f.site, "site");
  add(f.range_bias, "range-bias");
  return s.empty() ? "none" : s;
}

void validate(const FaultOptions& f) {
  auto nonneg = [](double v) { return std::isfinite(v) && v >= 0.0; };
  FMCWNET_REQUIRE(nonneg(f.clock_offset_max_s), "faults: clock_offset_max_s must be >= 0");
  FMCWNET_REQUIRE(nonneg(f.missed_min_fraction) && f.missed_min_fraction <= f.missed_max_fraction &&
                      f.missed_max_fraction < 1.0,
                  "faults: need 0 <= missed_min_fraction <= missed_max_fraction < 1");
  FMCWNET_REQUIRE(f.track_drops >= 0, "faults: track_drops must be >= 0");
  FMCWNET_REQUIRE(
      nonneg(f.drop_min_s) && f.drop_min_s <= f.drop_max_s && std::isfinite(f.drop_max_s),
      "faults: need 0 <= drop_min_s <= drop_max_s");
  FMCWNET_REQUIRE(nonneg(f.false_fraction) && f.false_fraction <= 1.0,
                  "faults: false_fraction must be in [0, 1]");
  FMCWNET_REQUIRE(std::isfinite(f.height_min_m) && std::isfinite(f.height_max_m) &&
                      f.height_min_m <= f.height_max_m,
                  "faults: need height_min_m <= height_max_m");
  FMCWNET_REQUIRE(nonneg(f.site_sigma_m), "faults: site_sigma_m must be >= 0");
  FMCWNET_REQUIRE(nonneg(f.range_bias_max_m), "faults: range_bias_max_m must be >= 0");
}

FaultedFlight apply_faults(const Layout& layout, const SimulatedFlight& clean,
                           const FaultOptions& f, Rng& rng) {
  validate(f);
  const int n = static_cast<int>(layout.sites.size());
  const std::size_t m = clean.plots.size();
  FMCWNET_REQUIRE(clean.drone_enu_m.rows() == static_cast<Eigen::Index>(m),
                  "faults: the clean flight needs one drone position per plot");
  double t_lo = 0.0, t_hi = 0.0;
  if (m > 0) {
    t_lo = clean.plots.front().time_s;
    t_hi = clean.plots.back().time_s;
    for (const Plot& p : clean.plots) {
      t_lo = std::min(t_lo, p.time_s);
      t_hi = std::max(t_hi, p.time_s);
    }
  }

  // Draws, in a fixed order whatever is switched on.
  FaultedFlight out;
  const double height = rng.uniform(f.height_min_m, f.height_max_m);
  out.drone_height_m = f.height ? height : layout.height_m;
  out.clock_offset_s.setZero(n);
  out.range_bias_m.setZero(n);
  out.sites = layout.sites;
  std::vector<double> missed(n);
  std::vector<std::vector<std::pair<double, double>>> drops(n);
  for (int i = 0; i < n; ++i) {
    const double c = rng.uniform(-f.clock_offset_max_s, f.clock_offset_max_s);
    const double b = rng.uniform(-f.range_bias_max_m, f.range_bias_max_m);
    Eigen::Vector3d e;
    for (int a = 0; a < 3; ++a) e(a) = f.site_sigma_m * rng.normal();
    missed[i] = rng.uniform(f.missed_min_fraction, f.missed_max_fraction);
    for (int d = 0; d < f.track_drops; ++d) {
      const double start = rng.uniform(t_lo, t_hi);
      drops[i].emplace_back(start, start + rng.uniform(f.drop_min_s, f.drop_max_s));
    }
    if (f.clock) out.clock_offset_s(i) = c;
    if (f.range_bias) out.range_bias_m(i) = b;
    if (f.site) out.sites[i].enu_m += e;
  }

  struct Row {
    Plot plot;
    bool is_false;
    double true_time;
  };
  std::vector<Row> rows;
  rows.reserve(m + m / 20 + 8);
  std::vector<int> clean_count(n, 0);
  for (const Plot& p : clean.plots) ++clean_count[p.radar];
  for (std::size_t k = 0; k < m; ++k) {
    Plot p = clean.plots[k];
    const int i = p.radar;
    const bool miss = rng.uniform() < missed[i];
    if (f.missed) {
      if (miss) continue;
      const bool dropped = std::any_of(drops[i].begin(), drops[i].end(), [&](const auto& d) {
        return p.time_s >= d.first && p.time_s <= d.second;
      });
      if (dropped) continue;
    }
    const Eigen::Vector3d& s = layout.sites[i].enu_m;
    if (f.height) {  // the same noise on the range of the drone at the drawn height
      Eigen::Vector3d q = clean.drone_enu_m.row(static_cast<Eigen::Index>(k)).transpose();
      const double before = (q - s).norm();
      q(2) = height;
      const double after = (q - s).norm();
      if (after > layout.detection_range_m) continue;
      p.range_m += after - before;
    }
    p.range_m += out.range_bias_m(i);
    const double true_time = p.time_s;
    p.time_s -= out.clock_offset_s(i);  // the radar stamps its own clock
    rows.push_back({p, false, true_time});
  }
  for (int i = 0; i < n; ++i) {  // false plots: uniform over the coverage disc
    const int count = static_cast<int>(std::lround(f.false_fraction * clean_count[i]));
    for (int k = 0; k < count; ++k) {
      Plot p;
      p.radar = i;
      p.time_s = rng.uniform(t_lo, t_hi);
      p.range_m = layout.detection_range_m * std::sqrt(rng.uniform());
      p.azimuth_rad = wrap_angle(rng.uniform(-kPi, kPi));
      if (f.false_plots) rows.push_back({p, true, p.time_s + out.clock_offset_s(i)});
    }
  }
  std::stable_sort(rows.begin(), rows.end(),
                   [](const Row& a, const Row& b) { return a.plot.time_s < b.plot.time_s; });
  for (const Row& r : rows) {
    out.plots.push_back(r.plot);
    out.false_plot.push_back(r.is_false);
    out.true_time_s.push_back(r.true_time);
  }
  return out;
}

}  // namespace fmcwnet::calibration
