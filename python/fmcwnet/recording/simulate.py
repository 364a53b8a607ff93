"""A simulated recording: point targets moving at constant radial velocity, frame by frame.

Frame ``k`` starts at ``t_k = k * frame_period_s``; each target's range at that frame's start is
``R_k = R_0 + v * t_k`` (its azimuth stays put) and the core simulator draws the frame (it models
the motion within the frame itself). Every frame has its own seed derived from ``seed`` and ``k``.
"""

from __future__ import annotations

import math
import os
from dataclasses import replace
from pathlib import Path
from typing import Any, Callable, Iterable, Mapping, Optional, Sequence, Union

import numpy as np

from ..detection.api import Target, simulate_frame
from ..detection.radar import Radar
from ..errors import InputError
from .hdf5 import Writer

__all__ = ["MovingTarget", "simulate_recording", "frame_seed", "targets_at"]

PathLike = Union[str, os.PathLike]
MovingTarget = Target  # a Target's range is its range at t = 0; it moves at radial_velocity_mps


def frame_seed(seed: int, frame: int) -> int:
    """The simulator seed of frame ``frame`` of a recording seeded ``seed`` (independent streams)."""
    return int(np.random.SeedSequence([int(seed), int(frame)]).generate_state(1, dtype=np.uint32)[0])


def targets_at(targets: Sequence[Target], time_s: float) -> list:
    """The targets at radar time ``time_s``: each range advanced by its radial velocity."""
    return [replace(t, range_m=t.range_m + t.radial_velocity_mps * time_s) for t in targets]


def simulate_recording(path: PathLike, radar: Radar, targets: Sequence[Target], *, frames: int,
                       frame_period_s: float, clutter: Iterable[Target] = (), seed: int = 1, radar_id: str = "radar",
                       site: Optional[Mapping[str, float]] = None, heading_deg: Optional[float] = None,
                       start_time_s: float = 0.0, inputs: Iterable[Optional[PathLike]] = (),
                       progress: Optional[Callable[[int], Any]] = None, **options: Any) -> Path:
    """Write an HDF5 recording of ``frames`` frames of moving ``targets`` and stationary
    ``clutter``. Every target must stay inside the unambiguous range for the whole recording
    (checked before any frame is simulated). ``options`` go to the core's SimulationOptions."""
    targets, clutter = list(targets), list(clutter)
    if isinstance(frames, bool) or not isinstance(frames, int) or frames < 1:
        raise InputError(f"must be a positive integer, got {frames!r}", field="frames")
    w = radar.waveform
    frame_s = w.chirps_per_frame * w.chirp_interval_s
    if not (isinstance(frame_period_s, (int, float)) and math.isfinite(frame_period_s)) or frame_period_s < frame_s:
        raise InputError(f"must be at least the frame's duration {frame_s:.6g} s (chirps_per_frame x "
                         f"chirp_interval_s), got {frame_period_s!r}", field="frame_period_s")
    if not targets and not clutter:
        raise InputError("give at least one target or clutter return", field="targets")
    end_s = (frames - 1) * frame_period_s
    max_range = w.max_range_m
    for i, t in enumerate(targets, start=1):
        last = t.range_m + t.radial_velocity_mps * end_s
        if not (0.0 < t.range_m < max_range and 0.0 < last < max_range):
            raise InputError(f"range goes from {t.range_m:.6g} m to {last:.6g} m over {end_s:.6g} s; it must stay "
                             f"inside (0, {max_range:.6g}) m, the unambiguous range", field=f"target {i}")
    simulate_frame(radar, targets, clutter, seed=seed, **options)  # checks every other field once, up front
    with Writer(path, radar, radar_id=radar_id, site=site, heading_deg=heading_deg, inputs=inputs) as out:
        for k in range(frames):
            t_k = k * frame_period_s
            cube = simulate_frame(radar, targets_at(targets, t_k), clutter, seed=frame_seed(seed, k), **options)
            out.append(start_time_s + t_k, cube)
            if progress is not None:
                progress(k + 1)
    return out.path
