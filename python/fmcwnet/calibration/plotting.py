"""Figures of network calibration: the report of one calibration, the Monte Carlo histograms
(Nowak 2019, Figures 8-14) and the calibration routes. matplotlib is imported only here, lazily,
and only its object API is used (no pyplot, no GUI backend).

Draw the routes of the built-in layouts (docs/figures/routes.png)::

    python -m fmcwnet.calibration.plotting routes docs/figures/routes.png
"""

from __future__ import annotations

import math
import os
import sys
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence, Union

import numpy as np

from ..outputs import save_figure
from .._core import wrap_angle

__all__ = ["report_figure", "batch_report_figure", "montecarlo_figures", "routes_figure"]

PathLike = Union[str, os.PathLike]

_MONTECARLO_NAMES = ("before", "after", "improvement", "deteriorated_initial", "improved_initial")
MONTECARLO_FIGURES = tuple(f"{n}.png" for n in _MONTECARLO_NAMES)  # written by montecarlo_figures


def _figure(width: float, height: float, layout: Optional[str] = "constrained"):
    from matplotlib.figure import Figure

    return Figure(figsize=(width, height), layout=layout)


def _grid_figure(width: float, height: float, rows: int, cols: int, **subplots):
    """A figure of rows x cols panels with fixed margins: the Monte Carlo figures' many small
    panels, where matplotlib's constrained layout costs half of the drawing time."""
    fig = _figure(width, height, layout=None)
    axes = fig.subplots(rows, cols, squeeze=False, **subplots)
    fig.subplots_adjust(left=0.6 / width, right=1 - 0.15 / width, bottom=0.45 / height, top=1 - 0.45 / height,
                        hspace=0.55 if rows > 1 else 0.2, wspace=0.3)
    return fig, axes


def _save(fig, path: PathLike, inputs: Sequence[Optional[PathLike]] = ()) -> Path:
    return save_figure(fig, path, inputs)


def _draw_sites(ax, radar: Sequence[str], enu_m: np.ndarray) -> None:
    ax.plot(enu_m[:, 0], enu_m[:, 1], "k^", ms=9, label="radars")
    for r, (e, n) in zip(radar, enu_m[:, :2]):
        ax.annotate(r, (e, n), textcoords="offset points", xytext=(6, 6), fontsize=9, weight="bold")


def _bias_panel(ax, radar: Sequence[str], bias_rad: np.ndarray, std_rad: np.ndarray,
                truth: Optional[Dict[str, Any]]) -> None:
    """Per radar the bias before calibration (true, else estimated) and what is left after it."""
    n = len(radar)
    x = np.arange(n)
    est = np.rad2deg(bias_rad)
    std = np.rad2deg(std_rad)
    if truth is not None:
        true = np.rad2deg(truth["bias_rad"])
        after = np.rad2deg(wrap_angle(bias_rad - truth["bias_rad"]))
        ax.bar(x - 0.2, true, 0.4, color="0.7", label="before: true bias")
        ax.bar(x + 0.2, after, 0.4, yerr=2 * std, color="C3", capsize=3, label="after: bias left (±2 std)")
        ax.plot(x - 0.2, est, "k_", ms=18, mew=2, label="estimated bias")
        for xi, a in zip(x, after):
            ax.annotate(f"{a:+.3f}°", (xi + 0.2, 0.0), textcoords="offset points", xytext=(0, 8), ha="center",
                        fontsize=8, color="C3")
        title = "Azimuth bias before / after calibration"
    else:
        ax.bar(x - 0.2, est, 0.4, color="0.7", label="before: estimated bias")
        ax.bar(x + 0.2, np.zeros(n), 0.4, yerr=2 * std, color="C3", capsize=3,
               label="after: 0 ± 2 std (standard error)")
        for xi, s in zip(x, std):
            ax.annotate(f"±{2 * s:.3f}°", (xi + 0.2, 0.0), textcoords="offset points", xytext=(0, 8), ha="center",
                        fontsize=8, color="C3")
        title = "Azimuth bias found / after correction"
    ax.axhline(0.0, color="k", lw=0.8)
    ax.set_xticks(x, radar)
    ax.set_ylabel("bias [deg]")
    ax.set_title(title)
    ax.legend(fontsize=7, loc="best")


def _draw_true_route(ax, truth: Optional[Dict[str, Any]]) -> None:
    if truth is not None and truth.get("route_en_m") is not None:
        route = truth["route_en_m"]
        ax.plot(route[:, 0], route[:, 1], "k--", lw=1.0, label="true route")


def _finish_map(ax, sites) -> None:
    _draw_sites(ax, sites.radar, np.asarray(sites.enu_m))
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("east [m]")
    ax.set_ylabel("north [m]")
    ax.set_title("Network and calibration flight")
    ax.legend(fontsize=7, loc="best")


def report_figure(path: PathLike, sites, calibration, plots=None, truth: Optional[Dict[str, Any]] = None,
                  inputs: Sequence[Optional[PathLike]] = ()) -> Path:
    """The report of one calibration: map (radars, estimated drone track, the true route when
    known, and where each radar puts the drone before/after its correction), the per-epoch
    azimuth errors over time, and per radar the bias before and after calibration. For a
    :class:`~fmcwnet.calibration.BatchCalibration` (``method == "batch"``): :func:`batch_report_figure`.

    ``sites``/``plots``: :class:`~fmcwnet.calibration.Sites`/:class:`~fmcwnet.calibration.Plots`;
    ``calibration``: :class:`~fmcwnet.calibration.Calibration`; ``truth``: from
    :func:`~fmcwnet.calibration.read_truth` (``bias_rad``, ``route_en_m``).
    """
    if calibration.method == "batch":
        if plots is None:
            raise ValueError("the batch report needs the plots")
        return batch_report_figure(path, sites, calibration, plots, truth, inputs)
    fig = _figure(15.0, 5.2)
    ax_map, ax_time, ax_bar = fig.subplots(1, 3, gridspec_kw={"width_ratios": [1.25, 1.25, 1.0]})
    n = len(sites)
    colors = [f"C{i % 10}" for i in range(n)]
    enu = np.asarray(sites.enu_m)

    if plots is not None:
        # Each radar's fix of the drone from its own plots (eq. 1), before and after eq. (24).
        frame_az = plots.azimuth_rad + sites.north_offset_rad[plots.radar]
        for az, label, alpha in ((frame_az, "x: fixes before calibration (colour: radar)", 0.25),
                                 (frame_az + calibration.correction_rad[plots.radar], ".: fixes after calibration",
                                  0.6)):
            e = enu[plots.radar, 0] + plots.range_m * np.sin(az)
            nn = enu[plots.radar, 1] + plots.range_m * np.cos(az)
            marker = "x" if alpha < 0.5 else "."
            for i in range(n):
                sel = plots.radar == i
                ax_map.plot(e[sel], nn[sel], marker, ms=2.5, color=colors[i], alpha=alpha, linestyle="none",
                            label=label if i == 0 else None)
    _draw_true_route(ax_map, truth)
    if calibration.drone_en_m.size:
        ax_map.plot(calibration.drone_en_m[:, 0], calibration.drone_en_m[:, 1], "-", color="0.3", lw=1.2,
                    label="drone track estimate (eq. 22)")
    _finish_map(ax_map, sites)

    eb = np.rad2deg(calibration.epoch_bias_rad)
    for i in range(n):
        sel = np.isfinite(eb[:, i])
        ax_time.plot(calibration.epoch_time_s[sel], eb[sel, i], ".", ms=2, color=colors[i], alpha=0.5)
        if math.isfinite(calibration.bias_rad[i]):
            ax_time.axhline(math.degrees(calibration.bias_rad[i]), color=colors[i], lw=1.5,
                            label=f"{sites.radar[i]}: {math.degrees(calibration.bias_rad[i]):+.2f} deg")
        if truth is not None:
            ax_time.axhline(math.degrees(truth["bias_rad"][i]), color=colors[i], lw=1.0, ls=":")
    ax_time.set_xlabel("epoch time [s]")
    ax_time.set_ylabel("azimuth error per epoch [deg]")
    ax_time.set_title("Per-epoch errors (eq. 21) and their mean (eq. 12)" + (", truth dotted" if truth else ""))
    ax_time.legend(fontsize=7, loc="best")

    _bias_panel(ax_bar, sites.radar, calibration.bias_rad, calibration.std_rad, truth)
    return _save(fig, path, inputs)


def batch_report_figure(path: PathLike, sites, calibration, plots, truth: Optional[Dict[str, Any]] = None,
                        inputs: Sequence[Optional[PathLike]] = ()) -> Path:
    """The report of one batch calibration: map (radars, the fitted trajectory, the true route
    when known, each used plot's corrected fix coloured by radar, gated plots and plots outside the
    friend track marked), per radar the normalized range and azimuth residuals over time, the bias
    before and after calibration, and per radar the standard error beside the Cramer-Rao bound.

    ``calibration``: :class:`~fmcwnet.calibration.BatchCalibration`; the rest as :func:`report_figure`.
    """
    from .batch_solve import PLOT_GATE, PLOT_OUTSIDE_TRACK, PLOT_USED

    n = len(sites)
    fig = _figure(19.0, max(5.2, 1.5 * n))
    grid = fig.add_gridspec(n, 4, width_ratios=[1.25, 1.25, 0.9, 0.8])
    ax_map = fig.add_subplot(grid[:, 0])
    ax_res = [fig.add_subplot(grid[i, 1]) for i in range(n)]
    ax_bar, ax_std = fig.add_subplot(grid[:, 2]), fig.add_subplot(grid[:, 3])
    colors = [f"C{i % 10}" for i in range(n)]
    enu = np.asarray(sites.enu_m)
    status = calibration.plot_status
    i = plots.radar
    z_range, z_az = calibration.normalized_residuals(sites, plots)

    # Each plot's fix from its corrected azimuth (eq. 24) and horizontal distance.
    az = plots.azimuth_rad + sites.north_offset_rad[i] + np.nan_to_num(calibration.correction_rad)[i]
    rng = plots.range_m - np.nan_to_num(calibration.range_bias_m)[i]
    if calibration.height_mode == "assumed elevation":
        elev = np.where(np.isfinite(plots.elevation_rad), plots.elevation_rad, calibration.assumed_elevation_rad)
        horizontal = rng * np.cos(elev)
    else:
        up = calibration.drone_height_m + calibration.up_offset_m - enu[i, 2]
        horizontal = np.sqrt(np.maximum(rng ** 2 - up ** 2, 0.0))
    e = enu[i, 0] + horizontal * np.sin(az)
    nn = enu[i, 1] + horizontal * np.cos(az)
    for k in range(n):
        sel = (i == k) & (status == PLOT_USED)
        ax_map.plot(e[sel], nn[sel], ".", ms=2.5, color=colors[k], alpha=0.5, linestyle="none",
                    label="used plots, corrected (colour: radar)" if k == 0 else None)
    for code, marker, color, label in ((PLOT_GATE, "x", "C3", "rejected: gate"),
                                       (PLOT_OUTSIDE_TRACK, "+", "0.5", "rejected: outside the friend track")):
        sel = status == code
        if np.any(sel):
            ax_map.plot(e[sel], nn[sel], marker, ms=5, color=color, linestyle="none", label=f"{label} ({sel.sum()})")
    _draw_true_route(ax_map, truth)
    core = calibration.core
    t_fit = np.linspace(core.trajectory_t0_s, core.trajectory_t_end_s, 2000)
    track = np.asarray(core.trajectory_at(t_fit))
    ax_map.plot(track[:, 0], track[:, 1], "-", color="0.2", lw=1.2, label="fitted trajectory (batch)")
    _finish_map(ax_map, sites)

    t = plots.time_s + np.nan_to_num(calibration.clock_offset_s)[i]
    for k, ax in enumerate(ax_res):
        mine = i == k
        used = mine & (status == PLOT_USED)
        ax.plot(t[used], z_az[used], ".", ms=2, color=colors[k], alpha=0.6, label="azimuth")
        ax.plot(t[used], z_range[used], ".", ms=2, color="0.45", alpha=0.4, label="range")
        gated = mine & (status == PLOT_GATE)
        distance = np.hypot(np.nan_to_num(z_range[gated]), np.nan_to_num(z_az[gated]))
        ax.plot(t[gated], np.minimum(distance, 6.0), "x", ms=4, color="C3", linestyle="none",
                label="gated: (range, azimuth) distance")
        ax.axhline(0.0, color="k", lw=0.6)
        ax.set_ylim(-6, 6)
        ax.set_ylabel(f"{sites.radar[k]} [sigma]", fontsize=8)
        ax.tick_params(labelsize=7)
        if k == 0:
            ax.set_title("Normalized residuals (residual / noise used); gated plots: their distance, clipped at 6",
                         fontsize=9)
            ax.legend(fontsize=6, loc="upper right", ncol=3, markerscale=3)
    ax_res[-1].set_xlabel("time [s] (frame clock)")

    _bias_panel(ax_bar, sites.radar, calibration.bias_rad, calibration.std_rad, truth)

    x = np.arange(n)
    ax_std.bar(x - 0.2, np.rad2deg(calibration.std_rad), 0.4, color="C0", label="std (normal matrix)")
    ax_std.bar(x + 0.2, np.rad2deg(calibration.crb_rad), 0.4, color="0.6", label="CRB")
    if truth is not None:
        err = np.abs(np.rad2deg(wrap_angle(calibration.bias_rad - truth["bias_rad"])))
        ax_std.plot(x, err, "kD", ms=5, label="|error| (truth)")
    ax_std.set_xticks(x, sites.radar)
    ax_std.set_ylabel("bias uncertainty [deg]")
    ax_std.set_title("Standard error vs Cramér–Rao bound")
    ax_std.legend(fontsize=7, loc="best")
    return _save(fig, path, inputs)


def _improvement_percent(before: np.ndarray, after: np.ndarray) -> np.ndarray:
    """Section 4: change of |error| in percent of the initial |error| (> 0: improved)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return 100.0 * (np.abs(before) - np.abs(after)) / np.abs(before)


def _hist(ax, values: np.ndarray, bins, xlabel: str, title: str) -> None:
    # One filled step artist per histogram (ax.hist draws a patch per bin: 10x slower to lay out
    # and render over the 15 panels of a figure).
    counts, edges = np.histogram(values, bins=bins)
    ax.stairs(counts, edges, fill=True, color="C0")
    ax.set_xlim(edges[0], edges[-1])
    ax.set_title(f"{title} ({values.size} runs)", fontsize=8, y=1.0, pad=3)  # y given: no title-position search over the ticks
    ax.set_xlabel(xlabel, fontsize=8)
    ax.tick_params(labelsize=7)
    ax.locator_params(axis="x", nbins=5)


def montecarlo_figures(out_dir: PathLike, result) -> List[Path]:
    """Histograms of a :func:`_core.montecarlo` result, as the paper's Figures 8-14, in ``out_dir``:
    ``before.png`` / ``after.png`` (Figures 8/9 for 3 radars, 10/11 for 4), ``improvement.png``
    (Figure 12), ``deteriorated_initial.png`` (Figure 13: initial errors of the runs whose error
    grew by > 0/50/100 %) and ``improved_initial.png`` (Figure 14: fell by > 0/50/80 %), one
    column per radar (the paper shows one radar)."""
    out = Path(out_dir)
    before = np.rad2deg(np.asarray(result.before_rad))
    after = np.rad2deg(np.asarray(result.after_rad))
    radar = list(result.radar_ids)
    n = len(radar)
    fig_no = {3: (8, 9), 4: (10, 11)}.get(n)
    paths = []
    limit = max(1e-6, float(np.nanmax(np.abs(after)))) if np.any(np.isfinite(after)) else 1.0
    for name, data, bins, label in (("before", before, np.linspace(-15, 15, 31), "before"),
                                    ("after", after, np.linspace(-limit, limit, 61), "after")):
        fig, axes = _grid_figure(7.0, 1.9 * n, n, 1, sharex=True)
        for i, ax in enumerate(axes[:, 0]):
            _hist(ax, data[np.isfinite(data[:, i]), i], bins, "constant azimuth error [deg]", f"{radar[i]} {label}")
        number = f" (paper's Figure {fig_no[0 if name == 'before' else 1]})" if fig_no else ""
        fig.suptitle(f"{result.layout}: constant azimuth error {label} calibration{number}", fontsize=10)
        paths.append(_save(fig, out / f"{name}.png"))

    pct = _improvement_percent(before, after)
    fig, axes = _grid_figure(3.2 * n, 5.0, 2, n)
    for i in range(n):
        p = pct[np.isfinite(pct[:, i]), i]
        _hist(axes[0, i], p[p > 0], np.linspace(0, 100, 51), "improvement [% of initial]", f"{radar[i]} improved")
        worse = p[p <= 0]
        top = max(100.0, float(-worse.min())) if worse.size else 100.0
        _hist(axes[1, i], worse, np.linspace(-top, 0, 51), "change [% of initial]", f"{radar[i]} deteriorated")
    fig.suptitle(f"{result.layout}: improvement and deterioration of the radar north (paper's Figure 12)", fontsize=10)
    paths.append(_save(fig, out / "improvement.png"))

    for name, sign, levels, what, number in (("deteriorated_initial", -1.0, (0, 50, 100), "grew", 13),
                                             ("improved_initial", 1.0, (0, 50, 80), "fell", 14)):
        fig, axes = _grid_figure(3.2 * n, 6.0, len(levels), n)
        for i in range(n):
            for row, level in enumerate(levels):
                sel = np.isfinite(pct[:, i]) & (sign * pct[:, i] > level)
                top = float(np.max(np.abs(before[sel, i]))) * 1.05 if np.any(sel) else 15.0
                _hist(axes[row, i], before[sel, i], np.linspace(-top, top, 31), "initial error [deg]",
                      f"{radar[i]}: |error| {what} > {level}%")
        fig.suptitle(f"{result.layout}: initial errors of the runs whose error {what} (paper's Figure {number})",
                     fontsize=10)
        paths.append(_save(fig, out / f"{name}.png"))
    return paths


def routes_figure(path: PathLike, layouts: Sequence[Any]) -> Path:
    """Draw calibration routes: per layout (``_core.Layout``) the radars, their detection range
    (grey circles), the route coloured by flight time with its direction and start, its length
    and duration."""
    from matplotlib.collections import LineCollection

    fig = _figure(6.6 * len(layouts), 6.2)
    axes = np.atleast_1d(fig.subplots(1, len(layouts)))
    for ax, layout in zip(axes, layouts):
        enu = np.asarray(layout.site_enu_m)
        wp = np.asarray(layout.waypoints_en_m)
        t = np.linspace(0.0, 2.0 * np.pi, 361)
        for e, n in enu[:, :2]:
            ax.plot(e + layout.detection_range_m * np.cos(t), n + layout.detection_range_m * np.sin(t), color="0.85",
                    lw=0.8)
        # The route coloured by flight time (legs flown out and back overlap in the plane).
        seg_len = np.linalg.norm(np.diff(wp, axis=0), axis=1)
        t_wp = np.concatenate([[0.0], np.cumsum(seg_len)]) / layout.speed_mps
        t_fine = np.linspace(0.0, t_wp[-1], 600)
        track = np.column_stack([np.interp(t_fine, t_wp, wp[:, 0]), np.interp(t_fine, t_wp, wp[:, 1])])
        pieces = np.stack([track[:-1], track[1:]], axis=1)
        lines = LineCollection(pieces, cmap="viridis", linewidths=2.0, capstyle="round")
        lines.set_array(0.5 * (t_fine[:-1] + t_fine[1:]) / 60.0)
        ax.add_collection(lines)
        mid = 0.5 * (wp[1:] + wp[:-1])
        step = wp[1:] - wp[:-1]
        unit = step / np.linalg.norm(step, axis=1, keepdims=True)
        ax.quiver(mid[:, 0], mid[:, 1], unit[:, 0], unit[:, 1], 0.5 * (t_wp[1:] + t_wp[:-1]) / 60.0, cmap="viridis",
                  clim=(0.0, t_wp[-1] / 60.0), angles="xy", scale=25, width=0.006)
        fig.colorbar(lines, ax=ax, shrink=0.8, label="flight time [min]")
        ax.plot(wp[0, 0], wp[0, 1], "o", color="C3", ms=7, label="start" if np.any(wp[0] != wp[-1]) else "start / end")
        _draw_sites(ax, list(layout.radar_ids), enu)
        minutes, seconds = divmod(round(layout.duration_s), 60)
        ax.set_title(f"{layout.name}: {layout.route_length_m / 1000:.2f} km, {minutes} min {seconds:02d} s "
                     f"at {layout.speed_mps:g} m/s, {layout.height_m:g} m", fontsize=10)
        lo = enu[:, :2].min(axis=0) - 400.0
        hi = enu[:, :2].max(axis=0) + 400.0
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
        ax.set_aspect("equal")
        ax.set_xlabel("east [m]")
        ax.set_ylabel("north [m]")
        ax.legend(fontsize=8, loc="lower right")
    return _save(fig, path)



def _main(argv: Sequence[str]) -> int:
    if len(argv) != 2 or argv[0] != "routes":
        print("usage: python -m fmcwnet.calibration.plotting routes OUT.png", file=sys.stderr)
        return 2
    from .. import _core

    print(routes_figure(argv[1], [_core.builtin_layout(name) for name in _core.builtin_layout_names()]))
    return 0


if __name__ == "__main__":
    sys.exit(_main(sys.argv[1:]))
