"""The per-frame detector behind detect-stream: one function, so the streaming ``Detector`` of the
core replaces the one-shot ``detect`` here and nowhere else."""

from __future__ import annotations

import math
from typing import Callable

import numpy as np

from ..detection.detector import METHODS, Detector
from ..detection.radar import Radar
from ..detection.tdm import detect_tdm
from ..errors import InputError

__all__ = ["frame_detector", "METHODS"]


def frame_detector(radar: Radar, method: str = "music", threads: int = 0) -> Callable[[np.ndarray], np.ndarray]:
    """A callable cube -> (n, 4) float array [range_m, azimuth_rad, radial_velocity_mps, power_db].
    ``method``: "music" = MUSIC in the radar's mode (RADAR.json ``estimator.mode``), "zoom" = zoom
    mode whatever the radar file says, "fft" = the FFT + CFAR chain. TDM-MIMO radars (tx > 1) get
    the motion-compensated azimuths of :func:`detect_tdm`."""
    if method not in METHODS:
        raise InputError(f"must be one of {', '.join(METHODS)}, got {method!r}", field="method")
    if radar.waveform.tx == 1:
        detector = Detector(radar, threads=threads) if method == "music" else \
            Detector(radar, threads=threads, method=method)

        def run(cube: np.ndarray) -> np.ndarray:
            return _rows(detector.process(cube))
    elif method == "zoom":
        def run(cube: np.ndarray) -> np.ndarray:
            return _rows(detect_tdm(cube, radar, "music", threads=threads, mode="zoom"))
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
