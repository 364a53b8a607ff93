#include "fmcwnet/core/version.hpp"

namespace fmcwnet {
const char* version() { return "0.1.0"; }
}  // namespace fmcwnet
