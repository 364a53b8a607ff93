"""The per-frame detector behind detect-stream: one function, so the streaming ``Detector`` of the
core replaces the one-shot ``detect`` here and nowhere else."""

from __future__ import annotations

import math
from typing import Callable

import numpy as np

from ..detection import api as detection_api
from ..detection.radar import Radar
from ..detection.tdm import detect_tdm

__all__ = ["frame_detector"]


def frame_detector(radar: Radar, method: str = "music", threads: int = 0) -> Callable[[np.ndarray], np.ndarray]:
    """A callable cube -> (n, 4) float array [range_m, azimuth_rad, radial_velocity_mps, power_db].
    TDM-MIMO radars (tx > 1) get the motion-compensated azimuths of :func:`detect_tdm`."""
    detector_class = getattr(detection_api, "Detector", None)  # the streaming detector, once on main
    if detector_class is not None and radar.waveform.tx == 1:
        detector = detector_class(radar, threads=threads) if method == "music" else \
            detector_class(radar, threads=threads, method=method)

        def run(cube: np.ndarray) -> np.ndarray:
            return _rows(detector.process(cube))
    else:
        def run(cube: np.ndarray) -> np.ndarray:
            return _rows(detect_tdm(cube, radar, method, threads=threads))
    return run


def _rows(found) -> np.ndarray:
    table = getattr(found, "detections", found)
    if isinstance(table, np.ndarray) and table.dtype.names:  # a structured array (FrameDetections of detect)
        return np.column_stack([table["range_m"], np.radians(table["azimuth_deg"]), table["radial_velocity_mps"],
                                table["power_db"]]).astype(float, copy=False).reshape(-1, 4)
    out = np.empty((len(table), 4))  # a list-like of detection objects (the streaming Detector)
    for i, d in enumerate(table):
        out[i] = (d.range_m, math.radians(d.azimuth_deg), d.radial_velocity_mps, d.power_db)
    return out
