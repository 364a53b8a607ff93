#pragma once
// 2D CFAR on the range-Doppler power map: cell-averaging (CA, training sums from summed-area
// tables in O(1) per cell) and ordered-statistic (OS), guard and training cells around the cell
// under test (Doppler wraps, range does not), adjacent detected cells clustered into one
// detection with an off-grid peak.
//
// Noise model: the power of a noise-only cell summed over L elements is Gamma(L, s) (exponential
// for L = 1). Threshold factors are derived analytically from Pfa:
//   CA: P(X > alpha * mean(Z_1..Z_M)) = sum_{i<L} C(ML+i-1, i) t^i / (1+t)^(ML+i), t = alpha / M
//       (L = 1: (1 + alpha/M)^-M); windowed or zero-padded maps correlate neighbouring cells, and
//       M is then replaced by the effective number of independent training cells
//       M_eff = M^2 / sum_ij |rho_ij|^2 (Gamma moment match; exact when the cells are independent).
//   OS: threshold alpha * Z_(k) (k-th smallest of the M training cells);
//       L = 1: Pfa = prod_{i<k} (M-i) / (M-i+alpha) (Rohling 1983); L > 1: the same expectation
//       E[S_L(alpha Z_(k))] integrated numerically over the order-statistic density.

#include <cstdint>
#include <utility>
#include <vector>

#include "fmcwnet/detection/range_doppler.hpp"

namespace fmcwnet::detection {

enum class CfarKind { kCellAveraging, kOrderedStatistic };

struct CfarOptions {
  CfarKind kind = CfarKind::kCellAveraging;
  int guard_range = 2;  // guard cells on each side of the cell under test
  int guard_doppler = 2;
  int train_range = 8;  // training cells beyond the guard, each side
  int train_doppler = 4;
  double pfa = 1e-6;               // false-alarm probability per cell
  double os_rank_fraction = 0.75;  // OS: k = round(fraction * M), at least 1
  int threads = 0;                 // 0 = all cores
};

struct CfarPeak {
  int doppler_bin = 0;  // strongest cell of the cluster
  int range_bin = 0;
  double doppler_index = 0.0;  // off-grid peak (interpolate_peak), in map bins
  double range_index = 0.0;
  double power = 0.0;      // map power of the strongest cell
  double threshold = 0.0;  // its CFAR threshold
  int cells = 0;           // cells in the cluster
};

struct CfarResult {
  std::vector<std::uint8_t> detected;  // [m][k] over the map; 1 = above threshold
  std::vector<double> threshold;       // [m][k]; 0 outside the valid range bins
  std::vector<CfarPeak> peaks;         // one per cluster, strongest first
};

CfarResult cfar(const RangeDopplerMap& map, const CfarOptions& options = {});

// Storage cfar() reuses over a stream of maps (threshold factors per range bin, kept while the
// options, map size and windows stay the same; summed-area sums; clustering scratch): with the
// same workspace and result, no allocation after the first map (CA-CFAR).
struct CfarWorkspace {
  bool valid = false;
  CfarOptions options;
  int doppler_bins = 0, range_bins = 0, valid_range_bins = 0, elements = 0;
  std::vector<double> range_window, doppler_window;
  std::vector<std::pair<double, int>> per_k;  // (threshold factor, training cells) per range bin
  std::vector<double> outer_rows, guard_rows, outer_prefix, guard_prefix;
  std::vector<std::uint8_t> seen;
  std::vector<std::pair<int, int>> stack;
};
void cfar(const RangeDopplerMap& map, const CfarOptions& options, CfarWorkspace& workspace,
          CfarResult& result);

// Throws InvalidInput naming the field unless the options fit a map of `doppler_bins` rows.
void check_cfar_options(const CfarOptions& options, int doppler_bins);

// Threshold factors and their false-alarm probabilities (see the header comment).
double ca_cfar_pfa(double alpha, double effective_cells, int elements);
double ca_cfar_factor(double pfa, double effective_cells, int elements);
double os_cfar_pfa(double alpha, int cells, int rank, int elements);
double os_cfar_factor(double pfa, int cells, int rank, int elements);

}  // namespace fmcwnet::detection
