"""Subcommand ``fmcwnet detect-stream`` (formats: docs/formats.md, docs/tracking.md).

Bad input raises InputError; fmcwnet/cli.py turns it into one line on stderr and exit code 2.
Ctrl-C stops the run and keeps the plots written so far (a valid, shorter file), exit code 130.
"""

from __future__ import annotations

import argparse
import math
import sys
from typing import Dict, Optional, Tuple

from ..arguments import add_command
from .frames import METHODS
from ..errors import InputError
from ..files import read_csv_columns
from ..outputs import check_distinct, check_output

__all__ = ["register", "heading_from_sites", "site_row"]


def register(sub: "argparse._SubParsersAction") -> None:
    """Add ``detect-stream`` to the ``fmcwnet`` parser."""
    p = add_command(sub, "detect-stream", _detect_stream, "detect and track over a recording, write plots (CSV, ASTERIX)")
    p.add_argument("recording", metavar="REC.h5", help="the recording (HDF5, or another format with --format)")
    p.add_argument("--radar", metavar="RADAR.json", help="override the recording's radar (or supply one)")
    p.add_argument("--sites", metavar="SITES.csv", help="take heading_deg from this file's row for the radar")
    p.add_argument("--heading-deg", type=float, help="boresight azimuth from north (deg), overrides the recording")
    p.add_argument("--format", help="recording format (default: by content)")
    p.add_argument("--method", choices=METHODS, default="music",
                   help="detector: music = MUSIC in the radar's estimator.mode (default), zoom = zoom mode, fft")
    p.add_argument("--update-period-s", type=float, help="at most one plot per track per this period (s)")
    p.add_argument("--threads", type=int, default=0, help="detector threads (0 = all cores)")
    p.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None,
                   help="progress bar with frames/s and real-time factor (default: when stderr is a terminal)")
    p.add_argument("-o", "--output", required=True, metavar="plots.csv", help="the plots (CSV)")
    p.add_argument("--asterix", metavar="plots.ast", help="also write the plots as ASTERIX CAT048 + CAT010, with "
                                                          "CAT034 north markers (SAC/SIC: --sac/--sic or SITES.csv)")
    p.add_argument("--sac", type=int, help="ASTERIX system area code (default: sac column of SITES.csv)")
    p.add_argument("--sic", type=int, help="ASTERIX system identification code (default: sic column of SITES.csv)")


# Other SITES.csv columns (docs/calibration.md, docs/network.md): allowed, not used here.
_SITE_COLUMNS = ("east_m", "north_m", "up_m", "sigma_range_m", "sigma_azimuth_deg", "fov_deg", "clock_offset_s")


def site_row(path: str, radar_id: str) -> Dict[str, float]:
    """The numeric columns heading_deg, sac, sic, lat_deg, lon_deg, height_m of radar ``radar_id``
    in SITES.csv (those present; NaN where empty)."""
    t = read_csv_columns(path, [], text=["radar"],
                         optional_numeric=["heading_deg", "sac", "sic", "lat_deg", "lon_deg", "height_m"],
                         known=_SITE_COLUMNS)
    for k, name in enumerate(t["radar"]):
        if name == radar_id:
            out = {c: float(t[c][k]) for c in t if c not in ("radar", "_rows")}
            out["_row"] = int(t["_rows"][k])
            return out
    raise InputError(f"no row for radar '{radar_id}' (the recording's radar_id)", source=path, field="radar")


def heading_from_sites(path: str, radar_id: str) -> float:
    """The ``heading_deg`` of radar ``radar_id`` in SITES.csv."""
    row = site_row(path, radar_id)
    if "heading_deg" not in row:
        raise InputError("no heading_deg column (needed to refer azimuths to north)", source=path, row=1)
    if not math.isfinite(row["heading_deg"]):
        raise InputError("empty value", source=path, row=row["_row"], field="heading_deg")
    return row["heading_deg"]


def _asterix_codes(args: argparse.Namespace, radar_id: str) -> Tuple[int, int]:
    row = site_row(args.sites, radar_id) if args.sites else {}
    codes = []
    for name in ("sac", "sic"):
        value = getattr(args, name)
        if value is None:
            x = row.get(name, math.nan)
            if not math.isfinite(x):
                raise InputError(f"--asterix needs --{name} or a {name} column in --sites", field=f"--{name}")
            value = int(x)
        codes.append(value)
    return codes[0], codes[1]


def _detect_stream(args: argparse.Namespace) -> int:
    """Run the detector on every frame of a recording, track per radar, and write one plot per
    confirmed track per frame:
    time_s,radar,range_m,azimuth_deg,radial_velocity_mps,power_db,track_id (azimuth from north)."""
    from .. import recording
    from ..detection.radar import load_radar
    from .plots import PlotWriter
    from .stream import StreamStats, iter_plots

    inputs = [args.recording, args.radar, args.sites]
    check_output(args.output, inputs, field="-o")
    if args.asterix is not None:
        check_output(args.asterix, inputs, field="--asterix")
        check_distinct([("-o", args.output), ("--asterix", args.asterix)])
    radar = load_radar(args.radar) if args.radar else None
    progress = sys.stderr.isatty() if args.progress is None else args.progress
    stats = StreamStats()
    with recording.open(args.recording, format=args.format, **({"radar": radar} if radar else {})) as src:
        heading: Optional[float] = args.heading_deg
        if heading is None and args.sites is not None:
            heading = heading_from_sites(args.sites, src.radar_id)
        asterix = None
        if args.asterix is not None:
            from ..asterix import AsterixPlotWriter

            sac, sic = _asterix_codes(args, src.radar_id)
            asterix = AsterixPlotWriter(args.asterix, sac=sac, sic=sic, site=src.site, inputs=inputs)
        try:
            with PlotWriter(args.output, inputs) as out:
                for row in iter_plots(src, heading_deg=heading, update_period_s=args.update_period_s,
                                      method=args.method, threads=args.threads, progress=progress, stats=stats):
                    out.write(row)
                    if asterix is not None:
                        asterix.write(row)
        except KeyboardInterrupt:
            if asterix is not None:
                asterix.close()
            print(f"detect-stream: interrupted after {stats.frames} of {len(src)} frames; wrote {stats.plots} plots "
                  f"to {args.output}", file=sys.stderr)
            return 130
        except BaseException:
            if asterix is not None:
                asterix.close(commit=False)
            raise
        if asterix is not None:
            asterix.close()
    also = f" and {args.asterix}" if args.asterix else ""
    print(f"detect-stream: {stats.frames} frames, {stats.confirmed_tracks} confirmed track(s), {stats.plots} plots "
          f"-> {args.output}{also}; {stats.frames / max(stats.wall_s, 1e-9):.1f} frames/s, "
          f"{stats.real_time_factor:.2f}x real time")
    return 0

