#pragma once
// Everything: include this, or one concept's umbrella header.
#include "fmcwnet/calibration.hpp"
#include "fmcwnet/core.hpp"
#include "fmcwnet/detection.hpp"
#include "fmcwnet/tracking.hpp"
