#!/usr/bin/env python3
"""detect-stream on a simulated recording: throughput, real-time factor, memory and plot accuracy.

Scenario (docs/tracking.md): the small preset (data/radars/small.json), frames every 50 ms, two
drones crossing in range (20 m receding at 1.5 m/s, 170 m approaching at 1.5 m/s, at -10 and +15
deg, 10 dB) beside two stationary clutter returns (50 m, 80 m, 40 dB). Each run is a fresh
``fmcwnet detect-stream`` process: wall time, frames/s, real-time factor (recording time / wall
time) and its peak resident memory (ru_maxrss), for F and 10 F frames (memory must stay flat).
Accuracy from the plots against the simulated truth: tracks per drone (1 = unbroken), plot RMSE
against the CRB at the drone's SNR. Usage:
  nice -n 10 .venv/bin/python bench/python/bench_detect_stream.py [--frames 2000] [--method music|zoom|fft]
      [--threads 2] [--no-10x]
Target: >= 4x real time on 2 cores; memory flat from F to 10 F frames (the 10 F recording of the
default is 20,000 frames, 5 GB in the temporary directory: TMPDIR must hold it).
"""

from __future__ import annotations

import argparse
import csv
import math
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from fmcwnet import _core
from fmcwnet.detection import Target, load_radar
from fmcwnet.recording import simulate_recording
from fmcwnet.streaming.frames import METHODS

import machine

REPO = Path(__file__).resolve().parents[2]
PERIOD_S = 0.05
DRONES = [Target(20.0, math.radians(-10.0), 1.5, 10.0), Target(170.0, math.radians(15.0), -1.5, 10.0)]
CLUTTER = [Target(r, snr_db=40.0) for r in (50.0, 80.0)]
HEADING_DEG = 0.0


def run_stream(rec: Path, out: Path, method: str, threads: int):
    cmd = [sys.executable, "-m", "fmcwnet", "detect-stream", str(rec), "--method", method, "--threads",
           str(threads), "--no-progress", "-o", str(out)]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if proc.returncode != 0:
        sys.exit(proc.stderr)
    return wall, after.ru_maxrss / 1024.0, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def accuracy(out: Path, radar, drones):
    with open(out, newline="") as fh:
        rows = list(csv.DictReader(fh))
    result = []
    for d in drones:
        ids, err = set(), []
        for r in rows:
            t = float(r["time_s"])
            truth_r = d.range_m + d.radial_velocity_mps * t
            if abs(float(r["range_m"]) - truth_r) < 1.0 and abs(float(r["radial_velocity_mps"]) -
                                                                d.radial_velocity_mps) < 0.5:
                ids.add(r["track_id"])
                err.append((float(r["range_m"]) - truth_r,
                            (float(r["azimuth_deg"]) - math.degrees(d.azimuth_rad) - HEADING_DEG + 180) % 360 - 180,
                            float(r["radial_velocity_mps"]) - d.radial_velocity_mps))
        e = np.asarray(err)
        b = _core.crb(radar.waveform, _core.Detection(range_m=d.range_m, azimuth_rad=d.azimuth_rad,
                                                      radial_velocity_mps=d.radial_velocity_mps), d.snr_db)
        rmse = np.sqrt(np.mean(e ** 2, axis=0)) if len(e) else np.full(3, math.nan)
        result.append((len(ids), len(e), rmse, (b.range_m, math.degrees(b.azimuth_rad), b.velocity_mps)))
    return result, len({r["track_id"] for r in rows})


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frames", type=int, default=2000)
    ap.add_argument("--method", default="music", choices=list(METHODS),
                    help="music = small.json's paper mode, zoom, fft (detect-stream --method)")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--no-10x", action="store_true", help="skip the 10x-frames memory run")
    args = ap.parse_args()
    radar = load_radar(REPO / "data" / "radars" / "small.json")
    print(machine.describe())
    with tempfile.TemporaryDirectory() as tmp:
        for frames in ([args.frames] if args.no_10x else [args.frames, 10 * args.frames]):
            rec, out = Path(tmp) / f"rec{frames}.h5", Path(tmp) / f"plots{frames}.csv"
            # The longer run flies the same paths: velocities scaled so every drone stays in range.
            slow = frames / args.frames
            drones = [Target(d.range_m, d.azimuth_rad, d.radial_velocity_mps / slow, d.snr_db) for d in DRONES]
            t0 = time.perf_counter()
            simulate_recording(rec, radar, drones, clutter=CLUTTER, frames=frames, frame_period_s=PERIOD_S, seed=1,
                               radar_id="r1", heading_deg=HEADING_DEG)
            sim_s = time.perf_counter() - t0
            wall, rss_mib, cpu = run_stream(rec, out, args.method, args.threads)
            radar_s = frames * PERIOD_S
            print(f"{frames} frames ({radar_s:.0f} s of radar time, {rec.stat().st_size / 2**20:.0f} MiB, simulated in "
                  f"{sim_s:.0f} s): detect-stream {args.method} threads={args.threads}: {wall:.1f} s wall, "
                  f"{frames / wall:.1f} frames/s, {radar_s / wall:.2f}x real time, CPU {cpu:.1f} s, peak RSS "
                  f"{rss_mib:.0f} MiB; load {os.getloadavg()[0]:.2f}")
            found, tracks = accuracy(out, radar, drones)
            for i, (ids, n, rmse, crb) in enumerate(found):
                print(f"  drone {i + 1}: {ids} track(s), {n} plots; RMSE range {rmse[0]:.4f} m (CRB {crb[0]:.4f}), "
                      f"azimuth {rmse[1]:.4f} deg (CRB {crb[1]:.4f}), velocity {rmse[2]:.4f} m/s (CRB {crb[2]:.4f})")
            print(f"  {tracks} confirmed tracks in all (2 drones + 2 stationary clutter returns expected)")
            if slow > 1:
                print(f"  (the memory run: its drones fly {slow:g}x slower, {abs(DRONES[0].radial_velocity_mps) / slow:g} "
                      "m/s, within a Doppler cell of the stationary returns they cross, so its track and error "
                      "figures are not the accuracy test: the first run is)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
