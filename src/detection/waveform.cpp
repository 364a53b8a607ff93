#include "fmcwnet/detection/waveform.hpp"

#include <cmath>

#include "fmcwnet/core/angles.hpp"
#include "fmcwnet/core/error.hpp"

namespace fmcwnet::detection {

double Waveform::wavelength_m() const {
  return kSpeedOfLight / carrier_hz;
}

double Waveform::range_resolution_m() const {
  return kSpeedOfLight / (2.0 * sampled_bandwidth_hz());
}

double Waveform::max_range_m() const {
  const double max_beat_hz = sampling == Sampling::kComplex ? sample_rate_hz : 0.5 * sample_rate_hz;
  return max_beat_hz * kSpeedOfLight / (2.0 * slope_hz_per_s());  // f_b = 2 S R / c
}

double Waveform::velocity_resolution_mps() const {
  return wavelength_m() / (2.0 * chirps_per_frame * chirp_interval_s);
}

double Waveform::max_velocity_mps() const {
  return wavelength_m() / (4.0 * chirp_interval_s);
}

double Waveform::field_of_view_rad() const {
  const double r = wavelength_m() / (2.0 * spacing_m());  // |d sin(phi) / lambda| < 1/2
  return r >= 1.0 ? 0.5 * kPi : std::asin(r);
}

void Waveform::validate() const {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  FMCWNET_REQUIRE(positive(carrier_hz),
                  "waveform.carrier_hz must be positive and finite, got " << carrier_hz);
  FMCWNET_REQUIRE(positive(bandwidth_hz),
                  "waveform.bandwidth_hz must be positive and finite, got " << bandwidth_hz);
  FMCWNET_REQUIRE(positive(chirp_s),
                  "waveform.chirp_s must be positive and finite, got " << chirp_s);
  FMCWNET_REQUIRE(
      positive(chirp_interval_s),
      "waveform.chirp_interval_s must be positive and finite, got " << chirp_interval_s);
  FMCWNET_REQUIRE(chirp_interval_s >= chirp_s, "waveform.chirp_interval_s ("
                                                   << chirp_interval_s
                                                   << ") must be at least waveform.chirp_s ("
                                                   << chirp_s << ")");
  FMCWNET_REQUIRE(positive(sample_rate_hz),
                  "waveform.sample_rate_hz must be positive and finite, got " << sample_rate_hz);
  FMCWNET_REQUIRE(samples_per_chirp >= 2,
                  "waveform.samples_per_chirp must be at least 2, got " << samples_per_chirp);
  FMCWNET_REQUIRE(chirps_per_frame >= 1,
                  "waveform.chirps_per_frame must be at least 1, got " << chirps_per_frame);
  FMCWNET_REQUIRE(rx >= 1, "waveform.rx must be at least 1, got " << rx);
  FMCWNET_REQUIRE(tx >= 1, "waveform.tx must be at least 1, got " << tx);
  FMCWNET_REQUIRE(slot_s() >= chirp_s * (1.0 - 1e-12),
                  "waveform.chirp_interval_s (" << chirp_interval_s << " s, the chirp loop) must hold "
                                                << "waveform.tx (" << tx << ") chirps of waveform.chirp_s ("
                                                << chirp_s << " s)");
  FMCWNET_REQUIRE(
      std::isfinite(element_spacing_m) && element_spacing_m >= 0.0,
      "waveform.element_spacing_m must be >= 0 (0 = one wavelength), got " << element_spacing_m);
  const double sampled_s = samples_per_chirp / sample_rate_hz;
  FMCWNET_REQUIRE(sampled_s <= chirp_s * (1.0 + 1e-9),
                  "waveform.samples_per_chirp / sample_rate_hz ("
                      << sampled_s << " s) exceeds waveform.chirp_s (" << chirp_s << " s)");
  FMCWNET_REQUIRE(carrier_hz > bandwidth_hz, "waveform.bandwidth_hz ("
                                                 << bandwidth_hz
                                                 << ") must be below waveform.carrier_hz ("
                                                 << carrier_hz << ")");
  if (stated_field_of_view_rad) {  // |d sin(phi) / lambda| < 1/2 over the stated field of view
    const double fov = *stated_field_of_view_rad;
    FMCWNET_REQUIRE(std::isfinite(fov) && fov > 0.0 && fov <= 0.5 * kPi,
                    "waveform.stated_field_of_view_rad must be in (0, pi/2], got " << fov);
    FMCWNET_REQUIRE(elements() < 2 || fov <= field_of_view_rad() * (1.0 + 1e-12),
                    "waveform.element_spacing_m ("
                        << spacing_m() << " m) makes the stated field of view +-" << rad_to_deg(fov)
                        << " deg ambiguous: the unambiguous one is +-"
                        << rad_to_deg(field_of_view_rad()) << " deg");
  }
  if (required_max_range_m) {
    const double r = *required_max_range_m;
    FMCWNET_REQUIRE(std::isfinite(r) && r > 0.0,
                    "waveform.required_max_range_m must be positive, got " << r);
    FMCWNET_REQUIRE(r <= max_range_m(),
                    "waveform.sample_rate_hz ("
                        << sample_rate_hz
                        << " Hz) cannot hold the beat frequency of waveform.required_max_range_m ("
                        << r << " m): the maximum range is " << max_range_m() << " m");
  }
}

Waveform choi2018_waveform() {
  Waveform w;  // the defaults are the paper's radar
  w.element_spacing_m = kSpeedOfLight / w.carrier_hz;
  w.stated_field_of_view_rad = deg_to_rad(30.0);
  w.required_max_range_m = 1500.0;
  return w;
}

}  // namespace fmcwnet::detection
