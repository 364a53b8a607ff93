// A tiny downstream program built against the installed fmcwnet package.
#include <fmcwnet/fmcwnet.hpp>

#include <cmath>
#include <cstdio>

int main() {
  const double w = fmcwnet::wrap_angle(3.0 * M_PI);
  std::printf("fmcwnet %s, wrap(3pi) = %.6f\n", fmcwnet::version(), w);
  return std::abs(w - M_PI) < 1e-12 ? 0 : 1;
}
