#include "fmcwnet/detection/waveform.hpp"

#include <cmath>

#include "fmcwnet/core/angles.hpp"
#include "fmcwnet/core/error.hpp"
#include "fmcwnet/core/limits.hpp"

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
  FMCWNET_REQUIRE_AT(positive(carrier_hz), "waveform", InvalidInput::kNoIndex, "carrier_hz",
                     "must be positive and finite, got " << carrier_hz);
  FMCWNET_REQUIRE_AT(positive(bandwidth_hz), "waveform", InvalidInput::kNoIndex, "bandwidth_hz",
                     "must be positive and finite, got " << bandwidth_hz);
  FMCWNET_REQUIRE_AT(positive(chirp_s), "waveform", InvalidInput::kNoIndex, "chirp_s",
                     "must be positive and finite, got " << chirp_s);
  FMCWNET_REQUIRE_AT(
      positive(chirp_interval_s), "waveform", InvalidInput::kNoIndex, "chirp_interval_s",
                     "must be positive and finite, got " << chirp_interval_s);
  FMCWNET_REQUIRE_AT(chirp_interval_s >= chirp_s, "waveform", InvalidInput::kNoIndex, "chirp_interval_s",
                     "value " << chirp_interval_s << " must be at least waveform.chirp_s ("
                                                   << chirp_s << ")");
  FMCWNET_REQUIRE_AT(positive(sample_rate_hz), "waveform", InvalidInput::kNoIndex, "sample_rate_hz",
                     "must be positive and finite, got " << sample_rate_hz);
  FMCWNET_REQUIRE_AT(samples_per_chirp >= 2, "waveform", InvalidInput::kNoIndex, "samples_per_chirp",
                     "must be at least 2, got " << samples_per_chirp);
  FMCWNET_REQUIRE_AT(chirps_per_frame >= 1, "waveform", InvalidInput::kNoIndex, "chirps_per_frame",
                     "must be at least 1, got " << chirps_per_frame);
  FMCWNET_REQUIRE_AT(rx >= 1, "waveform", InvalidInput::kNoIndex, "rx",
                     "must be at least 1, got " << rx);
  FMCWNET_REQUIRE_AT(tx >= 1, "waveform", InvalidInput::kNoIndex, "tx",
                     "must be at least 1, got " << tx);
  FMCWNET_REQUIRE_AT(slot_s() >= chirp_s * (1.0 - 1e-12), "waveform", InvalidInput::kNoIndex,
                     "chirp_interval_s",
                     "(" << chirp_interval_s << " s, the chirp loop) must hold tx (" << tx
                         << ") chirps of chirp_s (" << chirp_s << " s)");
  FMCWNET_REQUIRE_AT(
      std::isfinite(element_spacing_m) && element_spacing_m >= 0.0, "waveform", InvalidInput::kNoIndex, "element_spacing_m",
                     "must be >= 0 (0 = one wavelength), got " << element_spacing_m);
  require_memory(8.0 * samples_per_chirp * chirps_per_frame * elements(), "waveform", "samples_per_chirp",
                 "a frame of tx * rx * chirps_per_frame * samples_per_chirp complex samples");
  const double sampled_s = samples_per_chirp / sample_rate_hz;
  FMCWNET_REQUIRE_AT(sampled_s <= chirp_s * (1.0 + 1e-9), "waveform", InvalidInput::kNoIndex, "samples_per_chirp",
                     "samples_per_chirp / sample_rate_hz = "
                      << sampled_s << " s exceeds waveform.chirp_s (" << chirp_s << " s)");
  FMCWNET_REQUIRE_AT(carrier_hz > bandwidth_hz, "waveform", InvalidInput::kNoIndex, "bandwidth_hz",
                     "value " << bandwidth_hz << " must be below waveform.carrier_hz ("
                                                 << carrier_hz << ")");
  if (stated_field_of_view_rad) {  // |d sin(phi) / lambda| < 1/2 over the stated field of view
    const double fov = *stated_field_of_view_rad;
    FMCWNET_REQUIRE_AT(std::isfinite(fov) && fov > 0.0 && fov <= 0.5 * kPi, "waveform", InvalidInput::kNoIndex, "stated_field_of_view_deg",
                     "must be in (0, 90] deg, got " << rad_to_deg(fov));
    FMCWNET_REQUIRE_AT(elements() < 2 || fov <= field_of_view_rad() * (1.0 + 1e-12), "waveform", InvalidInput::kNoIndex, "element_spacing_m",
                     "("
                        << spacing_m() << " m) makes the stated field of view +-" << rad_to_deg(fov)
                        << " deg ambiguous: the unambiguous one is +-"
                        << rad_to_deg(field_of_view_rad()) << " deg");
  }
  if (required_max_range_m) {
    const double r = *required_max_range_m;
    FMCWNET_REQUIRE_AT(std::isfinite(r) && r > 0.0, "waveform", InvalidInput::kNoIndex, "required_max_range_m",
                     "must be positive, got " << r);
    FMCWNET_REQUIRE_AT(r <= max_range_m(), "waveform", InvalidInput::kNoIndex, "sample_rate_hz",
                     "("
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
