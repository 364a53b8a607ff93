"""TDM-MIMO motion compensation (conventions.md, "TDM-MIMO").

With ``tx`` transmitters taking turns, transmitter ``t``'s chirps start ``t * slot_s`` into each
chirp loop, so a target at range rate ``v`` adds ``2 pi (2 v / lambda) t slot_s`` to virtual
channels ``t * rx .. t * rx + rx - 1``: a linear phase across the virtual array that reads as an
azimuth bias. It is removed with the target's own Doppler estimate, then the azimuth is measured
again (one compensated pass per detection).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .api import FrameDetections, detect
from .radar import SPEED_OF_LIGHT, Radar

__all__ = ["compensate_tdm_motion", "detect_tdm"]


def compensate_tdm_motion(cube: np.ndarray, radar: Radar, radial_velocity_mps: float) -> np.ndarray:
    """``cube`` with each transmitter's slot phase of a target at ``radial_velocity_mps`` removed.

    The phase follows the instantaneous frequency of the sweep (conventions.md): sample ``n`` of
    transmitter ``t`` lags ``t * slot_s`` behind transmitter 0's, so it gains
    ``2 pi * 2 v t slot_s (f_0 + S n T_s) / c`` (using one wavelength leaves a bias of B / (2 f_0)).
    """
    w = radar.waveform
    if w.tx == 1:
        return cube
    slot = (np.arange(w.elements) // w.rx) * w.slot_s  # delay of each virtual channel's chirp
    frequency = w.carrier_hz + w.slope_hz_per_s * np.arange(w.samples_per_chirp) * w.sample_period_s
    phase = 2.0 * math.pi * 2.0 * radial_velocity_mps / SPEED_OF_LIGHT * np.outer(slot, frequency)
    return cube * np.exp(-1j * phase).astype(cube.dtype)[:, None, :]


def detect_tdm(cube: np.ndarray, radar: Radar, method: str = "music", **options: Any) -> FrameDetections:
    """:func:`~fmcwnet.detection.detect` with TDM motion compensation. The FFT chain gives each
    target's Doppler first (its Doppler FFT runs per channel, so the slot phases do not disturb it);
    the cube compensated with that velocity is measured again with ``method``, keeping the detection
    nearest the FFT one (within one range and one velocity cell). Radars with one transmitter:
    plain ``detect``."""
    if radar.waveform.tx == 1:
        return detect(cube, radar, method, **options)
    w = radar.waveform
    coarse = detect(cube, radar, "fft", **options)
    rows = []
    for d in coarse.detections:
        again = detect(compensate_tdm_motion(cube, radar, float(d["radial_velocity_mps"])), radar, method,
                       **options).detections
        if len(again) == 0:
            continue
        miss = (np.abs(again["range_m"] - d["range_m"]) / w.range_resolution_m +
                np.abs(again["radial_velocity_mps"] - d["radial_velocity_mps"]) / w.velocity_resolution_mps)
        k = int(np.argmin(miss))
        if miss[k] < 2.0:
            rows.append(again[k])
    table = np.array(rows, dtype=coarse.detections.dtype) if rows else coarse.detections[:0]
    return FrameDetections(model_order=len(table), detections=table, method=method,
                           mode=coarse.mode if method == "fft" else radar.estimator.mode)
