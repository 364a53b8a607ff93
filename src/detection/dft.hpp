#pragma once
// Batched complex DFTs through FFTW with cached plans. FFTW's planner is not thread-safe, so every
// FFTW plan of the library is made here, under one mutex; executing a cached plan is thread-safe.
// Plans use FFTW_ESTIMATE: deterministic (the same plan, hence the same bits, in every run).

#include <complex>
#include <vector>

namespace fmcwnet::detection {

enum class DftDirection {
  kForward,  // X[k] = sum_n x[n] exp(-j 2 pi k n / n_total)
  kInverse,  // x[n] = sum_k X[k] exp(+j 2 pi k n / n_total), unnormalized
};

// In place: `howmany` sequences of length n; element i of sequence b sits at data[b * dist + i *
// stride].
void dft_batch(std::complex<double>* data, int n, int howmany, int stride, int dist,
               DftDirection dir);

// Out of place, `in` to `out` (same layout, arrays apart; `in` may be overwritten): FFTW's in-place
// plans of some lengths (2560 = 20 x 128) buffer through an allocation at every execution, its
// out-of-place plans of the same algorithm do not (the same bits).
void dft_batch(const std::complex<double>* in, std::complex<double>* out, int n, int howmany,
               int stride, int dist, DftDirection dir);

// In place: a contiguous row-major array of the given shape (rank 1 to 3), all axes transformed.
void dft_nd(std::complex<double>* data, const std::vector<int>& shape, DftDirection dir);

}  // namespace fmcwnet::detection
