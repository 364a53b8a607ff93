"""Detection on one frame: input checks, the MUSIC and FFT detectors of the core, the frame simulator.

Cubes are numpy arrays of shape (L, P, N) = (rx, chirps, fast-time samples), complex64 or
complex128 (docs/conventions.md). SI units inside; degrees only in fields named ``_deg``.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from typing import Any, Iterable, List, Optional, Sequence, Union

import numpy as np

from .. import _core
from ..errors import InputError
from ..files import open_input
from .detector import DETECTION_DTYPE, Detector, FrameDetections
from .maps import fft_maps, music_maps
from .radar import Radar

__all__ = ["DETECTION_DTYPE", "FrameDetections", "check_cube", "load_cube", "detect", "Target",
           "simulate_frame"]

METHODS = ("music", "fft")


def check_cube(cube: Any, radar: Optional[Radar] = None, *, source: Optional[str] = None) -> np.ndarray:
    """Return ``cube`` as a C-contiguous complex array after the core's cube rule
    (``_core.check_cube``: rank, dtype, finiteness and, given ``radar``, the shape (rx,
    chirps_per_frame, samples_per_chirp)); InputError naming ``source`` and the field otherwise."""
    try:
        _core.check_cube(cube, None if radar is None else radar.waveform)
    except InputError as exc:
        raise InputError(exc.reason, source=source, field="cube") from None
    return np.ascontiguousarray(cube)


def load_cube(path: Union[str, os.PathLike]) -> np.ndarray:
    """Load a cube from a .npy file (no pickles); checks rank, dtype and finiteness. The header is
    read first: a shape beyond the file's size or the memory budget is refused before allocating."""
    _check_npy_header(path)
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


def _check_npy_header(path: Union[str, os.PathLike]) -> None:
    """The .npy header's shape and dtype, checked against the file size and the core's memory
    budget (``_core.MEMORY_BUDGET_BYTES``) before ``np.load`` allocates the array."""
    import tokenize

    fmt = np.lib.format
    with open_input(os.fspath(path), binary=True, expected="a .npy file") as fh:
        try:
            version = fmt.read_magic(fh)
            if version == (1, 0):
                shape, _, dtype = fmt.read_array_header_1_0(fh)
            elif version == (2, 0):
                shape, _, dtype = fmt.read_array_header_2_0(fh)
            else:
                raise InputError(f"unsupported .npy format version {version[0]}.{version[1]}", source=path)
        except (ValueError, SyntaxError, TypeError, EOFError, OverflowError, tokenize.TokenError) as exc:
            raise InputError(f"not a readable .npy array (bad header: {' '.join(str(exc).split())[:200]})",
                             source=path) from None
        offset = fh.tell()
        size = os.fstat(fh.fileno()).st_size
    if dtype.hasobject:
        raise InputError("not a readable .npy array: it holds Python objects (a pickle), expected a complex array",
                         source=path)
    if any(int(n) > _core.MEMORY_BUDGET_BYTES for n in shape):  # even beside a 0: numpy's int64 would overflow
        raise InputError(f"its header declares a dimension beyond the memory budget (shape {tuple(shape)})"[:300],
                         source=path)
    count = 1
    for n in shape:
        count *= int(n)
    nbytes = count * dtype.itemsize
    if nbytes > _core.MEMORY_BUDGET_BYTES:
        raise InputError(f"its header declares {nbytes / 2**30:.3g} GiB (shape {tuple(shape)}), more than the memory "
                         f"budget of {_core.MEMORY_BUDGET_BYTES / 2**30:g} GiB", source=path)
    if nbytes > size - offset:
        raise InputError(f"truncated: the header declares {nbytes} bytes of data (shape {tuple(shape)}), the file "
                         f"holds {size - offset}", source=path)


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
    for items in (targets, clutter):  # checked by the core (source "targets"/"clutter", index, field)
        for t in items:
            checked.append(_core.Scatterer(range_m=t.range_m, azimuth_rad=t.azimuth_rad,
                                           radial_velocity_mps=t.radial_velocity_mps, snr_db=t.snr_db))
    opts = _core.SimulationOptions(targets=checked[:len(targets)], clutter=checked[len(targets):], seed=seed,
                                   **options)
    cube = _core.simulate_frame(w, opts).cube
    return np.ascontiguousarray(cube, dtype=dtype)
