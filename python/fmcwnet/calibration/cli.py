"""Subcommands of network calibration: ``calibrate``, ``simulate-flight``, ``montecarlo``.

Forms (scripts rely on them; docs/calibration.md)::

    fmcwnet calibrate SITES.csv PLOTS.csv [-o corrections.json] [--plot report.png]
                      [--assumed-elevation-deg E | --drone-height-m H] [--truth truth.json]
    fmcwnet simulate-flight --layout triangle|square|FILE.json [--seed N] -o DIR
    fmcwnet montecarlo --layout triangle|square [--runs N] [--seed N] [--threads T] [-o DIR]
"""

from __future__ import annotations

import argparse
import math
import time
from pathlib import Path

from ..errors import InputError
from ..tables import ensure_output_path

__all__ = ["register"]


def register(sub: "argparse._SubParsersAction") -> None:
    """Add this concept's subcommands to the ``fmcwnet`` parser."""
    p = sub.add_parser("calibrate", help="north calibration of a radar network from a friend-drone flight",
                       description="Estimate each radar's constant azimuth error from plots of a friend drone "
                                   "(Nowak et al. 2019) and print the corrections.")
    p.add_argument("sites", metavar="SITES.csv", help="radar,lat_deg,lon_deg,height_m or radar,east_m,north_m,up_m")
    p.add_argument("plots", metavar="PLOTS.csv", help="time_s,radar,range_m,azimuth_deg[,elevation_deg]")
    p.add_argument("-o", "--output", metavar="corrections.json", help="write the corrections here")
    p.add_argument("--plot", metavar="report.png", help="write the report figure here")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--assumed-elevation-deg", metavar="E", type=float,
                   help="elevation for plots without one (default 5, half the beam width)")
    g.add_argument("--drone-height-m", metavar="H", type=float,
                   help="known drone height in the sites' vertical datum (ellipsoidal for lat/lon sites, "
                        "the up coordinate for ENU sites)")
    p.add_argument("--truth", metavar="truth.json", help="a simulated flight's truth: print the estimate against it")
    p.set_defaults(func=_calibrate)

    p = sub.add_parser("simulate-flight", help="simulate a calibration flight (plots in the real-data format)",
                       description="Simulate a friend-drone calibration flight over a radar layout (Nowak et al. "
                                   "2019, section 3); write sites.csv, plots.csv and truth.json.")
    p.add_argument("--layout", required=True, metavar="triangle|square|FILE.json")
    p.add_argument("--seed", type=int, default=1, metavar="N")
    p.add_argument("-o", "--output", required=True, metavar="DIR")
    p.set_defaults(func=_simulate_flight)

    p = sub.add_parser("montecarlo", help="the paper's Monte Carlo study (Tables 1-2, Figures 8-14)",
                       description="Many simulated calibrations with noise, scan rates and initial errors drawn as "
                                   "in Nowak et al. 2019, section 3; prints Tables 1 and 2.")
    p.add_argument("--layout", required=True, metavar="triangle|square", help="a built-in layout (or a layout JSON file)")
    p.add_argument("--runs", type=int, default=95000, metavar="N", help="default 95000, as the paper")
    p.add_argument("--seed", type=int, default=1, metavar="N")
    p.add_argument("--threads", type=int, default=0, metavar="T", help="0 = all cores")
    p.add_argument("-o", "--output", metavar="DIR", help="write summary.json and the histograms here")
    p.set_defaults(func=_montecarlo)


def _calibrate(args: argparse.Namespace) -> int:
    from .flight import read_truth
    from .io import read_plots, read_sites, write_json
    from .solve import calibrate

    elevation = None
    if args.assumed_elevation_deg is not None:
        e = args.assumed_elevation_deg
        if not (math.isfinite(e) and 0.0 <= e < 90.0):
            raise InputError(f"must be in [0, 90), got {e:g}", field="--assumed-elevation-deg")
        elevation = math.radians(e)
    if args.drone_height_m is not None and not math.isfinite(args.drone_height_m):
        raise InputError(f"must be finite, got {args.drone_height_m:g}", field="--drone-height-m")
    inputs = [args.sites, args.plots, args.truth]
    for out in (args.output, args.plot):  # refuse before the work, not after it
        if out is not None:
            ensure_output_path(out, inputs)
    sites = read_sites(args.sites)
    plots = read_plots(args.plots, sites)
    truth = read_truth(args.truth, sites.radar) if args.truth else None
    result = calibrate(sites, plots, assumed_elevation_rad=elevation, drone_height_m=args.drone_height_m)
    print(result.format_table(None if truth is None else truth["bias_rad"]))
    if args.output:
        print(f"wrote {write_json(args.output, result.to_dict(), inputs)}")
    if args.plot:
        from .plotting import report_figure

        print(f"wrote {report_figure(args.plot, sites, result, plots, truth, inputs)}")
    return 0


def _simulate_flight(args: argparse.Namespace) -> int:
    from .flight import simulate_flight, write_flight

    if args.seed < 0:
        raise InputError(f"must be >= 0, got {args.seed}", field="--seed")
    flight = simulate_flight(args.layout, args.seed)
    paths = write_flight(args.output, flight, [args.layout])
    layout = flight.scenario.layout
    print(f"simulated layout {layout.name} (seed {args.seed}): {len(layout.radar_ids)} radars, "
          f"{flight.data['time_s'].size} plots, route {layout.route_length_m:.0f} m in {layout.duration_s:.0f} s")
    for p in paths:
        print(f"wrote {p}")
    return 0


def _montecarlo(args: argparse.Namespace) -> int:
    from .. import _core
    from .flight import load_layout
    from .io import write_json
    from .montecarlo import montecarlo_report

    if args.runs < 1:
        raise InputError(f"must be >= 1, got {args.runs}", field="--runs")
    if args.threads < 0:
        raise InputError(f"must be >= 0 (0 = all cores), got {args.threads}", field="--threads")
    if args.seed < 0:
        raise InputError(f"must be >= 0, got {args.seed}", field="--seed")
    layout, _ = load_layout(args.layout)
    start = time.perf_counter()
    result = _core.montecarlo(layout, args.runs, args.seed, args.threads)
    elapsed = time.perf_counter() - start
    report = montecarlo_report(result, elapsed)
    print(report.format_tables())
    if args.output:
        from .plotting import montecarlo_figures

        out = Path(args.output)
        print(f"wrote {write_json(out / 'summary.json', report.to_dict(), [args.layout])}")
        for p in montecarlo_figures(out, result):
            print(f"wrote {p}")
    return 0
