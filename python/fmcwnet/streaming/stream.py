"""Frames -> plots: the detector per frame, the per-radar tracker, one plot per confirmed track.

Each plot is the detection the tracker assigned to a confirmed track in that frame (a measurement,
not the filtered state, so calibration sees independent errors); coasting tracks give no plot.
With ``update_period_s`` a track reports at most once per period. Azimuths are referred to north:
``A = heading_deg + phi`` (docs/conventions.md), wrapped to [0, 360).
"""

from __future__ import annotations

import math
import os
import sys
import time
from typing import Any, Dict, Iterator, List, Optional, Union

from .. import _core
from ..detection.radar import Radar
from ..errors import InputError
from .. import recording
from .frames import frame_detector
from .plots import PlotRow

__all__ = ["detect_stream", "iter_plots", "as_tracker_options", "StreamStats"]

PathLike = Union[str, os.PathLike]


def as_tracker_options(options: Union[None, "_core.TrackerOptions", Dict[str, Any]] = None) -> "_core.TrackerOptions":
    """TrackerOptions from None (defaults), a dict of fields, or TrackerOptions itself (validated)."""
    if options is None:
        return _core.TrackerOptions()
    if isinstance(options, dict):
        return _core.TrackerOptions(**options)
    options.validate()
    return options


class StreamStats:
    """Counters of one run: frames, plots, wall seconds, radar seconds (real-time factor = radar / wall)."""

    def __init__(self) -> None:
        self.frames = 0
        self.plots = 0
        self.wall_s = 0.0
        self.radar_s = 0.0
        self.confirmed_tracks = 0
        self.interrupted = False

    @property
    def real_time_factor(self) -> float:
        return self.radar_s / self.wall_s if self.wall_s > 0 else math.inf


def iter_plots(source: "recording.FrameSource", *, heading_deg: Optional[float] = None,
               tracker_options: Any = None, update_period_s: Optional[float] = None, method: str = "music",
               threads: int = 0, progress: bool = False, stats: Optional[StreamStats] = None) -> Iterator[PlotRow]:
    """Yield the plots of an open recording frame by frame (memory bounded by one frame)."""
    options = as_tracker_options(tracker_options)
    if update_period_s is not None and not (math.isfinite(update_period_s) and update_period_s > 0):
        raise InputError(f"must be positive, got {update_period_s!r}", field="update_period_s")
    heading = source.heading_deg if heading_deg is None else heading_deg
    if heading is None:
        print(f"warning: {source.source}: no heading_deg (recording attribute or SITES.csv): azimuths are from "
              "boresight, not north", file=sys.stderr)
        heading = 0.0
    detect = frame_detector(source.radar, method, threads)
    tracker = _core.Tracker(options)
    stats = stats if stats is not None else StreamStats()
    frame_s = source.duration_s / len(source) if len(source) else 0.0
    last_report: Dict[int, float] = {}
    bar = _progress_bar(len(source), source.source) if progress else None
    start = time.perf_counter()
    try:
        for time_s, cube in source:
            found = detect(cube)
            reports = tracker.update(time_s, found)
            for r in reports:
                if not (r.confirmed and r.updated):
                    continue
                if update_period_s is not None:
                    last = last_report.get(r.track_id)
                    if last is not None and time_s - last < update_period_s * (1 - 1e-9):
                        continue
                    last_report[r.track_id] = time_s
                d = found[r.detection]
                azimuth_deg = math.fmod(heading + math.degrees(d[1]), 360.0) % 360.0
                stats.plots += 1
                yield PlotRow(time_s, source.radar_id, float(d[0]), azimuth_deg, float(d[2]), float(d[3]),
                              int(r.track_id))
            stats.frames += 1
            stats.radar_s += frame_s
            stats.wall_s = time.perf_counter() - start
            stats.confirmed_tracks = int(tracker.confirmed_count)
            if bar is not None:
                bar.update(1)
                bar.set_postfix_str(f"{stats.real_time_factor:.2f}x real time, {stats.confirmed_tracks} tracks",
                                    refresh=False)
    finally:
        if bar is not None:
            bar.close()


def _progress_bar(total: int, name: str):
    from tqdm import tqdm

    return tqdm(total=total, unit="frame", desc=os.path.basename(name), file=sys.stderr)


def detect_stream(recording_path: PathLike, *, radar: Optional[Radar] = None, heading_deg: Optional[float] = None,
                  tracker_options: Any = None, progress: bool = False, update_period_s: Optional[float] = None,
                  method: str = "music", threads: int = 0, format: Optional[str] = None,
                  stats: Optional[StreamStats] = None) -> List[PlotRow]:
    """Run the detector and the tracker over a recording; return the plots (what ``fmcwnet
    detect-stream`` writes). ``radar`` overrides the recording's RADAR.json, ``heading_deg`` its
    heading; ``tracker_options`` is a TrackerOptions or a dict of its fields."""
    with recording.open(recording_path, format=format, **({"radar": radar} if radar is not None else {})) as src:
        return list(iter_plots(src, heading_deg=heading_deg, tracker_options=tracker_options,
                               update_period_s=update_period_s, method=method, threads=threads, progress=progress,
                               stats=stats))
