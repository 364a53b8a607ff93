#pragma once
// FMCW waveform and receive array (Choi 2018, section 2; corrected per docs/conventions.md).

#include <optional>
#include <string>

namespace fmcwnet::detection {

enum class Sampling { kComplex, kReal };

// Which terms of the exact de-chirped phase of a moving target the data hold (docs/conventions.md,
// "Beat signal"; docs/detection.md, "Signal model"). All on is the physics of raw data; switch a
// term off only for data already compensated for it. One model for the simulator, every
// estimator and the CRB: beat_cycles() in tone_map.hpp.
struct SignalModel {
  // The motion during each chirp: the Doppler shift adds f_v to the beat frequency (v f_0 / S of
  // range) and the delay grows within the chirp (eq. (5)'s gamma).
  bool range_doppler_coupling = true;
  // The motion from chirp to chirp in the beat frequency: the range follows R_0 + v t over the
  // frame (the fast-time tone drifts by 2 S v T_PRI / c per chirp).
  bool range_migration = true;
  // The slow-time (Doppler) and array phases advance at the instantaneous frequency of the echo,
  // f_0 + S (t_n - tau), on average near the sweep's centre f_0 + B / 2, not at carrier_hz.
  bool instantaneous_frequency = true;
};

struct Waveform {
  double carrier_hz = 24.025e9;  // f_0: the frequency at the start of the sweep
  double bandwidth_hz = 200e6;
  double chirp_s = 204.8e-6;         // T_sym, sampled part of the ramp
  double chirp_interval_s = 250e-6;  // T_PRI
  double sample_rate_hz = 12.5e6;    // f_s = 1/T_s
  int samples_per_chirp = 2560;      // N
  int chirps_per_frame = 64;         // P
  int rx = 2;                        // receivers
  // TDM-MIMO transmitters taking turns (conventions.md): the cube holds L = tx * rx virtual
  // channels v = t * rx + r at element_spacing_m; chirp_interval_s is the chirp loop (one chirp of
  // each transmitter), transmitter t's chirps start t * slot_s() into it.
  int tx = 1;
  double element_spacing_m = 0.0;    // d; 0 = one wavelength
  Sampling sampling = Sampling::kComplex;
  SignalModel model;  // the beat-signal model of this radar's data (default: the full physics)
  // Requirements the radar states; validate() rejects the waveform when it cannot meet them.
  std::optional<double>
      stated_field_of_view_rad;                // +- half-angle; must not exceed asin(lambda / 2d)
  std::optional<double> required_max_range_m;  // its beat frequency must fit the sample rate

  // Derived quantities (SI).
  double slope_hz_per_s() const {
    return bandwidth_hz / chirp_s;
  }  // S = B / T_sym (eq. (1) erratum)
  double wavelength_m() const;  // c / f_0 (carrier_hz: the start of the sweep)
  double spacing_m() const { return element_spacing_m > 0.0 ? element_spacing_m : wavelength_m(); }
  double sample_period_s() const { return 1.0 / sample_rate_hz; }
  double sampled_bandwidth_hz() const {
    return slope_hz_per_s() * samples_per_chirp / sample_rate_hz;
  }
  double range_resolution_m() const;       // c / (2 B_sampled)
  double max_range_m() const;              // beat frequency at f_s (complex) or f_s/2 (real)
  double velocity_resolution_mps() const;  // lambda / (2 P T_PRI)
  double max_velocity_mps() const;         // +- lambda / (4 T_PRI)
  double field_of_view_rad() const;        // +- asin(lambda / (2 d))
  double frame_duration_s() const { return chirps_per_frame * chirp_interval_s; }
  int elements() const { return tx * rx; }                // L, virtual channels of the cube
  double slot_s() const { return chirp_interval_s / tx; }  // one transmitter's TDM slot

  // Throws InvalidInput naming the field when the combination is not a valid radar.
  void validate() const;
};

// The paper's radar: 24.025-24.225 GHz, 12.5 MHz ADC, two elements spaced lambda (+-30 deg).
// Chirp timing (unstated in the paper) chosen so that 1.5 km fits: see docs/detection.md. States
// the +-30 deg field of view and the 1.5 km range it must meet.
Waveform choi2018_waveform();

}  // namespace fmcwnet::detection
