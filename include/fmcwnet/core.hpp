#pragma once
// Shared foundations: error policy, angles, deterministic parallelism, seeded randomness.
#include "fmcwnet/core/angles.hpp"
#include "fmcwnet/core/error.hpp"
#include "fmcwnet/core/parallel.hpp"
#include "fmcwnet/core/random.hpp"
#include "fmcwnet/core/version.hpp"
