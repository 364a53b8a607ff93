#pragma once
// Work and memory budgets. Every count that comes from input (samples, grid points, runs, plots,
// time steps, threads) is checked against these before memory or time is spent, by the
// validation of the struct that carries it; the message names the limit.

#include <cstddef>
#include <string>

#include "fmcwnet/core/error.hpp"

namespace fmcwnet {

inline constexpr double kMemoryBudgetBytes = 4.0 * 1024 * 1024 * 1024;  // one array: 4 GiB
inline constexpr double kMaxFlightDurationS = 24.0 * 3600.0;  // a calibration flight: one day
inline constexpr double kMaxPlots = 1e7;                       // simulated plots of one flight
inline constexpr double kMaxRouteSteps = 1e7;                  // route check time steps
inline constexpr double kMaxGridPoints = 67108864.0;           // MUSIC pseudo-spectrum (2^26)
inline constexpr double kMaxSubarraySamples = 1024.0;          // MUSIC L1*L2*L3 (its EVD: M^3)
inline constexpr int kMaxThreads = 1024;
inline constexpr double kMaxSnrDb = 200.0;  // simulated scatterers: |SNR| (amplitude 1e10 at most)
inline constexpr double kMaxExtentM = 1e6;  // positions: within 1000 km of the frame origin

// Throws InvalidInput (source, field) unless `bytes` (a double: products of input counts do not
// overflow) is within kMemoryBudgetBytes; `what` says what would be allocated.
inline void require_memory(double bytes, const std::string& source, const std::string& field,
                           const std::string& what) {
  FMCWNET_REQUIRE_AT(bytes <= kMemoryBudgetBytes, source, InvalidInput::kNoIndex, field,
                     what << " needs " << bytes / (1024.0 * 1024 * 1024)
                          << " GiB, more than the memory budget of "
                          << kMemoryBudgetBytes / (1024.0 * 1024 * 1024) << " GiB");
}

// Throws InvalidInput (source, field) unless a flight of `duration_s` seen at a summed scan rate
// of `total_rate_hz` gives at most kMaxPlots plots.
inline void require_plots(double duration_s, double total_rate_hz, const std::string& source,
                          const std::string& field) {
  const double plots = duration_s * total_rate_hz;
  FMCWNET_REQUIRE_AT(plots <= kMaxPlots, source, InvalidInput::kNoIndex, field,
                     "a flight of " << duration_s << " s at these scan rates gives " << plots
                                    << " plots, more than the limit of " << kMaxPlots);
}

}  // namespace fmcwnet
