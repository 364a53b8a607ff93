"""Calibration route planning: the route that minimizes the worst radar's bias Cramer-Rao bound
for a given flight length (the future work of Nowak 2019, section 5; docs/route-planning.md).

Plan a route over a sites file and write it::

    from fmcwnet.calibration import plan_route, write_route
    plan = plan_route("SITES.csv", max_length_m=6700.0)
    print(plan.format_report())
    write_route("out/route", plan)          # route.csv, route_plan.json, route.png

Candidates are closed loops from two families parameterized by a few numbers, flown repeatedly
and truncated to the flight length: ``spokes`` (a spoke toward every radar from a hub around the
centre, the family of the built-in routes) and ``lawnmower`` (serpentine lanes, 2 lanes = a
racetrack, at any orientation). Each candidate is checked against the paper's criteria
(section 3, points 1-5) with ``_core.check_route`` and scored by ``_core.batch_crb`` (the batch
model's bound at the true trajectory, plots at every radar's scan times); the grid is searched
coarse to fine (:mod:`.search`). Chunks of candidates run on any
``concurrent.futures.Executor`` (:func:`fmcwnet.executors.map_ordered`): the result does not
depend on it. Results: :mod:`.results`; files: :mod:`.files`.
"""

from __future__ import annotations

import math
import os
import time
from typing import Any, Optional, Sequence, Tuple, Union

import numpy as np

from ... import _core
from ...errors import InputError
from ..batch_solve import FIT_TERMS
from ..flight import PAPER_SCAN_RATES_HZ, PAPER_SIGMA_AZIMUTH_DEG, PAPER_SIGMA_RANGE_M
from ..io import Sites, read_sites
from .files import load_route, write_route
from .results import P99_SIGMAS, PAPER_FLIGHT_S, RouteEvaluation, RoutePlan
from .search import FAMILIES, LOOPS, REASONS, SearchSetup, close_loop, evaluate_loop, fly_loop, make_setup, \
    search

__all__ = ["RouteEvaluation", "RoutePlan", "plan_route", "shortest_plan", "evaluate_route", "check_settings",
           "write_route", "load_route", "P99_SIGMAS", "PAPER_FLIGHT_S", "MAX_FLIGHT_S"]

PathLike = Union[str, os.PathLike]

# The worst values of the paper's sets (section 3, points 2e, 2f, 2h): a field team plans for the worst.
DEFAULT_SIGMA_RANGE_M = max(PAPER_SIGMA_RANGE_M)
DEFAULT_SIGMA_AZIMUTH_RAD = math.radians(max(PAPER_SIGMA_AZIMUTH_DEG))
DEFAULT_SCAN_RATE_HZ = min(PAPER_SCAN_RATES_HZ)
DEFAULT_LENGTH_M = 6700.0  # the paper's 3-radar flight: 11 min 10 s at 10 m/s (section 3, point 3)
# Nowak 2019, section 3, point 2: the radial speed that separates clock offset from range bias, the
# batch solve's own (BatchOptions.separation_radial_speed_mps, which warns where a flight lacks it)
MIN_RADIAL_SPEED_MPS = _core.BatchOptions().separation_radial_speed_mps
MAX_FLIGHT_S = 4 * 3600.0  # longer flights are not planned (and not verified): no drone flies them


def _check_positive(name: str, value: float, allow_zero: bool = False) -> float:
    v = float(value)
    if not math.isfinite(v) or (v < 0 if allow_zero else v <= 0):
        raise InputError(f"must be {'>= 0' if allow_zero else '> 0'}, got {value!r}", field=name)
    return v


def _settings(sites: Sites, *, max_length_m: float = DEFAULT_LENGTH_M, speed_mps: float = 10.0,
              height_m: float = 20.0, detection_range_m: float = 2500.0, sigma_range_m: Optional[float] = None,
              sigma_azimuth_rad: Optional[float] = None, scan_rate_hz: Optional[float] = None,
              target_rad: float = math.radians(0.1), min_radial_speed_mps: float = MIN_RADIAL_SPEED_MPS, min_distance_m: float = 100.0,
              turn_window_s: float = 5.0, fit: Sequence[str] = FIT_TERMS) -> Tuple[SearchSetup, float]:
    """The validated settings of :func:`plan_route` (errors name the CLI option) -> (setup, target_rad)."""
    length = _check_positive("--max-length-m", max_length_m)
    speed = _check_positive("--speed-mps", speed_mps)
    if length / speed > MAX_FLIGHT_S:
        raise InputError(f"a flight of {length / speed / 3600:.1f} h (max-length-m / speed-mps) is beyond "
                         f"{MAX_FLIGHT_S / 3600:g} h", field="--max-length-m")
    rate = _check_positive("--scan-rate-hz", DEFAULT_SCAN_RATE_HZ if scan_rate_hz is None else scan_rate_hz)
    try:  # the core's plot budget, before the search simulates any
        _core.require_plots(length / speed, rate * len(sites))
    except InputError as exc:
        raise InputError(exc.reason, field="--scan-rate-hz") from None
    height = _check_positive("--height-m", height_m)  # above the mean site height: a flight, not a drive
    radial = _check_positive("--min-radial-speed-mps", min_radial_speed_mps, allow_zero=True)
    if radial >= speed:
        raise InputError(f"must be below the drone speed {speed:g} m/s, got {radial:g}", field="--min-radial-speed-mps")
    unknown = [t for t in fit if t not in FIT_TERMS]
    if unknown:
        raise InputError(f"unknown term '{unknown[0]}' (known: {', '.join(FIT_TERMS)})", field="--fit")
    setup = make_setup(
        sites, length_m=length, speed_mps=speed, height_m=height,
        detection_range_m=_check_positive("--detection-range-m", detection_range_m),
        sigma_range_m=_check_positive("--sigma-range-m", DEFAULT_SIGMA_RANGE_M if sigma_range_m is None
                                      else sigma_range_m),
        sigma_azimuth_rad=math.radians(_check_positive("--sigma-azimuth-deg", math.degrees(
            DEFAULT_SIGMA_AZIMUTH_RAD if sigma_azimuth_rad is None else sigma_azimuth_rad))),
        scan_rate_hz=rate,
        min_radial_speed_mps=radial, min_distance_m=_check_positive("--min-distance-m", min_distance_m, True),
        turn_window_s=_check_positive("--turn-window-s", turn_window_s, True), fit=fit)
    return setup, math.radians(_check_positive("--target-deg", math.degrees(target_rad)))


def check_settings(sites: Union[Sites, PathLike], **settings: Any) -> None:
    """Raise :class:`~fmcwnet.InputError` for settings :func:`plan_route` would refuse (cheap: no
    search), e.g. before connecting to a cluster."""
    _settings(sites if isinstance(sites, Sites) else read_sites(sites), **settings)


def _assess(setup: SearchSetup, name: str, loop: np.ndarray, target_rad: float) -> RouteEvaluation:
    """Full evaluation of one loop at the setup's length, with the time to the target (1/sqrt(T)
    law) and the bound evaluated directly at those flight times."""
    status, bound, criteria, plots, _, broken = evaluate_loop(setup, loop, setup.length_m, bound_always=True)
    violations = [n for b, (n, _) in enumerate(REASONS) if status & (1 << b)]
    e = RouteEvaluation(name=name, loop_en_m=loop, waypoints_en_m=fly_loop(loop, setup.length_m),
                        length_m=setup.length_m, duration_s=setup.length_m / setup.speed_mps, crb_rad=bound,
                        plots=plots, criteria={k: (np.asarray(v) if np.ndim(v) else float(v))
                                               for k, v in (criteria or {}).items()}, violations=violations,
                        stretches=broken)
    worst = e.worst_crb_rad
    if math.isfinite(worst):
        e.time_to_target_s = e.duration_s * (worst / target_rad) ** 2
        e.time_to_target_p99_s = e.duration_s * (P99_SIGMAS * worst / target_rad) ** 2
        e.crb_at_target_rad, e.flown_to_target_s = _flown_to(setup, loop, e.time_to_target_s, target_rad)
        e.crb_at_target_p99_rad, e.flown_to_target_p99_s = _flown_to(setup, loop, e.time_to_target_p99_s,
                                                                      target_rad / P99_SIGMAS)
    return e


def _worst_at(setup: SearchSetup, loop: np.ndarray, duration_s: float) -> float:
    if not (setup.speed_mps <= duration_s * setup.speed_mps and duration_s <= MAX_FLIGHT_S):
        return math.nan
    b = evaluate_loop(setup, loop, duration_s * setup.speed_mps, bound_always=True)[1]
    return float(np.max(b)) if np.all(np.isfinite(b)) else math.nan


def _flown_to(setup: SearchSetup, loop: np.ndarray, predicted_s: float, goal_rad: float) -> Tuple[float, float]:
    """(worst bound at the predicted flight time, the shortest flight time on this loop at which
    the directly evaluated worst bound meets ``goal_rad``, to 0.5 %): bracket from the prediction
    by the 1/sqrt(T) law, then bisect (a partial last lap makes the bound uneven in T)."""
    at_predicted = _worst_at(setup, loop, predicted_s)
    if not math.isfinite(at_predicted):
        return at_predicted, math.nan
    lo, hi = (math.nan, predicted_s) if at_predicted <= goal_rad else (predicted_s, math.nan)
    t, b = predicted_s, at_predicted
    for _ in range(12):  # bracket: step by the law, 5 % beyond it
        if math.isfinite(lo) and math.isfinite(hi):
            break
        t = t * ((b / goal_rad) ** 2) * (1.05 if b > goal_rad else 0.95)
        b = _worst_at(setup, loop, t)
        if not math.isfinite(b):
            return at_predicted, math.nan
        if b <= goal_rad:
            hi = t
        else:
            lo = t
    if not (math.isfinite(lo) and math.isfinite(hi)):
        return at_predicted, math.nan
    while hi - lo > 0.005 * hi:
        mid = 0.5 * (lo + hi)
        if _worst_at(setup, loop, mid) <= goal_rad:
            hi = mid
        else:
            lo = mid
    return at_predicted, hi


def evaluate_route(sites: Union[Sites, PathLike], route_en_m: np.ndarray, *, name: str = "route",
                   **settings: Any) -> RouteEvaluation:
    """Evaluate a given route (``(k, 2)`` east/north, flown repeatedly: an open route flies back
    to its start) under the settings of :func:`plan_route` (same keywords, no search)."""
    s = sites if isinstance(sites, Sites) else read_sites(sites)
    setup, target = _settings(s, **settings)
    return _assess(setup, name, close_loop(route_en_m), target)


def plan_route(sites: Union[Sites, PathLike], *, max_length_m: float = DEFAULT_LENGTH_M, speed_mps: float = 10.0,
               height_m: float = 20.0, detection_range_m: float = 2500.0, sigma_range_m: Optional[float] = None,
               sigma_azimuth_rad: Optional[float] = None, scan_rate_hz: Optional[float] = None,
               target_rad: float = math.radians(0.1), min_radial_speed_mps: float = MIN_RADIAL_SPEED_MPS,
               min_distance_m: float = 100.0, turn_window_s: float = 5.0, fit: Sequence[str] = FIT_TERMS,
               compare_en_m: Optional[np.ndarray] = None, compare_name: str = "compare",
               executor=None) -> RoutePlan:
    """Plan the calibration route minimizing the worst radar's bias CRB for a flight of
    ``max_length_m`` at ``speed_mps`` and ``height_m`` above the mean site height.

    Noise per radar from the sites' ``sigma_range_m`` / ``sigma_azimuth_rad`` where given, else
    the arguments, else the worst of the paper's sets (1.2 m, 1.4 deg, 0.5 Hz scans). Criteria
    (Nowak 2019, section 3): the whole flight within every radar's ``detection_range_m``,
    |radial speed| >= ``min_radial_speed_mps`` toward every radar outside ``turn_window_s`` of a
    turn, every radar approached and receded from at that speed, no closer than
    ``min_distance_m``. ``fit``: the batch model's optional unknowns in the bound (default clock
    offsets and range biases: the realistic faults). ``compare_en_m``: a route evaluated the same
    way (e.g. a built-in layout's). ``executor``: any ``concurrent.futures.Executor`` for the
    sweep; the result is the same without it. Raises :class:`~fmcwnet.InputError` on bad input.
    For geodetic sites the waypoints are also given in WGS84 (``RoutePlan.waypoints_lat_lon_deg``).
    """
    start = time.perf_counter()
    s = sites if isinstance(sites, Sites) else read_sites(sites)
    setup, target = _settings(s, max_length_m=max_length_m, speed_mps=speed_mps, height_m=height_m,
                              detection_range_m=detection_range_m, sigma_range_m=sigma_range_m,
                              sigma_azimuth_rad=sigma_azimuth_rad, scan_rate_hz=scan_rate_hz, target_rad=target_rad,
                              min_radial_speed_mps=min_radial_speed_mps, min_distance_m=min_distance_m,
                              turn_window_s=turn_window_s, fit=fit)
    family, best, candidates, feasible, rejected = search(setup, executor)
    route = _assess(setup, "planned", LOOPS[family](best, setup), target)
    compare = None if compare_en_m is None else _assess(setup, compare_name, close_loop(compare_en_m), target)
    lat_lon = ellipsoidal = None
    if s.geodetic and s.origin_geodetic is not None:  # the frame of read_sites: LocalCartesian at the origin site
        wp = route.waypoints_en_m
        enu = np.column_stack([wp, np.full(len(wp), setup.drone_up_m)])
        geo = np.asarray(_core.enu_to_geodetic(*s.origin_geodetic, enu))
        lat_lon, ellipsoidal = geo[:, :2], geo[:, 2]
    parameters = {}
    for k, v in zip(FAMILIES[family]["names"], best):
        angle_or_count = k.endswith("_deg") or k == "lanes"
        parameters[k if angle_or_count else f"{k}_m"] = round(float(v) if angle_or_count
                                                               else float(v) * setup.scale_m, 1)
    return RoutePlan(radar=list(s.radar), site_enu_m=setup.site_enu_m, route=route, compare=compare, family=family,
                     parameters=parameters, waypoints_lat_lon_deg=lat_lon, waypoints_height_m=ellipsoidal,
                     speed_mps=setup.speed_mps,
                     height_m=float(height_m), detection_range_m=setup.detection_range_m,
                     sigma_range_m=setup.sigma_range_m, sigma_azimuth_rad=setup.sigma_azimuth_rad,
                     scan_rate_hz=setup.scan_rate_hz, target_rad=target,
                     min_radial_speed_mps=setup.min_radial_speed_mps, min_distance_m=setup.min_distance_m,
                     turn_window_s=setup.turn_window_s, fit=tuple(t for t in FIT_TERMS if t in fit),
                     candidates=candidates, feasible=feasible, rejected=rejected,
                     elapsed_s=time.perf_counter() - start, sources=[] if s.source is None else [s.source],
                     north_offset_rad=setup.north_offset_rad, heading_rad=setup.heading_rad, fov_rad=setup.fov_rad)


def shortest_plan(sites: Union[Sites, PathLike], *, sigmas: float = 1.0, max_plans: int = 6,
                  start: Optional[RoutePlan] = None, **settings: Any) -> RoutePlan:
    """The plan for the shortest flight whose worst bound times ``sigmas`` meets the target
    (``sigmas`` = 1: the 1-sigma bound; :data:`P99_SIGMAS`: 99 % of flights within the target).
    Each step plans at the length the 1/sqrt(T) law predicts from the last plan (a route planned
    for the length flies whole laps, where the law holds); ``settings`` as :func:`plan_route`,
    whose ``max_length_m`` is the first length tried (or ``start``: a plan made with them)."""
    s = sites if isinstance(sites, Sites) else read_sites(sites)
    plan = start if start is not None else plan_route(s, **settings)
    goal = plan.target_rad / _check_positive("sigmas", sigmas)
    best: Optional[RoutePlan] = None
    for _ in range(max_plans):
        worst = plan.route.worst_crb_rad
        if worst <= goal and (best is None or plan.route.length_m < best.route.length_m):
            best = plan
        if best is not None and abs(worst / goal - 1.0) < 0.005:
            break
        length = plan.route.length_m * (worst / goal) ** 2 * (1.002 if worst > goal else 1.0)
        if length / plan.speed_mps > MAX_FLIGHT_S:
            break
        plan = plan_route(s, **{**settings, "max_length_m": length})
    if best is None:
        raise InputError(f"no planned flight up to {MAX_FLIGHT_S / 3600:g} h reaches the target", field="--target-deg")
    return best
