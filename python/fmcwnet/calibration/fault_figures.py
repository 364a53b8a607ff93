"""Figure of the fault Monte Carlo (:mod:`fmcwnet.calibration.fault_study`): per radar the
cumulative distribution of |error| after calibration, paper's method against batch solve on the
same runs, with the batch model's Cramer-Rao bound marked. matplotlib's object API, imported lazily
(plotting.py)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Optional, Sequence

import numpy as np

from .report import P99_SIGMAS
from .plotting import PathLike, _figure, _save

__all__ = ["fault_figure", "FAULT_FIGURE"]

FAULT_FIGURE = "errors_cdf.png"  # the file name fmcwnet montecarlo --faults -o DIR writes


def fault_figure(path: PathLike, study, inputs: Sequence[Optional[PathLike]] = ()) -> Path:
    """Write the |error| CDFs of a :class:`~fmcwnet.calibration.fault_study.FaultStudy` to
    ``path`` (log x axis, degrees): one panel per radar; vertical lines at the RMS CRB and at
    2.58 times it (the 99th percentile of an estimator that attains the bound)."""
    n = len(study.radar_ids)
    fig = _figure(3.6 * n, 3.4)
    axes = np.atleast_1d(fig.subplots(1, n, sharey=True))
    for i, ax in enumerate(axes):
        for method, colour in (("paper", "C1"), ("batch", "C0")):
            err = np.abs(np.rad2deg(np.asarray(getattr(study, f"{method}_rad"))[:, i]))
            err = np.sort(err[np.isfinite(err)])
            if err.size:
                s = study.summary[i][method]
                ax.step(np.maximum(err, 1e-4), np.arange(1, err.size + 1) / err.size, where="post", color=colour,
                        label=f"{method}: p99 {math.degrees(s['p99_rad']):.3f}°")
        crb = math.degrees(study.summary[i]["crb_rms_rad"])
        if math.isfinite(crb):
            ax.axvline(crb, color="k", ls="--", lw=0.8, label=f"RMS CRB {crb:.3f}°")
            ax.axvline(P99_SIGMAS * crb, color="k", ls=":", lw=0.8, label="2.58 × CRB (99 %)")
        ax.set_xscale("log")
        ax.set_xlabel("|constant azimuth error| after calibration [deg]", fontsize=8)
        ax.set_title(study.radar_ids[i], fontsize=9)
        ax.grid(True, which="both", lw=0.3, alpha=0.5)
        ax.tick_params(labelsize=7)
        ax.legend(fontsize=7, loc="upper left")
    axes[0].set_ylabel("fraction of runs")
    fig.suptitle(f"{study.layout}, faults {study.faults}: {study.runs} runs, seed {study.seed}", fontsize=10)
    return _save(fig, path, inputs)
