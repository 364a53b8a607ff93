#pragma once
// Real-world faults for the calibration Monte Carlo: a transform of a clean simulated
// flight (simulate.hpp) into what a field team's log looks like. Each fault can be switched on
// alone; "realistic" switches all on. Every value is drawn whether or not its fault is on, in a
// fixed order, so a run sees the same clock offsets, dropped plots, ... under any fault set.

#include <Eigen/Core>

#include <string>
#include <vector>

#include "fmcwnet/calibration/layout.hpp"
#include "fmcwnet/calibration/simulate.hpp"
#include "fmcwnet/calibration/types.hpp"
#include "fmcwnet/core/random.hpp"

namespace fmcwnet::calibration {

struct FaultOptions {
  bool clock = false;        // per-radar clock offsets, uniform in +-clock_offset_max_s
  bool missed = false;       // missed plots (fraction uniform per radar) and track drops
  bool false_plots = false;  // false plots, uniform within the coverage
  bool height = false;       // drone height uniform in [height_min_m, height_max_m], not told
  bool site = false;         // reported sites off by N(0, site_sigma_m) per axis (SBAS level)
  bool range_bias = false;   // per-radar range bias, uniform in +-range_bias_max_m

  double clock_offset_max_s = 0.5;
  double missed_min_fraction = 0.10;
  double missed_max_fraction = 0.30;
  int track_drops = 3;  // per radar and flight, each uniform in [drop_min_s, drop_max_s]
  double drop_min_s = 5.0;
  double drop_max_s = 20.0;
  double false_fraction = 0.02;  // false plots per radar, as a share of its plots
  double height_min_m = 20.0;
  double height_max_m = 120.0;
  double site_sigma_m = 0.5;
  double range_bias_max_m = 2.0;

  bool any() const { return clock || missed || false_plots || height || site || range_bias; }
};

// "clock,missed,false,height,site,range-bias" (any non-empty subset, comma-separated),
// "realistic" (all) or "none". Throws InvalidInput naming an unknown fault, an empty list or a
// "none" / "realistic" combined with others.
FaultOptions parse_faults(const std::string& list);
// The inverse: the enabled faults as a comma-separated list ("none" when none).
std::string fault_names(const FaultOptions& faults);
void validate(const FaultOptions& faults);

struct FaultedFlight {
  std::vector<RadarSite> sites;     // as reported to the solvers (with site errors)
  std::vector<Plot> plots;          // sorted by time stamp
  std::vector<bool> false_plot;     // per plot
  std::vector<double> true_time_s;  // per plot: time stamp + clock offset
  // Truth of the drawn faults, per radar (zero / nominal where the fault is off).
  Eigen::VectorXd clock_offset_s;  // true time = radar time stamp + offset
  Eigen::VectorXd range_bias_m;    // measured = true range + bias
  double drone_height_m = 0.0;     // frame up of the flown route
};

// Applies the enabled faults to `clean` (a flight of `layout`: its plots and per-plot drone
// positions). Draws from `rng` only.
FaultedFlight apply_faults(const Layout& layout, const SimulatedFlight& clean,
                           const FaultOptions& faults, Rng& rng);

}  // namespace fmcwnet::calibration
