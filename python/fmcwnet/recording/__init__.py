"""Recordings: a radar's frame stream on disk, read one frame at a time (docs/formats.md).

- :func:`open` -> a :class:`FrameSource` context manager (``.radar``, ``.radar_id``, ``.site``,
  ``.heading_deg``, ``.time_s``, ``len()``, iteration yielding ``(time_s, cube)``); the format is
  found by content or named (``format="hdf5" | "npy" | "raw-int16" | ...``).
- :class:`Writer` / :func:`write`: the HDF5 recording, written atomically.
- :func:`simulate_recording`: moving point targets and clutter, frame by frame, with the core simulator.
- A new format is one module: a :class:`FrameSource` subclass and a :func:`register_reader` call.
"""

from __future__ import annotations

import os
from typing import Any, Optional, Union

from . import arrays as _arrays  # noqa: F401  (registers the npy and raw-int16 readers)
from . import ti as _ti  # noqa: F401  (registers the ti-dca1000 reader)
from .hdf5 import FORMAT_VERSION, Hdf5Recording, Writer, write
from .simulate import MovingTarget, simulate_recording
from .source import FrameSource, Reader, reader_for, readers, register_reader, to_complex

__all__ = ["open", "Writer", "write", "FrameSource", "Reader", "register_reader", "readers", "Hdf5Recording",
           "simulate_recording", "MovingTarget", "to_complex", "FORMAT_VERSION"]


def open(path: Union[str, os.PathLike], *, format: Optional[str] = None, **options: Any) -> FrameSource:  # noqa: A001
    """Open a recording for streaming; ``options`` go to the reader (``radar=`` overrides or, for
    formats without one, supplies the RADAR.json; ``frame_period_s=`` or ``time_s=`` the clock)."""
    return reader_for(path, format).open(path, **options)
