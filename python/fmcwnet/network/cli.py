"""Command line of the network: ``simulate-network`` and ``network`` (docs/network.md)."""

from __future__ import annotations

import argparse
import math
import time
from pathlib import Path

from ..arguments import add_command, add_dask
from ..calibration.solve import DRONE_TRACK_SIGMA_M
from ..errors import InputError
from ..streaming.frames import METHODS
from .simulate import GNSS_SIGMA_M

__all__ = ["register"]

DEFAULT_RADAR = "network"  # the bundled preset (detection.radar.preset_path)


def register(sub: "argparse._SubParsersAction") -> None:
    p = add_command(sub, "simulate-network", _simulate_network, "simulate every radar's recording of a network (HDF5, int16)")
    p.add_argument("--layout", required=True, metavar="L", help="triangle|square|LAYOUT.json")
    p.add_argument("--duration-s", type=float, metavar="T", help="recording length (default: the friend's route)")
    p.add_argument("--frame-period-s", type=float, default=0.5, metavar="P", help="frame period (default 0.5)")
    p.add_argument("--intruders", type=int, default=2, metavar="N", help="intruder drones (default 2)")
    p.add_argument("--seed", type=int, default=1, metavar="S", help="random seed (default 1)")
    p.add_argument("--gnss-sigma-m", type=float, metavar="S",
                   help=f"the friend's GNSS log: horizontal noise, up twice it (default {GNSS_SIGMA_M:g}; ~0.02 for RTK)")
    p.add_argument("--radar", metavar="RADAR.json",
                   help="every radar's preset (default: the bundled network preset, data/radars/network.json)")
    p.add_argument("-o", "--output", required=True, metavar="DIR")

    p = add_command(sub, "network", _network, "recordings -> plots -> calibration -> one fused air picture")
    p.add_argument("directory", metavar="DIR", help="sites.csv (with heading_deg) and <radar>.h5 per radar")
    p.add_argument("-o", "--output", required=True, metavar="OUT")
    p.add_argument("--drone-track", metavar="GNSS.csv", help="the friend drone's own GNSS log (time_s + the sites' "
                                                             "coordinates): identifies its plots, absolute clocks")
    p.add_argument("--drone-track-sigma-m", metavar="S", type=float,
                   help=f"the GNSS log's horizontal accuracy, 1 sigma (up: twice it; default {DRONE_TRACK_SIGMA_M:g}; RTK ~0.02)")
    p.add_argument("--method", choices=METHODS, default="music",
                   help="detector: music = MUSIC in each radar's estimator.mode (default), zoom = zoom mode, fft")
    add_dask(p, "the radars")
    p.add_argument("--no-registration", action="store_true",
                   help="fuse with the friend calibration's norths alone (default: refined on the other targets)")
    p.add_argument("--no-progress", action="store_true", help="no progress bars")


def _simulate_network(args: argparse.Namespace) -> int:
    """Per radar DIR/<radar>.h5 (12-bit ADC as int16) with the friend drone on the layout's route,
    intruders, clutter and noise; DIR/sites.csv, DIR/truth.json, DIR/friend_gnss.csv
    (docs/network.md)."""
    from concurrent.futures import ProcessPoolExecutor

    from ..detection.radar import load_radar, preset_path
    from .simulate import simulate_network

    if args.seed < 0:
        raise InputError(f"must be >= 0, got {args.seed}", field="--seed")
    radar_path = args.radar or preset_path(DEFAULT_RADAR)
    if not Path(radar_path).is_file():
        raise InputError("radar preset not found: give --radar RADAR.json", source=radar_path, field="--radar")
    radar = load_radar(radar_path)
    start = time.perf_counter()
    with ProcessPoolExecutor(max_workers=2) as pool:
        summary = simulate_network(args.layout, args.output, radar, duration_s=args.duration_s,
                                   gnss_sigma_m=GNSS_SIGMA_M if args.gnss_sigma_m is None else args.gnss_sigma_m,
                                   frame_period_s=args.frame_period_s, intruders=args.intruders, seed=args.seed,
                                   executor=pool)
    s = summary["scenario"]
    print(f"simulated {s.layout_name}: {len(s.radar)} radars x {summary['frames']} frames "
          f"({summary['duration_s']:.0f} s at {args.frame_period_s:g} s), {args.intruders} intruders, seed {args.seed} "
          f"in {time.perf_counter() - start:.1f} s")
    for r, i in zip(summary["radars"], range(len(s.radar))):
        print(f"  {r['radar']}: heading {math.degrees(s.heading_rad[i]) % 360:.1f} deg, bias "
              f"{math.degrees(s.bias_rad[i]):+.2f} deg, clock {s.clock_offset_s[i]:+.3f} s, "
              f"{r['frames_with_targets']}/{r['frames']} frames with a target")
    for p in summary["paths"]:
        print(f"wrote {p}")
    return 0


def _network(args: argparse.Namespace) -> int:
    """Detect-stream every radar of DIR (in parallel), identify the friend drone's plots, batch-
    calibrate, apply the corrections and fuse every plot with Stone Soup. Writes OUT/plots.csv,
    corrections.json, tracks.csv, tracks.geojson, map.png (docs/network.md)."""
    from concurrent.futures import ProcessPoolExecutor

    from ..executors import check_dask_timeout, executor_for
    from .pipeline import run_network

    check_dask_timeout(args.dask_timeout_s)
    kw = dict(drone_track=args.drone_track, drone_track_sigma_m=args.drone_track_sigma_m, method=args.method,
              progress=not args.no_progress, register=not args.no_registration)
    with executor_for(args.dask, timeout_s=args.dask_timeout_s) as dask:
        if dask is not None:
            run = run_network(args.directory, args.output, executor=dask, **kw)
        else:
            with ProcessPoolExecutor(max_workers=2) as pool:
                run = run_network(args.directory, args.output, executor=pool, **kw)
    print(run.calibration.format_table())
    if run.registration is not None:
        print(run.registration.format_table())
    print(f"fused tracks: {run.before.tracks} before calibration, {run.after.tracks} after; "
          f"{int(run.friend.sum())} of {len(run.plots)} plots are the friend drone's")
    print(run.stage_table())
    for name in ("plots.csv", "corrections.json", "tracks.csv", "tracks.geojson", "map.png"):
        print(f"wrote {Path(args.output) / name}")
    return 0
