"""The paper's calibration on read tables: :func:`calibrate` and its friendly :class:`Calibration`.

A thin layer over ``_core.calibrate`` (Nowak 2019, eqs. (5), (12)-(25)): it passes the sites and
plots as numpy arrays, maps the core's errors (which name 0-based plot indices) back to file rows,
and keeps the per-radar results with the radar ids.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional

import numpy as np

from .. import _core
from ..errors import InputError
from .per_radar import PerRadar
from .report import TRUTH_HEAD, deg_text, table, truth_cells
from .io import Plots, Sites

__all__ = ["Calibration", "calibrate", "apply_corrections", "assumed_elevation_warning", "make_options"]

METHOD = "paper"


def make_options(*, assumed_elevation_rad: Optional[float] = None, drone_height_m: Optional[float] = None,
                 min_radars: Optional[int] = None, radars: Optional[int] = None) -> "_core.CalibrationOptions":
    """``CalibrationOptions`` with the given fields changed from the defaults.

    ``min_radars`` defaults to the core's 3, lowered to the number of radars for a 2-radar
    network (``radars``), where every epoch needs both.
    """
    o = _core.CalibrationOptions()
    if assumed_elevation_rad is not None:
        o.assumed_elevation_rad = float(assumed_elevation_rad)
    if drone_height_m is not None:
        o.drone_height_m = float(drone_height_m)
    if min_radars is not None:
        o.min_radars = int(min_radars)
    elif radars is not None:
        o.min_radars = min(o.min_radars, int(radars))
    return o


@dataclass
class Calibration(PerRadar):
    """Result of :func:`calibrate`, per radar in site order (SI units): the paper's columns of
    :class:`~fmcwnet.calibration.per_radar.PerRadar`.

    ``bias_rad`` is the constant azimuth error of eq. (12) (measured = true + bias, eq. 3);
    ``correction_rad = -bias_rad`` (eq. 23) is added to measured azimuths (eq. 24). ``std_rad``
    is its standard error, ``epochs_used`` the epochs that used each radar,
    ``residual_rms_azimuth_rad`` the RMS spread of the per-epoch errors about the bias. Per epoch:
    ``epoch_time_s``, ``drone_en_m`` (m, 2) the estimated drone east/north (eq. 22),
    ``epoch_bias_rad`` (m, n).
    """

    epochs: int
    warnings: List[str]
    epoch_time_s: np.ndarray
    drone_en_m: np.ndarray
    epoch_bias_rad: np.ndarray
    epoch_iterations: np.ndarray
    rejected_poor_geometry: int = 0
    rejected_diverged: int = 0
    method: str = METHOD
    core: Any = field(default=None, repr=False)  # the _core.CalibrationResult

    def to_dict(self) -> Dict[str, Any]:
        """The corrections.json payload (degrees; ``null`` for a radar without epochs)."""
        return {"radars": self.radar_records(), "method": self.method, "epochs": int(self.epochs),
                "warnings": list(self.warnings)}

    def format_table(self, true_bias_rad: Optional[np.ndarray] = None) -> str:
        """The table of corrections; with ``true_bias_rad`` also the truth and the error left."""
        head = ["radar", "bias_deg", "correction_deg", "std_deg", "epochs", "residual_rms_deg"]
        if true_bias_rad is not None:
            head += TRUTH_HEAD
        rows = []
        for i, r in enumerate(self.radar):
            row = [r, deg_text(self.bias_rad[i], 4, "+"), deg_text(self.correction_rad[i], 4, "+"),
                   deg_text(self.std_rad[i], 4), str(int(self.epochs_used[i])),
                   deg_text(self.residual_rms_azimuth_rad[i], 3)]
            if true_bias_rad is not None:
                row += truth_cells(self.bias_rad[i], self.std_rad[i], true_bias_rad[i])
            rows.append(row)
        lines = table(head, rows)
        lines.append(f"method {self.method}, {self.epochs} epochs")
        lines += [f"warning: {w}" for w in self.warnings]
        return "\n".join(lines)


# The options' fields -> the calibrate command's flags.
CALIBRATE_FLAGS = {"assumed_elevation_rad": "--assumed-elevation-deg", "drone_height_m": "--drone-height-m",
                   "site_sigma_m": "--site-sigma-m", "track_sigma_m": "--drone-track-sigma-m",
                   "track_sigma_up_m": "--drone-track-sigma-m"}


def check_calibration_flags(method: str, assumed_elevation_rad: Optional[float], drone_height_m: Optional[float],
                            site_sigma_m: float, track_sigma_m: Optional[float] = None,
                            drone_track: Optional[Any] = None) -> None:
    """The command line's calibration settings through the core's own option checks
    (``CalibrationOptions.validate`` / ``BatchOptions.validate``), before any file is read; the
    error names the flag. ``track_sigma_m`` (``--drone-track-sigma-m``) only with a ``drone_track``."""
    if track_sigma_m is not None and drone_track is None:
        raise InputError("only with --drone-track (the accuracy of its GNSS log)", field="--drone-track-sigma-m")
    try:
        if method == "paper":
            make_options(assumed_elevation_rad=assumed_elevation_rad, drone_height_m=drone_height_m,
                         min_radars=2).validate(2)
        else:
            o = _core.BatchOptions()
            if assumed_elevation_rad is not None:
                o.assumed_elevation_rad = float(assumed_elevation_rad)
            if drone_height_m is not None:
                o.drone_height_m = float(drone_height_m)
            o.site_sigma_m = float(site_sigma_m)
            if track_sigma_m is not None:
                set_track_sigma(o, track_sigma_m)
            o.validate()
    except InputError as exc:
        raise InputError(exc.reason, field=CALIBRATE_FLAGS.get(exc.field or "", exc.field)) from None


DRONE_TRACK_SIGMA_M = _core.BatchOptions().track_sigma_m  # the GNSS log's accuracy where none is told
# a GNSS fix's vertical error against its horizontal: BatchOptions' own defaults' ratio (4 m / 2 m)
GNSS_UP_RATIO = _core.BatchOptions().track_sigma_up_m / DRONE_TRACK_SIGMA_M


def set_track_sigma(options: "_core.BatchOptions", sigma_m: float) -> None:
    """The drone track prior of ``options`` from the GNSS receiver's horizontal accuracy
    ``sigma_m`` (1 sigma): east and north, and :data:`GNSS_UP_RATIO` times it up."""
    options.track_sigma_m = float(sigma_m)
    options.track_sigma_up_m = GNSS_UP_RATIO * float(sigma_m)


# The core's field names -> the files' column names (docs/calibration.md).
_FILE_FIELDS = {"azimuth_rad": "azimuth_deg", "elevation_rad": "elevation_deg", "sigma_azimuth_rad": "sigma_azimuth_deg"}


def in_files(exc: InputError, sites: Sites, plots: Plots, track: Optional[Any] = None) -> InputError:
    """A core error (source ``"plots"``, ``"sites"`` or ``"drone track"``, a 0-based index, a field)
    named in the user's terms: the file, its row, its column."""
    tables = {"plots": plots, "sites": sites, "drone track": track}
    table_ = tables.get(exc.source or "")
    if table_ is None:
        return exc
    return exc.located(getattr(table_, "source", None) or exc.source, getattr(table_, "rows", None), _FILE_FIELDS)


DRONE_BELOW_SITES_M = 100.0  # check_drone_height: a drone this far below the lowest site is a datum mix-up


def check_drone_height(sites: Sites, plots: Plots, drone_height_m: float) -> None:
    """Refuse a known drone height that cannot be in the sites' vertical datum (both methods,
    before solving): more than :data:`DRONE_BELOW_SITES_M` below the lowest site, or above the
    highest site by more than the largest plot range. The usual cause is a height above ground
    given with geodetic sites (whose datum is the ellipsoid), which otherwise ends in a misleading
    "too few epochs" error."""
    h = float(drone_height_m)
    site_h = np.asarray(sites.height_m if sites.geodetic and sites.height_m is not None else sites.enu_m[:, 2])
    low, high = float(site_h.min()), float(site_h.max())
    reach = float(np.max(plots.range_m)) if len(plots) else 0.0
    datum = "ellipsoidal height, as the lat/lon sites" if sites.geodetic else "the up coordinate, as the ENU sites"
    if not math.isfinite(h) or h < low - DRONE_BELOW_SITES_M or h > high + reach:
        raise InputError(f"{h:g} m is implausible for sites at {low:g} .. {high:g} m and plots up to {reach:g} m "
                         f"range: give it in the sites' vertical datum ({datum}), not above ground",
                         field="--drone-height-m")


def calibrate(sites: Sites, plots: Plots, *, options: Optional["_core.CalibrationOptions"] = None,
              assumed_elevation_rad: Optional[float] = None, drone_height_m: Optional[float] = None,
              check_elevation: bool = True) -> Calibration:
    """Calibrate the network of ``sites`` from the friend drone's ``plots`` (the paper's method).

    ``assumed_elevation_rad`` (default 5 deg) is used for plots without a measured elevation;
    ``drone_height_m`` (in the sites' vertical datum: ellipsoidal height for geodetic sites, the
    up coordinate for ENU sites; :func:`check_drone_height`) replaces elevations by the exact
    geometry. Raises :class:`~fmcwnet.InputError` naming the plots file (and row) on bad input or
    when no epoch is common to enough radars. With ``check_elevation`` (the default) an assumed
    elevation is checked against the batch solve's drone height (:func:`assumed_elevation_warning`).
    """
    if options is None:
        options = make_options(assumed_elevation_rad=assumed_elevation_rad, drone_height_m=drone_height_m,
                               radars=len(sites))
    elif assumed_elevation_rad is not None or drone_height_m is not None:
        raise ValueError("give either options or assumed_elevation_rad/drone_height_m, not both")
    if drone_height_m is not None:
        check_drone_height(sites, plots, drone_height_m)
    try:
        r = _core.calibrate(sites.enu_m, sites.north_offset_rad, plots.time_s, plots.radar, plots.range_m,
                            plots.azimuth_rad, plots.elevation_rad, options,
                            sites.height_m if sites.geodetic else None, list(sites.radar))
    except InputError as exc:
        raise in_files(exc, sites, plots) from None
    n = len(sites)
    columns = dict(r.radar_columns())
    warnings = list(r.warnings)
    if check_elevation and not math.isfinite(options.drone_height_m) and np.isnan(plots.elevation_rad).any():
        w = assumed_elevation_warning(sites, plots, np.asarray(columns["bias_rad"]), np.asarray(columns["std_rad"]),
                                      options.assumed_elevation_rad)
        if w is not None:
            warnings.append(w)
    return Calibration(radar=list(sites.radar), columns=columns, epochs=int(r.epochs),
                       warnings=warnings, epoch_time_s=np.asarray(r.epoch_time_s),
                       drone_en_m=np.asarray(r.drone_en_m).reshape(-1, 2),
                       epoch_bias_rad=np.asarray(r.epoch_bias_rad).reshape(-1, n),
                       epoch_iterations=np.asarray(r.epoch_iterations),
                       rejected_poor_geometry=int(r.rejected_poor_geometry),
                       rejected_diverged=int(r.rejected_diverged), core=r)


# The assumed elevation is refuted when the drone height the batch solve estimates moves a
# radar's bias by more than this many of the paper's own standard errors.
ELEVATION_TOLERANCE_STD = 1.0


def assumed_elevation_warning(sites: Sites, plots: Plots, bias_rad: np.ndarray, std_rad: np.ndarray,
                              elevation_rad: float) -> Optional[str]:
    """The paper's eq. (5) assumes one elevation for plots without one. The batch solve estimates
    the drone's height from every plot; the paper's method rerun with that height (exact geometry)
    shows what the assumption did to the biases. A move of more than ELEVATION_TOLERANCE_STD of the
    radar's standard error is a warning, as is a height the batch solve cannot estimate."""
    from .batch_solve import calibrate_batch

    assumed = f"the assumed elevation {math.degrees(elevation_rad):g} deg"
    try:
        batch = calibrate_batch(sites, plots)
    except InputError as exc:
        return f"{assumed} could not be checked: the batch solve failed ({exc.reason})"
    height, height_std = batch.drone_height_m, batch.drone_height_std_m
    if not (math.isfinite(height) and math.isfinite(height_std)):
        return f"{assumed} could not be checked: the batch solve cannot estimate the drone height"
    try:
        exact = calibrate(sites, plots, drone_height_m=height, check_elevation=False)
    except InputError as exc:
        return f"{assumed} could not be checked at the estimated drone height {height:.1f} m ({exc.reason})"
    moved = np.abs(np.asarray(_core.wrap_angle(bias_rad - exact.bias_rad)))
    ratio = moved / std_rad
    if not np.isfinite(ratio).any() or np.nanmax(ratio) <= ELEVATION_TOLERANCE_STD:
        return None
    i = int(np.nanargmax(ratio))
    return (f"{assumed} disagrees with the drone height the batch solve estimates ({height:.1f} +- "
            f"{height_std:.1f} m): at that height radar {sites.radar[i]}'s bias moves by "
            f"{math.degrees(moved[i]):.3g} deg, {ratio[i]:.1f} standard errors (give --drone-height-m "
            f"{height:.1f} or use the batch method)")


def apply_corrections(plots: Plots, calibration: Calibration) -> np.ndarray:
    """Corrected azimuths of ``plots`` (eq. 24): ``wrap(azimuth + correction[radar])``, radians."""
    return np.asarray(_core.apply_corrections(plots.azimuth_rad, plots.radar, calibration.correction_rad))
