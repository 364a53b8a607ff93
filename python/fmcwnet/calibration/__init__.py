"""Network north calibration with a friend drone (Nowak et al. 2019).

Read the inputs, calibrate, write the corrections::

    from fmcwnet.calibration import read_sites, read_plots, calibrate_batch
    sites = read_sites("SITES.csv")
    plots = read_plots("PLOTS.csv", sites)
    result = calibrate_batch(sites, plots)    # BatchCalibration: bias_rad, std_rad, crb_rad, ...
    print(result.format_table())              # calibrate(sites, plots): the paper's per-epoch method

SI units inside (m, s, rad); degrees only in files and in names that say so. The heavy work runs
in the C++ core (``fmcwnet._core``); :mod:`fmcwnet.calibration.reference` is an independent numpy
implementation of the printed equations (tests, benchmark); :mod:`fmcwnet.calibration.plotting`
draws the figures (matplotlib, imported only when used).
"""

from .flight import (PAPER_MAX_BIAS_DEG, PAPER_SCAN_RATES_HZ, PAPER_SIGMA_AZIMUTH_DEG, PAPER_SIGMA_RANGE_M,
                     SimulatedFlight, draw_scenario, load_layout, read_truth, simulate_flight, write_flight)
from .batch_solve import FIT_TERMS, BatchCalibration, calibrate_batch, make_batch_options, parse_fit
from .io import DroneTrack, Plots, Sites, read_drone_track, read_plots, read_sites, write_json, write_plots, write_sites
from .fault_study import FaultStudy, fault_study
from .montecarlo import ErrorStats, MonteCarloReport, PaperStudy, montecarlo_report, paper_study
from .solve import Calibration, apply_corrections, calibrate, make_options
from .route_planning import (RouteEvaluation, RoutePlan, evaluate_route, load_route, plan_route, shortest_plan,
                             write_route)

__all__ = [
    "Sites", "Plots", "read_sites", "read_plots", "write_sites", "write_plots", "write_json",
    "Calibration", "calibrate", "apply_corrections", "make_options",
    "DroneTrack", "read_drone_track", "BatchCalibration", "calibrate_batch", "make_batch_options", "parse_fit",
    "FIT_TERMS",
    "load_layout", "draw_scenario", "SimulatedFlight", "simulate_flight", "write_flight", "read_truth",
    "PAPER_SCAN_RATES_HZ", "PAPER_SIGMA_RANGE_M", "PAPER_SIGMA_AZIMUTH_DEG", "PAPER_MAX_BIAS_DEG",
    "ErrorStats", "MonteCarloReport", "montecarlo_report",
    "PaperStudy", "paper_study", "FaultStudy", "fault_study",
    "RoutePlan", "RouteEvaluation", "plan_route", "shortest_plan", "evaluate_route", "load_route", "write_route",
]
