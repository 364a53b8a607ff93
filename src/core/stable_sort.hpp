#pragma once
// A stable sort in place, without the temporary buffer (a heap allocation per call) that
// std::stable_sort takes: insertion sort, for the short per-frame lists of the streaming path
// (CFAR peaks, MUSIC peaks, fits, detections). `before(a, b)`: a goes before b.
#include <cstddef>
#include <utility>
#include <vector>

namespace fmcwnet {

template <typename T, typename Before>
void stable_sort_in_place(std::vector<T>& v, Before before) {
  for (std::size_t i = 1; i < v.size(); ++i)
    for (std::size_t j = i; j > 0 && before(v[j], v[j - 1]); --j) std::swap(v[j], v[j - 1]);
}

}  // namespace fmcwnet
