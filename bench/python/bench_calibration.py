#!/usr/bin/env python3
"""One whole calibration through fmcwnet vs a straightforward numpy implementation of Nowak 2019,
eqs. (13)-(22) (fmcwnet.calibration.reference), timed side by side in one run.

Configuration: a simulated flight over a built-in layout (default the triangle: 3 radars, 6.7 km,
11 min 10 s) with the paper's sensor settings drawn by the seed, assumed 5 deg elevation. fmcwnet
does everything from the raw plots (tracks, epoch choice, eq. 25, reduced solve, eq. 12); the
reference is given fmcwnet's epochs and does eq. (5), eq. (25), per epoch Gauss-Newton with the
full 2n x (n+2) matrix of eq. (19) and np.linalg.lstsq (eq. 20), and eq. (12). Both must give the
same biases. Usage: PYTHONPATH=build/<dir>/python python bench/python/bench_calibration.py
"""

from __future__ import annotations

import argparse
import math
import sys
import time

import numpy as np

from fmcwnet import _core
from fmcwnet.calibration import Plots, Sites, calibrate, draw_scenario, load_layout
from fmcwnet.calibration.reference import reference_calibrate


def best_of(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--layout", default="triangle", help="triangle, square or a layout JSON file")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--repeats", type=int, default=20, help="fmcwnet runs (best is reported)")
    ap.add_argument("--reference-repeats", type=int, default=3, help="numpy runs (best is reported)")
    args = ap.parse_args()

    layout, sensors = load_layout(args.layout)
    scenario = draw_scenario(layout, args.seed, sensors)
    data = _core.simulate_flight(scenario, args.seed)
    n = len(layout.radar_ids)
    sites = Sites(radar=list(layout.radar_ids), enu_m=np.asarray(layout.site_enu_m), north_offset_rad=np.zeros(n),
                  sigma_range_m=np.full(n, np.nan), sigma_azimuth_rad=np.full(n, np.nan))
    plots = Plots(time_s=np.asarray(data["time_s"]), radar=np.asarray(data["radar"], dtype=np.int64),
                  range_m=np.asarray(data["range_m"]), azimuth_rad=np.asarray(data["azimuth_rad"]),
                  elevation_rad=np.full(np.asarray(data["time_s"]).size, np.nan))

    result = calibrate(sites, plots, check_elevation=False)  # the method alone: no batch check
    members = np.isfinite(result.epoch_bias_rad)

    def reference():
        return reference_calibrate(sites.enu_m, sites.north_offset_rad, plots.time_s, plots.radar, plots.range_m,
                                   plots.azimuth_rad, result.epoch_time_s, members)

    ref = reference()
    diff = np.abs(np.remainder(ref.bias_rad - result.bias_rad + math.pi, 2 * math.pi) - math.pi)
    t_core = best_of(lambda: calibrate(sites, plots, check_elevation=False), args.repeats)
    t_ref = best_of(reference, args.reference_repeats)

    print(f"layout {layout.name}: {n} radars, {plots.time_s.size} plots, {result.epochs} epochs, "
          f"rates {', '.join(f'{r:g}' for r in np.asarray(scenario.scan_rate_hz))} Hz")
    print(f"{'':24}{'time [ms]':>12}{'per epoch [us]':>16}")
    print(f"{'fmcwnet (C++ core)':24}{1e3 * t_core:12.3f}{1e6 * t_core / result.epochs:16.2f}")
    print(f"{'numpy reference':24}{1e3 * t_ref:12.3f}{1e6 * t_ref / result.epochs:16.2f}")
    print(f"ratio numpy / fmcwnet: {t_ref / t_core:.1f}x")
    print("bias [deg]: " + ", ".join(f"{r} {math.degrees(b):+.6f}" for r, b in zip(sites.radar, result.bias_rad)))
    epoch_diff = np.abs(np.remainder(ref.epoch_bias_rad[members] - result.epoch_bias_rad[members] + math.pi,
                                     2 * math.pi) - math.pi)
    print(f"max |bias difference|: {math.degrees(float(np.max(diff))):.2e} deg "
          f"(per-epoch errors: {math.degrees(float(np.max(epoch_diff))):.2e} deg)")
    if not np.max(diff) < 1e-9:
        print("error: fmcwnet and the numpy reference disagree", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
