"""ASTERIX target reports as ``calibrate`` input: radars found by the ``sac``,``sic`` columns of SITES.csv."""

from __future__ import annotations

import math
import os
from typing import Dict, Tuple, Union

import numpy as np

from ..calibration.io import Plots, Sites
from ..errors import InputError
from ..files import read_csv_columns
from .codec import read_asterix_reports, unwrap_time_of_day

__all__ = ["read_asterix_plots", "site_codes"]

PathLike = Union[str, os.PathLike]


def site_codes(sites: Sites) -> Dict[Tuple[int, int], int]:
    """(SAC, SIC) -> index into ``sites``, from the ``sac``,``sic`` columns of the sites' file."""
    if sites.source is None:
        raise InputError("the sites carry no file to read sac,sic from", field="sac")
    t = read_csv_columns(sites.source, [], text=["radar"], optional_numeric=["sac", "sic"],
                         known=("east_m", "north_m", "up_m", "lat_deg", "lon_deg", "height_m", "sigma_range_m",
                                "sigma_azimuth_deg", "heading_deg", "fov_deg", "clock_offset_s"))
    if "sac" not in t or "sic" not in t:
        raise InputError("needs sac,sic columns to map ASTERIX data sources to radars", source=sites.source, row=1)
    index = sites.index()
    codes: Dict[Tuple[int, int], int] = {}
    for name, row, sac, sic in zip(t["radar"], t["_rows"], t["sac"], t["sic"]):
        for field, value in (("sac", sac), ("sic", sic)):
            if not (math.isfinite(value) and value == int(value) and 0 <= value <= 255):
                raise InputError(f"must be an integer in [0, 255], got {value:g}", source=sites.source, row=int(row),
                                 field=field)
        key = (int(sac), int(sic))
        if key in codes:
            raise InputError(f"SAC/SIC {key} given twice", source=sites.source, row=int(row), field="sic")
        codes[key] = index[name]
    return codes


def read_asterix_plots(path: PathLike, sites: Sites) -> Plots:
    """CAT010 (else CAT048) target reports as :class:`Plots`; each radar's time of day unwrapped
    across midnight. No elevation (2D radar)."""
    reports = read_asterix_reports(path)
    codes = site_codes(sites)
    radar = np.empty(len(reports), dtype=np.int64)
    for k, r in enumerate(reports):
        i = codes.get((r.sac, r.sic))
        if i is None:
            raise InputError(f"data block {r.block}: SAC/SIC ({r.sac}, {r.sic}) matches no radar of {sites.source}",
                             source=path, field="I010" if r.category == 10 else "I048/010")
        radar[k] = i
    tod = np.array([r.time_of_day_s for r in reports])
    time_s = np.empty_like(tod)
    for i in np.unique(radar):
        mine = radar == i
        time_s[mine] = unwrap_time_of_day(tod[mine])
    rng = np.array([r.range_m for r in reports])
    bad = np.flatnonzero(~(rng > 0))
    if bad.size:
        raise InputError(f"data block {reports[bad[0]].block}: range must be > 0, got {rng[bad[0]]:g}", source=path,
                         field="RHO")
    return Plots(time_s=time_s, radar=radar, range_m=rng, azimuth_rad=np.radians([r.azimuth_deg for r in reports]),
                 elevation_rad=np.full(len(reports), math.nan), source=os.fspath(path),
                 rows=np.array([r.block for r in reports], dtype=np.int64))
