#!/usr/bin/env python3
"""RMSE of range, velocity and azimuth against the Cramer-Rao bound over an SNR sweep, for MUSIC
(paper and zoom modes) and the FFT + CFAR chain, on one radar (default data/radars/small.json).

Writes OUT/detection_rmse_vs_crb.png, .csv and .json (default OUT = docs/figures). Seeded: the
same arguments give the same numbers. ``--quick`` runs a short sweep (a few SNRs, few trials).

``--velocity`` instead sweeps the radial velocity from -0.95 to +0.95 of the unambiguous limit at one SNR
(``--snr``, default -15 dB), target near min(600 m, half the maximum range) and 5 deg, on the exact de-chirp of a moving target (reference.dechirped_cube) and writes
the bias and RMSE against the CRB to OUT/detection_bias_vs_velocity_<radar>.csv, .json and .md;
``--separable`` reads the same cubes with every model term off (what the estimators did before the
moving-target model), suffix ``_separable``; ``--complex64`` rounds them to single precision first (the
detectors' float path), suffix ``_complex64``.

    PYTHONPATH=build/<dir>/python python scripts/study_detection_accuracy.py [--quick] [--out DIR]
    python scripts/study_detection_accuracy.py --velocity --radar data/radars/choi2018.json --trials 40
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from dataclasses import asdict
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]

FULL_SNRS = [-35.0, -32.5, -30.0, -27.5, -25.0, -22.5, -20.0, -15.0, -10.0, -5.0, 0.0]
QUICK_SNRS = [-35.0, -20.0, -5.0]
VELOCITY_FRACTIONS = [-0.95, -0.5, 0.0, 0.1, 0.25, 0.5, 0.75, 0.95]


def main() -> int:
    from fmcwnet.detection import load_radar
    from fmcwnet.detection.study import accuracy_study, plot_study, write_csv

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--radar", default=str(REPO / "data/radars/small.json"), help="RADAR.json")
    ap.add_argument("--quick", action="store_true", help=f"SNRs {QUICK_SNRS}, 8 trials each")
    ap.add_argument("--trials", type=int, help="frames per SNR (default 100, quick 8)")
    ap.add_argument("--snr", type=float, nargs="+", help="SNRs per sample and element (dB)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--threads", type=int, default=0, help="0 = all cores")
    ap.add_argument("--out", default=str(REPO / "docs/figures"), help="output folder")
    ap.add_argument("--velocity", action="store_true", help="bias and RMSE/CRB against radial velocity")
    ap.add_argument("--separable", action="store_true", help="with --velocity: every model term off")
    ap.add_argument("--complex64", action="store_true",
                    help="with --velocity: frames rounded to complex64 (the float path), suffix _complex64")
    args = ap.parse_args()

    radar = load_radar(args.radar)
    if args.velocity:
        return velocity_main(radar, args)
    snrs = args.snr or (QUICK_SNRS if args.quick else FULL_SNRS)
    trials = args.trials or (8 if args.quick else 100)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    points = accuracy_study(radar, snrs, trials, seed=args.seed, threads=args.threads, progress=print)
    elapsed = time.perf_counter() - t0
    stem = out / "detection_rmse_vs_crb"
    write_csv(str(stem.with_suffix(".csv")), points)
    w = radar.waveform
    doc = {"radar": radar.to_dict(), "radar_file": args.radar, "snrs_db": snrs, "trials": trials, "seed": args.seed,
           "seconds": elapsed, "points": [dict(asdict(p), hit_fraction=p.hit_fraction) for p in points]}
    stem.with_suffix(".json").write_text(json.dumps(doc, indent=1) + "\n")
    title = (f"{Path(args.radar).name}: L x P x N = {w.rx} x {w.chirps_per_frame} x {w.samples_per_chirp}, "
             f"sub-array {list(radar.estimator.subarray)}, {trials} frames per SNR, seed {args.seed}")
    plot_study(str(stem.with_suffix(".png")), points, title)
    print(f"wrote {stem}.png, .csv, .json ({elapsed:.1f} s)")
    return 0


def velocity_main(radar, args) -> int:
    import os

    import math

    from fmcwnet.detection import Target, radar_from_dict
    import numpy as np

    from fmcwnet.detection.study import velocity_study, velocity_table, write_csv

    if args.separable:
        doc = radar.to_dict()
        doc["model"] = {"range_doppler_coupling": False, "range_migration": False, "instantaneous_frequency": False}
        radar = radar_from_dict(doc, source=args.radar)
    w = radar.waveform
    velocities = [f * w.max_velocity_mps for f in VELOCITY_FRACTIONS]
    snr = args.snr[0] if args.snr else -15.0
    trials = args.trials or (4 if args.quick else 40)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    load = os.getloadavg()[0]
    base = Target(range_m=min(600.0, 0.5 * w.max_range_m), azimuth_rad=math.radians(5.0))
    points = velocity_study(radar, velocities, trials, snr_db=snr, seed=args.seed, threads=args.threads, base=base,
                            dtype=np.complex64 if args.complex64 else np.complex128, progress=print)
    elapsed = time.perf_counter() - t0
    suffix = ("_separable" if args.separable else "") + ("_complex64" if args.complex64 else "")
    stem = out / f"detection_bias_vs_velocity_{Path(args.radar).stem}{suffix}"
    write_csv(str(stem.with_suffix(".csv")), points)
    doc = {"radar": radar.to_dict(), "radar_file": args.radar, "snr_db": snr, "trials": trials, "seed": args.seed,
           "velocities_mps": velocities, "base_range_m": base.range_m, "base_azimuth_deg": 5.0,
           "frames_dtype": "complex64" if args.complex64 else "complex128", "seconds": elapsed,
           "load_average_1min_at_start": load,
           "points": [dict(asdict(p), hit_fraction=p.hit_fraction) for p in points]}
    stem.with_suffix(".json").write_text(json.dumps(doc, indent=1) + "\n")
    table = velocity_table(points)
    stem.with_suffix(".md").write_text(table)
    print(table)
    print(f"wrote {stem}.csv, .json, .md ({elapsed:.1f} s, load {load:.1f})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
