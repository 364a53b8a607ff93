#pragma once
// Network north calibration (Nowak et al. 2019).
#include "fmcwnet/core.hpp"
