"""The realistic-fault Monte Carlo: the paper's method and the batch solve on the same runs.

:func:`fault_study` runs ``_core.fault_montecarlo`` in chunks of runs, here or on any
``concurrent.futures.Executor`` / Dask cluster (:mod:`fmcwnet.executors`). Run r always draws its
flight from ``Rng(seed, r)`` and its faults from ``Rng(seed, 2^40 + r)``, so the chunks, wherever
they ran, concatenate to exactly the arrays of one local call; the statistics are the C++
``summarize`` of the concatenated arrays (``_core.fault_summary``). docs/calibration-batch.md.
"""

from __future__ import annotations

import concurrent.futures
import math
import os
from dataclasses import dataclass, field, fields
from typing import Any, Dict, List, Optional, Union

import numpy as np

from .. import _core
from .report import deg_or_none
from .montecarlo import LayoutData, _table, layout_data, run_chunked

__all__ = ["FaultStudy", "fault_study"]

METHODS = ("paper", "batch")
_ANGLE_KEYS = ("mean", "std", "rmse", "p99", "worst", "max_worsening")  # *_rad in the core's summary


def _fault_chunk(data: LayoutData, first_run: int, runs: int, seed: int, threads: int,
                 faults: str) -> Dict[str, np.ndarray]:
    """One chunk of the study (module level: executors pickle it by name; plain data in and out)."""
    r = _core.fault_montecarlo(_core.Layout(*data), runs, seed, threads, faults, first_run=first_run)
    return {k: np.array(getattr(r, k)) for k in FaultStudy.run_arrays()}


@dataclass
class FaultStudy:
    """Per-run arrays (rows in run order, columns per radar; radians, metres, seconds) of the paper's
    method and the batch solve on the same faulted flights, and their per-radar ``summary`` (the
    C++ statistics, radians: ``_core.FaultMonteCarloResult.summary()``)."""

    layout: str
    radar_ids: List[str]
    faults: str  # the enabled faults, _core.fault_names
    runs: int
    seed: int
    elapsed_s: float  # wall time of the chunks (caller side)
    before_rad: np.ndarray  # (runs, n) drawn bias
    paper_rad: np.ndarray  # (runs, n) after the paper's method; NaN: no correction
    batch_rad: np.ndarray  # (runs, n) after the batch solve; NaN: no correction
    batch_std_rad: np.ndarray
    crb_rad: np.ndarray  # the batch model's bound at the truth
    sigma_range_m: np.ndarray
    sigma_azimuth_rad: np.ndarray
    scan_rate_hz: np.ndarray
    clock_offset_s: np.ndarray  # drawn faults (0 when off)
    range_bias_m: np.ndarray
    batch_clock_error_s: np.ndarray  # relative to radar 0; NaN when not estimated
    batch_range_bias_error_m: np.ndarray
    drone_height_m: np.ndarray  # (runs,)
    batch_height_m: np.ndarray
    batch_warnings: np.ndarray  # (runs,) warnings of the batch result
    batch_rejected: np.ndarray  # (runs,) plots the batch solve rejected
    false_plots: np.ndarray  # (runs,) false plots injected
    false_plots_rejected: np.ndarray  # (runs,) ... of which the batch solve rejected
    summary: List[Dict[str, Any]] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self.summary = _core.fault_summary(self.before_rad, self.paper_rad, self.batch_rad, self.crb_rad)

    @classmethod
    def run_arrays(cls) -> List[str]:
        """Names of the per-run arrays (the fields typed ``np.ndarray``)."""
        return [f.name for f in fields(cls) if f.type == "np.ndarray"]

    @property
    def runs_per_s(self) -> float:
        return self.runs / self.elapsed_s if self.elapsed_s > 0 else math.inf

    def to_dict(self) -> Dict[str, Any]:
        """The summary.json payload (degrees; ``null`` where not finite)."""
        radars = []
        for rid, s in zip(self.radar_ids, self.summary):
            entry: Dict[str, Any] = {"radar": rid}
            for m in METHODS:
                stats = {f"{k}_deg": deg_or_none(s[m][f"{k}_rad"]) for k in _ANGLE_KEYS}
                stats.update(worse_fraction=float(s[m]["worse_fraction"]), failed_runs=int(s[m]["failed_runs"]))
                entry[m] = stats
            entry["compared_runs"] = int(s["compared_runs"])  # both methods gave a correction
            entry["crb_rms_deg"] = deg_or_none(s["crb_rms_rad"])
            entry["rmse_over_crb"] = float(s["rmse_over_crb"]) if math.isfinite(s["rmse_over_crb"]) else None
            radars.append(entry)
        return {"layout": self.layout, "faults": self.faults, "seed": self.seed, "runs": self.runs,
                "elapsed_s": self.elapsed_s, "runs_per_s": self.runs_per_s, "radars": radars,
                "plots": {"false_injected": int(self.false_plots.sum()),
                          "false_rejected": int(self.false_plots_rejected.sum()),
                          "batch_rejected": int(self.batch_rejected.sum())},
                "runs_with_batch_warnings": int(np.count_nonzero(self.batch_warnings))}

    def format_table(self) -> str:
        """Paper's method and batch solve side by side per radar, degrees."""
        cols = [f"{r} {m}" for r in self.radar_ids for m in METHODS]
        per = [(s, m) for s in self.summary for m in METHODS]

        def deg(key: str) -> List[Optional[float]]:
            return [math.degrees(s[m][key]) for s, m in per]

        def batch_only(value) -> List[Optional[float]]:
            return [value(s) if m == "batch" else None for s, m in per]

        lines = [f"Fault Monte Carlo, layout {self.layout}, faults {self.faults}, seed {self.seed}: {self.runs} runs "
                 f"in {self.elapsed_s:.2f} s ({self.runs_per_s:.1f} runs/s)", "",
                 "Constant azimuth error after calibration, deg (paper's method and batch solve on the same runs)"]
        lines += _table(cols, [("Mean", deg("mean_rad")), ("Standard deviation", deg("std_rad")),
                               ("RMSE", deg("rmse_rad")), ("99th percentile |error|", deg("p99_rad")),
                               ("Worst |error|", deg("worst_rad")), ("Max worsening", deg("max_worsening_rad")),
                               ("RMS CRB", batch_only(lambda s: math.degrees(s["crb_rms_rad"]))),
                               ("Got worse, %", [100 * s[m]["worse_fraction"] for s, m in per], "{:.2f}"),
                               ("RMSE / CRB", batch_only(lambda s: s["rmse_over_crb"]), "{:.2f}")], "{:.3f}")
        failed = [f"{r} {m} {s[m]['failed_runs']}" for r, s in zip(self.radar_ids, self.summary) for m in METHODS
                  if s[m]["failed_runs"]]
        if failed:
            lines.append("runs without a correction: " + ", ".join(failed))
        injected, rejected = int(self.false_plots.sum()), int(self.false_plots_rejected.sum())
        share = f" ({100 * rejected / injected:.2f} %)" if injected else ""
        lines += ["", f"false plots injected {injected}, rejected by the batch solve {rejected}{share}; "
                      f"plots rejected by the batch solve in all {int(self.batch_rejected.sum())}; "
                      f"runs with batch warnings {int(np.count_nonzero(self.batch_warnings))}"]
        return "\n".join(lines)


def fault_study(layout: "Union[_core.Layout, str, os.PathLike]", runs: int = 10000, *, seed: int = 1,
                faults: str = "realistic", threads: Optional[int] = None, chunk_runs: Optional[int] = None,
                executor: Optional[concurrent.futures.Executor] = None) -> FaultStudy:
    """The fault Monte Carlo on a layout (``_core.Layout``, built-in name or JSON file). ``faults``:
    'realistic', 'none' or a comma list of clock, missed, false, height, site, range-bias (ValueError
    naming an unknown one). Chunks of ``chunk_runs`` runs on ``executor`` (None: here); ``threads``
    per chunk (0 = all cores), default all cores locally and 1 on an executor. The numbers do not
    depend on the chunking, the executor or the threads."""
    names = _core.fault_names(_core.parse_faults(faults))
    data = layout_data(layout)
    arrays, elapsed = run_chunked(_fault_chunk, data, runs, seed=seed, threads=threads, chunk_runs=chunk_runs,
                                  executor=executor, extra=(faults,))
    return FaultStudy(layout=data[0], radar_ids=list(data[1]), faults=names, runs=runs, seed=seed,
                      elapsed_s=elapsed, **arrays)
