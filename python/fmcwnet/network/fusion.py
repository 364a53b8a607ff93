"""Fusion of every radar's plots into one air picture with Stone Soup (docs/network.md).

Each plot (range, azimuth from north with the radar's heading applied, radial velocity) is a
Stone Soup :class:`~stonesoup.types.detection.Detection` with its own measurement model: a 2D
bearing / range / range-rate model at its radar's site
(:class:`~fmcwnet.network.stonesoup_models.SiteBearingRangeRate`, analytic Jacobian), after the
calibration's corrections (azimuth correction, clock offset, range bias). A global-nearest-
neighbour tracker (extended Kalman filter, nearly-constant-velocity motion) with a multi-
measurement initiator and a time-since-update deleter fuses them. The radars are 2D (no
elevation): slant ranges and range rates are projected to the horizontal at an assumed target
height (:attr:`FusionOptions.target_up_m`); its uncertainty (``target_up_sigma_m``) enters each
plot's horizontal-range noise as ``dz / r_h * sigma_up`` (1.3 m at 1 km, 12 m at 100 m for a
target 50 m up), so that close plots are not gated away.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from datetime import datetime, timedelta
from typing import Any, Dict, List, Optional

import numpy as np

__all__ = ["FusionOptions", "Corrections", "FusedTracks", "fuse", "TRACKS_COLUMNS"]

TRACKS_COLUMNS = ("time_s", "track_id", "east_m", "north_m", "up_m", "lat_deg", "lon_deg", "height_m", "speed_mps")
_EPOCH = datetime(2000, 1, 1)  # Stone Soup wants datetimes: time_s counts from here


@dataclass
class FusionOptions:
    """The tracker's settings (SI units). Noise per plot: range, azimuth and range rate."""

    sigma_range_m: float = 1.5
    sigma_azimuth_rad: float = math.radians(1.0)
    sigma_range_rate_mps: float = 0.5
    target_up_m: float = 50.0  # assumed target up (frame) for the horizontal projection
    target_up_sigma_m: float = 25.0  # its uncertainty: adds (dz / horizontal) * this to the range noise
    acceleration_psd: float = 2.0  # nearly-constant-velocity process noise q (m^2/s^3) per axis
    gate: float = 4.0  # Mahalanobis distance beyond which a plot is not associated (missed)
    initial_speed_sigma_mps: float = 15.0  # prior on the unmeasured velocity of a new track
    min_points: int = 3  # plots that confirm a track
    delete_after_s: float = 3.0  # no update for this long: the track ends

    def validate(self) -> None:
        for name in ("sigma_range_m", "sigma_azimuth_rad", "sigma_range_rate_mps", "acceleration_psd", "gate",
                     "target_up_sigma_m",
                     "initial_speed_sigma_mps", "delete_after_s"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ValueError(f"FusionOptions.{name} must be a positive number, got {v!r}")
        if not math.isfinite(self.target_up_m):
            raise ValueError(f"FusionOptions.target_up_m must be finite, got {self.target_up_m!r}")
        if not (isinstance(self.min_points, int) and self.min_points >= 1):
            raise ValueError(f"FusionOptions.min_points must be an integer >= 1, got {self.min_points!r}")


@dataclass
class Corrections:
    """Per radar (site order): azimuth correction (added, eq. 24), clock offset (true time = radar
    time + offset) and range bias (subtracted). :meth:`none` = the raw plots.

    ``correction_std_rad``: the azimuth correction's standard error, added in quadrature to the
    plots' azimuth noise (default 0). A radar whose correction is NaN (the calibration could not
    estimate its north: it never saw the friend) is left out of the fusion: its plots would be
    ghosts up to the heading error away."""

    correction_rad: np.ndarray
    clock_offset_s: np.ndarray
    range_bias_m: np.ndarray
    correction_std_rad: Optional[np.ndarray] = None

    @classmethod
    def none(cls, n: int) -> "Corrections":
        return cls(np.zeros(n), np.zeros(n), np.zeros(n))

    @classmethod
    def from_calibration(cls, calibration: Any) -> "Corrections":
        """From a :class:`~fmcwnet.calibration.BatchCalibration` (a clock offset or range bias
        not estimated: 0)."""
        return cls(np.asarray(calibration.correction_rad, float),
                   np.nan_to_num(np.asarray(calibration.clock_offset_s, float)),
                   np.nan_to_num(np.asarray(calibration.range_bias_m, float)),
                   np.asarray(calibration.std_rad, float))

    def usable(self) -> np.ndarray:
        """Per radar: True where its north is known (a finite correction)."""
        return np.isfinite(np.asarray(self.correction_rad, float))

    def azimuth_variance_rad2(self) -> np.ndarray:
        """Per radar: the correction's variance (0 where not given or not finite)."""
        if self.correction_std_rad is None:
            return np.zeros(len(self.correction_rad))
        return np.nan_to_num(np.asarray(self.correction_std_rad, float) ** 2, nan=0.0, posinf=0.0)


@dataclass
class FusedTracks:
    """The fused tracks: one row per Kalman update of a confirmed track (frame ENU, true time)."""

    time_s: np.ndarray
    track_id: np.ndarray
    enu_m: np.ndarray  # (k, 3)
    speed_mps: np.ndarray
    tracks: int
    elapsed_s: float = 0.0
    extra: Dict[str, Any] = field(default_factory=dict)

    def __len__(self) -> int:
        return int(self.time_s.size)

    def of(self, track_id: int) -> np.ndarray:
        return np.flatnonzero(self.track_id == track_id)


def _horizontal(range_m: np.ndarray, rate_mps: np.ndarray, dz_m: np.ndarray):
    """Slant range and range rate -> horizontal (target dz above the site, constant height)."""
    h = np.sqrt(np.maximum(range_m ** 2 - dz_m ** 2, (0.1 * range_m) ** 2))
    return h, rate_mps * range_m / h


def fuse(sites: Any, time_s: np.ndarray, radar: np.ndarray, range_m: np.ndarray, azimuth_rad: np.ndarray,
         radial_velocity_mps: np.ndarray, corrections: Optional[Corrections] = None,
         options: Optional[FusionOptions] = None, progress: bool = False) -> FusedTracks:
    """Fuse the plots of every radar of ``sites`` (a :class:`~fmcwnet.calibration.Sites`) into
    tracks. ``azimuth_rad``: from the radar's own north, heading applied (the plots CSV);
    ``corrections``: :class:`Corrections` (None: the raw plots)."""
    import time as _time

    from stonesoup.dataassociator.neighbour import GNNWith2DAssignment
    from stonesoup.deleter.time import UpdateTimeDeleter
    from stonesoup.hypothesiser.distance import DistanceHypothesiser
    from stonesoup.initiator.simple import MultiMeasurementInitiator
    from stonesoup.measures import Mahalanobis
    from stonesoup.models.transition.linear import ConstantVelocity
    from stonesoup.predictor.kalman import ExtendedKalmanPredictor
    from stonesoup.types.angle import Bearing
    from stonesoup.types.detection import Detection
    from stonesoup.types.state import GaussianState
    from stonesoup.types.update import Update
    from stonesoup.updater.kalman import ExtendedKalmanUpdater

    from .stonesoup_models import NearlyConstantVelocity2D, SiteBearingRangeRate

    start = _time.perf_counter()
    o = options or FusionOptions()
    o.validate()
    n = len(sites)
    c = corrections or Corrections.none(n)
    radar = np.asarray(radar, dtype=np.int64)
    keep = c.usable()[radar]  # radars of unknown north left out (Corrections)
    time_s, radar, range_m, azimuth_rad, radial_velocity_mps = (
        np.asarray(a)[keep] for a in (time_s, radar, range_m, azimuth_rad, radial_velocity_mps))
    t_true = np.asarray(time_s, float) + c.clock_offset_s[radar]
    az = np.asarray(azimuth_rad, float) + c.correction_rad[radar] + np.asarray(sites.north_offset_rad)[radar]
    rng = np.asarray(range_m, float) - c.range_bias_m[radar]
    dz = o.target_up_m - np.asarray(sites.enu_m)[radar, 2]
    horizontal, rate = _horizontal(rng, np.asarray(radial_velocity_mps, float), dz)
    sigma_h = np.sqrt(o.sigma_range_m ** 2 + (dz / horizontal * o.target_up_sigma_m) ** 2)
    var_az = o.sigma_azimuth_rad ** 2 + c.azimuth_variance_rad2()[radar]  # plot noise + the correction's
    bearing = np.pi / 2 - az  # Stone Soup: atan2(north, east); the plots: from north, clockwise

    offsets = [np.asarray(sites.enu_m, float)[i, :2].reshape(2, 1) for i in range(n)]

    def model(k: int):  # per plot: its horizontal-range noise depends on its range, its azimuth noise on its radar
        covar = np.diag([var_az[k], sigma_h[k] ** 2, o.sigma_range_rate_mps ** 2])
        return SiteBearingRangeRate(ndim_state=4, mapping=(0, 2), velocity_mapping=(1, 3), noise_covar=covar,
                         translation_offset=offsets[radar[k]])
    transition = NearlyConstantVelocity2D([ConstantVelocity(o.acceleration_psd), ConstantVelocity(o.acceleration_psd)])
    predictor = ExtendedKalmanPredictor(transition)
    updater = ExtendedKalmanUpdater(measurement_model=None)
    hypothesiser = DistanceHypothesiser(predictor, updater, measure=Mahalanobis(), missed_distance=o.gate)
    associator = GNNWith2DAssignment(hypothesiser)
    deleter = UpdateTimeDeleter(timedelta(seconds=o.delete_after_s))
    v2 = o.initial_speed_sigma_mps ** 2
    prior = GaussianState(np.zeros((4, 1)), np.diag([0.0, v2, 0.0, v2]))
    initiator = MultiMeasurementInitiator(
        prior_state=prior, deleter=deleter, updater=updater, min_points=o.min_points,
        data_associator=GNNWith2DAssignment(DistanceHypothesiser(predictor, updater, measure=Mahalanobis(),
                                                                 missed_distance=o.gate)))

    # One scan = one radar's plots of one frame, in true-time order.
    order = np.lexsort((radar, t_true))
    keys = np.stack([t_true[order], radar[order]], axis=1)
    breaks = np.flatnonzero(np.any(np.diff(keys, axis=0) != 0, axis=1)) + 1
    scans = np.split(order, breaks) if order.size else []
    tracks: set = set()
    every: list = []
    bar = None
    if progress:
        from tqdm import tqdm
        bar = tqdm(total=len(scans), desc="fusion", unit="scan", leave=False)
    for idx in scans:
        when = _EPOCH + timedelta(seconds=float(t_true[idx[0]]))
        detections = {Detection(np.array([[Bearing(bearing[k])], [horizontal[k]], [rate[k]]]), timestamp=when,
                                measurement_model=model(k)) for k in idx}
        hypotheses = associator.associate(tracks, detections, when)
        used = set()
        for track in tracks:
            h = hypotheses[track]
            if h.measurement:
                track.append(updater.update(h))
                used.add(h.measurement)
            else:
                track.append(h.prediction)
        tracks -= deleter.delete_tracks(tracks)
        fresh = initiator.initiate(detections - used, when)
        tracks |= fresh
        every.extend(fresh)
        if bar is not None:
            bar.update()
    if bar is not None:
        bar.close()

    rows_t, rows_id, rows_x, rows_v = [], [], [], []
    every.sort(key=lambda tr: (tr.states[0].timestamp, float(tr.states[0].state_vector[0, 0])))
    for tid, track in enumerate(every, start=1):
        for s in track.states:
            if not isinstance(s, Update):
                continue
            x = np.asarray(s.state_vector, float)[:, 0]
            rows_t.append((s.timestamp - _EPOCH).total_seconds())
            rows_id.append(tid)
            rows_x.append((x[0], x[2]))
            rows_v.append(math.hypot(x[1], x[3]))
    en = np.asarray(rows_x, float).reshape(-1, 2)
    enu = np.column_stack([en, np.full(len(en), o.target_up_m)])
    return FusedTracks(time_s=np.asarray(rows_t, float), track_id=np.asarray(rows_id, dtype=np.int64), enu_m=enu,
                       speed_mps=np.asarray(rows_v, float), tracks=len(every),
                       elapsed_s=_time.perf_counter() - start)


def tracks_rows(tracks: FusedTracks, sites: Any) -> List[List[Any]]:
    """tracks.csv rows (:data:`TRACKS_COLUMNS`); lat/lon/height for geodetic sites, else empty."""
    geo = None
    if getattr(sites, "geodetic", False) and sites.origin_geodetic is not None and len(tracks):
        from .. import _core
        geo = np.asarray(_core.enu_to_geodetic(*sites.origin_geodetic, np.ascontiguousarray(tracks.enu_m)))
    rows = []
    for k in range(len(tracks)):
        g = geo[k] if geo is not None else (math.nan, math.nan, math.nan)
        rows.append([tracks.time_s[k], int(tracks.track_id[k]), *tracks.enu_m[k], *g, tracks.speed_mps[k]])
    return rows


def tracks_geojson(tracks: FusedTracks, sites: Any) -> Dict[str, Any]:
    """A GeoJSON FeatureCollection: one LineString per track (WGS84 lon/lat for geodetic sites;
    otherwise the frame's east/north in metres, flagged by the ``crs_note`` member)."""
    rows = tracks_rows(tracks, sites)
    geodetic = bool(rows) and all(math.isfinite(r[5]) for r in rows)
    features = []
    for tid in sorted(set(int(r[1]) for r in rows)):
        mine = [r for r in rows if r[1] == tid]
        coords = [[r[6], r[5], r[7]] if geodetic else [r[2], r[3], r[4]] for r in mine]
        features.append({"type": "Feature", "geometry": {"type": "LineString", "coordinates": coords},
                         "properties": {"track_id": tid, "start_s": mine[0][0], "end_s": mine[-1][0],
                                        "updates": len(mine)}})
    doc: Dict[str, Any] = {"type": "FeatureCollection", "features": features}
    if not geodetic:
        doc["crs_note"] = "local ENU frame of the sites (east_m, north_m, up_m), not WGS84"
    return doc

