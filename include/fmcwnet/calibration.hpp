#pragma once
// Network north calibration (Nowak et al. 2019).
#include "fmcwnet/core.hpp"
#include "fmcwnet/calibration/types.hpp"
#include "fmcwnet/calibration/checks.hpp"
#include "fmcwnet/calibration/geodesy.hpp"
#include "fmcwnet/calibration/epoch_solver.hpp"
#include "fmcwnet/calibration/calibrate.hpp"
#include "fmcwnet/calibration/layout.hpp"
#include "fmcwnet/calibration/simulate.hpp"
#include "fmcwnet/calibration/montecarlo.hpp"
#include "fmcwnet/calibration/batch.hpp"
#include "fmcwnet/calibration/faults_montecarlo.hpp"
