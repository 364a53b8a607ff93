#include "detection/dft.hpp"

#include <fftw3.h>

#include <map>
#include <mutex>
#include <tuple>

#include "fmcwnet/core/error.hpp"

namespace fmcwnet::detection {
namespace {

// (shape..., howmany, stride, dist, sign, alignment class, in place); shape padded with 0 to
// rank 3.
using PlanKey = std::tuple<int, int, int, int, int, int, int, int, int>;

class PlanCache {
 public:
  ~PlanCache() {
    for (auto& kv : plans_) fftw_destroy_plan(kv.second);
  }
  // The plan for this layout, made on a scratch buffer (FFTW_ESTIMATE does not touch it, but the
  // planner needs an array of the right alignment and in-place-ness).
  // (Out of place: `in` and `out` apart; FFTW_ESTIMATE plans touch neither.)
  fftw_plan get(const int* shape, int rank, int howmany, int stride, int dist, int sign,
                const std::complex<double>* in, std::complex<double>* out) {
    auto* data = const_cast<std::complex<double>*>(in);
    const int aligned = fftw_alignment_of(reinterpret_cast<double*>(data)) == 0 &&
                                fftw_alignment_of(reinterpret_cast<double*>(out)) == 0
                            ? 1
                            : 0;
    const int in_place = in == out ? 1 : 0;
    int dims[3] = {0, 0, 0};
    for (int i = 0; i < rank; ++i) dims[i] = shape[i];
    const PlanKey key{dims[0], dims[1], dims[2], howmany, stride, dist, sign, aligned, in_place};
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = plans_.find(key);
    if (it != plans_.end()) return it->second;
    unsigned flags = FFTW_ESTIMATE;
    if (!aligned) flags |= FFTW_UNALIGNED;
    auto* src = reinterpret_cast<fftw_complex*>(data);  // ESTIMATE plans never write the arrays
    auto* dst = reinterpret_cast<fftw_complex*>(out);
    const fftw_plan plan = fftw_plan_many_dft(rank, shape, howmany, src, nullptr, stride, dist, dst,
                                              nullptr, stride, dist, sign, flags);
    FMCWNET_REQUIRE(plan != nullptr, "FFTW could not plan a DFT of this layout");
    plans_.emplace(key, plan);
    return plan;
  }

 private:
  std::mutex mutex_;
  std::map<PlanKey, fftw_plan> plans_;
};

PlanCache& cache() {
  static PlanCache c;
  return c;
}

// No allocation once the plan exists (the host's per-frame path), bar the buffered in-place
// plans of dft_batch's out-of-place note.
void execute(const int* shape, int rank, int howmany, int stride, int dist, DftDirection dir,
             const std::complex<double>* in, std::complex<double>* out) {
  const int sign = dir == DftDirection::kForward ? FFTW_FORWARD : FFTW_BACKWARD;
  fftw_plan plan = cache().get(shape, rank, howmany, stride, dist, sign, in, out);
  auto* src = reinterpret_cast<fftw_complex*>(const_cast<std::complex<double>*>(in));
  fftw_execute_dft(plan, src, reinterpret_cast<fftw_complex*>(out));  // new-array: thread-safe
}

}  // namespace

void dft_batch(std::complex<double>* data, int n, int howmany, int stride, int dist,
               DftDirection dir) {
  FMCWNET_REQUIRE(n >= 1 && howmany >= 1 && stride >= 1 && dist >= 0,
                  "dft_batch: invalid layout n=" << n << " howmany=" << howmany);
  execute(&n, 1, howmany, stride, dist, dir, data, data);
}

void dft_batch(const std::complex<double>* in, std::complex<double>* out, int n, int howmany,
               int stride, int dist, DftDirection dir) {
  FMCWNET_REQUIRE(n >= 1 && howmany >= 1 && stride >= 1 && dist >= 0,
                  "dft_batch: invalid layout n=" << n << " howmany=" << howmany);
  FMCWNET_REQUIRE(in != out, "dft_batch: out of place needs two arrays");
  execute(&n, 1, howmany, stride, dist, dir, in, out);
}

void dft_nd(std::complex<double>* data, const std::vector<int>& shape, DftDirection dir) {
  FMCWNET_REQUIRE(!shape.empty() && shape.size() <= 3,
                  "dft_nd: rank must be 1 to 3, got " << shape.size());
  int total = 1;
  for (int s : shape) {
    FMCWNET_REQUIRE(s >= 1, "dft_nd: every axis must have at least one sample, got " << s);
    total *= s;
  }
  execute(shape.data(), static_cast<int>(shape.size()), 1, 1, total, dir, data, data);
}

}  // namespace fmcwnet::detection
