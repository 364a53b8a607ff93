"""Range-Doppler and range-azimuth maps with the detections marked (like Choi 2018, Figs. 17-19).

matplotlib is imported only when a figure is drawn, and only its Agg canvas is used (no pyplot,
no GUI backend), so plotting works headless and does not change the user's backend.
"""

from __future__ import annotations

import os
from typing import Optional, Sequence, Tuple, Union

import numpy as np

from ..outputs import save_figure
from .maps import DetectionMaps

__all__ = ["plot_detection_maps"]


def plot_detection_maps(path: Union[str, os.PathLike], maps: DetectionMaps,
                        detections: Optional[np.ndarray] = None, *, title: str = "",
                        range_limits_m: Optional[Tuple[float, float]] = None,
                        dynamic_range_db: float = 40.0, inputs: Sequence[object] = ()) -> None:
    """Draw ``maps`` side by side (range-Doppler left, range-azimuth right) and save to ``path``
    (atomically, never over one of ``inputs``: :func:`fmcwnet.outputs.save_figure`).

    ``detections`` is a structured array with fields ``range_m``, ``azimuth_deg`` and
    ``radial_velocity_mps`` (what :func:`fmcwnet.detection.detect` returns); each is circled and
    numbered in both maps, strongest first. Colours span ``dynamic_range_db`` below each map's peak.
    """
    from matplotlib.figure import Figure
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    fig = Figure(figsize=(11.0, 4.6), layout="constrained")
    FigureCanvasAgg(fig)
    ax_rd, ax_ra = fig.subplots(1, 2)
    panels = (
        (ax_rd, maps.range_m, maps.velocity_mps, maps.range_doppler, "radial velocity (m/s)",
         "radial_velocity_mps", "range-Doppler"),
        (ax_ra, maps.range_m, maps.azimuth_deg, maps.range_azimuth, "azimuth (deg)", "azimuth_deg",
         "range-azimuth"),
    )
    for ax, r_axis, y_axis, values, ylabel, field, name in panels:
        values = np.asarray(values, dtype=float)
        top = float(np.nanmax(values)) if np.isfinite(values).any() else 0.0
        mesh = ax.pcolormesh(_edges(r_axis), _edges(y_axis), values.T, shading="flat", cmap="viridis",
                             vmin=top - dynamic_range_db, vmax=top, rasterized=True)
        fig.colorbar(mesh, ax=ax, label="dB")
        ax.set_xlabel("range (m)")
        ax.set_ylabel(ylabel)
        ax.set_title(f"{name}: {maps.label}" if maps.label else name, fontsize=9)
        if range_limits_m is not None:
            ax.set_xlim(*range_limits_m)
        if detections is not None:
            for i, det in enumerate(detections):
                ax.plot(det["range_m"], det[field], marker="o", markersize=11, markerfacecolor="none",
                        markeredgecolor="red", markeredgewidth=1.5)
                ax.annotate(str(i + 1), (det["range_m"], det[field]), xytext=(7, 7),
                            textcoords="offset points", color="red", fontsize=9)
    if title:
        fig.suptitle(title, fontsize=10)
    save_figure(fig, path, inputs)


def _edges(centres: Sequence[float]) -> np.ndarray:
    """Cell edges for pcolormesh from (possibly non-uniform) increasing cell centres."""
    c = np.asarray(centres, dtype=float)
    if c.size == 1:
        return np.array([c[0] - 0.5, c[0] + 0.5])
    mid = 0.5 * (c[1:] + c[:-1])
    return np.concatenate([[c[0] - (mid[0] - c[0])], mid, [c[-1] + (c[-1] - mid[-1])]])
