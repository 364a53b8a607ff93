#pragma once
// Shared by the detection binding files: a MUSIC grid (Q, G, W) as a Python tuple.
#include <fmcwnet/detection/music_spectrum.hpp>

#include <tuple>

namespace fmcwnet::python {

using Triple = std::tuple<int, int, int>;

inline detection::Grid grid_of(const Triple& t) {
  detection::Grid g;
  g.Q = std::get<0>(t);
  g.G = std::get<1>(t);
  g.W = std::get<2>(t);
  return g;
}

inline Triple triple_of(const detection::Grid& g) {
  return {g.Q, g.G, g.W};
}

}  // namespace fmcwnet::python
