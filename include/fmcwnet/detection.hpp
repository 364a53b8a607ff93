#pragma once
// FMCW drone detection (Choi et al. 2018).
#include "fmcwnet/core.hpp"
