// A small downstream program built against the installed fmcwnet package. It runs one detection
// (FFTW behind the range-Doppler map) and one geodetic conversion (GeographicLib), so a broken link
// interface of either dependency fails here, not in a user's firmware host.
#include <fmcwnet/fmcwnet.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>

int main() {
  namespace fd = fmcwnet::detection;
  namespace fc = fmcwnet::calibration;
  if (std::strcmp(fmcwnet::version(), FMCWNET_VERSION_STRING) != 0) {
    std::printf("library %s, headers %s\n", fmcwnet::version(), FMCWNET_VERSION_STRING);
    return 1;
  }

  // One drone at 300 m, 10 deg, receding at 4 m/s, 0 dB per sample, found by the FFT + CFAR chain.
  const fd::Waveform w = fd::choi2018_waveform();
  fd::SimulationOptions so;
  so.targets = {fd::point_target(300.0, fmcwnet::deg_to_rad(10.0), 4.0, 0.0)};
  const fd::SimulationResult sim = fd::simulate_frame(w, so);
  const fd::DetectionResult found = fd::detect_fft<double>(sim.cube, w, fd::FftOptions());
  if (found.detections.empty()) {
    std::printf("no detection\n");
    return 1;
  }
  const fd::Detection& d = found.detections[0];
  std::printf("fmcwnet %s: detection at %.1f m, %.2f deg, %+.2f m/s\n", fmcwnet::version(),
              d.range_m, fmcwnet::rad_to_deg(d.azimuth_rad), d.radial_velocity_mps);
  if (std::abs(d.range_m - 300.0) > 3.0 * w.range_resolution_m()) return 1;

  // Two sites 0.01 deg of longitude apart at 54 deg N: N(lat) cos(lat) * 0.01 deg = 655.76 m on
  // WGS84.
  Eigen::VectorXd lat(2), lon(2), h(2);
  lat << 54.0, 54.0;
  lon << 18.0, 18.01;
  h << 10.0, 10.0;
  const fc::EnuSites enu = fc::geodetic_to_enu(lat, lon, h);
  const double east_m = enu.enu_m(1, 0);
  std::printf("second site %.2f m east\n", east_m);
  return std::abs(east_m - 655.76) < 0.5 ? 0 : 1;
}
