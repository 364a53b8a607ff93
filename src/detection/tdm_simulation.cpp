// TDM-MIMO frames from the single-transmitter simulator (conventions.md, "TDM-MIMO"): in the far
// field, transmitter t and receiver r act as one virtual element at x_v = -(t rx + r) d, so a
// virtual array receiving every TDM slot holds each transmitter's chirps at their true times.
#include <algorithm>

#include "fmcwnet/core/error.hpp"
#include "fmcwnet/detection/simulation.hpp"

namespace fmcwnet::detection {

SimulationResult simulate_tdm_frame(const Waveform& w, const SimulationOptions& o) {
  w.validate();
  FMCWNET_REQUIRE(w.tx >= 1, "waveform.tx must be at least 1, got " << w.tx);
  Waveform slots = w;  // one receive array of all virtual elements, a chirp every TDM slot
  slots.tx = 1;
  slots.rx = w.elements();
  slots.chirps_per_frame = w.chirps_per_frame * w.tx;
  slots.chirp_interval_s = w.slot_s();
  slots.stated_field_of_view_rad.reset();
  SimulationResult all = simulate_frame(slots, o);
  SimulationResult r;
  r.target_amplitudes = std::move(all.target_amplitudes);
  r.clutter_amplitudes = std::move(all.clutter_amplitudes);
  r.noise_power = all.noise_power;
  r.cube = CubeD(w.elements(), w.chirps_per_frame, w.samples_per_chirp);
  const auto N = static_cast<std::size_t>(w.samples_per_chirp);
  for (int v = 0; v < w.elements(); ++v) {
    const int t = v / w.rx;
    for (int p = 0; p < w.chirps_per_frame; ++p) {
      const auto* src = &all.cube(v, p * w.tx + t, 0);
      std::copy(src, src + N, &r.cube(v, p, 0));
    }
  }
  return r;
}

}  // namespace fmcwnet::detection
