#!/usr/bin/env python3
"""The network chain's real-time factor: 3 radars (the triangle), 2 minutes at 2 frames/s.

Target (docs/network.md): the whole chain (detect+track on 2 processes, calibrate, fuse) faster
than real time on 2 cores. The case is the study's (``fmcwnet.network.study.run_case``: simulate,
``fmcwnet network``'s pipeline, score against the truth), so accuracy is printed beside the time:
each radar's heading error against the truth (z = error / std) and the intruders' fused-track
RMSE after calibration and bias-free. Baseline in the same run: the fusion with Stone Soup's own
models (finite-difference Jacobian, block_diag motion matrices) on the same plots, interleaved
with ours, wall and CPU time. Usage:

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


def _stone_soup_models():
    """The fusion's models as Stone Soup has them: its own function and finite-difference Jacobian
    for the measurement model, its block_diag combination of ConstantVelocity for the motion."""
    from stonesoup.models.base import Model
    from stonesoup.models.measurement.nonlinear import CartesianToBearingRangeRate2D
    from stonesoup.models.transition.linear import CombinedLinearGaussianTransitionModel

    from fmcwnet.network.stonesoup_models import SiteBearingRangeRate

    class StoneSoupJacobian(SiteBearingRangeRate):
        _function = CartesianToBearingRangeRate2D._function
        jacobian = Model.jacobian  # stonesoup.functions.jacobian: finite differences

    return {"SiteBearingRangeRate": StoneSoupJacobian,
            "NearlyConstantVelocity2D": CombinedLinearGaussianTransitionModel}


def timed_fuse(run, models=None):
    """The chain's fusion (after calibration) of ``run``'s plots, with ``models`` patched into
    :mod:`fmcwnet.network.stonesoup_models` (None: ours); (wall s, CPU s, tracks)."""
    from fmcwnet.network import stonesoup_models
    from fmcwnet.network.fusion import Corrections
    from fmcwnet.network.pipeline import _fuse

    saved = {k: getattr(stonesoup_models, k) for k in (models or {})}
    for k, v in (models or {}).items():
        setattr(stonesoup_models, k, v)
    try:
        wall, cpu = time.perf_counter(), time.process_time()
        tracks = _fuse(run.sites, run.plots, Corrections.from_calibration(run.calibration), run.options, False)
        return time.perf_counter() - wall, time.process_time() - cpu, tracks.tracks
    finally:
        for k, v in saved.items():
            setattr(stonesoup_models, k, v)


def main() -> int:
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

        theirs = _stone_soup_models()
        for label, models in (("ours (closed forms)", None), ("Stone Soup's own models", theirs),
                              ("ours (closed forms)", None), ("Stone Soup's own models", theirs)):
            wall, cpu, tracks = timed_fuse(run, models)
            print(f"  fuse again with {label:<24}: {wall:6.2f} s wall, {cpu:6.2f} s CPU, {tracks} tracks; "
                  f"{machine.load()}")
    z = ", ".join(f"{r['z']:+.2f}" for r in case["radars"])
    print(f"accuracy: heading error / std per radar {z}")
    for variant in ("before", "after", "bias-free"):
        rmse = ", ".join(f"{k} {v:.2f} m" for k, v in case[variant]["intruder_rmse_m"].items())
        print(f"  intruder RMSE {variant}: {rmse}; false tracks {case[variant]['false_tracks']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
