"""Two more readers: ``.npy`` frame stacks and raw int16 files with a stated layout.

Neither format carries the radar or the clock: ``radar`` is required, and either ``time_s`` (one
per frame) or ``frame_period_s`` (frame ``k`` starts at ``k * frame_period_s``).
"""

from __future__ import annotations

import os
from tokenize import TokenError
from typing import Any, Optional, Sequence, Union

import numpy as np

from ..detection.radar import Radar
from ..errors import InputError
from .source import (FrameSource, Reader, check_frame_shape, check_heading, check_site, frame_clock, read_magic,
                     register_reader)

__all__ = ["NpyStack", "RawInt16", "RAW_AXES"]

PathLike = Union[str, os.PathLike]
NPY_MAGIC = b"\x93NUMPY"
# Raw layout letters: F frame, L receiver, P chirp, N fast-time sample, C component (I then Q).
RAW_AXES = "FLPNC"


class _Headless(FrameSource):
    def _meta(self, radar: Optional[Radar], radar_id: Optional[str], site: Any, heading_deg: Any) -> None:
        if radar is None:
            raise InputError("this format carries no radar: give the radar (RADAR.json)", source=self.source,
                             field="radar")
        self.radar = radar
        self.radar_id = radar_id if radar_id else os.path.splitext(os.path.basename(self.source))[0]
        self.site = check_site(site, self.source)
        self.heading_deg = check_heading(heading_deg, self.source)

    def close(self) -> None:
        self._data = None


class NpyStack(_Headless):
    """A ``.npy`` array (F, L, P, N) complex64 or (F, L, P, N, 2) int16, memory-mapped."""

    def __init__(self, path: PathLike, *, radar: Optional[Radar] = None, time_s: Optional[Sequence[float]] = None,
                 frame_period_s: Optional[float] = None, radar_id: Optional[str] = None, site: Any = None,
                 heading_deg: Any = None) -> None:
        self.source = os.fspath(path)
        self._meta(radar, radar_id, site, heading_deg)
        try:
            data = np.load(self.source, mmap_mode="r", allow_pickle=False)
        except FileNotFoundError:
            raise InputError("file not found", source=self.source) from None
        except (ValueError, OSError, EOFError, SyntaxError, TokenError) as exc:  # a malformed header too
            raise InputError(f"not a readable .npy array (truncated? {' '.join(str(exc).split())[:200]})",
                             source=self.source) from None
        self.dtype = check_frame_shape(data.shape, data.dtype, self.radar, self.source, "frames")
        self._data = data
        self.time_s = frame_clock(data.shape[0], time_s, frame_period_s, self.source)

    def _read(self, index: int) -> np.ndarray:
        return np.array(self._data[index])


class RawInt16(_Headless):
    """A headerless file of little-endian int16 I/Q samples in the axis order ``layout``, a
    permutation of "FLPNC" (F frame, L receiver, P chirp, N sample, C = I then Q; the default
    "FLPNC" is the HDF5 int16 layout). The frame count follows from the file size, which must be a
    whole number of frames."""

    def __init__(self, path: PathLike, *, radar: Optional[Radar] = None, layout: str = RAW_AXES,
                 time_s: Optional[Sequence[float]] = None, frame_period_s: Optional[float] = None,
                 radar_id: Optional[str] = None, site: Any = None, heading_deg: Any = None) -> None:
        self.source = os.fspath(path)
        self._meta(radar, radar_id, site, heading_deg)
        if sorted(layout) != sorted(RAW_AXES) or layout[0] != "F":
            raise InputError(f"must be a permutation of {RAW_AXES!r} starting with F, got {layout!r}",
                             source=self.source, field="layout")
        w = self.radar.waveform
        sizes = {"L": w.elements, "P": w.chirps_per_frame, "N": w.samples_per_chirp, "C": 2}
        per_frame = 2 * w.elements * w.chirps_per_frame * w.samples_per_chirp
        try:
            nbytes = os.path.getsize(self.source)
        except FileNotFoundError:
            raise InputError("file not found", source=self.source) from None
        frame_bytes = 2 * per_frame
        if nbytes == 0 or nbytes % frame_bytes:
            raise InputError(f"size {nbytes} bytes is not a whole number of frames of {frame_bytes} bytes "
                             f"(truncated, or the wrong radar/layout?)", source=self.source)
        frames = nbytes // frame_bytes
        shape = (frames,) + tuple(sizes[a] for a in layout[1:])
        self._data = np.memmap(self.source, dtype="<i2", mode="r", shape=shape)
        self._order = tuple(layout[1:].index(a) for a in "LPNC")
        self.dtype = "int16"
        self.time_s = frame_clock(frames, time_s, frame_period_s, self.source)

    def _read(self, index: int) -> np.ndarray:
        return np.ascontiguousarray(np.transpose(self._data[index], self._order), dtype=np.int16)


register_reader(Reader(name="npy", description=".npy stack (F, L, P, N) complex64 or (F, L, P, N, 2) int16",
                       sniff=lambda path: read_magic(path, 6) == NPY_MAGIC, open=NpyStack))
register_reader(Reader(name="raw-int16", description="headerless little-endian int16 I/Q, stated axis order",
                       sniff=lambda path: False, open=RawInt16))
