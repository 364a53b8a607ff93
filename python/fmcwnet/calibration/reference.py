"""A straightforward numpy implementation of Nowak 2019, eqs. (5), (12)-(25), written from the paper.

It is the independent check of the C++ core (tests) and the baseline of
bench/python/bench_calibration.py: per epoch it builds the printed 2n x (n+2) system of eq. (19)
and solves eq. (20) with ``np.linalg.lstsq``, without the reduced form the core uses. It does not
choose epochs: it is given the epoch times and the radars of each epoch (those of a
:class:`~fmcwnet.calibration.Calibration`), so that both solve the same problems.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

import numpy as np

from .._core import wrap_angle

__all__ = ["ReferenceResult", "reference_calibrate", "reference_solve_epoch"]


@dataclass
class ReferenceResult:
    bias_rad: np.ndarray  # (n,) eq. (12), circular mean
    epoch_bias_rad: np.ndarray  # (m, n) eq. (21), NaN where the radar is not in the epoch
    drone_en_m: np.ndarray  # (m, 2) eq. (22)
    iterations: np.ndarray  # (m,)


def reference_solve_epoch(site_en: np.ndarray, distance_m: np.ndarray, azimuth_frame_rad: np.ndarray,
                          max_iterations: int = 20, convergence_m: float = 1.0):
    """One epoch, eqs. (13)-(22), with the full matrix of eq. (19).

    ``site_en`` (k, 2) radar east/north; ``distance_m`` (k,) horizontal distances (eq. 5);
    ``azimuth_frame_rad`` (k,) measured azimuths turned to the frame's north. Starts from the
    position fix (eq. 14, sin/cos as in eq. 1) of the nearest radar. Returns
    ``(position (2,), delta (k,), iterations)``; ``delta`` from the last iteration (eq. 21).
    """
    k = distance_m.size
    s = int(np.argmin(distance_m))
    p = site_en[s] + distance_m[s] * np.array([np.sin(azimuth_frame_rad[s]), np.cos(azimuth_frame_rad[s])])
    a = np.zeros((2 * k, k + 2))
    a[2 * np.arange(k) + 1, 2 + np.arange(k)] = 1.0
    d = np.empty(2 * k)
    for it in range(1, max_iterations + 1):  # noqa: B007 (the count is returned)
        rel = p - site_en  # (k, 2): east, north from each radar
        r2 = np.sum(rel**2, axis=1)
        r = np.sqrt(r2)
        a[0::2, 0] = rel[:, 0] / r  # m_Dx, eqs. (16), (18)
        a[0::2, 1] = rel[:, 1] / r  # m_Dy
        a[1::2, 0] = rel[:, 1] / r2  # m_Ax: d/dx atan2(x, y), eq. (17)
        a[1::2, 1] = -rel[:, 0] / r2  # m_Ay
        d[0::2] = distance_m - r
        d[1::2] = wrap_angle(azimuth_frame_rad - np.arctan2(rel[:, 0], rel[:, 1]))
        x = np.linalg.lstsq(a, d, rcond=None)[0]  # eq. (20)
        p = p + x[:2]  # eq. (22)
        if abs(x[0]) <= convergence_m and abs(x[1]) <= convergence_m:
            break
    return p, wrap_angle(x[2:]), it


def _interpolate(t: np.ndarray, values: np.ndarray, at: float, angle: bool) -> float:
    """eq. (25): linear interpolation between the plots just before and after ``at``."""
    j = int(np.searchsorted(t, at, side="right")) - 1
    if t[j] == at:
        return float(values[j])
    f = (at - t[j]) / (t[j + 1] - t[j])
    step = values[j + 1] - values[j]
    return float(values[j] + f * (wrap_angle(step) if angle else step))


def reference_calibrate(site_enu_m: np.ndarray, north_offset_rad: np.ndarray, time_s: np.ndarray,
                        radar: np.ndarray, range_m: np.ndarray, azimuth_rad: np.ndarray,
                        epoch_time_s: np.ndarray, epoch_members: np.ndarray, *,
                        elevation_rad: Optional[np.ndarray] = None, assumed_elevation_rad: float = np.deg2rad(5.0),
                        drone_height_m: float = np.nan, site_height_m: Optional[np.ndarray] = None,
                        max_iterations: int = 20, convergence_m: float = 1.0) -> ReferenceResult:
    """The whole method at given epochs.

    ``epoch_members`` (m, n) bool: radar ``i`` takes part in epoch ``j``. Horizontal distance from
    eq. (5): ``sqrt(D^2 - (h - h_site)^2)`` with a known drone height, else ``D cos(E)`` with the
    measured elevation where present, else the assumed one.
    """
    site = np.asarray(site_enu_m, dtype=float)
    n = site.shape[0]
    heights = site[:, 2] if site_height_m is None else np.asarray(site_height_m, dtype=float)
    elev = np.full(range_m.shape, np.nan) if elevation_rad is None else np.asarray(elevation_rad, dtype=float)
    if np.isfinite(drone_height_m):
        dist = np.sqrt(range_m**2 - (drone_height_m - heights[radar]) ** 2)
    else:
        dist = range_m * np.cos(np.where(np.isfinite(elev), elev, assumed_elevation_rad))
    tracks = []
    for i in range(n):
        sel = np.flatnonzero(radar == i)
        order = sel[np.argsort(time_s[sel], kind="stable")]
        tracks.append((time_s[order], dist[order], azimuth_rad[order]))
    m = len(epoch_time_s)
    epoch_bias = np.full((m, n), np.nan)
    drone = np.empty((m, 2))
    iterations = np.empty(m, dtype=np.int64)
    for j, te in enumerate(epoch_time_s):
        members = np.flatnonzero(epoch_members[j])
        d_j = np.array([_interpolate(tracks[i][0], tracks[i][1], te, False) for i in members])
        a_j = np.array([_interpolate(tracks[i][0], tracks[i][2], te, True) for i in members])
        p, delta, it = reference_solve_epoch(site[members, :2], d_j, a_j + north_offset_rad[members],
                                             max_iterations, convergence_m)
        epoch_bias[j, members] = delta
        drone[j] = p
        iterations[j] = it
    with np.errstate(invalid="ignore"):
        s = np.nansum(np.sin(epoch_bias), axis=0)
        c = np.nansum(np.cos(epoch_bias), axis=0)
    bias = np.where(np.any(np.isfinite(epoch_bias), axis=0), np.arctan2(s, c), np.nan)  # eq. (12), wrap-safe
    return ReferenceResult(bias_rad=bias, epoch_bias_rad=epoch_bias, drone_en_m=drone, iterations=iterations)
