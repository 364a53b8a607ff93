"""Plots: one row per confirmed track per frame, the CSV that ``calibrate`` reads as it is.

Columns ``time_s,radar,range_m,azimuth_deg,radial_velocity_mps,power_db,track_id`` (docs/formats.md):
radar clock at the frame start, slant range, azimuth clockwise from north (the radar's heading
applied, in [0, 360)), range rate (positive receding), power of the detection, the tracker's id.
"""

from __future__ import annotations

import csv
import os
from pathlib import Path
from typing import Any, Iterable, NamedTuple, Optional, Union

from ..atomic_output import AtomicOutput

__all__ = ["PlotRow", "PLOT_COLUMNS", "PlotWriter", "write_plot_rows"]

PathLike = Union[str, os.PathLike]
PLOT_COLUMNS = ("time_s", "radar", "range_m", "azimuth_deg", "radial_velocity_mps", "power_db", "track_id")


class PlotRow(NamedTuple):
    time_s: float
    radar: str
    range_m: float
    azimuth_deg: float
    radial_velocity_mps: float
    power_db: float
    track_id: int


def _cells(row: PlotRow) -> list:
    return [repr(float(row.time_s)), row.radar, repr(float(row.range_m)), repr(float(row.azimuth_deg)),
            repr(float(row.radial_velocity_mps)), repr(float(row.power_db)), str(int(row.track_id))]


class PlotWriter(AtomicOutput):
    """Write plots row by row to a temporary file beside ``path``; :meth:`close` renames it onto
    ``path``. ``close(commit=False)`` discards it. Rows are written as whole lines, so a file
    committed after an interruption is a valid, shorter plots file."""

    def __init__(self, path: PathLike, inputs: Iterable[Optional[PathLike]] = ()) -> None:
        super().__init__(path, inputs)
        self._fh: Any = open(self.tmp_path, "w", newline="", encoding="utf-8")
        self._csv = csv.writer(self._fh)
        self._csv.writerow(PLOT_COLUMNS)
        self.count = 0

    def write(self, row: PlotRow) -> None:
        self._csv.writerow(_cells(row))
        self.count += 1

    def _release(self) -> None:
        self._fh.flush()
        os.fsync(self._fh.fileno())
        self._fh.close()


def write_plot_rows(path: PathLike, rows: Iterable[PlotRow], inputs: Iterable[Optional[PathLike]] = ()) -> Path:
    with PlotWriter(path, inputs) as w:
        for row in rows:
            w.write(row)
    return w.path
