"""The reader interface: what every recording format gives the rest of the package.

A reader is one class deriving from :class:`FrameSource` plus one :func:`register_reader` call
(``sniff(path) -> bool`` by content, ``open(path, **options)``); :func:`fmcwnet.recording.open`
picks the reader by ``format=`` or by content. Frames come out one at a time, so memory stays
bounded by one frame whatever the length of the recording.
"""

from __future__ import annotations

import abc
import json
import math
import os
from dataclasses import dataclass
from typing import Any, Callable, Dict, Iterator, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from ..detection.api import check_cube
from ..detection.radar import Radar
from ..errors import InputError

__all__ = ["FrameSource", "Reader", "register_reader", "readers", "reader_for", "check_site", "check_heading",
           "check_times", "check_frame_shape", "frame_clock"]

PathLike = Union[str, os.PathLike]

_SITE_KEYS = (("lat_deg", "lon_deg", "height_m"), ("east_m", "north_m", "up_m"))


class FrameSource(abc.ABC):
    """One radar's frame stream. Subclasses set the attributes in ``__init__`` and implement
    :meth:`_read` (frame ``i`` as stored) and :meth:`close`.

    - ``radar`` (:class:`~fmcwnet.detection.Radar`), ``radar_id`` (str), ``site`` (dict or None),
      ``heading_deg`` (float or None), ``time_s`` (F,) float64 (the radar's clock at each frame start)
    - ``len(source)`` frames; ``for time_s, cube in source`` yields complex64 cubes (L, P, N);
      :meth:`frame` reads one; :meth:`raw_frames` yields frames as stored ((L, P, N, 2) int16 I/Q
      for int16 recordings).
    """

    source: str
    radar: Radar
    radar_id: str
    site: Optional[Dict[str, float]]
    heading_deg: Optional[float]
    time_s: np.ndarray
    dtype: str  # "complex64" | "int16"

    def __len__(self) -> int:
        return int(self.time_s.size)

    @abc.abstractmethod
    def _read(self, index: int) -> np.ndarray:
        """Frame ``index`` as stored."""

    @abc.abstractmethod
    def close(self) -> None:
        """Release the file."""

    def raw_frame(self, index: int) -> np.ndarray:
        """Frame ``index`` as stored (complex64 (L, P, N) or int16 (L, P, N, 2))."""
        if not 0 <= index < len(self):
            raise IndexError(f"frame {index} outside [0, {len(self)})")
        return self._read(index)

    def frame(self, index: int) -> np.ndarray:
        """Frame ``index`` as a complex64 (L, P, N) cube, checked (finite, the radar's shape)."""
        cube = to_complex(self.raw_frame(index))
        return check_cube(cube, self.radar, source=f"{self.source}: frame {index}")

    def raw_frames(self) -> Iterator[Tuple[float, np.ndarray]]:
        for i in range(len(self)):
            yield float(self.time_s[i]), self.raw_frame(i)

    def __iter__(self) -> Iterator[Tuple[float, np.ndarray]]:
        for i in range(len(self)):
            yield float(self.time_s[i]), self.frame(i)

    def __enter__(self) -> "FrameSource":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    @property
    def duration_s(self) -> float:
        """Radar time covered: last frame start - first frame start + one frame period (0 if empty)."""
        t = self.time_s
        if t.size == 0:
            return 0.0
        period = float(np.median(np.diff(t))) if t.size > 1 else self.radar.waveform.chirps_per_frame * \
            self.radar.waveform.chirp_interval_s
        return float(t[-1] - t[0]) + period


def to_complex(frame: np.ndarray) -> np.ndarray:
    """An int16 (..., 2) I/Q frame as complex64 I + jQ (ADC counts); complex frames unchanged."""
    if frame.dtype == np.int16:
        out = np.empty(frame.shape[:-1], dtype=np.complex64)
        out.real = frame[..., 0]
        out.imag = frame[..., 1]
        return out
    return frame


@dataclass(frozen=True)
class Reader:
    """One recording format: ``name`` (the ``format=`` value), ``sniff(path) -> bool`` (by content)
    and ``open(path, **options) -> FrameSource``."""

    name: str
    description: str
    sniff: Callable[[str], bool]
    open: Callable[..., FrameSource]


_READERS: List[Reader] = []


def register_reader(reader: Reader) -> Reader:
    if any(r.name == reader.name for r in _READERS):
        raise ValueError(f"reader {reader.name!r} registered twice")
    _READERS.append(reader)
    return reader


def readers() -> Tuple[Reader, ...]:
    return tuple(_READERS)


def reader_for(path: PathLike, format: Optional[str] = None) -> Reader:
    """The reader named ``format``, or the first whose ``sniff`` recognises the file's content."""
    names = ", ".join(r.name for r in _READERS)
    if format is not None:
        for r in _READERS:
            if r.name == format:
                return r
        raise InputError(f"unknown format {format!r} (known: {names})", field="format")
    path = os.fspath(path)
    if not os.path.exists(path):
        raise InputError("file not found", source=path)
    if os.path.isdir(path):
        raise InputError("is a directory, expected a recording file", source=path)
    for r in _READERS:
        if r.sniff(path):
            return r
    raise InputError(f"not a recording this package can identify by content; name the format (known: {names})",
                     source=path)


def read_magic(path: str, size: int) -> bytes:
    try:
        with open(path, "rb") as fh:
            return fh.read(size)
    except OSError:
        return b""


# --- checks shared by every reader (one rule, one place) ---------------------------------------------------------

def check_times(time_s: Any, frames: int, source: str, field: str = "time_s") -> np.ndarray:
    """``time_s`` as float64 (F,): finite, strictly increasing, one per frame."""
    t = np.asarray(time_s)
    if t.ndim != 1 or t.size != frames:
        raise InputError(f"must have shape ({frames},), one time per frame, got {t.shape}", source=source, field=field)
    if t.size and not np.issubdtype(t.dtype, np.number):
        raise InputError(f"must be numbers, got dtype {t.dtype}", source=source, field=field)
    t = t.astype(np.float64)
    bad = np.flatnonzero(~np.isfinite(t))
    if bad.size:
        raise InputError(f"non-finite time at frame {bad[0]}", source=source, field=field)
    bad = np.flatnonzero(np.diff(t) <= 0)
    if bad.size:
        k = int(bad[0]) + 1
        raise InputError(f"must increase: frame {k} at {t[k]!r} s after frame {k - 1} at {t[k - 1]!r} s",
                         source=source, field=field)
    return t


def frame_clock(frames: int, time_s: Optional[Sequence[float]], frame_period_s: Optional[float],
                source: str) -> np.ndarray:
    """Frame start times: ``time_s`` (checked) or ``k * frame_period_s``; exactly one must be given."""
    if (time_s is None) == (frame_period_s is None):
        raise InputError("give exactly one of time_s or frame_period_s (the format carries no clock)",
                         source=source, field="time_s")
    if time_s is not None:
        return check_times(time_s, frames, source)
    period = float(frame_period_s)  # type: ignore[arg-type]
    if not np.isfinite(period) or period <= 0:
        raise InputError(f"must be positive, got {frame_period_s!r}", source=source, field="frame_period_s")
    return np.arange(frames, dtype=np.float64) * period


def check_frame_shape(shape: Tuple[int, ...], dtype: np.dtype, radar: Radar, source: str,
                      field: str = "frames") -> str:
    """Check a frame stack's shape (F, L, P, N) complex64 or (F, L, P, N, 2) int16 against the radar;
    return "complex64" or "int16"."""
    w = radar.waveform
    want = (w.elements, w.chirps_per_frame, w.samples_per_chirp)
    if dtype == np.complex64:
        kind, rank, tail = "complex64", 4, ()
    elif dtype == np.int16:
        kind, rank, tail = "int16", 5, (2,)
    else:
        raise InputError(f"dtype must be complex64 (F, L, P, N) or int16 (F, L, P, N, 2), got {dtype}",
                         source=source, field=field)
    if len(shape) != rank or tuple(shape[1:4]) != want or tuple(shape[4:]) != tail:
        expect = "(F, " + ", ".join(str(x) for x in want + tail) + ")"
        raise InputError(f"{kind} frames must have shape {expect} (F, tx x rx, chirps_per_frame, samples_per_chirp"
                         f"{', I/Q' if tail else ''}), got {tuple(shape)}", source=source, field=field)
    return kind


def check_site(site: Any, source: str, field: str = "site") -> Optional[Dict[str, float]]:
    """A site: None, or a JSON object (or its text) {"lat_deg","lon_deg","height_m"} or
    {"east_m","north_m","up_m"} of finite numbers."""
    if site is None:
        return None
    if isinstance(site, (str, bytes)):
        try:
            site = json.loads(site)
        except json.JSONDecodeError as exc:
            raise InputError(f"not JSON text ({exc.msg})", source=source, field=field) from None
    if not isinstance(site, Mapping):
        raise InputError(f"must be a JSON object, got {type(site).__name__}", source=source, field=field)
    for keys in _SITE_KEYS:
        if set(site) == set(keys):
            out = {}
            for k in keys:
                x = site[k]
                if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
                    raise InputError(f"{k} must be a finite number, got {x!r}", source=source, field=field)
                out[k] = float(x)
            if "lat_deg" in out and (abs(out["lat_deg"]) > 90 or abs(out["lon_deg"]) > 180):
                raise InputError(f"latitude/longitude out of range: {out}", source=source, field=field)
            return out
    raise InputError(f"must have exactly the keys {' or '.join(str(list(k)) for k in _SITE_KEYS)}, got {sorted(site)}",
                     source=source, field=field)


def check_heading(heading_deg: Any, source: str, field: str = "heading_deg") -> Optional[float]:
    if heading_deg is None:
        return None
    if isinstance(heading_deg, (bool, str, bytes)) or not np.isscalar(heading_deg):
        raise InputError(f"must be a number, got {heading_deg!r}", source=source, field=field)
    x = float(heading_deg)
    if not math.isfinite(x) or abs(x) > 360.0:
        raise InputError(f"must be finite, within [-360, 360] deg, got {x!r}", source=source, field=field)
    return x
