#pragma once

namespace fmcwnet {
// The library version, "MAJOR.MINOR.PATCH".
const char* version();
}  // namespace fmcwnet
