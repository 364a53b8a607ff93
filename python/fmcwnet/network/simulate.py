"""``fmcwnet simulate-network``: one HDF5 recording per radar of a simulated network
(docs/network.md): every radar a sector radar of the network preset, the friend drone on the
layout's route, intruders, stationary clutter and noise, drawn frame by frame by the core
simulator at each target's geometry relative to that radar (:mod:`.scenario`), with a 12-bit ADC
stored as int16; each radar's own clock. Writes ``DIR/<radar>.h5``, ``DIR/sites.csv`` (with
``heading_deg``, ``fov_deg``), ``DIR/truth.json`` and ``DIR/friend_gnss.csv`` (the friend drone's
own GNSS log, for ``--drone-track``).
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence, Union

import numpy as np

from ..detection.api import Target, simulate_frame
from ..detection.radar import Radar
from ..errors import InputError
from ..executors import map_ordered
from .scenario import NetworkScenario, clutter_seen_by, draw_network, seen_by, truth_document

__all__ = ["simulate_network", "ADC_BITS", "ADC_FULL_SCALE"]

PathLike = Union[str, os.PathLike]
ADC_BITS = 12
ADC_FULL_SCALE = 64.0  # clip level of I and Q in units of the noise's standard deviation per complex sample
_COUNTS = 2 ** (ADC_BITS - 1) - 1  # 2047: full scale in ADC counts
TRUTH_STEP_S = 0.5


def _frame_seed(seed: int, radar: int, frame: int) -> int:
    return int(np.random.SeedSequence([int(seed), int(radar), int(frame)]).generate_state(1, dtype=np.uint32)[0])


def _targets(seen: Sequence[Any]) -> List[Target]:
    return [Target(range_m=s.range_m, azimuth_rad=s.phi_rad, radial_velocity_mps=s.radial_velocity_mps,
                   snr_db=s.snr_db) for s in seen]


def _simulate_radar(scenario: NetworkScenario, radar_doc: Dict[str, Any], i: int, frames: int, frame_period_s: float,
                    seed: int, path: str) -> Dict[str, Any]:
    """One radar's recording (a module-level function of picklable arguments: runs on any
    executor; the radar travels as its RADAR.json document)."""
    from ..detection.radar import radar_from_dict
    from ..recording import Writer

    radar = radar_from_dict(radar_doc)

    w = radar.waveform
    clutter = _targets(clutter_seen_by(scenario, i, w))
    site = {"east_m": float(scenario.site_enu_m[i, 0]), "north_m": float(scenario.site_enu_m[i, 1]),
            "up_m": float(scenario.site_enu_m[i, 2])}
    seen_frames = 0
    with Writer(path, radar, radar_id=scenario.radar[i], site=site,
                heading_deg=math.degrees(scenario.heading_rad[i]) % 360.0, dtype="int16") as out:
        for k in range(frames):
            t_radar = k * frame_period_s
            targets = _targets(seen_by(scenario, i, t_radar + scenario.clock_offset_s[i], w))
            seen_frames += bool(targets)
            cube = simulate_frame(radar, targets, clutter, seed=_frame_seed(seed, i, k), adc_bits=ADC_BITS,
                                  adc_full_scale=ADC_FULL_SCALE, dtype=np.complex128)
            out.append(t_radar, np.round(cube * (_COUNTS / ADC_FULL_SCALE)))
    return {"radar": scenario.radar[i], "frames": frames, "frames_with_targets": seen_frames}


GNSS_SIGMA_M = 1.0  # the friend's own GNSS log: east and north noise (standard deviation); up GNSS_UP_RATIO x
GNSS_PERIOD_S = 1.0


def check_gnss_sigma(sigma_m: Any) -> float:
    """A simulated GNSS log's horizontal noise: in (0, 100] m (InputError naming --gnss-sigma-m)."""
    if not (isinstance(sigma_m, (int, float)) and math.isfinite(sigma_m) and 0 < sigma_m <= 100):
        raise InputError(f"must be in (0, 100] m, got {sigma_m!r}", field="--gnss-sigma-m")
    return float(sigma_m)


def _write_gnss_log(path: Path, scenario: NetworkScenario, span_s: float, seed: int, sigma_m: float) -> None:
    """The friend drone's GNSS log (true time, ENU with white GNSS noise of ``sigma_m`` east and
    north, GNSS_UP_RATIO times it up): ``--drone-track`` of ``network``. The same seed draws the
    same unit noise at any ``sigma_m``."""
    from ..calibration.solve import GNSS_UP_RATIO

    import csv

    from ..outputs import atomic_write

    rng = np.random.default_rng(np.random.SeedSequence([int(seed), 0x6E55]))
    times = np.arange(0.0, min(span_s, scenario.friend.end_s) + 1e-9, GNSS_PERIOD_S)
    with atomic_write(path, newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["time_s", "east_m", "north_m", "up_m"])
        for t in times:
            p = scenario.friend.state(float(t))[0] + rng.standard_normal(3) * (sigma_m, sigma_m, GNSS_UP_RATIO * sigma_m)
            w.writerow([f"{t:.3f}", *(f"{x:.3f}" for x in p)])


def simulate_network(layout: PathLike, out_dir: PathLike, radar: Radar, *, duration_s: Optional[float] = None,
                     frame_period_s: float = 0.5, intruders: int = 2, seed: int = 1, gnss_sigma_m: float = GNSS_SIGMA_M,
                     executor=None) -> Dict[str, Any]:
    """Simulate every radar's recording of ``layout`` (a built-in name or a layout JSON) into
    ``out_dir``; ``duration_s`` defaults to the friend's route. ``gnss_sigma_m``: the friend's GNSS
    log's horizontal noise (default 1 m, a drone's single-frequency receiver; ~0.02 m for RTK),
    up twice it; the recordings do not depend on it. Radars run on ``executor`` (any
    ``concurrent.futures.Executor``; the bits do not depend on it). Returns a summary."""
    w = radar.waveform
    if not (isinstance(frame_period_s, (int, float)) and math.isfinite(frame_period_s)
            and frame_period_s >= w.frame_duration_s):
        raise InputError(f"must be at least the frame's duration {w.frame_duration_s:.6g} s, got {frame_period_s!r}",
                         field="--frame-period-s")
    if duration_s is not None and not (math.isfinite(duration_s) and duration_s > 0):
        raise InputError(f"must be positive, got {duration_s!r}", field="--duration-s")
    gnss_sigma_m = check_gnss_sigma(gnss_sigma_m)
    if isinstance(intruders, bool) or not isinstance(intruders, int) or not 0 <= intruders <= 20:
        raise InputError(f"must be an integer in 0 .. 20, got {intruders!r}", field="--intruders")
    scenario = draw_network(layout, intruders=intruders, seed=seed, duration_s=duration_s, waveform=w,
                            fov_rad=2.0 * w.field_of_view_rad)
    span = duration_s if duration_s is not None else scenario.friend.end_s
    frames = int(math.floor(span / frame_period_s + 1e-9)) + 1
    if frames * len(scenario.radar) * w.rx * w.chirps_per_frame * w.samples_per_chirp * 4 > 16 * 2 ** 30:
        raise InputError(f"{frames} frames per radar would exceed 16 GiB of recordings: shorten --duration-s or "
                         "raise --frame-period-s", field="--duration-s")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = [out / f"{r}.h5" for r in scenario.radar]
    args = [(scenario, radar.to_dict(), i, frames, float(frame_period_s), int(seed), os.fspath(p))
            for i, p in enumerate(paths)]
    summary = map_ordered(_simulate_radar, args, executor)
    from ..calibration.io import write_json, write_sites

    write_sites(out / "sites.csv", scenario.radar, scenario.site_enu_m, heading_rad=np.mod(scenario.heading_rad,
                                                                                           2 * math.pi),
                fov_rad=scenario.fov_rad)
    times = np.arange(0.0, span + 1e-9, TRUTH_STEP_S)
    write_json(out / "truth.json", truth_document(scenario, times))
    _write_gnss_log(out / "friend_gnss.csv", scenario, span, seed, gnss_sigma_m)
    return {"radars": summary, "frames": frames, "duration_s": span, "paths": [os.fspath(p) for p in paths],
            "scenario": scenario}
