#pragma once
// Shared foundations: error policy, angles, seeded randomness, version.
#include "fmcwnet/core/angles.hpp"
#include "fmcwnet/core/error.hpp"
#include "fmcwnet/core/limits.hpp"
#include "fmcwnet/core/random.hpp"
#include "fmcwnet/core/version.hpp"
