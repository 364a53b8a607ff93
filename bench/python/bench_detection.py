#!/usr/bin/env python3
"""One frame through fmcwnet's MUSIC detector vs a straightforward numpy implementation of
Choi 2018, eqs. (16)-(22) (fmcwnet.detection.reference), timed side by side in one run.

Reference configuration (docs/detection.md): N = 256 samples, P = 64 chirps, L = 2 elements
(data/radars/small.json), sub-arrays L1 = L2 = 8, L3 = 2, grid Q x G x W = 512 x 128 x 64, MDL,
paper mode. Both must find the simulated target; the ratio of their times is printed (expected
>= 100x). Usage: PYTHONPATH=build/<dir>/python python bench/python/bench_detection.py [--threads T]
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from fmcwnet import _core
from fmcwnet.detection import Target, load_radar, simulate_frame
from fmcwnet.detection.reference import music_reference

REPO = Path(__file__).resolve().parents[2]
TRUTH = Target(range_m=100.3, azimuth_rad=math.radians(10.0), radial_velocity_mps=5.2, snr_db=0.0)


def best_of(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--radar", default=str(REPO / "data/radars/small.json"))
    ap.add_argument("--threads", type=int, default=0, help="fmcwnet threads (0 = all cores)")
    ap.add_argument("--repeats", type=int, default=5, help="fmcwnet runs (best is reported)")
    args = ap.parse_args()

    radar = load_radar(args.radar)
    est = replace(radar.estimator, subarray=(8, 8, 2), grid=(512, 128, 64), model_order="mdl", clutter="none",
                  forward_backward=False, mode="paper")
    w = radar.waveform
    cube = simulate_frame(radar, [TRUTH], seed=7, dtype=np.complex128)
    options = est.music_options(threads=args.threads)

    fast = _core.detect_music(cube, w, options)
    t_fast = best_of(lambda: _core.detect_music(cube, w, options), args.repeats)
    t0 = time.perf_counter()
    ref = music_reference(cube, w, est.subarray, est.grid, est.model_order)
    t_ref = time.perf_counter() - t0

    # Both must find the target: within the paper-mode resolution of the truth, and within one grid
    # step of each other.
    res_r = w.range_resolution_m * w.samples_per_chirp / est.subarray[0]
    res_v = w.velocity_resolution_mps * w.chirps_per_frame / est.subarray[1]
    step = (w.max_range_m / est.grid[0], 2 * w.max_velocity_mps / est.grid[1])
    d = fast.detections[0]
    print(f"frame: L x P x N = {w.rx} x {w.chirps_per_frame} x {w.samples_per_chirp}, sub-array "
          f"{est.subarray}, grid {est.grid}, threads {args.threads or os.cpu_count()}")
    print(f"truth    : range {TRUTH.range_m:9.3f} m  azimuth {math.degrees(TRUTH.azimuth_rad):7.3f} deg  "
          f"velocity {TRUTH.radial_velocity_mps:7.3f} m/s")
    print(f"fmcwnet  : range {d.range_m:9.3f} m  azimuth {math.degrees(d.azimuth_rad):7.3f} deg  "
          f"velocity {d.radial_velocity_mps:7.3f} m/s  K = {fast.model_order}")
    print(f"numpy ref: range {ref.range_m[0]:9.3f} m  azimuth {math.degrees(ref.azimuth_rad[0]):7.3f} deg  "
          f"velocity {ref.radial_velocity_mps[0]:7.3f} m/s  K = {ref.model_order}")
    ok = (fast.model_order == ref.model_order
          and abs(d.range_m - TRUTH.range_m) < res_r and abs(ref.range_m[0] - TRUTH.range_m) < res_r
          and abs(d.radial_velocity_mps - TRUTH.radial_velocity_mps) < res_v
          and abs(ref.radial_velocity_mps[0] - TRUTH.radial_velocity_mps) < res_v
          and abs(d.range_m - ref.range_m[0]) < step[0]
          and abs(d.radial_velocity_mps - ref.radial_velocity_mps[0]) < step[1])
    print(f"fmcwnet detect_music: {t_fast * 1e3:9.2f} ms (best of {args.repeats}); frame duration "
          f"{w.frame_duration_s * 1e3:.2f} ms")
    print(f"numpy eqs. (16)-(22): {t_ref * 1e3:9.2f} ms")
    print(f"ratio numpy / fmcwnet: {t_ref / t_fast:9.1f}x  (expected >= 100x)")
    print("same target found by both: " + ("yes" if ok else "NO"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
