"""Results of the route planner: one route's evaluation (:class:`RouteEvaluation`) and the plan
(:class:`RoutePlan`) with the report printed by ``fmcwnet plan-route`` and the route_plan.json
payload (degrees at the edge)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np

from ..report import P99_SIGMAS, deg_or_none, deg_text, num

__all__ = ["RouteEvaluation", "RoutePlan", "P99_SIGMAS", "PAPER_FLIGHT_S"]

PAPER_FLIGHT_S = {3: 670.0, 4: 640.0}  # section 3, point 3: 11 min 10 s (3 radars), 10 min 40 s (4)


@dataclass
class RouteEvaluation:
    """One route flown repeatedly and truncated to ``length_m`` (SI units; per-radar arrays in site
    order). ``crb_rad``: bias Cramer-Rao bound per radar; ``plots``: plots per radar;
    ``violations``: the criteria it fails (names of the rejection reasons, empty = all met);
    ``stretches``: where in the flight each radar's criterion breaks (time span, radar, criterion).
    ``time_to_target_s`` / ``time_to_target_p99_s``: flight time for the worst bound to reach
    the target (1 sigma) / target / 2.576 (99 % of flights within the target), from the
    1/sqrt(T) law; ``crb_at_target_rad`` / ``crb_at_target_p99_rad``: the worst bound evaluated
    directly on the loop flown that long; ``flown_to_target_s`` / ``flown_to_target_p99_s``: the
    shortest flight time on this loop at which the directly evaluated worst bound meets the goal
    (bisection, to 0.5 %). NaN: beyond MAX_FLIGHT_S or not found."""

    name: str
    loop_en_m: np.ndarray
    waypoints_en_m: np.ndarray
    length_m: float
    duration_s: float
    crb_rad: np.ndarray
    plots: np.ndarray
    criteria: Dict[str, Any]
    violations: List[str]
    stretches: List[Dict[str, Any]] = field(default_factory=list)  # {"radar", "criterion", "start_s", "end_s"}
    time_to_target_s: float = math.nan
    time_to_target_p99_s: float = math.nan
    crb_at_target_rad: float = math.nan
    crb_at_target_p99_rad: float = math.nan
    flown_to_target_s: float = math.nan
    flown_to_target_p99_s: float = math.nan

    @property
    def worst_crb_rad(self) -> float:
        return float(np.max(self.crb_rad)) if np.all(np.isfinite(self.crb_rad)) else math.nan

    def efficiency(self, sigma_azimuth_rad: np.ndarray) -> np.ndarray:
        """crb * sqrt(plots) / sigma_azimuth per radar: 1 = each plot's azimuth gives the bias
        its full information; above 1 = information lost to the other unknowns (geometry)."""
        return self.crb_rad * np.sqrt(np.maximum(self.plots, 1)) / sigma_azimuth_rad

    def to_dict(self, radar: Sequence[str]) -> Dict[str, Any]:
        return {"name": self.name, "length_m": self.length_m, "duration_s": self.duration_s,
                "worst_crb_deg": deg_or_none(self.worst_crb_rad),
                "radars": [{"radar": r, "crb_deg": deg_or_none(self.crb_rad[i]), "plots": int(self.plots[i]),
                            **{k: float(np.asarray(v)[i]) for k, v in self.criteria.items() if np.ndim(v) == 1}}
                           for i, r in enumerate(radar)],
                "violations": list(self.violations), "stretches": list(self.stretches),
                "time_to_target_s": num(self.time_to_target_s),
                "time_to_target_p99_s": num(self.time_to_target_p99_s),
                "crb_at_target_deg": deg_or_none(self.crb_at_target_rad),
                "crb_at_target_p99_deg": deg_or_none(self.crb_at_target_p99_rad),
                "flown_to_target_s": num(self.flown_to_target_s),
                "flown_to_target_p99_s": num(self.flown_to_target_p99_s),
                "loop_en_m": self.loop_en_m.tolist()}


@dataclass
class RoutePlan:
    """Result of :func:`~fmcwnet.calibration.plan_route`: the planned route (``route``), the
    comparison route when one was given (``compare``, same length and noise), the noise and
    criteria assumed, and the search. ``waypoints_lat_lon_deg``: the flight's waypoints in WGS84
    for geodetic sites (else None); ``waypoints_height_m``: their ellipsoidal heights (the height
    to fly, WGS84; else None)."""

    radar: List[str]
    site_enu_m: np.ndarray
    route: RouteEvaluation
    compare: Optional[RouteEvaluation]
    family: str
    parameters: Dict[str, float]
    waypoints_lat_lon_deg: Optional[np.ndarray]
    speed_mps: float
    height_m: float  # above the mean site height
    detection_range_m: float
    sigma_range_m: np.ndarray
    sigma_azimuth_rad: np.ndarray
    scan_rate_hz: np.ndarray
    target_rad: float
    min_radial_speed_mps: float
    min_distance_m: float
    turn_window_s: float
    fit: Tuple[str, ...]
    candidates: int
    feasible: int
    rejected: Dict[str, int]
    elapsed_s: float
    sources: List[str] = field(default_factory=list)
    waypoints_height_m: Optional[np.ndarray] = None  # (k,) ellipsoidal, geodetic sites only
    # The sectors planned for (per radar, NaN = omnidirectional) and the sites' north offsets
    north_offset_rad: Optional[np.ndarray] = None
    heading_rad: Optional[np.ndarray] = None
    fov_rad: Optional[np.ndarray] = None

    # The planned route's main figures, as attributes of the plan.
    @property
    def waypoints_en_m(self) -> np.ndarray:
        return self.route.waypoints_en_m

    @property
    def duration_s(self) -> float:
        return self.route.duration_s

    def format_report(self) -> str:
        """The table printed by ``fmcwnet plan-route``."""
        routes = [self.route] + ([self.compare] if self.compare is not None else [])
        parameters = ", ".join(f"{k}={v:g}" for k, v in self.parameters.items())
        lines = [f"planned route: {self.family} {parameters}; {self.candidates} candidates, "
                 f"{self.feasible} meet the criteria ({self.elapsed_s:.1f} s)"
                 + ("; none does: the best found is planned, with the stretches that break a criterion"
                    if self.feasible == 0 else ""),
                 f"noise: worst-case unless the sites give it; bound of the batch model with the unknowns: "
                 f"biases, trajectory, height{''.join(', ' + t for t in self.fit)}"]
        head = f"{'radar':<8}{'sigma_range_m':>14}{'sigma_az_deg':>13}{'scan_hz':>8}"
        head += "".join(f"{'crb_deg ' + r.name:>22}" for r in routes)
        lines.append(head)
        for i, r in enumerate(self.radar):
            row = f"{r:<8}{self.sigma_range_m[i]:>14.2f}{math.degrees(self.sigma_azimuth_rad[i]):>13.2f}"
            row += f"{self.scan_rate_hz[i]:>8.2f}"
            row += "".join(f"{_deg_text(e.crb_rad[i]):>22}" for e in routes)
            lines.append(row)
        target = math.degrees(self.target_rad)
        for e in routes:
            lines.append(f"{e.name}: {e.length_m / 1000:.2f} km, flight time {_time_text(e.duration_s)} at "
                         f"{self.speed_mps:g} m/s, {self.height_m:g} m; worst bound {_deg_text(e.worst_crb_rad)}; "
                         + ("meets the criteria" if not e.violations else "fails: " + ", ".join(e.violations)))
            lines += _stretch_lines(e.stretches)
            for what, law, there, flown in (
                    (f"worst bound {target:g} deg (1 sigma)", e.time_to_target_s, e.crb_at_target_rad,
                     e.flown_to_target_s),
                    (f"99 % within {target:g} deg (2.576 sigma)", e.time_to_target_p99_s, e.crb_at_target_p99_rad,
                     e.flown_to_target_p99_s)):
                lines.append(f"  {what}: {_time_text(law)} by the 1/sqrt(T) law (bound evaluated there "
                             f"{_deg_text(there)}); flown on this loop: {_time_text(flown)}")
        paper = PAPER_FLIGHT_S.get(len(self.radar))
        if paper is not None:
            lines.append(f"the paper flies {_time_text(paper)} with {len(self.radar)} radars (section 3)")
        return "\n".join(lines)

    def to_dict(self) -> Dict[str, Any]:
        """The route_plan.json payload (degrees at the edge)."""
        return {"family": self.family, "parameters": self.parameters, "speed_mps": self.speed_mps,
                "height_m": self.height_m, "detection_range_m": self.detection_range_m,
                "target_deg": math.degrees(self.target_rad), "p99_sigmas": P99_SIGMAS,
                "noise": [{"radar": r, "sigma_range_m": float(self.sigma_range_m[i]),
                           "sigma_azimuth_deg": math.degrees(self.sigma_azimuth_rad[i]),
                           "scan_rate_hz": float(self.scan_rate_hz[i])} for i, r in enumerate(self.radar)],
                "fit": list(self.fit),
                "criteria": {"min_radial_speed_mps": self.min_radial_speed_mps, "min_distance_m": self.min_distance_m,
                             "turn_window_s": self.turn_window_s, "detection_range_m": self.detection_range_m},
                "route": self.route.to_dict(self.radar),
                "compare": None if self.compare is None else self.compare.to_dict(self.radar),
                "search": {"candidates": self.candidates, "feasible": self.feasible, "rejected": self.rejected,
                           "elapsed_s": self.elapsed_s}}


def _deg_text(x: float) -> str:
    """A bound in the report: degrees to 4 places, ``-`` when not computable."""
    return deg_text(x, 4) if math.isfinite(x) else "-"


def _time_text(t: float) -> str:
    if not math.isfinite(t):
        return "-"
    minutes, seconds = divmod(int(round(t)), 60)
    return f"{minutes} min {seconds:02d} s"


MAX_STRETCH_LINES = 20  # the report lists this many; route_plan.json has them all


def _stretch_lines(stretches: Sequence[Dict[str, Any]]) -> List[str]:
    lines = [f"  breaks {x['criterion']} for radar {x['radar']}: {_time_text(x['start_s'])} .. "
             f"{_time_text(x['end_s'])}" for x in stretches[:MAX_STRETCH_LINES]]
    if len(stretches) > MAX_STRETCH_LINES:
        lines.append(f"  ... and {len(stretches) - MAX_STRETCH_LINES} more stretches (route_plan.json)")
    return lines
