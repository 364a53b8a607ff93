"""Reporting of the Monte Carlo study of Nowak 2019, section 4: Tables 1 and 2 and summary.json.

The study and its statistics run in the C++ core (``_core.montecarlo``, ``summary()``); this
module puts them in degrees and prints them as the paper's tables. "Best" and "worst" are the
smallest and largest absolute error (Table 2 prints the two row labels swapped). Runs in which a
radar got no correction ("failed") are left out of its "after" measures and counted.

:func:`paper_study` runs the study in chunks of runs on any ``concurrent.futures.Executor`` (or a
Dask cluster, :func:`fmcwnet.executors.executor_for`): run r always draws from ``Rng(seed, r)``,
so the chunks concatenate to exactly the numbers of one local call. :func:`run_chunked` is the
machinery, shared with the fault study (:mod:`fmcwnet.calibration.fault_study`).
"""

from __future__ import annotations

import concurrent.futures
import math
import os
import sys
import time
from dataclasses import dataclass
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

from .. import _core
from ..errors import InputError
from ..executors import chunk_ranges, map_ordered, progress_bar
from ..limits import INT_MAX, UINT64_MAX
from .report import num, table

__all__ = ["ErrorStats", "MonteCarloReport", "montecarlo_report", "PaperStudy", "paper_study"]

ABOVE_DEG = 6.0  # the threshold of above_6deg_fraction (section 4: "about 5 % ... exceeded 6 deg")


@dataclass
class ErrorStats:
    """Per-radar measures of one set of constant azimuth errors, in degrees."""

    mean_deg: float
    std_deg: float
    best_deg: float
    worst_deg: float
    above_6deg_fraction: float

    def to_dict(self) -> Dict[str, Optional[float]]:
        """Degrees; ``None`` (null) where undefined (no runs; the std of one run)."""
        return {"mean_deg": num(self.mean_deg), "std_deg": num(self.std_deg), "best_deg": num(self.best_deg),
                "worst_deg": num(self.worst_deg), "above_6deg_fraction": num(self.above_6deg_fraction)}


def _stats_deg(s: Dict[str, float]) -> ErrorStats:
    """One ``ErrorStats`` of the core's summary (radians) in degrees."""
    return ErrorStats(mean_deg=math.degrees(s["mean_rad"]), std_deg=math.degrees(s["std_rad"]),
                      best_deg=math.degrees(s["best_rad"]), worst_deg=math.degrees(s["worst_rad"]),
                      above_6deg_fraction=float(s["above_6deg_fraction"]))


@dataclass
class MonteCarloReport:
    """The paper's measures for one layout: per radar before/after stats and worse fraction."""

    layout: str
    runs: int
    elapsed_s: float
    radar: List[str]
    before: List[ErrorStats]
    after: List[ErrorStats]
    worse_fraction: np.ndarray  # (n,) fraction of runs in which |after| > |before|
    failed_runs: np.ndarray  # (n,) runs without a correction for the radar (excluded from "after")
    seed: Optional[int] = None

    def to_dict(self) -> Dict[str, Any]:
        """The summary.json payload."""
        out: Dict[str, Any] = {"layout": self.layout, "runs": self.runs, "elapsed_s": self.elapsed_s}
        if self.seed is not None:
            out["seed"] = self.seed
        out["radars"] = [{"radar": r, "before": b.to_dict(), "after": a.to_dict(), "worse_fraction": num(w),
                          "failed_runs": int(f)}
                         for r, b, a, w, f in zip(self.radar, self.before, self.after, self.worse_fraction,
                                                  self.failed_runs)]
        return out

    def format_tables(self) -> str:
        """Tables 1/2 of the paper (after calibration), the same for before, and the fractions."""
        lines = [f"Monte Carlo, layout {self.layout}: {self.runs} runs in {self.elapsed_s:.2f} s "
                 f"({1e3 * self.elapsed_s / max(self.runs, 1):.3f} ms per run)", ""]
        for title, stats in (("after calibration (Tables 1 and 2 of the paper)", self.after),
                             ("before calibration", self.before)):
            lines.append(f"Constant azimuth error {title}, deg")
            lines += _table(self.radar, [("Mean value", [s.mean_deg for s in stats]),
                                         ("Standard deviation", [s.std_deg for s in stats]),
                                         ("Best (min |error|)", [s.best_deg for s in stats]),
                                         ("Worst (max |error|)", [s.worst_deg for s in stats])], "{:.3f}")
            lines.append("")
        lines.append("Fractions of runs, %")
        lines += _table(self.radar, [(f"|error| > {ABOVE_DEG:g} deg before", [100 * s.above_6deg_fraction
                                                                            for s in self.before]),
                                     (f"|error| > {ABOVE_DEG:g} deg after", [100 * s.above_6deg_fraction
                                                                           for s in self.after]),
                                     ("got worse", list(100 * self.worse_fraction))], "{:.2f}")
        if np.any(self.failed_runs):
            lines.append("runs without a correction: " + ", ".join(f"{r} {int(f)}" for r, f in
                                                                 zip(self.radar, self.failed_runs)))
        return "\n".join(lines)


def _table(radar: Sequence[str], rows: Sequence[tuple], fmt: str) -> List[str]:
    """The measures table: one row per ``(name, values[, own format])`` (``None``: not applicable, "-")."""
    cells = [[name] + ["-" if v is None else (own[0] if own else fmt).format(v) for v in values]
             for name, values, *own in rows]
    return table(["Measure", *radar], cells, sep="", pad=2, min_width=10, label=True)


def montecarlo_report(result: "_core.MonteCarloResult", elapsed_s: float) -> MonteCarloReport:
    """The report of a finished study; ``elapsed_s`` is the caller's own timing of it."""
    summary = result.summary()
    return MonteCarloReport(layout=result.layout, runs=int(result.runs), elapsed_s=float(elapsed_s),
                            radar=list(result.radar_ids), before=[_stats_deg(s["before"]) for s in summary],
                            after=[_stats_deg(s["after"]) for s in summary],
                            worse_fraction=np.array([s["worse_fraction"] for s in summary], dtype=float),
                            failed_runs=np.array([s["failed_runs"] for s in summary], dtype=np.int64),
                            seed=int(result.seed))


# --- chunked studies on an executor -------------------------------------------------------------

LayoutData = Tuple[str, List[str], np.ndarray, np.ndarray, float, float, float]
DEFAULT_CHUNKS = 64  # chunks of a study on an executor when chunk_runs is not given


def layout_data(layout: "Union[_core.Layout, str, os.PathLike]") -> LayoutData:
    """A layout as picklable plain data (``_core.Layout`` is not picklable): the arguments of
    ``_core.Layout(...)``. A string is a built-in name or a layout JSON file (``load_layout``)."""
    if not isinstance(layout, _core.Layout):
        from .flight import load_layout

        layout = load_layout(layout)[0]
    return (layout.name, list(layout.radar_ids), np.array(layout.site_enu_m), np.array(layout.waypoints_en_m),
            float(layout.speed_mps), float(layout.height_m), float(layout.detection_range_m))


CHUNK_FLAGS = {"runs": "--runs", "seed": "--seed", "threads": "--threads", "chunk_runs": "--chunk-runs"}


def check_chunking(runs: Optional[int], *, seed: int, threads: Optional[int], chunk_runs: Optional[int]) -> None:
    """The one check of a chunked study's counts (``None``: the default): raises
    :class:`~fmcwnet.InputError` naming the argument and its CLI flag (:data:`CHUNK_FLAGS`). The
    CLI calls it before connecting to a cluster; :func:`run_chunked` before the work."""
    # The C++ types' ranges (the core's budgets -- runs' memory, threads -- are checked by the core).
    for name, value, low, high in (("runs", runs, 1, INT_MAX), ("seed", seed, 0, UINT64_MAX),
                                   ("threads", threads, 0, INT_MAX), ("chunk_runs", chunk_runs, 1, INT_MAX)):
        if value is not None and not low <= value <= high:
            raise InputError(f"must be in [{low}, {high}]{' (0 = all cores)' if name == 'threads' else ''}, got {value}",
                             field=f"{name} ({CHUNK_FLAGS[name]})")


def check_study_budget(data: LayoutData, runs: int) -> None:
    """The core's budget of the whole study (the sum over chunks, which are each within it alone),
    before any chunk runs: the flag named."""
    try:
        _core.check_study(_core.Layout(*data), runs)
    except InputError as exc:
        if exc.field in CHUNK_FLAGS:
            raise InputError(exc.reason, field=f"{exc.field} ({CHUNK_FLAGS[exc.field]})") from None
        raise


def run_chunked(worker: Callable[..., Dict[str, np.ndarray]], data: LayoutData, runs: int, *,
                seed: int, threads: Optional[int], chunk_runs: Optional[int],
                executor: Optional[concurrent.futures.Executor], extra: Tuple[Any, ...] = (),
                progress: Optional[bool] = None, desc: str = "runs") -> Tuple[Dict[str, np.ndarray], float]:
    """Runs 0 .. runs - 1 as ``worker(data, first_run, count, seed, threads, *extra)`` chunks
    (through :func:`~fmcwnet.executors.map_ordered`); returns the workers' arrays concatenated
    in run order and the wall time. Defaults: locally one chunk on all cores (``threads`` 0); on
    an executor :data:`DEFAULT_CHUNKS` chunks of ``threads`` 1 (the executor is the parallelism)."""
    check_chunking(runs, seed=seed, threads=threads, chunk_runs=chunk_runs)
    check_study_budget(data, runs)
    if threads is None:
        threads = 0 if executor is None else 1
    show = sys.stderr.isatty() if progress is None else progress
    if chunk_runs is None:  # a progress bar needs chunks; the numbers do not depend on them
        chunk_runs = max(1, -(-runs // DEFAULT_CHUNKS)) if executor is not None or show else runs
    ranges = list(chunk_ranges(runs, chunk_runs))
    start = time.perf_counter()
    try:
        with progress_bar(runs, "run", desc, show) as update:
            parts = map_ordered(worker, [(data, first, count, seed, threads, *extra) for first, count in ranges],
                                executor, progress=lambda k: update(ranges[k][1]))
    except InputError as exc:  # the core's budget of a study's options: name the flag
        if exc.source == "options" and exc.field in CHUNK_FLAGS:
            raise InputError(exc.reason, field=f"{exc.field} ({CHUNK_FLAGS[exc.field]})") from None
        raise
    elapsed = time.perf_counter() - start
    return {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}, elapsed


def _paper_chunk(data: LayoutData, first_run: int, runs: int, seed: int, threads: int) -> Dict[str, np.ndarray]:
    """One chunk of the paper's study (module level: executors pickle it by name)."""
    r = _core.montecarlo(_core.Layout(*data), runs, seed, threads, first_run=first_run)
    return {k: np.array(getattr(r, k)) for k in PaperStudy.RUN_ARRAYS}


@dataclass
class PaperStudy:
    """The paper's Monte Carlo (section 3) over runs 0 .. runs - 1, the per-run arrays concatenated
    in run order: usable wherever a ``_core.MonteCarloResult`` is (``montecarlo_report``,
    ``plotting.montecarlo_figures``); ``summary()`` is the C++ ``summarize``."""

    RUN_ARRAYS = ("before_rad", "after_rad", "sigma_range_m", "sigma_azimuth_rad", "scan_rate_hz", "epochs")

    layout: str
    radar_ids: List[str]
    runs: int
    seed: int
    elapsed_s: float  # wall time of the chunks (caller side)
    before_rad: np.ndarray  # (runs, n) drawn bias
    after_rad: np.ndarray  # (runs, n) after calibration; NaN: no correction
    sigma_range_m: np.ndarray
    sigma_azimuth_rad: np.ndarray
    scan_rate_hz: np.ndarray
    epochs: np.ndarray  # (runs,)

    def summary(self) -> List[Dict[str, Any]]:
        """Per radar, as ``_core.MonteCarloResult.summary()`` (radians)."""
        return _core.montecarlo_summary(self.before_rad, self.after_rad)


def paper_study(layout: "Union[_core.Layout, str, os.PathLike]", runs: int = 95000, *, seed: int = 1,
                threads: Optional[int] = None, chunk_runs: Optional[int] = None,
                executor: Optional[concurrent.futures.Executor] = None) -> PaperStudy:
    """The paper's Monte Carlo on a layout (``_core.Layout``, built-in name or JSON file), in
    chunks of ``chunk_runs`` runs on ``executor`` (None: here). ``threads``: per chunk (0 = all
    cores); default all cores locally, 1 on an executor. The numbers do not depend on the
    chunking, the executor or the threads."""
    data = layout_data(layout)
    arrays, elapsed = run_chunked(_paper_chunk, data, runs, seed=seed, threads=threads, chunk_runs=chunk_runs,
                                  executor=executor)
    return PaperStudy(layout=data[0], radar_ids=list(data[1]), runs=runs, seed=seed, elapsed_s=elapsed, **arrays)
