#pragma once
// De-chirp at complex baseband and the frame simulator (Choi 2018, eqs. (1)-(5); corrected beat
// model of docs/conventions.md: y = tx * conj(rx), elements at x_l = -l*d, positive azimuth toward
// element 0, receding = positive slow-time frequency).

#include <complex>
#include <cstdint>
#include <optional>
#include <vector>

#include "fmcwnet/detection/cube.hpp"
#include "fmcwnet/detection/waveform.hpp"

namespace fmcwnet::detection {

// One point scatterer. Its beat amplitude a (y = a * exp(j*2*pi*(...)), docs/conventions.md) has
// magnitude `amplitude` when given, else sqrt(noise_power * 10^(snr_db/10)) (SNR per sample per
// element), and phase `phase_rad` when given, else a seeded uniform draw.
struct Scatterer {
  double range_m = 100.0;
  double azimuth_rad = 0.0;          // positive toward the side of element 0
  double radial_velocity_mps = 0.0;  // positive = receding
  double snr_db = 20.0;
  std::optional<double> amplitude;  // linear beat amplitude; overrides snr_db
  std::optional<double> phase_rad;  // beat phase at (l, p, n) = (0, 0, 0) of the analytic model
};

// A point target given by the four numbers the paper's experiments list (SI: azimuth in rad).
inline Scatterer point_target(double range_m, double azimuth_rad, double radial_velocity_mps,
                              double snr_db) {
  Scatterer s;
  s.range_m = range_m;
  s.azimuth_rad = azimuth_rad;
  s.radial_velocity_mps = radial_velocity_mps;
  s.snr_db = snr_db;
  return s;
}

// Complex-baseband transmitted chirp of one ramp, tx[n] = exp(j pi S (n T_s)^2) (eq. (1) with the
// slope in Hz/s, erratum), n = 0..N-1.
std::vector<std::complex<double>> transmit_chirp(const Waveform& waveform);

// Complex-baseband echo of chirp p on element l: rx(t) = alpha * tx(t - tau) * exp(-j 2 pi f_c tau)
// with the exact, time-varying delay tau = 2 (R + v (p T_PRI + t)) / c + l d sin(phi) / c
// (eqs. (2), (4); the echo carries the Doppler shift through tau(t)), t = n T_s, n = 0..N-1.
// alpha = conj(a) exp(j 2 pi (f_c tau0 - S tau0^2 / 2)), tau0 = 2 R / c, so that de-chirping gives
// the beat amplitude a at (l, p, n) = (0, 0, 0).
std::vector<std::complex<double>> echo_chirp(const Waveform& waveform, const Scatterer& s,
                                             std::complex<double> beat_amplitude, int element,
                                             int chirp);

// De-chirp (eq. (3), conventions): y[n] = tx[n] * conj(rx[n]). Sizes must match.
std::vector<std::complex<double>> dechirp(const std::vector<std::complex<double>>& tx,
                                          const std::vector<std::complex<double>>& rx);

struct SimulationOptions {
  std::vector<Scatterer> targets;
  std::vector<Scatterer> clutter;        // stationary returns: radial_velocity_mps must be 0
  std::optional<double> leakage_snr_db;  // Tx->Rx leakage: zero Doppler, own phase per element
  double leakage_range_m = 0.3;          // its (tiny) path length
  double leakage_drift_hz = 0.0;         // slow phase drift over the frame (oscillator, heat)
  double noise_power = 1.0;              // E|w|^2 per complex sample (the 0 dB of snr_db)
  bool noise = true;                     // false: noiseless (snr_db still scales amplitudes)
  int adc_bits = 0;                     // 0 = no quantization; 12 = the paper's ADC (section 5.3)
  double adc_full_scale = 0.0;          // clip level of I and Q; 0 = the frame's peak |I|, |Q|
  std::uint64_t seed = 1;               // phases from Rng(seed, 0), noise from Rng(seed, 1)
};

struct SimulationResult {
  CubeD cube;                                           // [L][P][N]; waveform.sampling kReal: Q = 0
  std::vector<std::complex<double>> target_amplitudes;  // beat amplitude a_k of each target
  std::vector<std::complex<double>> clutter_amplitudes;  // and of each clutter return
  double noise_power = 0.0;  // per complex sample (kReal: per I sample / 2)
};

// Simulates one frame of beat samples (L = waveform.elements(), P = chirps_per_frame, N =
// samples_per_chirp). waveform.sampling == kReal keeps only I = Re(y) (imaginary part zero).
// Every return follows waveform.model (tone_map.hpp; default: the exact de-chirped phase of a
// moving scatterer, range and velocity at the frame start).
SimulationResult simulate_frame(const Waveform& waveform, const SimulationOptions& options);

// A TDM-MIMO frame (waveform.tx > 1): the virtual array of tx * rx elements simulated as one
// receive array whose chirps come every slot_s(); virtual channel v = t * rx + r keeps only the
// chirps of transmitter t (slot t of every loop). The slot delay's Doppler phase is therefore in
// the data, as in a real TDM radar. simulate_frame calls this when tx > 1.
SimulationResult simulate_tdm_frame(const Waveform& waveform, const SimulationOptions& options);

// Element-wise cast, e.g. to the complex64 cube a 12-bit front end delivers.
template <typename To, typename From>
Cube<To> cube_cast(const Cube<From>& in) {
  Cube<To> out(in.L, in.P, in.N);
  for (std::size_t i = 0; i < in.data.size(); ++i) out.data[i] = std::complex<To>(in.data[i]);
  return out;
}

}  // namespace fmcwnet::detection
