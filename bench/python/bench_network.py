#!/usr/bin/env python3
"""The network chain's real-time factor: 3 radars (the triangle), 2 minutes at 2 frames/s.

Target (docs/network.md): the whole chain (detect+track on 2 processes, calibrate, fuse) faster
than real time on 2 cores. The case is the study's (``fmcwnet.network.study.run_case``: simulate,
``fmcwnet network``'s pipeline, score against the truth), so accuracy is printed beside the time:
each radar's heading error against the truth (z = error / std) and the intruders' fused-track
RMSE after calibration and bias-free. Baseline in the same run: the fusion with Stone Soup's own
measurement model (finite-difference Jacobian) on the same plots. Usage:

    nice -n 10 .venv/bin/python bench/python/bench_network.py [--layout triangle] [--duration-s 120] [--seed 1]
"""

from __future__ import annotations

import argparse
import math
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import machine

REPO = Path(__file__).resolve().parents[2]


def _stone_soup_model():
    """The fusion's measurement model with Stone Soup's own function and numerical Jacobian."""
    from stonesoup.models.base import Model
    from stonesoup.models.measurement.nonlinear import CartesianToBearingRangeRate2D

    from fmcwnet.network.measurement_model import SiteBearingRangeRate

    class StoneSoupJacobian(SiteBearingRangeRate):
        _function = CartesianToBearingRangeRate2D._function
        jacobian = Model.jacobian  # stonesoup.functions.jacobian: finite differences

    return StoneSoupJacobian


def main() -> int:
    from fmcwnet.network import measurement_model
    from fmcwnet.network.fusion import Corrections
    from fmcwnet.network.pipeline import CHAIN_STAGES
    from fmcwnet.network.study import run_case

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--layout", default="triangle")
    ap.add_argument("--duration-s", type=float, default=120.0)
    ap.add_argument("--frame-period-s", type=float, default=0.5)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    print(machine.describe())
    with tempfile.TemporaryDirectory() as tmp, ProcessPoolExecutor(max_workers=2) as pool:
        case, run = run_case(args.layout, args.seed, args.duration_s, args.frame_period_s,
                             str(REPO / "data" / "radars" / "network.json"), Path(tmp), pool)
        stages = case["stages_s"]
        rec = case["recording_s"]
        print(f"{args.layout}, seed {args.seed}: {len(run.sites)} radars, {rec:.0f} s of recording at "
              f"{args.frame_period_s:g} s frames, {len(run.plots)} plots (simulated in {case['simulate_s']:.0f} s)")
        for name, wall in stages.items():
            print(f"  {name:<16}{wall:8.2f} s  {rec / wall if wall else math.inf:8.1f}x real time")
        chain = sum(stages[s] for s in CHAIN_STAGES)
        print(f"  chain ({' + '.join(CHAIN_STAGES)}): {chain:.1f} s, {rec / chain:.2f}x real time; {machine.load()}")

        model = measurement_model.SiteBearingRangeRate
        measurement_model.SiteBearingRangeRate = _stone_soup_model()
        try:
            from fmcwnet.network.pipeline import _fuse
            start = time.perf_counter()
            baseline = _fuse(run.sites, run.plots, Corrections.from_calibration(run.calibration), run.options, False)
            baseline_s = time.perf_counter() - start
        finally:
            measurement_model.SiteBearingRangeRate = model
        print(f"  fuse with Stone Soup's numerical Jacobian (same plots): {baseline_s:.2f} s "
              f"({baseline.tracks} tracks) against {stages['fuse']:.2f} s analytic ({run.after.tracks} tracks): "
              f"{baseline_s / stages['fuse']:.1f}x; {machine.load()}")
    z = ", ".join(f"{r['z']:+.2f}" for r in case["radars"])
    print(f"accuracy: heading error / std per radar {z}")
    for variant in ("before", "after", "bias-free"):
        rmse = ", ".join(f"{k} {v:.2f} m" for k, v in case[variant]["intruder_rmse_m"].items())
        print(f"  intruder RMSE {variant}: {rmse}; false tracks {case[variant]['false_tracks']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
