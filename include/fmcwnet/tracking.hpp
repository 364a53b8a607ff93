#pragma once
// Per-radar tracking: constant-velocity Kalman filters, gating, GNN assignment, M-of-N logic.
#include "fmcwnet/core.hpp"
#include "fmcwnet/tracking/assignment.hpp"
#include "fmcwnet/tracking/tracker.hpp"
