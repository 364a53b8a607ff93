#pragma once
// The zero-Doppler part of a frame removed in place: the mean over chirps of every (element,
// sample) (Choi 2018 section 6.1, corrected: docs/conventions.md). One rule for the clutter
// mitigation and the refinement's projected model.

#include <complex>

namespace fmcwnet::detection {

// in, out: [l][p][n], C order (out may be in where S = T); the means summed in double, on up to
// `threads` threads of the current pool (0 = all). (S, T) = (float, float), (float, double) or
// (double, double).
template <typename S, typename T>
void remove_chirp_mean(const std::complex<S>* in, std::complex<T>* out, int L, int P, int N,
                       int threads);

}  // namespace fmcwnet::detection
