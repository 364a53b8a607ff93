#include "fmcwnet/core/version.hpp"

namespace fmcwnet {
const char* version() {
  return FMCWNET_VERSION_STRING;
}
}  // namespace fmcwnet
