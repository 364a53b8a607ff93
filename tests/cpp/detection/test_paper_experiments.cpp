// The paper's experiments (Choi 2018, section 6.2) re-created with the preset radar in paper mode:
// one drone at 966 m / 13.5 deg / -0.7 m/s (Exp. 1), one at 1005 m / 4.5 deg / 3.4 m/s (Exp. 2),
// two at once, 339 m / 8.8 deg / +3.1 m/s and 247 m / -11.5 deg / -3.0 m/s (Exp. 3), each also
// under strong stationary clutter (eight returns at +30 dB per sample, Tx->Rx leakage at +50 dB,
// 12-bit ADC) with the paper's subspace mitigation (section 6.1).
//
// Tolerance: what the paper mode resolves. Its sub-array spans L1 of the N fast-time samples, so
// its range cell is c / (2 S L1 T_s) = (N / L1) FFT bins (240 m here), its Doppler cell
// lambda / (2 L2 T_PRI) and its spatial cell lambda / (L3 d) in sin(phi); a detection counts when
// it lies within half a cell of the drone on every axis (the right resolution cell).
#include <fmcwnet/detection.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace fmcwnet::detection {
namespace {

struct Experiment {
  std::string name;
  std::vector<Scatterer> drones;
};

void PrintTo(const Experiment& e, std::ostream* os) {
  *os << e.name;
}

class PaperExperiment : public ::testing::TestWithParam<std::tuple<Experiment, bool>> {};

TEST_P(PaperExperiment, DetectedWithinTheSubarrayResolution) {
  const auto& [exp, clutter] = GetParam();
  const Waveform w = choi2018_waveform();
  SimulationOptions o;
  o.targets = exp.drones;
  o.seed = 11;
  if (clutter) {
    const double ranges[] = {120, 310, 520, 760, 905, 1100, 1320, 1480};
    const double azimuths[] = {-20, 12, -5, 25, 0, -14, 8, 18};
    for (int i = 0; i < 8; ++i)
      o.clutter.push_back(point_target(ranges[i], deg_to_rad(azimuths[i]), 0.0, 30.0));
    o.leakage_snr_db = 50.0;
    o.adc_bits = 12;
  }
  const CubeF cube =
      cube_cast<float>(simulate_frame(w, o).cube);  // what a 12-bit front end delivers
  MusicOptions mo = choi2018_estimator();           // data/radars/choi2018.json, in paper mode
  mo.clutter = clutter ? ClutterMitigation::kSubspace : ClutterMitigation::kNone;
  const DetectionResult r = detect_music(cube.view(), w, mo);

  const double range_cell = w.range_resolution_m() * w.samples_per_chirp / mo.subarray.L1;
  const double velocity_cell = w.wavelength_m() / (2.0 * mo.subarray.L2 * w.chirp_interval_s);
  const double sine_cell = w.wavelength_m() / (mo.subarray.L3 * w.spacing_m());
  EXPECT_NEAR(range_cell, 240.0, 0.5);  // c / (2 B) = 0.75 m times N / L1 = 320
  EXPECT_EQ(r.model_order, static_cast<int>(exp.drones.size()));
  ASSERT_EQ(r.detections.size(), exp.drones.size());
  for (const Scatterer& t : exp.drones) {
    bool found = false;
    for (const Detection& d : r.detections)
      found =
          found || (std::abs(d.range_m - t.range_m) < 0.5 * range_cell &&
                    std::abs(d.radial_velocity_mps - t.radial_velocity_mps) < 0.5 * velocity_cell &&
                    std::abs(std::sin(d.azimuth_rad) - std::sin(t.azimuth_rad)) < 0.5 * sine_cell);
    EXPECT_TRUE(found) << exp.name << ": no detection near " << t.range_m << " m";
  }
  for (const Detection& d : r.detections)
    std::printf("[ %s%s ] R = %.2f m, az = %.2f deg, v = %.3f m/s, P = %.1f dB\n", exp.name.c_str(),
                clutter ? " + clutter" : "", d.range_m, rad_to_deg(d.azimuth_rad),
                d.radial_velocity_mps, d.power_db);
}

INSTANTIATE_TEST_SUITE_P(
    Choi2018, PaperExperiment,
    ::testing::Combine(
        ::testing::Values(Experiment{"exp1", {point_target(966.0, deg_to_rad(13.5), -0.7, -10.0)}},
                          Experiment{"exp2", {point_target(1005.0, deg_to_rad(4.5), 3.4, -10.0)}},
                          Experiment{"exp3",
                                     {point_target(339.0, deg_to_rad(8.8), 3.1, -5.0),
                                      point_target(247.0, deg_to_rad(-11.5), -3.0, -5.0)}}),
        ::testing::Bool()),
    [](const auto& info) {
      return std::get<0>(info.param).name + (std::get<1>(info.param) ? "_clutter" : "_clear");
    });

}  // namespace
}  // namespace fmcwnet::detection
