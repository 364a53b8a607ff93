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

from ..tables import ensure_output_path

__all__ = ["report_figure", "montecarlo_figures", "routes_figure"]

PathLike = Union[str, os.PathLike]


def _figure(width: float, height: float):
    from matplotlib.figure import Figure

    return Figure(figsize=(width, height), layout="constrained")


def _save(fig, path: PathLike, inputs: Sequence[Optional[PathLike]] = ()) -> Path:
    out = ensure_output_path(path, inputs)
    fig.savefig(out, dpi=110)
    return out


def _draw_sites(ax, radar: Sequence[str], enu_m: np.ndarray) -> None:
    ax.plot(enu_m[:, 0], enu_m[:, 1], "k^", ms=9, label="radars")
    for r, (e, n) in zip(radar, enu_m[:, :2]):
        ax.annotate(r, (e, n), textcoords="offset points", xytext=(6, 6), fontsize=9, weight="bold")


def report_figure(path: PathLike, sites, calibration, plots=None, truth: Optional[Dict[str, Any]] = None,
                  inputs: Sequence[Optional[PathLike]] = ()) -> Path:
    """The report of one calibration: map (radars, estimated drone track, the true route when
    known, and where each radar puts the drone before/after its correction), the per-epoch
    azimuth errors over time, and per radar the bias before and after calibration.

    ``sites``/``plots``: :class:`~fmcwnet.calibration.Sites`/:class:`~fmcwnet.calibration.Plots`;
    ``calibration``: :class:`~fmcwnet.calibration.Calibration`; ``truth``: from
    :func:`~fmcwnet.calibration.read_truth` (``bias_rad``, ``route_en_m``).
    """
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
    if truth is not None and truth.get("route_en_m") is not None:
        route = truth["route_en_m"]
        ax_map.plot(route[:, 0], route[:, 1], "k--", lw=1.0, label="true route")
    if calibration.drone_en_m.size:
        ax_map.plot(calibration.drone_en_m[:, 0], calibration.drone_en_m[:, 1], "-", color="0.3", lw=1.2,
                    label="drone track estimate (eq. 22)")
    _draw_sites(ax_map, sites.radar, enu)
    ax_map.set_aspect("equal", adjustable="datalim")
    ax_map.set_xlabel("east [m]")
    ax_map.set_ylabel("north [m]")
    ax_map.set_title("Network and calibration flight")
    ax_map.legend(fontsize=7, loc="best")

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

    x = np.arange(n)
    est = np.rad2deg(calibration.bias_rad)
    std = np.rad2deg(calibration.std_rad)
    if truth is not None:
        true = np.rad2deg(truth["bias_rad"])
        after = np.rad2deg(np.remainder(calibration.bias_rad - truth["bias_rad"] + np.pi, 2 * np.pi) - np.pi)
        ax_bar.bar(x - 0.2, true, 0.4, color="0.7", label="before: true bias")
        ax_bar.bar(x + 0.2, after, 0.4, yerr=2 * std, color="C3", capsize=3, label="after: bias left (±2 std)")
        ax_bar.plot(x - 0.2, est, "k_", ms=18, mew=2, label="estimated bias")
        for xi, a in zip(x, after):
            ax_bar.annotate(f"{a:+.3f}°", (xi + 0.2, 0.0), textcoords="offset points", xytext=(0, 8), ha="center",
                            fontsize=8, color="C3")
        title = "Azimuth bias before / after calibration"
    else:
        ax_bar.bar(x - 0.2, est, 0.4, color="0.7", label="before: estimated bias")
        ax_bar.bar(x + 0.2, np.zeros(n), 0.4, yerr=2 * std, color="C3", capsize=3,
                   label="after: 0 ± 2 std (standard error)")
        for xi, s in zip(x, std):
            ax_bar.annotate(f"±{2 * s:.3f}°", (xi + 0.2, 0.0), textcoords="offset points", xytext=(0, 8), ha="center",
                            fontsize=8, color="C3")
        title = "Azimuth bias found / after correction"
    ax_bar.axhline(0.0, color="k", lw=0.8)
    ax_bar.set_xticks(x, sites.radar)
    ax_bar.set_ylabel("bias [deg]")
    ax_bar.set_title(title)
    ax_bar.legend(fontsize=7, loc="best")
    return _save(fig, path, inputs)


def _improvement_percent(before: np.ndarray, after: np.ndarray) -> np.ndarray:
    """Section 4: change of |error| in percent of the initial |error| (> 0: improved)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return 100.0 * (np.abs(before) - np.abs(after)) / np.abs(before)


def _hist(ax, values: np.ndarray, bins, xlabel: str, title: str) -> None:
    ax.hist(values, bins=bins, color="C0", edgecolor="white", linewidth=0.3)
    ax.set_title(f"{title} ({values.size} runs)", fontsize=8)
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
        fig = _figure(7.0, 1.9 * n)
        axes = np.atleast_1d(fig.subplots(n, 1, sharex=True))
        for i, ax in enumerate(axes):
            _hist(ax, data[np.isfinite(data[:, i]), i], bins, "constant azimuth error [deg]", f"{radar[i]} {label}")
        number = f" (paper's Figure {fig_no[0 if name == 'before' else 1]})" if fig_no else ""
        fig.suptitle(f"{result.layout}: constant azimuth error {label} calibration{number}", fontsize=10)
        paths.append(_save(fig, out / f"{name}.png"))

    pct = _improvement_percent(before, after)
    fig = _figure(3.2 * n, 5.0)
    axes = fig.subplots(2, n, squeeze=False)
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
        fig = _figure(3.2 * n, 6.0)
        axes = fig.subplots(len(levels), n, squeeze=False)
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
