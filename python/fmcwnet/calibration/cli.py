"""Subcommands of network calibration: ``calibrate``, ``simulate-flight``, ``montecarlo``, ``plan-route``.

Forms (scripts rely on them; docs/calibration.md, docs/route-planning.md)::

    fmcwnet calibrate SITES.csv PLOTS.csv [-o corrections.json] [--plot report.png]
                      [--method batch|paper] [--fit clock,range-bias|none] [--drone-track GNSS.csv]
                      [--site-sigma-m S]
                      [--assumed-elevation-deg E | --drone-height-m H] [--truth truth.json]
    fmcwnet simulate-flight --layout triangle|square|FILE.json [--seed N] -o DIR
    fmcwnet montecarlo --layout triangle|square|FILE.json [--faults realistic|none|LIST] [--runs N] [--seed N]
                       [--threads T] [--chunk-runs K] [--dask ADDRESS [--dask-timeout-s S]] [-o DIR]
    fmcwnet plan-route --sites SITES.csv [--max-length-m L] [--speed-mps V] [--height-m H] [-o DIR]
                       [--sigma-range-m S] [--sigma-azimuth-deg S] [--scan-rate-hz F] [--target-deg D]
                       [--min-radial-speed-mps V] [--min-distance-m D] [--turn-window-s S] [--detection-range-m R]
                       [--fit clock,range-bias|none] [--compare triangle|square|FILE.json|WAYPOINTS.csv]
                       [--shortest] [--dask ADDRESS [--dask-timeout-s S]]
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

from ..arguments import add_command, add_dask
from ..errors import InputError
from ..executors import check_dask_timeout
from ..limits import check_seed
from ..outputs import check_distinct, check_output, check_output_dir
from .route_planning.planner import MIN_RADIAL_SPEED_MPS
from .solve import DRONE_TRACK_SIGMA_M

__all__ = ["register"]

# plan-route's numeric settings: flag, default (None: the planner's), metavar, help.
_ROUTE_SETTINGS = (
    ("--max-length-m", 6700.0, "L", "flight length (default 6700: the paper's 11 min 10 s at 10 m/s)"),
    ("--speed-mps", 10.0, "V", "drone speed (default 10)"),
    ("--height-m", 20.0, "H", "drone height above the mean site height (default 20, the paper's)"),
    ("--detection-range-m", 2500.0, "R", "slant detection range of every radar (default 2500)"),
    ("--sigma-range-m", None, "S", "range noise where the sites give none (default 1.2, the paper's worst)"),
    ("--sigma-azimuth-deg", None, "S", "azimuth noise where the sites give none (default 1.4, the paper's worst)"),
    ("--scan-rate-hz", None, "F", "scan rate of every radar (default 0.5, the paper's slowest)"),
    ("--target-deg", 0.1, "D", "target for the worst radar's 1-sigma bias bound (default 0.1)"),
    ("--min-radial-speed-mps", MIN_RADIAL_SPEED_MPS, "V",
     f"lowest |radial speed| toward any radar outside the turns (default {MIN_RADIAL_SPEED_MPS:g})"),
    ("--min-distance-m", 100.0, "D", "closest approach (default 100)"),
    ("--turn-window-s", 5.0, "S", "radial speed not checked this long around a turn (default 5)"),
)


def register(sub: "argparse._SubParsersAction") -> None:
    """Add this concept's subcommands to the ``fmcwnet`` parser."""
    p = add_command(sub, "calibrate", _calibrate, "north calibration of a radar network from a friend-drone flight")
    p.add_argument("sites", metavar="SITES.csv", help="radar,lat_deg,lon_deg,height_m or radar,east_m,north_m,up_m")
    p.add_argument("plots", metavar="PLOTS.csv", help="time_s,radar,range_m,azimuth_deg[,elevation_deg]")
    p.add_argument("-o", "--output", metavar="corrections.json", help="write the corrections here")
    p.add_argument("--plot", metavar="report.png", help="write the report figure here")
    p.add_argument("--method", choices=("batch", "paper"), default="batch",
                   help="batch: one robust maximum-likelihood solve over every plot (default); paper: the "
                        "per-epoch method of Nowak et al. 2019")
    p.add_argument("--drone-track", metavar="GNSS.csv",
                   help="batch: the friend drone's GNSS log, time_s,lat_deg,lon_deg,height_m (or "
                        "time_s,east_m,north_m,up_m for ENU sites); clock offsets become absolute")
    p.add_argument("--drone-track-sigma-m", metavar="S", type=float,
                   help=f"batch: the GNSS log's horizontal accuracy, 1 sigma (up: twice it; default {DRONE_TRACK_SIGMA_M:g}, a drone's "
                        "single-frequency receiver ~1-2, RTK ~0.02): the clock offsets' precision follows it")
    p.add_argument("--fit", metavar="LIST",
                   help="batch: per-radar unknowns besides the bias, a comma list of clock,range-bias or none "
                        "(default clock,range-bias; clock with --assumed-elevation-deg, eq. (5), where a range "
                        "bias would absorb the elevation model's error)")
    p.add_argument("--site-sigma-m", metavar="S", type=float,
                   help="batch: the sites' east/north are known to S metres (e.g. 0.5 for SBAS); their offsets "
                        "are fitted under that prior and std/CRB include them (default 0: sites exact)")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--assumed-elevation-deg", metavar="E", type=float,
                   help="elevation for plots without one, eq. (5) (paper: default 5, half the beam width; "
                        "batch: default none, the drone height is estimated)")
    g.add_argument("--drone-height-m", metavar="H", type=float,
                   help="known drone height in the sites' vertical datum (ellipsoidal for lat/lon sites, "
                        "the up coordinate for ENU sites)")
    p.add_argument("--truth", metavar="truth.json", help="a simulated flight's truth: print the estimate against it")

    p = add_command(sub, "simulate-flight", _simulate_flight, "simulate a calibration flight (plots in the real-data format)")
    _add_study(p, "a built-in layout or a layout JSON file",
               "Monte Carlo run N: the same settings and noise as run N of `fmcwnet montecarlo` (default 1)")
    p.add_argument("-o", "--output", required=True, metavar="DIR")

    p = add_command(sub, "montecarlo", _montecarlo, "the paper's Monte Carlo study (Tables 1-2, Figures 8-14)")
    _add_study(p, "a built-in layout (or a layout JSON file)", "the study's seed: run r draws from Rng(N, r) (default 1)")
    p.add_argument("--faults", metavar="realistic|none|LIST",
                   help="fault study: 'realistic' (all), 'none' (the paper's error model) or a comma list of "
                        "clock,missed,false,height,site,range-bias")
    p.add_argument("--runs", type=int, metavar="N",
                   help=f"default {PAPER_RUNS} as the paper; with --faults {FAULT_RUNS} (a run costs ~0.1 s of one core)")
    p.add_argument("--threads", type=int, metavar="T",
                   help="threads per chunk, 0 = all cores (default here; 1 per chunk with --dask)")
    p.add_argument("--chunk-runs", type=int, metavar="K",
                   help="runs per chunk (default: one chunk here, 64 chunks with --dask)")
    add_dask(p, "the chunks")
    p.add_argument("-o", "--output", metavar="DIR", help="write summary.json and the figures here")

    p = add_command(sub, "plan-route", _plan_route, "plan the calibration route with the best worst-radar accuracy")
    p.add_argument("--sites", required=True, metavar="SITES.csv",
                   help="as for calibrate; optional columns sigma_range_m,sigma_azimuth_deg: each radar's noise")
    for flag, default, metavar, help in _ROUTE_SETTINGS:
        p.add_argument(flag, type=float, default=default, metavar=metavar, help=help)
    p.add_argument("--fit", default="clock,range-bias", metavar="clock,range-bias|none",
                   help="optional unknowns of the batch model in the bound (default both)")
    p.add_argument("--compare", metavar="ROUTE", help="a route to compare: triangle|square|FILE.json|WAYPOINTS.csv")
    p.add_argument("--shortest", action="store_true",
                   help="also plan the shortest flights reaching the target at 1 sigma and for 99 %% (slower)")
    p.add_argument("-o", "--output", metavar="DIR", help="write route.csv, route_plan.json and route.png here")
    add_dask(p, "the sweep")


def _add_study(p: argparse.ArgumentParser, layout_help: str, seed_help: str) -> None:
    """``--layout`` and ``--seed`` of the simulated studies (simulate-flight, montecarlo)."""
    p.add_argument("--layout", required=True, metavar="triangle|square|FILE.json", help=layout_help)
    p.add_argument("--seed", type=int, default=1, metavar="N", help=seed_help)


def _calibrate(args: argparse.Namespace) -> int:
    """Estimate each radar's constant azimuth error from plots of a friend drone (Nowak et al. 2019)
    and print the corrections."""
    from .flight import read_truth
    from .batch_solve import calibrate_batch, parse_fit
    from .io import read_drone_track, read_plots, read_sites, write_json
    from .solve import calibrate, check_calibration_flags

    if args.method == "paper":
        for flag, value in (("--drone-track", args.drone_track), ("--fit", args.fit),
                            ("--site-sigma-m", args.site_sigma_m), ("--drone-track-sigma-m", args.drone_track_sigma_m)):
            if value is not None:
                raise InputError("only with --method batch (the paper's method has no such model)", field=flag)
    fit = None if args.fit is None else parse_fit(args.fit)  # None: default_fit (clock only in eq. (5) mode)
    elevation = None if args.assumed_elevation_deg is None else math.radians(args.assumed_elevation_deg)
    site_sigma = 0.0 if args.site_sigma_m is None else args.site_sigma_m
    # The options' own checks (the core's, once) before reading anything: errors name the flag.
    check_calibration_flags(args.method, elevation, args.drone_height_m, site_sigma, args.drone_track_sigma_m,
                            args.drone_track)
    inputs = [args.sites, args.plots, args.truth, args.drone_track]
    check_distinct([("-o", args.output), ("--plot", args.plot)])
    if args.output is not None:  # refuse before the work, writing nothing
        check_output(args.output, inputs, field="-o")
    if args.plot is not None:
        check_output(args.plot, inputs, field="--plot", figure=True)
    sites = read_sites(args.sites)
    plots = read_plots(args.plots, sites)
    track = read_drone_track(args.drone_track, sites) if args.drone_track else None
    truth = read_truth(args.truth, sites.radar) if args.truth else None
    if args.method == "paper":
        result = calibrate(sites, plots, assumed_elevation_rad=elevation, drone_height_m=args.drone_height_m)
    else:
        result = calibrate_batch(sites, plots, drone_track=track, fit=fit, assumed_elevation_rad=elevation,
                                 drone_height_m=args.drone_height_m, site_sigma_m=site_sigma,
                                 track_sigma_m=args.drone_track_sigma_m)
    print(result.format_table(None if truth is None else truth["bias_rad"]))
    for w in result.warnings:  # also on stderr: a failed assumption must not pass unseen in a pipe
        print(f"fmcwnet calibrate: warning: {w}", file=sys.stderr)
    if args.output:
        print(f"wrote {write_json(args.output, result.to_dict(), inputs)}")
    if args.plot:
        from .plotting import report_figure

        print(f"wrote {report_figure(args.plot, sites, result, plots, truth, inputs)}")
    return 0


def _simulate_flight(args: argparse.Namespace) -> int:
    """Simulate a friend-drone calibration flight over a radar layout (Nowak et al. 2019, section
    3); write sites.csv, plots.csv and truth.json."""
    from .flight import FLIGHT_FILES, simulate_flight, write_flight

    check_seed(args.seed)
    check_output_dir(args.output, FLIGHT_FILES, [args.layout], field="-o")  # before the work
    flight = simulate_flight(args.layout, args.seed)
    paths = write_flight(args.output, flight, [args.layout])
    layout = flight.scenario.layout
    print(f"simulated layout {layout.name} (seed {args.seed}): {len(layout.radar_ids)} radars, "
          f"{flight.data['time_s'].size} plots, route {layout.route_length_m:.0f} m in {layout.duration_s:.0f} s")
    for p in paths:
        print(f"wrote {p}")
    return 0


# The fault study's default runs: one run (simulation, paper's method, batch solve, bound) costs
# 37-42 ms of one core (48-53 runs/s on 2 idle threads), so 10,000 runs take 3-3.5 min on 2 cores
# while resolving a 99th percentile by the ~100 runs beyond it.
FAULT_RUNS = 10000
PAPER_RUNS = 95000  # the paper's study (section 3)


def _montecarlo(args: argparse.Namespace) -> int:
    """Many simulated calibrations with noise, scan rates and initial errors drawn as in Nowak et
    al. 2019, section 3; prints Tables 1 and 2. With --faults: the realistic-fault study, paper's
    method and batch solve side by side on the same runs (docs/calibration-batch.md)."""
    from .. import _core
    from ..executors import executor_for
    from .io import write_json
    from .fault_figures import FAULT_FIGURE
    from .montecarlo import check_chunking, check_study_budget, layout_data, montecarlo_report, paper_study
    from .plotting import MONTECARLO_FIGURES

    runs = args.runs if args.runs is not None else FAULT_RUNS if args.faults is not None else PAPER_RUNS
    chunks = dict(seed=args.seed, threads=args.threads, chunk_runs=args.chunk_runs)
    check_chunking(runs, **chunks)
    check_dask_timeout(args.dask_timeout_s)
    if args.faults is not None:
        try:
            _core.parse_faults(args.faults)
        except InputError as exc:
            raise InputError(exc.reason, field="--faults") from None
    layout = layout_data(args.layout)  # checks the layout before connecting anywhere
    check_study_budget(layout, runs)  # every chunk together, before a cluster is asked
    out = Path(args.output) if args.output else None
    if out is not None:  # refuse the outputs before the study, writing nothing
        names = ("summary.json", FAULT_FIGURE) if args.faults is not None else ("summary.json", *MONTECARLO_FIGURES)
        check_output_dir(out, names, [args.layout], field="-o")
    with executor_for(args.dask, timeout_s=args.dask_timeout_s) as executor:
        if args.faults is not None:
            from .fault_study import fault_study

            study = fault_study(_core.Layout(*layout), runs, faults=args.faults, executor=executor, **chunks)
        else:
            result = paper_study(_core.Layout(*layout), runs, executor=executor, **chunks)
    if args.faults is not None:
        print(study.format_table())
        if out is not None:
            from .fault_figures import fault_figure  # matplotlib: only when writing

            print(f"wrote {write_json(out / 'summary.json', study.to_dict(), [args.layout])}")
            print(f"wrote {fault_figure(out / FAULT_FIGURE, study, [args.layout])}")
        return 0
    report = montecarlo_report(result, result.elapsed_s)
    print(report.format_tables())
    if out is not None:
        from .plotting import montecarlo_figures

        print(f"wrote {write_json(out / 'summary.json', report.to_dict(), [args.layout])}")
        for p in montecarlo_figures(out, result):
            print(f"wrote {p}")
    return 0


def _plan_route(args: argparse.Namespace) -> int:
    """Choose a calibration route minimizing the worst radar's bias Cramer-Rao bound for a flight
    length, within the common coverage and without low radial speed (Nowak 2019, section 3
    criteria); print the accuracy per radar, the flight time and the flight time to a target
    accuracy (docs/route-planning.md)."""
    from ..executors import executor_for
    from .batch_solve import parse_fit
    from .io import read_sites
    from .route_planning import (P99_SIGMAS, check_route_output, check_settings, load_route, plan_route,
                                 shortest_plan, write_route)

    check_dask_timeout(args.dask_timeout_s)
    fit = parse_fit(args.fit)
    sites = read_sites(args.sites)
    compare = load_route(args.compare) if args.compare else (None, None)
    settings = dict(max_length_m=args.max_length_m, speed_mps=args.speed_mps, height_m=args.height_m,
                    detection_range_m=args.detection_range_m, sigma_range_m=args.sigma_range_m,
                    sigma_azimuth_rad=None if args.sigma_azimuth_deg is None else math.radians(args.sigma_azimuth_deg),
                    scan_rate_hz=args.scan_rate_hz, target_rad=math.radians(args.target_deg),
                    min_radial_speed_mps=args.min_radial_speed_mps, min_distance_m=args.min_distance_m,
                    turn_window_s=args.turn_window_s, fit=fit)
    check_settings(sites, **settings)  # every argument before connecting to a cluster, and before the work
    if args.output:
        check_route_output(args.output, [args.sites, args.compare])
    with executor_for(args.dask, timeout_s=args.dask_timeout_s) as executor:
        plan = plan_route(sites, compare_en_m=compare[1], compare_name=compare[0] or "compare", executor=executor,
                          **settings)
        shortest = [(what, k, shortest_plan(sites, sigmas=k, start=plan, compare_en_m=compare[1],
                                            compare_name=compare[0] or "compare", executor=executor, **settings))
                    for what, k in (("1 sigma", 1.0), ("99 %", P99_SIGMAS))] if args.shortest else []
    print(plan.format_report())
    for what, k, short in shortest:
        versus = ""
        if short.compare is not None:
            flown = short.compare.flown_to_target_s if k == 1.0 else short.compare.flown_to_target_p99_s
            versus = f"; {short.compare.name} flown: {flown / 60:.1f} min"
        print(f"shortest planned flight for {args.target_deg:g} deg ({what}): {short.duration_s / 60:.1f} min "
              f"({short.route.length_m:.0f} m, {short.family}, worst bound "
              f"{math.degrees(short.route.worst_crb_rad):.4f} deg){versus}; its waypoints: --max-length-m "
              f"{short.route.length_m:.0f}")
    if args.output:
        for p in write_route(args.output, plan, [args.sites, args.compare]):
            print(f"wrote {p}")
    return 0
