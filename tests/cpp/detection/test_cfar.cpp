// CA- and OS-CFAR: analytic threshold factors, false-alarm rate on pure noise, clustering.
#include <gtest/gtest.h>

#include <cmath>

#include "estimator_fixtures.hpp"
#include "fmcwnet/core/error.hpp"
#include "fmcwnet/detection/cfar.hpp"
#include "fmcwnet/detection/fft_chain.hpp"

namespace fmcwnet::detection {
namespace {

using testing::simulate;
using testing::small_waveform;
using testing::target;

TEST(CfarFactor, ClosedFormsAndTheirInverses) {
  // CA, exponential noise: alpha = M (pfa^(-1/M) - 1).
  EXPECT_NEAR(ca_cfar_factor(1e-6, 32.0, 1), 32.0 * (std::pow(1e-6, -1.0 / 32.0) - 1.0), 1e-12);
  for (int L : {1, 2, 4})
    for (double pfa : {1e-3, 1e-6}) {
      EXPECT_NEAR(ca_cfar_pfa(ca_cfar_factor(pfa, 40.0, L), 40.0, L) / pfa, 1.0, 1e-9) << L;
      const int k = 30;
      EXPECT_NEAR(os_cfar_pfa(os_cfar_factor(pfa, 40, k, L), 40, k, L) / pfa, 1.0, 1e-9) << L;
    }
  // OS, exponential noise (Rohling): Pfa = prod_{i<k} (M - i) / (M - i + alpha).
  double p = 1.0;
  for (int i = 0; i < 3; ++i) p *= (10.0 - i) / (10.0 - i + 5.0);
  EXPECT_NEAR(os_cfar_pfa(5.0, 10, 3, 1), p, 1e-15);
  // More elements summed (Gamma(L)): a smaller factor for the same Pfa.
  EXPECT_LT(ca_cfar_factor(1e-6, 40.0, 2), ca_cfar_factor(1e-6, 40.0, 1));
  EXPECT_THROW(ca_cfar_factor(0.0, 40.0, 1), InvalidInput);
  EXPECT_THROW(os_cfar_factor(1e-3, 10, 11, 1), InvalidInput);
}

// Pure noise through the chain; false alarms counted over many frames against pfa * cells with a
// 4-sigma binomial tolerance.
void expect_false_alarm_rate(const FftOptions& o, int frames) {
  const Waveform w = small_waveform();
  long long alarms = 0, cells = 0;
  for (int f = 0; f < frames; ++f) {
    const SimulationResult sim = simulate(w, {}, 1000 + f);
    const RangeDopplerMap map = range_doppler_map<double>(sim.cube, w, o.map);
    const CfarResult r = cfar(map, o.cfar);
    for (std::uint8_t d : r.detected) alarms += d;
    cells += static_cast<long long>(map.valid_range_bins) * map.doppler_bins;
  }
  const double expected = o.cfar.pfa * cells;
  EXPECT_NEAR(static_cast<double>(alarms), expected, 4.0 * std::sqrt(expected * (1.0 - o.cfar.pfa)))
      << "cells " << cells;
}

TEST(Cfar, CellAveragingFalseAlarmRateMatchesPfa) {
  FftOptions o;  // independent cells: rectangular windows, no zero-padding
  o.map.range_window = o.map.doppler_window = Window::kRectangular;
  o.cfar.pfa = 1e-3;
  expect_false_alarm_rate(o, 40);
}

TEST(Cfar, OrderedStatisticFalseAlarmRateMatchesPfa) {
  FftOptions o;
  o.map.range_window = o.map.doppler_window = Window::kRectangular;
  o.cfar.kind = CfarKind::kOrderedStatistic;
  o.cfar.pfa = 1e-3;
  expect_false_alarm_rate(o, 40);
}

TEST(Cfar, RejectsBadOptions) {
  const Waveform w = small_waveform();
  const SimulationResult sim = simulate(w, {}, 1);
  const RangeDopplerMap map = range_doppler_map<double>(sim.cube, w);
  CfarOptions o;
  o.train_doppler = 20;  // 2 (2 + 20) + 1 > 32 Doppler bins
  EXPECT_THROW(cfar(map, o), InvalidInput);
  o = CfarOptions{};
  o.pfa = 1.5;
  EXPECT_THROW(cfar(map, o), InvalidInput);
  o = CfarOptions{};
  o.train_range = o.train_doppler = 0;
  EXPECT_THROW(cfar(map, o), InvalidInput);
}

TEST(Cfar, OneClusterPerTargetAlsoAcrossTheDopplerWrap) {
  const Waveform w = small_waveform();
  // The second target sits on the Doppler edge (-v_max): its main lobe wraps around.
  const Scatterer a = target(50.0, 0.0, 3.0, 0.0),
                  b = target(120.0, 0.0, -w.max_velocity_mps(), 0.0);
  const SimulationResult sim = simulate(w, {a, b}, 21);
  const RangeDopplerMap map = range_doppler_map<double>(sim.cube, w);
  const CfarResult r = cfar(map);
  ASSERT_EQ(r.peaks.size(), 2u);
  for (const CfarPeak& p : r.peaks) {
    EXPECT_GT(p.cells, 1);
    EXPECT_GT(p.power, p.threshold);
  }
  const double k_a = a.range_m / w.range_resolution_m(), k_b = b.range_m / w.range_resolution_m();
  const double ka =
      std::min(std::abs(r.peaks[0].range_index - k_a), std::abs(r.peaks[1].range_index - k_a));
  const double kb =
      std::min(std::abs(r.peaks[0].range_index - k_b), std::abs(r.peaks[1].range_index - k_b));
  EXPECT_LT(ka, 0.5);
  EXPECT_LT(kb, 0.5);
}

}  // namespace
}  // namespace fmcwnet::detection
