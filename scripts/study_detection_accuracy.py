#!/usr/bin/env python3
"""RMSE of range, velocity and azimuth against the Cramer-Rao bound over an SNR sweep, for MUSIC
(paper and zoom modes) and the FFT + CFAR chain, on one radar (default data/radars/small.json).

Writes OUT/detection_rmse_vs_crb.png, .csv and .json (default OUT = docs/figures). Seeded: the
same arguments give the same numbers. ``--quick`` runs a short sweep (a few SNRs, few trials).

    PYTHONPATH=build/<dir>/python python scripts/study_detection_accuracy.py [--quick] [--out DIR]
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
    args = ap.parse_args()

    radar = load_radar(args.radar)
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


if __name__ == "__main__":
    sys.exit(main())
