#pragma once
// The library version. FMCWNET_VERSION_* (fmcwnet/version_number.hpp, generated from
// CMakeLists.txt) are the version of the headers compiled against; version() is that of the library
// linked.
#include "fmcwnet/version_number.hpp"

namespace fmcwnet {
// The library version, "MAJOR.MINOR.PATCH".
const char* version();
}  // namespace fmcwnet
