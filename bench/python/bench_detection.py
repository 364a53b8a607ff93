#!/usr/bin/env python3
"""One frame through fmcwnet's MUSIC detector vs a straightforward numpy implementation of
Choi 2018, eqs. (16)-(22) (fmcwnet.detection.reference), timed side by side in one run.

The frame is the reference configuration of docs/detection.md and bench/bench_detection.cpp (the
same cube: same simulator, targets and seed): the paper's radar (data/radars/choi2018.json) with
N = 256 samples per chirp, P = 64 chirps, L = 2 elements; sub-arrays L1 = L2 = 8, L3 = 2; grid
Q x G x W = 512 x 128 x 64; MDL; paper mode; complex64; two targets (300 m / 10 deg / +4 m/s,
700 m / -15 deg / -6 m/s) at 0 dB per sample. Both implementations must find both targets; the
ratio of their times is printed (expected >= 100x), with the frame's own duration P T_PRI.

    PYTHONPATH=build/<dir>/python python bench/python/bench_detection.py [--threads T] [--repeats R]
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time
from pathlib import Path

import numpy as np

from fmcwnet.detection import Detector, Estimator, Target, load_radar, radar_from_dict, simulate_frame
from fmcwnet.detection.reference import music_reference

REPO = Path(__file__).resolve().parents[2]
TARGETS = [Target(300.0, math.radians(10.0), 4.0, 0.0), Target(700.0, math.radians(-15.0), -6.0, 0.0)]
SEED = 2024
ESTIMATOR = Estimator(subarray=(8, 8, 2), grid=(512, 128, 64), model_order="mdl", clutter="none",
                      forward_backward=False, mode="paper")


def reference_radar():
    """choi2018.json's waveform sampling the first 256 samples (20.48 us) of each ramp."""
    doc = load_radar(REPO / "data/radars/choi2018.json").to_dict()
    doc["waveform"]["samples_per_chirp"] = 256
    doc["waveform"].pop("required_max_range_m", None)  # 7.5 m bins x 256 = 1.9 km still hold 1.5 km
    doc["estimator"] = {"subarray": list(ESTIMATOR.subarray), "grid": list(ESTIMATOR.grid),
                        "model_order": ESTIMATOR.model_order, "clutter": ESTIMATOR.clutter,
                        "forward_backward": ESTIMATOR.forward_backward, "mode": ESTIMATOR.mode}
    return radar_from_dict(doc)


def nearest(ranges, target_range):
    return int(np.argmin(np.abs(np.asarray(ranges) - target_range)))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--threads", type=int, default=0, help="fmcwnet threads (0 = all cores)")
    ap.add_argument("--repeats", type=int, default=5, help="fmcwnet runs (the best is reported)")
    args = ap.parse_args()

    radar = reference_radar()
    w = radar.waveform
    cube = simulate_frame(radar, TARGETS, seed=SEED, dtype=np.complex64)
    detector = Detector(radar, args.threads, method="music")

    fast = detector.process(cube)
    times = []
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        detector.process(cube)
        times.append(time.perf_counter() - t0)
    t_fast = min(times)
    t0 = time.perf_counter()
    ref = music_reference(cube, w, ESTIMATOR.subarray, ESTIMATOR.grid, ESTIMATOR.model_order)
    t_ref = time.perf_counter() - t0

    # Both must find each target within the paper-mode resolution (N / L1 range cells, P / L2
    # Doppler cells) and agree with each other within one grid step.
    res_r = w.range_resolution_m * w.samples_per_chirp / ESTIMATOR.subarray[0]
    res_v = w.velocity_resolution_mps * w.chirps_per_frame / ESTIMATOR.subarray[1]
    step_r, step_v = w.max_range_m / ESTIMATOR.grid[0], 2 * w.max_velocity_mps / ESTIMATOR.grid[1]
    print(f"frame: L x P x N = {w.rx} x {w.chirps_per_frame} x {w.samples_per_chirp} complex64, sub-array "
          f"{ESTIMATOR.subarray}, grid {ESTIMATOR.grid}, threads {args.threads or os.cpu_count()}")
    ok = fast.model_order == ref.model_order == len(TARGETS)
    ours = fast.detections
    for t in TARGETS:
        i, j = nearest(ours["range_m"], t.range_m), nearest(ref.range_m, t.range_m)
        d = {"range_m": ours["range_m"][i], "azimuth_rad": math.radians(ours["azimuth_deg"][i]),
             "radial_velocity_mps": ours["radial_velocity_mps"][i]}
        print(f"truth    : range {t.range_m:9.3f} m  azimuth {math.degrees(t.azimuth_rad):7.3f} deg  "
              f"velocity {t.radial_velocity_mps:7.3f} m/s")
        print(f"  fmcwnet: range {d['range_m']:9.3f} m  azimuth {math.degrees(d['azimuth_rad']):7.3f} deg  "
              f"velocity {d['radial_velocity_mps']:7.3f} m/s")
        print(f"  numpy  : range {ref.range_m[j]:9.3f} m  azimuth {math.degrees(ref.azimuth_rad[j]):7.3f} deg  "
              f"velocity {ref.radial_velocity_mps[j]:7.3f} m/s")
        ok &= (abs(d["range_m"] - t.range_m) < res_r and abs(ref.range_m[j] - t.range_m) < res_r
               and abs(d["radial_velocity_mps"] - t.radial_velocity_mps) < res_v
               and abs(ref.radial_velocity_mps[j] - t.radial_velocity_mps) < res_v
               and abs(d["range_m"] - ref.range_m[j]) < step_r
               and abs(d["radial_velocity_mps"] - ref.radial_velocity_mps[j]) < step_v)
    print(f"model order K: fmcwnet {fast.model_order}, numpy {ref.model_order}")
    print(f"fmcwnet Detector    : {t_fast * 1e3:10.2f} ms (best of {args.repeats}); frame duration P T_PRI = "
          f"{w.frame_duration_s * 1e3:.2f} ms")
    print(f"numpy eqs. (16)-(22) : {t_ref * 1e3:10.2f} ms")
    print(f"ratio numpy / fmcwnet: {t_ref / t_fast:10.1f}x  (expected >= 100x)")
    print("same targets found by both: " + ("yes" if ok else "NO"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
