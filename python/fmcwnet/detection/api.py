"""Detection on one frame: input checks, the MUSIC and FFT detectors of the core, the frame simulator.

Cubes are numpy arrays of shape (L, P, N) = (rx, chirps, fast-time samples), complex64 or
complex128 (conventions.md). SI units inside; degrees only in fields named ``_deg``.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from typing import Any, Iterable, List, Optional, Sequence, Union

import numpy as np

from .. import _core
from ..errors import InputError
from .detector import DETECTION_DTYPE, Detector, FrameDetections
from .maps import fft_maps, music_maps
from .radar import Radar

__all__ = ["DETECTION_DTYPE", "FrameDetections", "check_cube", "load_cube", "detect", "Target",
           "simulate_frame"]

METHODS = ("music", "fft")


def check_cube(cube: Any, radar: Optional[Radar] = None, *, source: Optional[str] = None) -> np.ndarray:
    """Return ``cube`` as a C-contiguous complex array after checking rank, dtype, finiteness and
    (given ``radar``) the shape (rx, chirps_per_frame, samples_per_chirp); InputError otherwise."""
    if not isinstance(cube, np.ndarray):
        raise InputError(f"must be a numpy array, got {type(cube).__name__}", source=source, field="cube")
    if cube.ndim != 3:
        raise InputError(f"must have rank 3 (L, P, N) = (rx, chirps, samples), got shape {cube.shape}",
                         source=source, field="cube")
    if cube.dtype not in (np.complex64, np.complex128):
        raise InputError(f"dtype must be complex64 or complex128 (I + jQ), got {cube.dtype}", source=source,
                         field="cube")
    if radar is not None:
        w = radar.waveform
        want = (w.elements, w.chirps_per_frame, w.samples_per_chirp)
        if cube.shape != want:
            raise InputError(f"shape {cube.shape} does not match the waveform (tx x rx, chirps_per_frame, "
                             f"samples_per_chirp) = {want}", source=source, field="cube")
    finite = np.isfinite(cube)
    if not finite.all():
        l, p, n = np.argwhere(~finite)[0]
        raise InputError(f"non-finite sample at [{l}, {p}, {n}] ({np.count_nonzero(~finite)} in all)",
                         source=source, field="cube")
    return np.ascontiguousarray(cube)


def load_cube(path: Union[str, os.PathLike]) -> np.ndarray:
    """Load a cube from a .npy file (no pickles); checks rank, dtype and finiteness."""
    try:
        cube = np.load(os.fspath(path), allow_pickle=False)
    except FileNotFoundError:
        raise InputError("file not found", source=path) from None
    except IsADirectoryError:
        raise InputError("is a directory, expected a .npy file", source=path) from None
    except (ValueError, OSError, EOFError) as exc:
        raise InputError(f"not a readable .npy array ({' '.join(str(exc).split())})", source=path) from None
    if not isinstance(cube, np.ndarray):  # an .npz archive
        raise InputError("is an .npz archive, expected one .npy array", source=path)
    return check_cube(cube, source=os.fspath(path))


def detect(cube: np.ndarray, radar: Radar, method: str = "music", *, mode: Optional[str] = None,
           threads: int = 0, maps: bool = False) -> FrameDetections:
    """Detect targets in one frame.

    ``method`` "music" runs the smoothed 3D autocorrelation + MUSIC of Choi 2018 in the radar's
    estimator mode ("paper" or "zoom"; ``mode`` overrides it); "fft" runs the conventional chain
    (range/Doppler FFTs, CFAR, phase-comparison azimuth) with the radar's ``fft`` settings.
    ``maps=True`` also returns the range-Doppler and range-azimuth maps for plotting (MUSIC: max
    projections of the whole-band pseudo-spectrum; FFT: the FFT power maps). ``threads`` 0 = all cores.
    """
    if method not in METHODS:
        raise InputError(f"must be one of {', '.join(METHODS)}, got {method!r}", field="method")
    if mode is not None and mode not in ("paper", "zoom"):
        raise InputError(f"must be 'paper' or 'zoom', got {mode!r}", field="mode")
    cube = check_cube(cube, radar)
    if method == "music":
        mode = radar.estimator.mode if mode is None else mode
        found = Detector(radar, threads, method="music" if mode == "paper" else "zoom").process(cube)
    else:
        found = Detector(radar, threads, method="fft").process(cube)
    if maps:
        found.maps = music_maps(cube, radar, threads) if method == "music" else fft_maps(cube, radar, threads)
    return found


@dataclass(frozen=True)
class Target:
    """A point target of the simulator: range (m), azimuth (rad, positive toward element 0),
    radial velocity (m/s, positive = receding) and SNR (dB, per sample per element)."""

    range_m: float
    azimuth_rad: float = 0.0
    radial_velocity_mps: float = 0.0
    snr_db: float = 20.0


def simulate_frame(radar: Radar, targets: Sequence[Target], clutter: Iterable[Target] = (), *, seed: int = 1,
                   dtype: Union[type, np.dtype] = np.complex64, **options: Any) -> np.ndarray:
    """Simulate one frame of beat samples (L, P, N) with the core simulator: ``targets`` plus
    stationary ``clutter`` returns (their velocity must be 0) in unit-power white noise, seeded.

    Targets outside the radar's unambiguous range, velocity or field of view are rejected (they
    would alias). Further keyword ``options`` go to the core's SimulationOptions (e.g.
    ``adc_bits=12``, ``leakage_snr_db=50``, ``noise=False``).
    """
    w = radar.waveform
    targets, clutter = list(targets), list(clutter)
    checked: List[Any] = []
    for kind, items in (("target", targets), ("clutter", clutter)):
        for i, t in enumerate(items, start=1):
            _check_scatterer(t, w, f"{kind} {i}", stationary=kind == "clutter")
            checked.append(_core.Scatterer(range_m=t.range_m, azimuth_rad=t.azimuth_rad,
                                           radial_velocity_mps=t.radial_velocity_mps, snr_db=t.snr_db))
    opts = _core.SimulationOptions(targets=checked[:len(targets)], clutter=checked[len(targets):], seed=seed,
                                   **options)
    cube = _core.simulate_frame(w, opts).cube
    return np.ascontiguousarray(cube, dtype=dtype)


def _check_scatterer(t: Target, w: "_core.Waveform", name: str, stationary: bool) -> None:
    values = (t.range_m, t.azimuth_rad, t.radial_velocity_mps, t.snr_db)
    if not all(isinstance(x, (int, float)) and math.isfinite(x) for x in values):
        raise InputError(f"values must be finite numbers, got {values}", field=name)
    max_range = w.max_range_m
    if not 0.0 < t.range_m < max_range:
        raise InputError(f"range {t.range_m} m is outside (0, {max_range:.6g}) m, the unambiguous range",
                         field=name)
    fov = w.field_of_view_rad
    if abs(t.azimuth_rad) >= fov:
        raise InputError(f"azimuth {math.degrees(t.azimuth_rad):.6g} deg is outside the field of view "
                         f"+-{math.degrees(fov):.6g} deg", field=name)
    vmax = w.max_velocity_mps
    if stationary and t.radial_velocity_mps != 0.0:
        raise InputError("clutter is stationary: radial velocity must be 0", field=name)
    if not -vmax <= t.radial_velocity_mps < vmax:
        raise InputError(f"radial velocity {t.radial_velocity_mps} m/s is outside [-{vmax:.6g}, {vmax:.6g}) m/s",
                         field=name)
