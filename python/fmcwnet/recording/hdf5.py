"""The project's recording format: HDF5 through h5py (docs/formats.md).

``/frames`` (F, L, P, N) complex64 or (F, L, P, N, 2) int16 I/Q, chunked one frame per chunk;
``/time_s`` (F,) float64, the radar's clock at each frame start; attributes ``radar_json`` (the
RADAR.json text), ``radar_id``, optional ``site`` (JSON text) and ``heading_deg``.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any, Iterable, Mapping, Optional, Union

import numpy as np

from .. import _core
from ..detection.radar import Radar, radar_from_dict
from ..errors import InputError
from ..atomic_output import AtomicOutput
from .source import (FrameSource, Reader, check_frame_shape, check_heading, check_site, check_times, read_magic,
                     register_reader)

__all__ = ["Hdf5Recording", "Writer", "write", "HDF5_MAGIC", "FORMAT_VERSION"]

PathLike = Union[str, os.PathLike]
HDF5_MAGIC = b"\x89HDF\r\n\x1a\n"
FORMAT_VERSION = 1
_TIME_CHUNK = 4096  # time stamps per chunk of /time_s
# A read loads (and, when the dataset is compressed, decompresses) whole chunks: a chunk is at most
# this large, and libhdf5's chunk cache holds one, so that streaming reads each chunk once with
# bounded memory (the writer's chunks are one frame: 1.3 MiB for the preset's int16 frames).
MAX_CHUNK_BYTES = 64 * 2**20


def _h5py():
    import h5py  # imported on use: the rest of the package works without it

    return h5py


class Hdf5Recording(FrameSource):
    """An HDF5 recording opened for streaming: the metadata is read and checked on opening, frames
    one chunk at a time. ``radar`` overrides the file's ``radar_json`` (shapes still checked)."""

    def __init__(self, path: PathLike, *, radar: Optional[Radar] = None) -> None:
        h5py = _h5py()
        self.source = os.fspath(path)
        try:
            self._file = h5py.File(self.source, "r", rdcc_nbytes=MAX_CHUNK_BYTES)
        except FileNotFoundError:
            raise InputError("file not found", source=self.source) from None
        except (OSError, KeyError, ValueError, RuntimeError, TypeError) as exc:
            raise _damaged(exc, self.source) from None
        try:
            self._load(radar)
        except InputError:
            self._file.close()
            raise
        except (OSError, KeyError, ValueError, RuntimeError, TypeError) as exc:  # libhdf5 on damaged metadata
            self._file.close()
            raise _damaged(exc, self.source) from None
        except BaseException:
            self._file.close()
            raise

    def _load(self, radar: Optional[Radar]) -> None:
        f, src = self._file, self.source
        for name in ("frames", "time_s"):
            if name not in f:
                raise InputError("missing dataset", source=src, field=f"/{name}")
            if not isinstance(f[name], _h5py().Dataset):
                raise InputError("must be a dataset", source=src, field=f"/{name}")
        for name in ("radar_json", "radar_id"):
            if name not in f.attrs:
                raise InputError("missing attribute", source=src, field=name)
        self.radar_id = _text_attr(self._attr("radar_id"), src, "radar_id")
        if not self.radar_id.strip():
            raise InputError("must not be empty", source=src, field="radar_id")
        text = _text_attr(self._attr("radar_json"), src, "radar_json")
        try:
            doc = json.loads(text)
        except json.JSONDecodeError as exc:
            raise InputError(f"not JSON text ({exc.msg}, line {exc.lineno})", source=src, field="radar_json") from None
        file_radar = radar_from_dict(doc, source=f"{src} (attribute radar_json)")
        self.radar = file_radar if radar is None else radar
        self._frames = f["frames"]
        self.dtype = check_frame_shape(self._frames.shape, self._frames.dtype, self.radar, src, "/frames")
        _check_chunks(self._frames, src, "/frames")
        ds = f["time_s"]
        frames = self._frames.shape[0]
        if ds.shape != (frames,) or ds.dtype.kind not in "iuf":  # checked before reading: no vlen, no size
            raise InputError(f"must be ({frames},) numbers, one time per frame, got {ds.dtype} {ds.shape}",
                             source=src, field="/time_s")
        if 8 * frames > _core.MEMORY_BUDGET_BYTES:  # the times are read whole
            raise InputError(f"{frames} frames: their times need {8 * frames / 2**30:.3g} GiB, more than the memory "
                             f"budget of {_core.MEMORY_BUDGET_BYTES / 2**30:g} GiB", source=src, field="/time_s")
        _check_chunks(ds, src, "/time_s")
        self.time_s = check_times(ds[()], frames, src, "/time_s")
        self.site = check_site(_text_attr(self._attr("site"), src, "site"), src) if "site" in f.attrs else None
        self.heading_deg = check_heading(self._attr("heading_deg"), src) if "heading_deg" in f.attrs else None

    def _attr(self, name: str) -> Any:
        """An attribute's value, its type checked first (from the object header, reading no value):
        a variable-length value is refused unread. libhdf5 reads one from a global heap without
        bounds: a damaged heap object of size 0 loops forever, a damaged heap ID allocates its
        length (up to 4 GiB) before anything is checked. Recordings store text as fixed-length UTF-8."""
        if self._file.attrs.get_id(name).dtype.hasobject:
            raise InputError("a variable-length value, which libhdf5 reads without bounds (recordings store text "
                             "as fixed-length UTF-8: a recording written before that must be written again)",
                             source=self.source, field=name)
        return self._file.attrs[name]

    def _read(self, index: int) -> np.ndarray:
        try:
            return self._frames[index]
        except (OSError, KeyError, ValueError, RuntimeError, TypeError) as exc:
            raise _damaged(exc, self.source, "/frames", f"cannot read frame {index}") from None

    def close(self) -> None:
        self._file.close()


def _check_chunks(ds: Any, source: str, field: str) -> None:
    """The dataset's chunk size (from its creation properties: nothing read) within MAX_CHUNK_BYTES."""
    if ds.chunks is None:
        return
    nbytes = ds.dtype.itemsize * int(np.prod(ds.chunks, dtype=np.float64))
    if nbytes > MAX_CHUNK_BYTES:
        raise InputError(f"chunks of shape {tuple(ds.chunks)} hold {nbytes / 2**20:.4g} MiB each, more than the "
                         f"{MAX_CHUNK_BYTES / 2**20:g} MiB a read may load (recordings store one frame per chunk)",
                         source=source, field=field)


def _damaged(exc: BaseException, source: str, field: Optional[str] = None,
             what: str = "not a readable HDF5 recording") -> InputError:
    """libhdf5's complaint about a damaged file as one line naming the file."""
    reason = " ".join(str(exc).split()) or type(exc).__name__
    return InputError(f"{what} (truncated or damaged? {reason})", source=source, field=field)


def _text_attr(value: Any, source: str, field: str) -> str:
    if isinstance(value, bytes):
        try:
            return value.decode("utf-8")
        except UnicodeDecodeError:
            raise InputError("not UTF-8 text", source=source, field=field) from None
    if isinstance(value, str):
        return value
    raise InputError(f"must be text, got {type(value).__name__}", source=source, field=field)


def _text_attr_write(f: Any, name: str, text: str) -> None:
    """Text as a fixed-length UTF-8 string: no variable-length value, so no global heap in our files."""
    data = text.encode("utf-8")
    f.attrs.create(name, np.array(data, dtype=f"S{max(len(data), 1)}"),
                   dtype=_h5py().string_dtype("utf-8", max(len(data), 1)))


class Writer(AtomicOutput):
    """Write a recording frame by frame; the file appears at ``path`` only when the writer closes
    without an error (a temporary file in the same folder, renamed). Nothing is overwritten on
    failure.

    ``dtype`` "complex64" stores (L, P, N) complex cubes; "int16" stores (L, P, N, 2) int16 I/Q
    (give int16 (L, P, N, 2) frames, or complex ones already in ADC counts: they are rounded and
    must fit int16). ``keep_partial`` commits the frames written so far on ``KeyboardInterrupt``.
    """

    def __init__(self, path: PathLike, radar: Radar, *, radar_id: str, site: Optional[Mapping[str, float]] = None,
                 heading_deg: Optional[float] = None, dtype: str = "complex64",
                 inputs: Iterable[Optional[PathLike]] = (), keep_partial: bool = False) -> None:
        h5py = _h5py()
        if dtype not in ("complex64", "int16"):
            raise InputError(f"must be 'complex64' or 'int16', got {dtype!r}", field="dtype")
        if not isinstance(radar_id, str) or not radar_id.strip():
            raise InputError(f"must be a non-empty string, got {radar_id!r}", field="radar_id")
        self.radar = radar
        self.dtype = dtype
        self.keep_on_interrupt = keep_partial
        self.count = 0
        self._last_time: Optional[float] = None
        site = check_site(dict(site) if site is not None else None, os.fspath(path))
        heading = check_heading(heading_deg, os.fspath(path))
        w = radar.waveform
        self._shape = (w.elements, w.chirps_per_frame, w.samples_per_chirp) + ((2,) if dtype == "int16" else ())
        super().__init__(path, inputs)
        self._file = None
        try:
            self._file = h5py.File(self.tmp_path, "w")
            f = self._file
            _text_attr_write(f, "radar_json", json.dumps(radar.to_dict(), indent=2))
            _text_attr_write(f, "radar_id", radar_id)
            f.attrs["format_version"] = FORMAT_VERSION
            if site is not None:
                _text_attr_write(f, "site", json.dumps(site))
            if heading is not None:
                f.attrs["heading_deg"] = heading
            self._frames = f.create_dataset("frames", shape=(0,) + self._shape, maxshape=(None,) + self._shape,
                                            dtype=np.complex64 if dtype == "complex64" else np.int16,
                                            chunks=(1,) + self._shape)
            self._times = f.create_dataset("time_s", shape=(0,), maxshape=(None,), dtype=np.float64,
                                           chunks=(_TIME_CHUNK,))
        except BaseException:
            self.close(commit=False)
            raise

    def append(self, time_s: float, cube: np.ndarray) -> None:
        """Append one frame taken at radar time ``time_s`` (after the previous frame's)."""
        t = float(time_s)
        if not np.isfinite(t):
            raise InputError(f"frame {self.count}: time must be finite, got {time_s!r}", field="time_s")
        if self._last_time is not None and t <= self._last_time:
            raise InputError(f"frame {self.count}: time {t!r} s is not after the previous frame's "
                             f"{self._last_time!r} s", field="time_s")
        frame = self._convert(np.asarray(cube))
        n = self.count
        self._frames.resize(n + 1, axis=0)
        self._frames[n] = frame
        self._times.resize(n + 1, axis=0)
        self._times[n] = t
        self.count += 1
        self._last_time = t

    def _convert(self, cube: np.ndarray) -> np.ndarray:
        where = f"frame {self.count}"
        if self.dtype == "complex64":
            if cube.shape != self._shape or not np.iscomplexobj(cube):
                raise InputError(f"{where}: expected a complex cube of shape {self._shape}, got {cube.dtype} "
                                 f"{cube.shape}", field="cube")
            if not np.isfinite(cube).all():
                raise InputError(f"{where}: non-finite sample", field="cube")
            return cube.astype(np.complex64, copy=False)
        if cube.dtype == np.int16 and cube.shape == self._shape:
            return cube
        if np.iscomplexobj(cube) and cube.shape == self._shape[:-1]:
            iq = np.stack([np.rint(cube.real), np.rint(cube.imag)], axis=-1)
            if not np.isfinite(iq).all() or np.abs(iq).max(initial=0) > 32767:
                raise InputError(f"{where}: samples must be finite ADC counts within int16", field="cube")
            return iq.astype(np.int16)
        raise InputError(f"{where}: expected int16 {self._shape} or complex {self._shape[:-1]}, got {cube.dtype} "
                         f"{cube.shape}", field="cube")

    def _release(self) -> None:
        if self._file is not None:
            self._file.close()
            self._file = None


def write(path: PathLike, radar: Radar, frames: Iterable[np.ndarray], time_s: Iterable[float], *, radar_id: str,
          site: Optional[Mapping[str, float]] = None, heading_deg: Optional[float] = None,
          dtype: str = "complex64") -> Path:
    """Write a whole recording (``frames`` and ``time_s`` of equal length) atomically."""
    frames = list(frames) if not isinstance(frames, np.ndarray) else frames
    times = np.asarray(list(time_s), dtype=float)
    if len(frames) != times.size:
        raise InputError(f"{len(frames)} frames but {times.size} times", field="time_s")
    with Writer(path, radar, radar_id=radar_id, site=site, heading_deg=heading_deg, dtype=dtype) as w:
        for t, cube in zip(times, frames):
            w.append(t, cube)
    return w.path


register_reader(Reader(name="hdf5", description="fmcwnet HDF5 recording (/frames, /time_s, radar_json)",
                       sniff=lambda path: read_magic(path, 8) == HDF5_MAGIC,
                       open=Hdf5Recording))
