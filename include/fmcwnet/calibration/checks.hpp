#pragma once
// The checks of calibration inputs, written once and used by both methods (calibrate(),
// calibrate_batch()) and by the Python readers (_core.check_sites / _core.check_plots). Each
// throws InvalidInput with source "sites" or "plots", the 0-based index and the field.

#include <vector>

#include "fmcwnet/calibration/types.hpp"

namespace fmcwnet::calibration {

// At least 2 sites; finite position and north offset; height finite or NaN; sigmas > 0 or NaN
// (unknown); non-empty ids unique.
void check_sites(const std::vector<RadarSite>& sites);

// Every plot: radar a site index in [0, radars); time finite; slant range finite and > 0;
// azimuth finite within one turn ([-2 pi, 2 pi]); elevation NaN (2D radar) or in (-pi/2, pi/2).
// measured = false: only the radar and the time (the plot schedule of a bound, batch_crb()).
void check_plots(const std::vector<Plot>& plots, int radars, bool measured = true);

}  // namespace fmcwnet::calibration
