"""The batch maximum-likelihood calibration on read tables: :func:`calibrate_batch` and its
friendly :class:`BatchCalibration` (docs/calibration-batch.md).

A thin layer over ``_core.calibrate_batch``: one robust solve over every plot at its own time
stamp, with each radar's bias, optionally its clock offset and range bias, and the drone height
(estimated, fixed, or eq. (5) of Nowak 2019 with an assumed elevation). It passes the sites,
plots and an optional drone GNSS track as numpy arrays, converts a known drone height from the
sites' vertical datum to the frame's up axis and back, maps the core's errors (0-based rows) back
to file rows, and keeps the per-radar results with the radar ids.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np

from .. import _core
from ..errors import InputError
from .._core import wrap_angle
from .per_radar import PerRadar
from .report import TRUTH_HEAD, deg_text, num, table, truth_cells
from .io import DroneTrack, Plots, Sites
from .solve import check_drone_height, in_files, set_track_sigma

__all__ = ["BatchCalibration", "calibrate_batch", "make_batch_options", "default_fit", "parse_fit", "FIT_TERMS",
           "RANGE_BIAS_EQ5_WARNING"]

METHOD = "batch"
FIT_TERMS = ("clock", "range-bias")  # the optional per-radar unknowns, as --fit names them
PLOT_USED, PLOT_GATE, PLOT_OUTSIDE_TRACK = 0, 1, 2  # _core BatchResult.plot_status


def parse_fit(text: str) -> Tuple[str, ...]:
    """``--fit``: a comma list of :data:`FIT_TERMS`, or ``none``."""
    terms = [t.strip() for t in text.split(",")]
    if terms == ["none"]:
        return ()
    for t in terms:
        if t not in FIT_TERMS:
            raise InputError(f"unknown term '{t}': give a comma list of {', '.join(FIT_TERMS)}, or none",
                             field="--fit")
    return tuple(t for t in FIT_TERMS if t in terms)


def _up_offset(sites: Sites) -> float:
    """Frame up = height in the sites' vertical datum + this offset (0 for ENU sites). For
    geodetic sites the mean over the sites of (frame up - ellipsoidal height): the frame's up axis
    leaves the ellipsoid normal by the Earth's curvature (0.3 m at 2 km), averaged over the network."""
    if not sites.geodetic or sites.height_m is None:
        return 0.0
    return float(np.mean(sites.enu_m[:, 2] - sites.height_m))


def default_fit(assumed_elevation_rad: Optional[float] = None) -> Tuple[str, ...]:
    """The default ``fit``: :data:`FIT_TERMS`, but only ``clock`` in the eq. (5) mode (an assumed
    elevation), where a fitted range bias absorbs the elevation model's error (:data:`RANGE_BIAS_EQ5_WARNING`)."""
    return ("clock",) if assumed_elevation_rad is not None else FIT_TERMS


RANGE_BIAS_EQ5_WARNING = "range biases in the assumed-elevation mode also absorb the elevation model's error"


def make_batch_options(sites: Sites, *, fit: Optional[Sequence[str]] = None,
                       assumed_elevation_rad: Optional[float] = None, drone_height_m: Optional[float] = None,
                       site_sigma_m: float = 0.0, track_sigma_m: Optional[float] = None) -> "_core.BatchOptions":
    """``BatchOptions`` for ``fit`` (terms of :data:`FIT_TERMS`; None: :func:`default_fit`) and the
    drone height mode: a known ``drone_height_m`` (sites' vertical datum) is fixed;
    ``assumed_elevation_rad`` selects eq. (5) (horizontal distance = range cos E); neither = one
    constant height estimated. ``site_sigma_m``
    (e.g. 0.5 for SBAS-surveyed sites): the sites' east/north are uncertain by this much; their
    offsets are fitted under that prior and the standard errors and bounds include them.
    ``track_sigma_m``: the drone track's GNSS accuracy (:func:`~fmcwnet.calibration.solve.set_track_sigma`;
    None: the core's 2 m)."""
    if assumed_elevation_rad is not None and drone_height_m is not None:
        raise ValueError("give either assumed_elevation_rad or drone_height_m, not both")
    if fit is None:
        fit = default_fit(assumed_elevation_rad)
    unknown = [t for t in fit if t not in FIT_TERMS]
    if unknown:
        raise ValueError(f"fit: unknown term '{unknown[0]}' (known: {', '.join(FIT_TERMS)})")
    o = _core.BatchOptions()
    o.estimate_clock_offset = "clock" in fit
    o.estimate_range_bias = "range-bias" in fit
    o.site_sigma_m = float(site_sigma_m)
    if track_sigma_m is not None:
        set_track_sigma(o, track_sigma_m)
    if drone_height_m is not None:
        o.estimate_height = False
        o.drone_height_m = float(drone_height_m) + _up_offset(sites)
    elif assumed_elevation_rad is not None:
        o.estimate_height = False
        o.assumed_elevation_rad = float(assumed_elevation_rad)
    return o


def _height_mode(o: "_core.BatchOptions") -> str:
    if o.estimate_height:
        return "estimated"
    return "fixed" if math.isfinite(o.drone_height_m) else "assumed elevation"


@dataclass
class BatchCalibration(PerRadar):
    """Result of :func:`calibrate_batch`, per radar in site order (SI units): the batch solve's
    columns of :class:`~fmcwnet.calibration.per_radar.PerRadar`.

    ``bias_rad`` (measured = true + bias, eq. 3), ``correction_rad = -bias_rad`` (eq. 23), its
    standard error ``std_rad`` (normal matrix) and Cramer-Rao bound ``crb_rad``; NaN for a radar
    no plot of which fits the friend track (see ``warnings``). ``clock_offset_s`` (true time =
    radar time + offset; unless a drone track was given, relative to ``clock_reference``, the
    first radar with 10 or more plots) and ``range_bias_m`` with their standard errors (NaN when
    not fitted);
    the noise used (``sigma_*``, ``sigma_estimated``: from the residuals); plot counts;
    ``site_offset_m`` (n, 2) true - reported site, east/north (NaN when not fitted).
    ``drone_height_m`` is in the sites' vertical datum (NaN in the assumed-elevation mode);
    ``plot_status`` per input plot: PLOT_USED, PLOT_GATE, PLOT_OUTSIDE_TRACK.
    """

    drone_height_m: float
    drone_height_std_m: float
    height_mode: str  # "estimated", "fixed" or "assumed elevation"
    chi2: float
    chi2_dof: float
    fit: Tuple[str, ...]
    clock_reference: Optional[str]  # "drone track", a radar id, or None (clocks not fitted)
    plot_status: np.ndarray
    warnings: List[str]
    converged: bool = True
    method: str = METHOD
    core: Any = field(default=None, repr=False)  # the _core.BatchResult
    up_offset_m: float = 0.0  # frame up = datum height + this
    assumed_elevation_rad: float = math.nan  # eq. (5) mode: the elevation of plots without one

    def to_dict(self) -> Dict[str, Any]:
        """The corrections.json payload (degrees for angles; ``null`` where not available)."""
        return {"radars": self.radar_records(), "method": self.method, "fit": list(self.fit), "clock_reference": self.clock_reference,
                "height": self.height_mode, "drone_height_m": num(self.drone_height_m),
                "drone_height_std_m": num(self.drone_height_std_m), "chi2": num(self.chi2),
                "chi2_dof": num(self.chi2_dof), "warnings": list(self.warnings)}

    def format_table(self, true_bias_rad: Optional[np.ndarray] = None) -> str:
        """The corrections with std and CRB side by side; the fitted clock offsets / range biases;
        the rejected plots and why; with ``true_bias_rad`` also the truth and the error left."""
        clock, rbias = "clock" in self.fit, "range-bias" in self.fit
        head = ["radar", "bias_deg", "correction_deg", "std_deg", "crb_deg"]
        head += ["clock_offset_s"] * clock + ["range_bias_m"] * rbias
        head += ["sigma_range_m", "sigma_az_deg", "plots_used"]
        if true_bias_rad is not None:
            head += TRUTH_HEAD
        rows = []
        for i, r in enumerate(self.radar):
            mark = "*" if self.sigma_estimated[i] else ""
            row = [r, deg_text(self.bias_rad[i], 4, "+"), deg_text(self.correction_rad[i], 4, "+"),
                   deg_text(self.std_rad[i], 4), deg_text(self.crb_rad[i], 4)]
            row += [_pm(self.clock_offset_s[i], self.clock_offset_std_s[i], 4)] * clock
            row += [_pm(self.range_bias_m[i], self.range_bias_std_m[i], 2)] * rbias
            row += [f"{self.sigma_range_m[i]:.2f}{mark}", deg_text(self.sigma_azimuth_rad[i], 2) + mark,
                    f"{int(self.plots_used[i])}/{int(self.plots[i])}"]
            if true_bias_rad is not None:
                row += truth_cells(self.bias_rad[i], self.std_rad[i], true_bias_rad[i])
            rows.append(row)
        lines = table(head, rows)
        lines.append(f"method {self.method}: {int(self.plots_used.sum())} of {int(self.plots.sum())} plots used; "
                     f"rejected {self._rejected_text(self.rejected_gate)} by the gate, "
                     f"{self._rejected_text(self.rejected_outside_track)} outside the friend track's time span")
        if np.any(self.sigma_estimated):
            lines.append("*: noise estimated from the residuals (not given in the sites file)")
        if clock:
            lines.append("clock offsets (true time = radar time + offset): " +
                         ("absolute, against the drone track" if self.clock_reference == "drone track"
                          else f"relative to radar {self.clock_reference}"))
        if self.height_mode == "assumed elevation":
            lines.append(f"drone height: not used (eq. (5), assumed elevation "
                         f"{math.degrees(self.assumed_elevation_rad):g} deg where not measured)")
        else:
            std = f" ± {self.drone_height_std_m:.2f}" if math.isfinite(self.drone_height_std_m) else ""
            lines.append(f"drone height {self.drone_height_m:.2f}{std} m ({self.height_mode}, sites' vertical datum)")
        if np.all(np.isfinite(self.site_offset_m)):
            lines.append("site offsets fitted (true - reported, east/north m): " + ", ".join(
                f"{r} {_pm(e, se, 2)} / {_pm(n, sn, 2)}"
                for r, (e, n), (se, sn) in zip(self.radar, self.site_offset_m, self.site_offset_std_m)))
        lines.append(f"chi2 {self.chi2:.1f} on {self.chi2_dof:.1f} dof")
        lines += [f"warning: {w}" for w in self.warnings]
        return "\n".join(lines)

    def _rejected_text(self, counts: np.ndarray) -> str:
        per = ", ".join(f"{r} {int(c)}" for r, c in zip(self.radar, counts) if c)
        return f"{int(counts.sum())}" + (f" ({per})" if per else "")

    def normalized_residuals(self, sites: Sites, plots: Plots) -> Tuple[np.ndarray, np.ndarray]:
        """Per input plot, the (range, azimuth) residuals against the fitted trajectory divided by
        the noise used (the model of docs/calibration-batch.md; eq. (5) horizontal distances in the
        assumed-elevation mode). For the report figure; NaN outside the trajectory's span."""
        i = plots.radar
        clock = np.nan_to_num(self.clock_offset_s)[i]
        t = plots.time_s + clock
        inside = (t >= self.core.trajectory_t0_s) & (t <= self.core.trajectory_t_end_s)
        en = np.full((len(plots), 2), np.nan)
        en[inside] = np.asarray(self.core.trajectory_at(np.ascontiguousarray(t[inside])))
        d = en - (sites.enu_m[:, :2] + np.nan_to_num(self.site_offset_m))[i]
        rng = plots.range_m - np.nan_to_num(self.range_bias_m)[i]
        if self.height_mode == "assumed elevation":
            elev = np.where(np.isfinite(plots.elevation_rad), plots.elevation_rad, self.assumed_elevation_rad)
            r_res = rng * np.cos(elev) - np.hypot(d[:, 0], d[:, 1])
        else:
            up = self.drone_height_m + self.up_offset_m - sites.enu_m[i, 2]
            r_res = rng - np.sqrt(d[:, 0] ** 2 + d[:, 1] ** 2 + up ** 2)
        predicted = np.arctan2(d[:, 0], d[:, 1]) - sites.north_offset_rad[i] + np.nan_to_num(self.bias_rad)[i]
        a_res = wrap_angle(plots.azimuth_rad - predicted)
        return r_res / self.sigma_range_m[i], a_res / self.sigma_azimuth_rad[i]


def _pm(value: float, std: float, digits: int) -> str:
    if not math.isfinite(value):
        return "-"
    if std == 0.0:  # the reference radar of relative clock offsets
        return f"{value:+.{digits}f} (ref)"
    return f"{value:+.{digits}f}" + (f"±{std:.{digits}f}" if math.isfinite(std) else "")


def calibrate_batch(sites: Sites, plots: Plots, *, drone_track: Optional[DroneTrack] = None,
                    options: Optional["_core.BatchOptions"] = None, fit: Optional[Sequence[str]] = None,
                    assumed_elevation_rad: Optional[float] = None, drone_height_m: Optional[float] = None,
                    site_sigma_m: float = 0.0, track_sigma_m: Optional[float] = None) -> BatchCalibration:
    """Calibrate the network of ``sites`` from the friend drone's ``plots`` in one batch solve.

    ``fit``: the optional unknowns (default ``("clock", "range-bias")``: a field log has unknown
    clock offsets and range biases; ``("clock",)`` with ``assumed_elevation_rad``, see
    :func:`default_fit`; range biases fitted in that mode add :data:`RANGE_BIAS_EQ5_WARNING`).
    ``drone_height_m`` (sites' vertical datum) fixes the height, ``assumed_elevation_rad`` selects eq. (5); neither = height estimated. Or ``options``
    (:func:`make_batch_options`, a ``_core.BatchOptions``) for all settings. With ``drone_track``
    (:func:`~fmcwnet.calibration.read_drone_track`) the trajectory has a GNSS prior and clock
    offsets are absolute; ``track_sigma_m`` its receiver's accuracy (default 2 m; the clocks'
    precision follows it). ``site_sigma_m``: see :func:`make_batch_options`. The sites' sigmas
    are used where given (NaN: estimated). Raises
    :class:`~fmcwnet.InputError` naming the file (and row) on bad input or when too few plots of
    two or more radars agree on one target.
    """
    if options is None:
        options = make_batch_options(sites, fit=fit,
                                     assumed_elevation_rad=assumed_elevation_rad, drone_height_m=drone_height_m,
                                     site_sigma_m=site_sigma_m, track_sigma_m=track_sigma_m)
    elif (fit is not None or assumed_elevation_rad is not None or drone_height_m is not None or site_sigma_m
          or track_sigma_m is not None):
        raise ValueError("give either options or fit/assumed_elevation_rad/drone_height_m/site_sigma_m/"
                         "track_sigma_m, not both")
    if drone_height_m is not None:
        check_drone_height(sites, plots, drone_height_m)
    track = {} if drone_track is None else {"track_time_s": drone_track.time_s, "track_enu_m": drone_track.enu_m}
    try:
        r = _core.calibrate_batch(sites.enu_m, sites.north_offset_rad, plots.time_s, plots.radar, plots.range_m,
                                  plots.azimuth_rad, plots.elevation_rad, sites.sigma_range_m, sites.sigma_azimuth_rad,
                                  options, **track, radar_ids=list(sites.radar))
    except InputError as exc:
        raise in_files(exc, sites, plots, drone_track) from None
    columns = dict(r.radar_columns())
    nan = np.full(len(sites), np.nan)
    used = columns["plots_used"] > 0
    for name in ("bias_rad", "correction_rad", "std_rad", "crb_rad", "clock_offset_s", "clock_offset_std_s",
                 "range_bias_m", "range_bias_std_m"):  # NaN for a radar that no plot calibrates
        columns[name] = np.where(used, columns[name], np.nan)
    if not options.estimate_clock_offset:
        columns["clock_offset_s"] = nan
    if not options.estimate_range_bias:
        columns["range_bias_m"] = nan
    if not options.site_sigma_m > 0:
        columns["site_offset_m"] = np.full((len(sites), 2), np.nan)
    fitted = tuple(t for t, on in zip(FIT_TERMS, (options.estimate_clock_offset, options.estimate_range_bias)) if on)
    clock_reference = None
    if options.estimate_clock_offset:
        clock_reference = "drone track" if drone_track is not None else sites.radar[int(r.clock_reference)]
    offset = _up_offset(sites)
    mode = _height_mode(options)
    warnings = list(r.warnings)
    if mode == "assumed elevation" and options.estimate_range_bias:
        warnings.append(RANGE_BIAS_EQ5_WARNING)
    height = float(r.drone_height_m) - offset if mode != "assumed elevation" else math.nan
    return BatchCalibration(
        radar=list(sites.radar), columns=columns, plot_status=np.asarray(r.plot_status),
        drone_height_m=height, drone_height_std_m=float(r.drone_height_std_m),
        height_mode=mode, chi2=float(r.chi2), chi2_dof=float(r.chi2_dof), fit=fitted, clock_reference=clock_reference,
        warnings=warnings,
        converged=bool(r.converged), core=r, up_offset_m=offset,
        assumed_elevation_rad=options.assumed_elevation_rad if mode == "assumed elevation" else math.nan)
