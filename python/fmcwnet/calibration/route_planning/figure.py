"""The figure of ``fmcwnet plan-route``: the sites, their common coverage, the planned route (and
the comparison route), the bound per radar, and the worst bound against flight time.
matplotlib is imported lazily (object API only), as in :mod:`fmcwnet.calibration.plotting`."""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Optional, Sequence, Union

import numpy as np

from ..plotting import _draw_sites, _figure, _save
from .results import P99_SIGMAS, PAPER_FLIGHT_S, RoutePlan
from .search import in_sector

__all__ = ["route_plan_figure"]

PathLike = Union[str, os.PathLike]


def _draw_loop(ax, loop: np.ndarray, color: str, style: str, label: str) -> None:
    ax.plot(loop[:, 0], loop[:, 1], style, color=color, lw=1.8, label=label)
    mid = 0.5 * (loop[1:] + loop[:-1])
    step = loop[1:] - loop[:-1]
    unit = step / np.linalg.norm(step, axis=1, keepdims=True)
    ax.quiver(mid[:, 0], mid[:, 1], unit[:, 0], unit[:, 1], color=color, angles="xy", scale=30, width=0.005)
    ax.plot(loop[0, 0], loop[0, 1], "o", color=color, ms=6)


def route_plan_figure(path: PathLike, plan: RoutePlan, inputs: Sequence[Optional[PathLike]] = ()) -> Path:
    """Three panels for a :class:`~fmcwnet.calibration.RoutePlan`: map (radars, detection
    circles or, for sector radars, sectors; common coverage shaded: within every radar's range and
    field of view, one lap of the planned route with its direction and start,
    the comparison route dashed); the bias bound per radar at the flight length; the worst radar's
    bound against flight time (1/sqrt(T)) with the target at 1 sigma and at 99 % (2.576 sigma)."""
    fig = _figure(17.0, 5.6)
    ax_map, ax_bar, ax_time = fig.subplots(1, 3, gridspec_kw={"width_ratios": [1.3, 1.0, 1.1]})
    enu = np.asarray(plan.site_enu_m)
    det = plan.detection_range_m
    lo = enu[:, :2].min(axis=0) - 0.25 * det
    hi = enu[:, :2].max(axis=0) + 0.25 * det
    e, n = np.meshgrid(np.linspace(lo[0], hi[0], 240), np.linspace(lo[1], hi[1], 240))
    de, dn = e[None] - enu[:, 0, None, None], n[None] - enu[:, 1, None, None]  # (radars, rows, cols)
    margin = det - np.max(np.hypot(de, dn), axis=0)
    if plan.heading_rad is not None and np.any(np.isfinite(plan.fov_rad)):  # sectors: outside = not covered
        az = np.arctan2(de, dn).reshape(len(enu), -1).T  # (points, radars), frame azimuth
        margin = np.where(np.all(in_sector(plan, az), axis=1).reshape(e.shape), margin, -1.0)
    ax_map.contourf(e, n, margin, levels=[0.0, np.inf], colors=["#dff0d8"])
    ax_map.contour(e, n, margin, levels=[0.0], colors=["#5cb85c"], linewidths=0.8)
    for i, (x, y) in enumerate(enu[:, :2]):
        sector = plan.fov_rad is not None and math.isfinite(plan.fov_rad[i])
        if sector:  # boresight from true north: frame azimuth = heading + north offset
            h = plan.heading_rad[i] + plan.north_offset_rad[i]
            t = np.linspace(h - 0.5 * plan.fov_rad[i], h + 0.5 * plan.fov_rad[i], 91)
            ax_map.plot(np.r_[x, x + det * np.sin(t), x], np.r_[y, y + det * np.cos(t), y], color="0.7", lw=0.7)
        else:
            t = np.linspace(0.0, 2.0 * np.pi, 361)
            ax_map.plot(x + det * np.cos(t), y + det * np.sin(t), color="0.8", lw=0.7)
    routes = [(plan.route, "C0", "-")] + ([(plan.compare, "C1", "--")] if plan.compare is not None else [])
    for r, color, style in routes:
        lap = float(np.sum(np.linalg.norm(np.diff(r.loop_en_m, axis=0), axis=1)))
        _draw_loop(ax_map, r.loop_en_m, color, style, f"{r.name}: lap {lap / 1000:.2f} km, "
                                                    f"{r.length_m / lap:.2f} laps")
    _draw_sites(ax_map, plan.radar, enu)
    ax_map.set_xlim(lo[0], hi[0])
    ax_map.set_ylim(lo[1], hi[1])
    ax_map.set_aspect("equal")
    ax_map.set_xlabel("east [m]")
    ax_map.set_ylabel("north [m]")
    ax_map.set_title(f"{plan.family} route, {plan.route.length_m / 1000:.2f} km at {plan.speed_mps:g} m/s, "
                     f"{plan.height_m:g} m (green: common coverage)", fontsize=9)
    ax_map.legend(fontsize=8, loc="lower right")

    x = np.arange(len(plan.radar))
    width = 0.8 / len(routes)
    target = math.degrees(plan.target_rad)
    for k, (r, color, _) in enumerate(routes):
        ax_bar.bar(x + (k - (len(routes) - 1) / 2) * width, np.degrees(r.crb_rad), width, color=color, label=r.name)
    ax_bar.axhline(target / P99_SIGMAS, color="0.3", ls=":", lw=1.0, label=f"{target:g}/{P99_SIGMAS:.3f} deg (99 %)")
    ax_bar.set_xticks(x, plan.radar)
    ax_bar.set_ylabel("bias CRB (1 sigma) [deg]")
    ax_bar.set_title(f"per radar, {plan.route.duration_s / 60:.1f} min flight", fontsize=9)
    ax_bar.legend(fontsize=8)

    for r, color, style in routes:
        if not math.isfinite(r.worst_crb_rad):
            continue
        t_end = max(r.time_to_target_p99_s, r.duration_s) * 1.3
        times = np.linspace(0.05 * t_end, t_end, 200)
        ax_time.plot(times / 60, math.degrees(r.worst_crb_rad) * np.sqrt(r.duration_s / times), style, color=color,
                     label=f"{r.name}: 1 sigma {r.time_to_target_s / 60:.1f} min, "
                           f"99 % {r.time_to_target_p99_s / 60:.1f} min")
        for t_check, value in ((r.time_to_target_s, r.crb_at_target_rad),
                               (r.time_to_target_p99_s, r.crb_at_target_p99_rad)):
            if math.isfinite(value):
                ax_time.plot(t_check / 60, math.degrees(value), "x", color=color, ms=7)
    ax_time.axhline(target, color="0.3", ls="-", lw=0.8)
    ax_time.axhline(target / P99_SIGMAS, color="0.3", ls=":", lw=1.0)
    paper = PAPER_FLIGHT_S.get(len(plan.radar))
    if paper is not None:
        ax_time.axvline(paper / 60, color="C3", lw=0.8, label=f"the paper's flight ({paper / 60:.1f} min)")
    ax_time.set_yscale("log")
    ax_time.set_xlabel("flight time [min]")
    ax_time.set_ylabel("worst radar's bias CRB [deg]")
    ax_time.set_title(f"1/sqrt(T) law (x: evaluated); target {target:g} deg", fontsize=9)
    ax_time.legend(fontsize=7)
    return _save(fig, path, inputs)
