#pragma once
// The zero-Doppler part of a frame removed in place: the mean over chirps of every (element,
// sample) (Choi 2018 section 6.1, corrected: docs/conventions.md). One rule for the clutter
// mitigation and the refinement's projected model.

#include <complex>

namespace fmcwnet::detection {

// data: [l][p][n], C order; the means summed in double. T = float or double.
template <typename T>
void remove_chirp_mean(std::complex<T>* data, int L, int P, int N);

}  // namespace fmcwnet::detection
