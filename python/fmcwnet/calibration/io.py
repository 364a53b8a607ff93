"""Reading SITES.csv and PLOTS.csv, writing corrections.json and simulated flights.

Formats (docs/calibration.md): SITES.csv has ``radar`` and either ``lat_deg,lon_deg,height_m``
(WGS84, ellipsoidal height) or ``east_m,north_m,up_m`` (one local ENU frame), optionally
``sigma_range_m,sigma_azimuth_deg``. PLOTS.csv has ``time_s,radar,range_m,azimuth_deg`` (slant
range, azimuth clockwise from the radar's own north), optionally ``elevation_deg``. The drone's GNSS
log (``--drone-track``) has ``time_s`` and the sites' coordinate columns. Everything is converted
to SI (m, s, rad) here; degrees stay at the file edges.
"""

from __future__ import annotations

import csv
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, Iterable, List, Optional, Sequence, Tuple, Union

import numpy as np

from .. import _core
from ..errors import InputError
from ..files import read_csv_columns
from ..outputs import atomic_write, check_output, write_json

__all__ = ["Sites", "Plots", "DroneTrack", "read_sites", "read_plots", "read_drone_track", "write_sites", "write_plots",
           "write_json"]

PathLike = Union[str, os.PathLike]

_GEODETIC = ("lat_deg", "lon_deg", "height_m")
_ENU = ("east_m", "north_m", "up_m")


@dataclass
class Sites:
    """Radar sites in one ENU frame (SI units).

    ``north_offset_rad[i]`` is the azimuth, in the frame, of true north at site ``i`` (meridian
    convergence; zero for ENU input). ``geodetic`` tells the vertical datum of the input: ``True``
    for lat/lon/height sites (``height_m`` ellipsoidal), ``False`` for ENU sites.
    """

    radar: List[str]
    enu_m: np.ndarray  # (n, 3) east, north, up
    north_offset_rad: np.ndarray  # (n,)
    sigma_range_m: np.ndarray  # (n,), NaN = not given
    sigma_azimuth_rad: np.ndarray  # (n,), NaN = not given
    geodetic: bool = False
    height_m: Optional[np.ndarray] = None  # (n,) ellipsoidal heights of geodetic input
    # Sector radars: boresight azimuth from true north and the full field of view; NaN = omnidirectional.
    heading_rad: Optional[np.ndarray] = None  # (n,)
    fov_rad: Optional[np.ndarray] = None  # (n,)
    origin_geodetic: Optional[Tuple[float, float, float]] = None  # frame origin (lat_deg, lon_deg, height_m)
    source: Optional[str] = None
    rows: Optional[np.ndarray] = None

    def __len__(self) -> int:
        return len(self.radar)

    def index(self) -> Dict[str, int]:
        """Radar id -> position in the site list."""
        return {r: i for i, r in enumerate(self.radar)}


@dataclass
class Plots:
    """Radar measurements ("plots"), SI units, in file order. ``radar`` indexes :class:`Sites`."""

    time_s: np.ndarray
    radar: np.ndarray  # int, index into Sites
    range_m: np.ndarray  # slant range
    azimuth_rad: np.ndarray  # clockwise from the radar's own (biased) north
    elevation_rad: np.ndarray  # NaN = not measured (2D radar)
    source: Optional[str] = None
    rows: Optional[np.ndarray] = field(default=None, repr=False)

    def __len__(self) -> int:
        return int(self.time_s.size)


def read_sites(path: PathLike, *, origin_index: int = 0) -> Sites:
    """Read SITES.csv. Geodetic sites are converted to ENU around site ``origin_index``.

    Raises :class:`~fmcwnet.InputError` naming the file, row and field for a missing column,
    a non-numeric or non-finite value, a duplicate radar id, a latitude/longitude out of range,
    a sigma that is not positive, or fewer than 2 radars.
    """
    t = read_csv_columns(path, [], text=["radar"],
                         optional_numeric=["sigma_range_m", "sigma_azimuth_deg", "heading_deg", "fov_deg"],
                         alternatives=[_GEODETIC, _ENU], known=("sac", "sic"))  # sac,sic: ASTERIX plots
    rows = t["_rows"]
    ids: List[str] = t["radar"]
    n = len(ids)
    sigma_r = t.get("sigma_range_m", np.full(n, math.nan))
    sigma_a = t.get("sigma_azimuth_deg", np.full(n, math.nan))
    fov = t.get("fov_deg", np.full(n, math.nan))
    bad = np.flatnonzero(~((fov > 0) & (fov <= 360)) & ~np.isnan(fov))
    if bad.size:
        raise InputError(f"must be in (0, 360] (leave empty for an omnidirectional radar), got {fov[bad[0]]:g}",
                         source=path, row=int(rows[bad[0]]), field="fov_deg")
    heading = t.get("heading_deg", np.full(n, math.nan))
    bad = np.flatnonzero(np.isfinite(fov) & np.isnan(heading))
    if bad.size:
        raise InputError("a sector radar (fov_deg given) needs its heading_deg", source=path, row=int(rows[bad[0]]),
                         field="heading_deg")
    geodetic = "lat_deg" in t
    height = None
    located = _site_columns(geodetic)
    try:
        if geodetic:
            lat, lon, height = t["lat_deg"], t["lon_deg"], t["height_m"]
            enu, north = _core.geodetic_to_enu(lat, lon, height, origin_index)
            enu = np.asarray(enu, dtype=float)
            north = np.asarray(north, dtype=float)
        else:
            enu = np.column_stack([t["east_m"], t["north_m"], t["up_m"]])
            north = np.zeros(n)
        _core.check_sites(enu, north, sigma_r, np.deg2rad(sigma_a), list(ids))  # the rules of both methods
    except InputError as exc:
        raise exc.located(path, rows, located) from None
    origin = (float(lat[origin_index]), float(lon[origin_index]), float(height[origin_index])) if geodetic else None
    return Sites(radar=list(ids), enu_m=enu, north_offset_rad=north, sigma_range_m=sigma_r,
                 sigma_azimuth_rad=np.deg2rad(sigma_a), geodetic=geodetic, height_m=height,
                 origin_geodetic=origin, source=os.fspath(path), rows=rows, heading_rad=np.deg2rad(heading),
                 fov_rad=np.deg2rad(fov))


def _site_columns(geodetic: bool) -> Dict[str, str]:
    """The core's site fields -> the file's columns."""
    return {"enu_m": ",".join(_GEODETIC if geodetic else _ENU), "sigma_azimuth_rad": "sigma_azimuth_deg",
            "north_offset_rad": ",".join(_GEODETIC)}


# Columns of the plots interface besides the ones calibration reads (docs/calibration.md).
PLOT_EXTRA_COLUMNS = ("radial_velocity_mps", "power_db", "track_id")
_PLOT_COLUMNS = {"azimuth_rad": "azimuth_deg", "elevation_rad": "elevation_deg"}


def read_plots(path: PathLike, sites: Sites) -> Plots:
    """Read PLOTS.csv (or an ASTERIX CAT010/CAT048 file, found by content) against ``sites``;
    rows may be unsorted and interleaved.

    Raises :class:`~fmcwnet.InputError` naming the file, row and field for a missing column,
    a non-numeric or non-finite value, an unknown radar id, a non-positive range, an azimuth
    outside [-360, 360] deg or an elevation outside (-90, 90) deg. (Two plots of one radar at
    the same time are found by :func:`~fmcwnet.calibration.calibrate`.)
    """
    from ..asterix import is_asterix

    if is_asterix(path):  # by content: ASTERIX CAT010/CAT048 (docs/formats.md)
        from ..asterix.plots import read_asterix_plots

        return read_asterix_plots(path, sites)
    t = read_csv_columns(path, ["time_s", "range_m", "azimuth_deg"], text=["radar"],
                         optional_numeric=["elevation_deg"], known=PLOT_EXTRA_COLUMNS)
    rows = t["_rows"]
    index = sites.index()
    radar = np.empty(rows.size, dtype=np.int64)
    for k, (r, row) in enumerate(zip(t["radar"], rows)):
        i = index.get(r)
        if i is None:
            known = ", ".join(sites.radar)
            raise InputError(f"unknown radar '{r}' (the sites{_of(sites)} are: {known})", source=path, row=int(row),
                             field="radar")
        radar[k] = i
    rng, az = t["range_m"], np.deg2rad(t["azimuth_deg"])
    elev = np.deg2rad(t.get("elevation_deg", np.full(rows.size, math.nan)))
    try:
        _core.check_plots(len(sites), t["time_s"], radar, rng, az, elev)  # the rules of both methods
    except InputError as exc:
        raise exc.located(path, rows, _PLOT_COLUMNS) from None
    return Plots(time_s=t["time_s"], radar=radar, range_m=rng, azimuth_rad=az,
                 elevation_rad=elev, source=os.fspath(path), rows=rows)


@dataclass
class DroneTrack:
    """The friend drone's own GNSS log in the sites' ENU frame: ``time_s`` (true time, increasing)
    and ``enu_m`` (g, 3) east, north, up."""

    time_s: np.ndarray
    enu_m: np.ndarray
    source: Optional[str] = None
    rows: Optional[np.ndarray] = field(default=None, repr=False)

    def __len__(self) -> int:
        return int(self.time_s.size)


def read_drone_track(path: PathLike, sites: Sites) -> DroneTrack:
    """Read the friend drone's GNSS log: ``time_s,lat_deg,lon_deg,height_m`` (WGS84, ellipsoidal
    height) for geodetic sites, ``time_s,east_m,north_m,up_m`` for ENU sites; converted to the
    sites' frame with the conversion of :func:`read_sites` (GeographicLib ``LocalCartesian``).

    Raises :class:`~fmcwnet.InputError` naming the file, row and field for a missing column (or
    the other format than the sites'), a non-numeric or non-finite value, a latitude/longitude out
    of range, a time not after the previous row's, or fewer than 2 rows.
    """
    t = read_csv_columns(path, ["time_s"], alternatives=[_GEODETIC, _ENU], known=())
    rows = t["_rows"]
    geodetic = "lat_deg" in t
    if geodetic != sites.geodetic:
        want, got = (_GEODETIC, _ENU) if sites.geodetic else (_ENU, _GEODETIC)
        raise InputError(f"columns {','.join(got)} given, but the sites{_of(sites)} are in {','.join(want)}: "
                         f"use time_s,{','.join(want)}", source=path, row=1)
    if rows.size < 2:
        raise InputError(f"need at least 2 rows, found {rows.size}", source=path)
    time_s = t["time_s"]
    bad = np.flatnonzero(np.diff(time_s) <= 0)
    if bad.size:
        k = int(bad[0]) + 1
        raise InputError(f"must increase: {time_s[k]:g} after {time_s[k - 1]:g} (row {int(rows[k - 1])})", source=path,
                         row=int(rows[k]), field="time_s")
    if geodetic:
        o_lat, o_lon, o_h = sites.origin_geodetic  # type: ignore[misc]  # geodetic sites have an origin
        try:  # the sites' origin first: the core's index k is the file's row rows[k - 1]
            enu, _ = _core.geodetic_to_enu(np.concatenate([[o_lat], t["lat_deg"]]),
                                           np.concatenate([[o_lon], t["lon_deg"]]),
                                           np.concatenate([[o_h], t["height_m"]]), 0)
        except InputError as exc:
            raise exc.located(path, np.concatenate([[1], rows])) from None
        enu = np.asarray(enu, dtype=float)[1:]
    else:
        enu = np.column_stack([t["east_m"], t["north_m"], t["up_m"]])
    return DroneTrack(time_s=time_s, enu_m=enu, source=os.fspath(path), rows=rows)


def _of(sites: Sites) -> str:
    return f" of {sites.source}" if sites.source else ""


def write_sites(path: PathLike, radar: Sequence[str], enu_m: np.ndarray, sigma_range_m: Optional[np.ndarray] = None,
                sigma_azimuth_rad: Optional[np.ndarray] = None, heading_rad: Optional[np.ndarray] = None,
                fov_rad: Optional[np.ndarray] = None, *, inputs: Iterable[Optional[PathLike]] = ()) -> Path:
    """Write an ENU SITES.csv (``radar,east_m,north_m,up_m``, the sigmas, the headings and the
    fields of view when given; NaN cells are left empty), atomically, never over one of ``inputs``."""
    enu = np.asarray(enu_m, dtype=float).reshape(-1, 3)
    header = ["radar", *_ENU]
    cols: List[Iterable[Any]] = [radar, *(enu[:, k] for k in range(3))]
    if sigma_range_m is not None and sigma_azimuth_rad is not None:
        header += ["sigma_range_m", "sigma_azimuth_deg"]
        cols += [np.asarray(sigma_range_m, float), np.rad2deg(np.asarray(sigma_azimuth_rad, float))]
    for name, values in (("heading_deg", heading_rad), ("fov_deg", fov_rad)):
        if values is not None:
            header.append(name)
            cols.append(np.rad2deg(np.asarray(values, float)))
    return _write_csv(path, header, cols, inputs)


def write_plots(path: PathLike, radar_names: Sequence[str], time_s: np.ndarray, radar: np.ndarray,
                range_m: np.ndarray, azimuth_rad: np.ndarray, elevation_rad: Optional[np.ndarray] = None, *,
                inputs: Iterable[Optional[PathLike]] = ()) -> Path:
    """Write a PLOTS.csv; azimuths in degrees [0, 360). ``elevation_deg`` only if any is measured."""
    names = [radar_names[int(i)] for i in np.asarray(radar)]
    az = np.mod(np.rad2deg(np.asarray(azimuth_rad, float)), 360.0)
    header = ["time_s", "radar", "range_m", "azimuth_deg"]
    cols: List[Iterable[Any]] = [np.asarray(time_s, float), names, np.asarray(range_m, float), az]
    if elevation_rad is not None and np.any(np.isfinite(elevation_rad)):
        header.append("elevation_deg")
        cols.append(np.rad2deg(np.asarray(elevation_rad, float)))
    return _write_csv(path, header, cols, inputs)


def _write_csv(path: PathLike, header: List[str], cols: List[Iterable[Any]],
               inputs: Iterable[Optional[PathLike]] = ()) -> Path:
    out = check_output(path, inputs)
    with atomic_write(out, newline="") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        for values in zip(*cols):
            w.writerow([v if isinstance(v, str) else _fmt(v) for v in values])
    return out


def _fmt(x: float) -> str:
    return repr(float(x)) if math.isfinite(float(x)) else ""
