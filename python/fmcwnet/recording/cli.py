"""Subcommands ``fmcwnet simulate-recording`` and ``fmcwnet import-capture`` (formats: docs/formats.md).

Bad input raises InputError; fmcwnet/cli.py turns it into one line on stderr and exit code 2.
"""

from __future__ import annotations

import argparse

from ..detection.api import Target
from ..detection.cli import CLUTTER_SNR_DB, DEFAULT_TARGET_SNR_DB, _parse_ranges, _parse_target
from ..detection.radar import load_radar
from ..arguments import add_command, add_scene, add_seed
from ..errors import InputError
from ..outputs import check_output

__all__ = ["register"]


def register(sub: "argparse._SubParsersAction") -> None:
    """Add ``simulate-recording`` and ``import-capture`` to the ``fmcwnet`` parser."""
    s = add_command(sub, "simulate-recording", _simulate_recording, "simulate a recording of moving targets (HDF5)")
    s.add_argument("--radar", required=True, metavar="RADAR.json", help="waveform (and estimator settings)")
    add_scene(s, DEFAULT_TARGET_SNR_DB, CLUTTER_SNR_DB, " at t = 0")
    s.add_argument("--frames", type=int, required=True, help="number of frames")
    s.add_argument("--frame-period-s", type=float, required=True, help="time from one frame start to the next (s)")
    s.add_argument("--radar-id", default="radar", help="the radar's id in the network (default 'radar')")
    s.add_argument("--heading-deg", type=float, help="boresight azimuth from north (deg), stored in the recording")
    add_seed(s, "random seed (phases and noise), default 1")
    s.add_argument("--progress", action="store_true", help="show a progress bar")
    s.add_argument("-o", "--output", required=True, metavar="REC.h5", help="the recording (HDF5)")

    c = add_command(sub, "import-capture", _import_capture, "convert a raw radar capture (TI DCA1000) into an HDF5 recording")
    c.add_argument("capture", metavar="adc_data.bin", help="the raw capture")
    c.add_argument("--format", required=True, choices=["ti-dca1000", "raw-int16"], help="capture format")
    src = c.add_mutually_exclusive_group(required=True)
    src.add_argument("--cfg", metavar="PROFILE.cfg", help="TI mmWave SDK chirp configuration (waveform, frame period)")
    src.add_argument("--radar", metavar="RADAR.json", help="the radar (then --frame-period-s is needed)")
    c.add_argument("--frame-period-s", type=float, help="frame period (default: frameCfg of the .cfg)")
    c.add_argument("--layout", default="FLPNC", help="raw-int16 axis order (default FLPNC)")
    c.add_argument("--radar-id", help="the radar's id in the network (default: the capture's file name)")
    c.add_argument("--heading-deg", type=float, help="boresight azimuth from north (deg)")
    c.add_argument("--drop-partial-frame", action="store_true", help="ignore a last, incomplete frame")
    c.add_argument("--progress", action="store_true", help="show a progress bar")
    c.add_argument("-o", "--output", required=True, metavar="REC.h5", help="the recording (HDF5, int16)")


def _simulate_recording(args: argparse.Namespace) -> int:
    """Simulate a radar's frame stream: point targets moving at their radial velocity (range at each
    frame's start), stationary clutter, white noise; write an HDF5 recording."""
    from .simulate import simulate_recording

    radar = load_radar(args.radar)
    check_output(args.output, [args.radar], field="-o")
    targets = [_parse_target(text, i) for i, text in enumerate(args.target, start=1)]
    clutter = [Target(range_m=r, snr_db=CLUTTER_SNR_DB) for text in args.clutter for r in _parse_ranges(text)]
    if args.seed < 0:
        raise InputError(f"must be >= 0, got {args.seed}", field="--seed")
    bar = None
    if args.progress:
        from tqdm import tqdm

        bar = tqdm(total=args.frames, unit="frame", desc="simulate-recording")
    try:
        out = simulate_recording(args.output, radar, targets, frames=args.frames, frame_period_s=args.frame_period_s,
                                 clutter=clutter, seed=args.seed, radar_id=args.radar_id, heading_deg=args.heading_deg,
                                 inputs=[args.radar], progress=(lambda k: bar.update(1)) if bar else None)
    finally:
        if bar is not None:
            bar.close()
    print(f"simulate-recording: wrote {out}: {args.frames} frames every {args.frame_period_s:g} s, "
          f"{len(targets)} target(s), {len(clutter)} clutter return(s), seed {args.seed}")
    return 0


def _import_capture(args: argparse.Namespace) -> int:
    """Read a raw capture frame by frame and write it as an int16 HDF5 recording with its
    RADAR.json, clock and radar id (docs/formats.md)."""
    from . import open as open_recording
    from .hdf5 import Writer
    from .ti import radar_from_mmwave, read_mmwave_cfg

    check_output(args.output, [args.capture, args.cfg, args.radar], field="-o")
    period = args.frame_period_s
    if args.cfg is not None:
        cfg = read_mmwave_cfg(args.cfg)
        radar = radar_from_mmwave(cfg, source=args.cfg)
        period = cfg.frame_period_s if period is None else period
    else:
        radar = load_radar(args.radar)
        if period is None:
            raise InputError("give the frame period (a RADAR.json has no frame clock)", field="--frame-period-s")
    options = {"drop_partial": args.drop_partial_frame} if args.format == "ti-dca1000" else {"layout": args.layout}
    with open_recording(args.capture, format=args.format, radar=radar, frame_period_s=period,
                        radar_id=args.radar_id, heading_deg=args.heading_deg, **options) as src:
        bar = None
        if args.progress:
            from tqdm import tqdm

            bar = tqdm(total=len(src), unit="frame", desc="import-capture")
        try:
            with Writer(args.output, radar, radar_id=src.radar_id, heading_deg=src.heading_deg, dtype="int16",
                        inputs=[args.capture, args.cfg, args.radar]) as out:
                for time_s, frame in src.raw_frames():
                    out.append(time_s, frame)
                    if bar is not None:
                        bar.update(1)
        finally:
            if bar is not None:
                bar.close()
    w = radar.waveform
    print(f"import-capture: wrote {args.output}: {len(src)} frames of {w.tx} Tx x {w.rx} Rx x {w.chirps_per_frame} "
          f"chirps x {w.samples_per_chirp} samples ({w.sampling}), every {period:g} s")
    return 0
