"""Subcommands ``fmcwnet detect`` and ``fmcwnet simulate-frame`` (formats: docs/detection-cli.md).

Bad input raises InputError; fmcwnet/cli.py turns it into one line on stderr and exit code 2.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path
from typing import List

import numpy as np

from ..arguments import add_command, add_scene, add_seed
from ..errors import InputError
from ..limits import check_seed
from ..outputs import atomic_write, check_distinct, check_output, write_json
from .api import METHODS, Target, check_cube, detect, load_cube, simulate_frame
from .radar import load_radar

__all__ = ["register", "format_table"]

CLUTTER_SNR_DB = 40.0  # per sample per element: stationary returns well above the drones
DEFAULT_TARGET_SNR_DB = 20.0


def register(sub: "argparse._SubParsersAction") -> None:
    """Add ``detect`` and ``simulate-frame`` to the ``fmcwnet`` parser."""
    p = add_command(sub, "detect", _detect, "detect drones in one frame of beat samples (MUSIC or FFT + CFAR)")
    p.add_argument("cube", metavar="CUBE.npy", help="frame of beat samples, shape (rx, chirps, samples)")
    p.add_argument("--radar", required=True, metavar="RADAR.json", help="waveform and estimator settings")
    p.add_argument("--method", choices=METHODS, default="music",
                   help="music: smoothed 3D MUSIC in the radar's mode (default); fft: FFT + CFAR chain")
    p.add_argument("-o", "--output", metavar="detections.json", help="write the detections as JSON")
    p.add_argument("--plot", metavar="maps.png", help="draw range-Doppler and range-azimuth maps")

    s = add_command(sub, "simulate-frame", _simulate, "simulate one frame of beat samples (targets, clutter, noise)")
    s.add_argument("--radar", required=True, metavar="RADAR.json", help="waveform (estimator part unused)")
    add_scene(s, DEFAULT_TARGET_SNR_DB, CLUTTER_SNR_DB)
    add_seed(s, "random seed (phases and noise), default 1")
    s.add_argument("-o", "--output", required=True, metavar="CUBE.npy", help="the frame, complex64 (L, P, N)")


def _detect(args: argparse.Namespace) -> int:
    """Detect targets in CUBE.npy, an (L, P, N) complex64/complex128 array of beat samples
    [rx][chirp][sample], with the radar of RADAR.json."""
    inputs = [args.cube, args.radar]
    check_distinct([("-o", args.output), ("--plot", args.plot)])
    if args.output is not None:  # every output refused before the work, writing nothing
        check_output(args.output, inputs, field="-o")
    if args.plot is not None:
        check_output(args.plot, inputs, field="--plot", figure=True)
    radar = load_radar(args.radar)
    cube = check_cube(load_cube(args.cube), radar, source=args.cube)  # errors name the file
    result = detect(cube, radar, args.method, maps=args.plot is not None)
    print(format_table(result.detections, result.model_order, f"{args.method} ({result.mode})"))
    if args.output is not None:
        write_json(args.output, result.to_dict(), inputs, field="-o")
    if args.plot is not None:
        from .plotting import plot_detection_maps

        plot_detection_maps(args.plot, result.maps, result.detections, inputs=inputs,
                            title=f"{Path(args.cube).name}: {args.method} ({result.mode}), {len(result)} detection(s)")
    return 0


def _simulate(args: argparse.Namespace) -> int:
    """Simulate the beat samples of one frame for the radar of RADAR.json: point targets and
    stationary clutter in unit-power white noise."""
    # np.save appends .npy to a name without it: the guard checks the file really written.
    out = check_output(args.output, [args.radar], field="-o", suffix=".npy")
    radar = load_radar(args.radar)
    if not args.target and not args.clutter:
        raise InputError("give at least one --target or --clutter", field="--target")
    targets = [_parse_target(text, i) for i, text in enumerate(args.target, start=1)]
    clutter = [Target(range_m=r, snr_db=CLUTTER_SNR_DB) for text in args.clutter for r in _parse_ranges(text)]
    check_seed(args.seed)
    try:
        cube = simulate_frame(radar, targets, clutter, seed=args.seed)
    except InputError as exc:
        if exc.source in ("targets", "clutter") and exc.index is not None:
            flag = f"--target {exc.index + 1}" if exc.source == "targets" else f"--clutter {exc.index + 1}"
            raise InputError(exc.reason, field=f"{flag} {exc.field}") from None
        raise
    with atomic_write(out, "wb") as fh:
        np.save(fh, cube, allow_pickle=False)
    L, P, N = cube.shape
    print(f"simulate-frame: wrote {out}: {L} x {P} x {N} complex64, {len(targets)} target(s), "
          f"{len(clutter)} clutter return(s), seed {args.seed}")
    return 0


def _parse_target(text: str, index: int) -> Target:
    parts = [p.strip() for p in text.split(",")]
    name = f"--target {index}"
    if len(parts) not in (3, 4):
        raise InputError(f"expected R_M,AZ_DEG,V_MPS[,SNR_DB], got {text!r}", field=name)
    values = [_finite(p, name) for p in parts]
    snr = values[3] if len(values) == 4 else DEFAULT_TARGET_SNR_DB
    return Target(range_m=values[0], azimuth_rad=math.radians(values[1]), radial_velocity_mps=values[2], snr_db=snr)


def _parse_ranges(text: str) -> List[float]:
    parts = [p.strip() for p in text.split(",")]
    return [_finite(p, "--clutter") for p in parts]


def _finite(text: str, name: str) -> float:
    try:
        x = float(text)
    except ValueError:
        raise InputError(f"not a number: {text!r}", field=name) from None
    if not math.isfinite(x):
        raise InputError(f"not finite: {text!r}", field=name)
    return x


def format_table(detections: np.ndarray, model_order: int, what: str = "") -> str:
    """The detections as a fixed-width text table (one row per detection, strongest first)."""
    head = f"{len(detections)} detection(s), model order K = {model_order}" + (f", {what}" if what else "")
    lines = [head, f"{'#':>3} {'range_m':>11} {'azimuth_deg':>12} {'velocity_mps':>13} {'power_db':>9}"]
    for i, d in enumerate(detections, start=1):
        lines.append(f"{i:>3} {d['range_m']:>11.3f} {d['azimuth_deg']:>12.3f} {d['radial_velocity_mps']:>13.3f} "
                     f"{d['power_db']:>9.2f}")
    return "\n".join(lines)
