"""Reporting of the Monte Carlo study of Nowak 2019, section 4: Tables 1 and 2 and summary.json.

The study and its statistics run in the C++ core (``_core.montecarlo``, ``summary()``); this
module puts them in degrees and prints them as the paper's tables. "Best" and "worst" are the
smallest and largest absolute error (Table 2 prints the two row labels swapped). Runs in which a
radar got no correction ("failed") are left out of its "after" measures and counted.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Dict, List, Optional, Sequence

import numpy as np

from .. import _core

__all__ = ["ErrorStats", "MonteCarloReport", "montecarlo_report"]

ABOVE_DEG = 6.0  # the threshold of above_6deg_fraction (section 4: "about 5 % ... exceeded 6 deg")


@dataclass
class ErrorStats:
    """Per-radar measures of one set of constant azimuth errors, in degrees."""

    mean_deg: float
    std_deg: float
    best_deg: float
    worst_deg: float
    above_6deg_fraction: float

    def to_dict(self) -> Dict[str, float]:
        return {"mean_deg": self.mean_deg, "std_deg": self.std_deg, "best_deg": self.best_deg,
                "worst_deg": self.worst_deg, "above_6deg_fraction": self.above_6deg_fraction}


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
        out["radars"] = [{"radar": r, "before": b.to_dict(), "after": a.to_dict(), "worse_fraction": float(w),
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
    width = max(10, *(len(r) + 2 for r in radar))
    label = max(len(name) for name, _ in rows) + 2
    out = ["Measure".ljust(label) + "".join(r.rjust(width) for r in radar)]
    for name, values in rows:
        out.append(name.ljust(label) + "".join(fmt.format(v).rjust(width) for v in values))
    return out


def montecarlo_report(result: "_core.MonteCarloResult", elapsed_s: float) -> MonteCarloReport:
    """The report of a finished study; ``elapsed_s`` is the caller's own timing of it."""
    summary = result.summary()
    return MonteCarloReport(layout=result.layout, runs=int(result.runs), elapsed_s=float(elapsed_s),
                            radar=list(result.radar_ids), before=[_stats_deg(s["before"]) for s in summary],
                            after=[_stats_deg(s["after"]) for s in summary],
                            worse_fraction=np.array([s["worse_fraction"] for s in summary], dtype=float),
                            failed_runs=np.array([s["failed_runs"] for s in summary], dtype=np.int64),
                            seed=int(result.seed))
