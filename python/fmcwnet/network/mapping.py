"""map.png of ``fmcwnet network``: the sites and their sectors, the fused tracks before and after
calibration, and the truth when the directory has one (matplotlib, imported only here)."""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any, Dict, Optional, Union

import numpy as np

__all__ = ["network_map"]


def _draw_sites(ax, run: Any) -> None:
    """The sites and, for sector radars, each sector out to the radar's farthest plot (where it
    detected in this run; half the sites' spread for a radar without plots)."""
    from matplotlib.patches import Wedge

    s = run.sites
    spread = 0.5 * float(np.max(np.ptp(s.enu_m[:, :2], axis=0))) or 1000.0
    labelled = False
    for i, r in enumerate(s.radar):
        e, n = s.enu_m[i, :2]
        ax.plot(e, n, "k^", ms=7)
        ax.annotate(r, (e, n), textcoords="offset points", xytext=(4, 4), fontsize=8)
        if s.fov_rad is not None and np.isfinite(s.fov_rad[i]):
            ranges = run.plots.range_m[run.plots.radar == i]
            reach = float(np.max(ranges)) if ranges.size else spread
            h, f = s.heading_rad[i], s.fov_rad[i]
            # Wedge angles: counter-clockwise from east; azimuths: clockwise from north.
            ax.add_patch(Wedge((e, n), reach, 90 - math.degrees(h + f / 2), 90 - math.degrees(h - f / 2),
                               color="0.85", alpha=0.35, lw=0, label=None if labelled else "sectors (to the farthest plot)"))
            labelled = True


def _limits(run: Any, truth: Optional[Dict[str, Any]]):
    """Axis limits around the sites, the fused tracks and the truth (the sectors may reach beyond)."""
    e = [run.sites.enu_m[:, 0], run.before.enu_m[:, 0], run.after.enu_m[:, 0]]
    n = [run.sites.enu_m[:, 1], run.before.enu_m[:, 1], run.after.enu_m[:, 1]]
    if truth:
        for m in [truth["friend"], *truth.get("intruders", [])]:
            e.append(np.asarray(m["east_m"], float))
            n.append(np.asarray(m["north_m"], float))
    e, n = np.concatenate(e), np.concatenate(n)
    margin = 0.08 * max(float(np.ptp(e)), float(np.ptp(n)), 100.0)
    return (e.min() - margin, e.max() + margin), (n.min() - margin, n.max() + margin)


def _draw_tracks(ax, tracks: Any, style: str, label: str) -> None:
    first = True
    for tid in np.unique(tracks.track_id):
        rows = tracks.of(int(tid))
        ax.plot(tracks.enu_m[rows, 0], tracks.enu_m[rows, 1], style, lw=1.0, ms=1.5,
                label=label if first else None)
        first = False


def _draw_truth(ax, truth: Optional[Dict[str, Any]]) -> None:
    if not truth:
        return
    ax.plot(truth["friend"]["east_m"], truth["friend"]["north_m"], "g--", lw=0.8, label="friend (truth)")
    for k, m in enumerate(truth.get("intruders", [])):
        ax.plot(m["east_m"], m["north_m"], "k--", lw=0.8, label="intruders (truth)" if k == 0 else None)


def network_map(path: Union[str, os.PathLike], run: Any, truth: Optional[Dict[str, Any]] = None) -> Path:
    """Two panels: the fused picture with the raw headings, and after calibration."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..outputs import save_figure

    fig, axes = plt.subplots(1, 2, figsize=(12, 6), sharex=True, sharey=True)
    xlim, ylim = _limits(run, truth)
    for ax, tracks, title in ((axes[0], run.before, "before calibration (raw headings)"),
                              (axes[1], run.after, "after calibration")):
        _draw_sites(ax, run)
        _draw_truth(ax, truth)
        _draw_tracks(ax, tracks, "-", f"fused tracks ({tracks.tracks})")
        ax.set_title(title, fontsize=10)
        ax.set_xlabel("east (m)")
        ax.set_xlim(*xlim)
        ax.set_ylim(*ylim)
        ax.set_aspect("equal", adjustable="box")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper right")
    axes[0].set_ylabel("north (m)")
    fig.tight_layout()
    out = save_figure(fig, path)
    plt.close(fig)
    return out
