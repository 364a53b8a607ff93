"""The route planner's search (docs/route-planning.md, "The search"): the two candidate families,
a loop flown to a length, the criteria and the bound of one candidate, and the coarse-to-fine
grid. Chunks of candidates run through :func:`fmcwnet.executors.map_ordered`: the worker
(:func:`_evaluate_chunk`) is a module-level function of picklable arguments (:class:`SearchSetup`
holds plain arrays; ``_core.Layout`` is built in the worker), so any executor gives the same result.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np

from ... import _core
from ...errors import InputError
from ...executors import chunk_ranges, map_ordered, progress_bar
from ..io import Sites

__all__ = ["SearchSetup", "make_setup", "FAMILIES", "LOOPS", "REASONS", "dedupe", "fly_loop", "close_loop",
           "evaluate_loop", "search", "in_sector", "criterion_breaks", "stretches"]

_CHECK_STEP_S = 0.1  # check_route sampling
_TRUTH_STEP_S = 0.5  # true-trajectory samples handed to crb (knots every 1 s)
_CHUNK = 48  # candidates per executor task (~0.1 s of work)
_SEEDS = 3  # best candidates refined per round
_ROUNDS = 2  # refinement rounds (the local step halves each round)
# Where no candidate of the coarse grid meets every criterion (a radar at the centroid breaks the
# distance rule on every loop centred near it), its best _SHIFTED_SHAPES are tried again with their
# centre moved by these fractions of the network scale, east and north, before the rounds (which
# then refine around the best of all).
_CENTRE_SHIFTS = (-0.5, -0.25, 0.0, 0.25, 0.5)
_SHIFTED_SHAPES = 16

# Rejection reasons (bit flags of the worker's status).
REASONS = (("coverage", "outside some radar's detection range or field of view (point 1)"),
           ("distance", "closer to a radar than min_distance_m"),
           ("radial-speed", "low radial speed toward some radar outside the turns (point 2)"),
           ("approach", "some radar neither approached nor receded from fast enough (point 4)"),
           ("geometry", "degenerate parameters"),
           ("bound", "bound not computable (unobservable geometry)"))
_COVERAGE, _DISTANCE, _RADIAL, _APPROACH, _GEOMETRY, _BOUND = (1 << k for k in range(len(REASONS)))

# Families: parameter names (lengths as fractions of the network scale, angles in degrees), the
# coarse grid, and the refinement step of each parameter (0 = fixed).
FAMILIES: Dict[str, Dict[str, Any]] = {
    "spokes": {
        "names": ("hub", "overshoot", "near", "center_east", "center_north"),
        "grid": ((0.0, 0.1, 0.2, 0.3, 0.4, 0.5), (0.0, 0.1, 0.2, 0.3), (0.1, 0.2, 0.3, 0.4, 0.5, 0.6), (0.0,),
                 (0.0,)),
        "step": (0.05, 0.05, 0.05, 0.05, 0.05),
    },
    "lawnmower": {
        "names": ("heading_deg", "lane_length", "width", "lanes", "center_east", "center_north"),
        "grid": (tuple(range(0, 180, 15)), (0.4, 0.7, 1.0, 1.3), (0.2, 0.5, 0.8, 1.1), (2, 4), (0.0,), (0.0,)),
        "step": (7.5, 0.15, 0.15, 0.0, 0.05, 0.05),
    },
}


@dataclass(frozen=True)
class SearchSetup:
    """Everything a worker needs, as plain picklable values (``_core.Layout`` is not picklable)."""

    radar: Tuple[str, ...]
    site_enu_m: np.ndarray  # (n, 3)
    north_offset_rad: np.ndarray  # (n,)
    sigma_range_m: np.ndarray  # (n,)
    sigma_azimuth_rad: np.ndarray  # (n,)
    scan_rate_hz: np.ndarray  # (n,)
    center_en_m: np.ndarray  # (2,) centroid of the sites
    scale_m: float  # mean site distance from the centroid: unit of the families' lengths
    length_m: float
    speed_mps: float
    drone_up_m: float  # frame up of the drone
    detection_range_m: float
    min_radial_speed_mps: float
    min_distance_m: float
    turn_window_s: float
    estimate_clock_offset: bool
    estimate_range_bias: bool
    heading_rad: np.ndarray  # (n,) boresight from true north; NaN = omnidirectional
    fov_rad: np.ndarray  # (n,) full field of view; NaN = omnidirectional


def make_setup(sites: Sites, *, length_m: float, speed_mps: float, height_m: float, detection_range_m: float,
               sigma_range_m: float, sigma_azimuth_rad: float, scan_rate_hz: float, min_radial_speed_mps: float,
               min_distance_m: float, turn_window_s: float, fit: Sequence[str]) -> SearchSetup:
    """The setup of validated settings: per-radar noise from the sites where given, else the
    arguments; the drone ``height_m`` above the mean site up."""
    enu = np.ascontiguousarray(np.asarray(sites.enu_m, dtype=float))
    center = enu[:, :2].mean(axis=0)
    scale = float(np.mean(np.linalg.norm(enu[:, :2] - center, axis=1)))
    if not scale > 1.0:
        raise InputError("the radars are all at one place: no route geometry to plan", source=sites.source,
                         field="east_m")
    n = len(sites)
    return SearchSetup(radar=tuple(sites.radar), site_enu_m=enu,
                       north_offset_rad=np.asarray(sites.north_offset_rad, dtype=float),
                       sigma_range_m=_per_radar(sites, sites.sigma_range_m, sigma_range_m, "sigma_range_m"),
                       sigma_azimuth_rad=_per_radar(sites, sites.sigma_azimuth_rad, sigma_azimuth_rad,
                                                    "sigma_azimuth_deg"),
                       scan_rate_hz=np.full(n, scan_rate_hz), center_en_m=center, scale_m=scale, length_m=length_m,
                       speed_mps=speed_mps, drone_up_m=float(np.mean(enu[:, 2])) + height_m,
                       detection_range_m=detection_range_m, min_radial_speed_mps=min_radial_speed_mps,
                       min_distance_m=min_distance_m, turn_window_s=turn_window_s,
                       estimate_clock_offset="clock" in fit, estimate_range_bias="range-bias" in fit,
                       heading_rad=_or_nan(sites.heading_rad, n), fov_rad=_or_nan(sites.fov_rad, n))


def _or_nan(values: Optional[np.ndarray], n: int) -> np.ndarray:
    return np.full(n, math.nan) if values is None else np.asarray(values, dtype=float)


def in_sector(s: SearchSetup, azimuth_rad: np.ndarray) -> np.ndarray:
    """Whether true azimuths (frame, from each radar; columns = radars) lie in the radars' fields of
    view: within fov/2 of the boresight (true north = frame north + the site's north offset).
    Omnidirectional radars see every azimuth."""
    off = np.angle(np.exp(1j * (np.asarray(azimuth_rad) - s.north_offset_rad - s.heading_rad)))
    return ~(np.abs(off) > 0.5 * s.fov_rad)  # NaN fov (omnidirectional): True


def _per_radar(sites: Sites, given: np.ndarray, default: float, name: str) -> np.ndarray:
    v = np.asarray(given, dtype=float)
    bad = np.flatnonzero(v <= 0)  # as read_sites: a given sigma is positive (NaN: not given)
    if bad.size:
        row = None if sites.rows is None else int(sites.rows[bad[0]])
        raise InputError(f"must be positive (> 0), got {v[bad[0]]:g}", source=sites.source, row=row, field=name)
    return np.where(np.isfinite(v), v, default)


# --- candidate loops -------------------------------------------------------------------------------

def dedupe(points: np.ndarray) -> np.ndarray:
    """``points`` without consecutive repeats (1 um)."""
    keep = np.concatenate([[True], np.any(np.abs(np.diff(points, axis=0)) > 1e-6, axis=1)])
    return points[keep]


def _spokes_loop(p: Sequence[float], s: SearchSetup) -> Optional[np.ndarray]:
    """Hub H_i = C + hub * u_i (u_i: unit vector from C toward radar i), for each radar in turn
    (decreasing azimuth about C from radar 0): H_i -> X_i (overshoot behind the hub, away from
    the radar) -> N_i (``near`` from the radar) -> H_i, then on to H_(i+1). hub = 0 with an
    overshoot is the built-in triangle's star through the centroid, overshoot = 0 the square's clover."""
    hub, over, near = (v * s.scale_m for v in p[:3])
    c = s.center_en_m + s.scale_m * np.asarray(p[3:5], dtype=float)
    d = s.site_enu_m[:, :2] - c
    dist = np.linalg.norm(d, axis=1)
    if min(hub, over) < 0 or near <= 0 or np.any(dist - near <= hub + 1.0):
        return None
    u = d / dist[:, None]
    az = np.arctan2(d[:, 0], d[:, 1])
    order = sorted(range(len(dist)), key=lambda i: (float(np.mod(az[0] - az[i], 2 * math.pi)), i))
    pts: List[np.ndarray] = []
    for i in order:
        h = c + hub * u[i]
        pts += [h, h - over * u[i], s.site_enu_m[i, :2] - near * u[i], h]
    pts.append(pts[0])
    return dedupe(np.array(pts))


def _lawnmower_loop(p: Sequence[float], s: SearchSetup) -> Optional[np.ndarray]:
    """``lanes`` (even) parallel lanes of ``lane_length`` across ``width``, flown as a serpentine,
    then back along the first lanes' end line; heading = azimuth of the first lane. 2 lanes = a
    racetrack (rectangle)."""
    heading, lane, width, lanes = math.radians(p[0]), p[1] * s.scale_m, p[2] * s.scale_m, int(round(p[3]))
    if lane <= 0 or width <= 0 or lanes < 2 or lanes % 2:
        return None
    c = s.center_en_m + s.scale_m * np.asarray(p[4:6], dtype=float)
    along = np.array([math.sin(heading), math.cos(heading)])
    across = np.array([math.cos(heading), -math.sin(heading)])
    local = []
    for j in range(lanes):
        y = -width / 2 + j * width / (lanes - 1)
        xs = (-lane / 2, lane / 2) if j % 2 == 0 else (lane / 2, -lane / 2)
        local += [(xs[0], y), (xs[1], y)]
    local.append(local[0])
    xy = np.array(local)
    return dedupe(c + xy[:, :1] * along + xy[:, 1:] * across)


LOOPS = {"spokes": _spokes_loop, "lawnmower": _lawnmower_loop}


def fly_loop(loop: np.ndarray, length_m: float) -> np.ndarray:
    """The closed ``loop`` flown repeatedly from its first point, truncated to ``length_m``."""
    lap = float(np.sum(np.linalg.norm(np.diff(loop, axis=0), axis=1)))
    reps = int(math.ceil(length_m / lap)) + 1
    path = np.vstack([loop[:-1]] * reps + [loop[-1:]])
    cum = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(path, axis=0), axis=1))])
    k = int(np.searchsorted(cum, length_m, side="left"))
    frac = (length_m - cum[k - 1]) / (cum[k] - cum[k - 1])
    end = path[k - 1] + frac * (path[k] - path[k - 1])
    head = path[:k] if frac > 1e-9 else path[:k - 1]
    return np.vstack([head, end[None, :]])


def close_loop(route_en_m: np.ndarray) -> np.ndarray:
    """A route as a closed loop: an open one flies back to its start in a straight line."""
    r = dedupe(np.asarray(route_en_m, dtype=float).reshape(-1, 2))
    return r if np.allclose(r[0], r[-1]) else np.vstack([r, r[:1]])


# --- evaluation (runs in the workers) --------------------------------------------------------------

def criterion_breaks(s: SearchSetup, samples: Dict[str, np.ndarray]) -> Dict[str, np.ndarray]:
    """Per route sample (rows) and radar (columns) of ``_core.check_route``'s ``samples``: where
    each criterion is broken. ``coverage``: beyond the detection range or outside the field of view
    (point 1); ``distance``: closer than min_distance_m; ``radial-speed``: |radial speed| below
    min_radial_speed_mps outside the turns (point 2); ``approach`` (point 4, a whole-flight
    criterion): every sample of a radar never approached and receded from at that speed."""
    d, vr = np.asarray(samples["distance_m"]), np.asarray(samples["radial_speed_mps"])
    turn = np.asarray(samples["near_turn"]).astype(bool)[:, None]
    v = s.min_radial_speed_mps
    approach = (vr.min(axis=0) > -v) | (vr.max(axis=0) < v)
    return {"coverage": (d > s.detection_range_m) | ~in_sector(s, samples["azimuth_rad"]),
            "distance": d < s.min_distance_m, "radial-speed": (np.abs(vr) < v) & ~turn,
            "approach": np.broadcast_to(approach, d.shape)}


def _status(breaks: Dict[str, np.ndarray]) -> int:
    status = 0
    for bit, name in ((_COVERAGE, "coverage"), (_DISTANCE, "distance"), (_RADIAL, "radial-speed"),
                      (_APPROACH, "approach")):
        if np.any(breaks[name]):
            status |= bit
    return status


def _broken_s(breaks: Dict[str, np.ndarray], step_s: float) -> float:
    """How badly a route breaks the criteria: radar-seconds of broken samples, all criteria."""
    return float(sum(np.count_nonzero(b) for b in breaks.values())) * step_s


def stretches(breaks: Dict[str, np.ndarray], time_s: np.ndarray, radar: Sequence[str]) -> List[Dict[str, Any]]:
    """The contiguous stretches of the flight that break a criterion: ``{"radar", "criterion",
    "start_s", "end_s"}`` in order of radar, criterion and time."""
    out: List[Dict[str, Any]] = []
    t = np.asarray(time_s)
    for i, r in enumerate(radar):
        for name, b in breaks.items():
            col = np.asarray(b[:, i], dtype=np.int8)
            edges = np.diff(np.concatenate([[0], col, [0]]))
            for first, end in zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)):
                out.append({"radar": r, "criterion": name, "start_s": float(t[first]), "end_s": float(t[end - 1])})
    return out


def _bound(s: SearchSetup, layout: "_core.Layout") -> Tuple[np.ndarray, np.ndarray]:
    """Per radar: the bias CRB (rad; NaN if not computable) and its number of plots, every scan
    (phase 0) while the drone is within the detection range."""
    duration = layout.duration_s
    truth_t = np.append(np.arange(0.0, duration, _TRUTH_STEP_S), duration)
    truth = np.ascontiguousarray(layout.drone_enu_at(truth_t))
    times, radars = [], []
    for i, rate in enumerate(s.scan_rate_hz):
        t = np.arange(0.0, duration + 1e-9, 1.0 / rate)
        los = np.asarray(layout.drone_enu_at(t)) - s.site_enu_m[i]
        sector = in_sector(s, np.arctan2(los[:, 0], los[:, 1])[:, None])[:, i]
        seen = (np.linalg.norm(los, axis=1) <= s.detection_range_m) & sector
        times.append(t[seen])
        radars.append(np.full(int(seen.sum()), i, dtype=np.int64))
    plots = np.array([t.size for t in times], dtype=np.int64)
    t_all, r_all = np.concatenate(times), np.concatenate(radars)
    order = np.argsort(t_all, kind="stable")
    options = _core.BatchOptions()
    options.estimate_clock_offset = s.estimate_clock_offset
    options.estimate_range_bias = s.estimate_range_bias
    try:
        c = _core.batch_crb(s.site_enu_m, s.north_offset_rad, s.sigma_range_m, s.sigma_azimuth_rad, t_all[order],
                       r_all[order], truth_t, truth, options)
        bound = np.asarray(c["bias_rad"], dtype=float)
    except ValueError:  # too few plots or a singular information matrix
        bound = np.full(len(s.radar), math.nan)
    return np.where(np.isfinite(bound) & (bound > 0), bound, math.nan), plots


def evaluate_loop(s: SearchSetup, loop: Optional[np.ndarray], length_m: float, bound_always: bool = False
                  ) -> Tuple[int, np.ndarray, Optional[Dict[str, Any]], np.ndarray, float, List[Dict[str, Any]]]:
    """``loop`` flown ``length_m``: (status: bit ``k`` set = ``REASONS[k]``, bound per radar (rad),
    the ``_core.check_route`` per-radar criteria, plots per radar, radar-seconds breaking a
    criterion, the stretches that break one). The bound only for a feasible route unless
    ``bound_always``."""
    n = len(s.radar)
    if loop is None or len(loop) < 3:
        return _GEOMETRY, np.full(n, math.nan), None, np.zeros(n, dtype=np.int64), math.inf, []
    layout = _core.Layout("route", list(s.radar), s.site_enu_m, fly_loop(loop, length_m), s.speed_mps, s.drone_up_m,
                          s.detection_range_m)
    criteria = _core.check_route(layout, _CHECK_STEP_S, s.turn_window_s)
    samples = criteria.pop("samples")
    breaks = criterion_breaks(s, samples)
    status = _status(breaks)
    broken = _broken_s(breaks, _CHECK_STEP_S)
    if status and not bound_always:
        return status, np.full(n, math.nan), criteria, np.zeros(n, dtype=np.int64), broken, []
    bound, plots = _bound(s, layout)
    if not np.all(np.isfinite(bound)):
        status |= _BOUND
    return status, bound, criteria, plots, broken, stretches(breaks, samples["time_s"], s.radar)


def _evaluate_chunk(family: str, params: np.ndarray, setup: SearchSetup) -> np.ndarray:
    """Rows ``[status, broken radar-seconds, bound_0 .. bound_(n-1)]`` for each candidate (rows of
    ``params``). A module-level function of picklable arguments: it runs on any executor."""
    out = np.full((params.shape[0], 2 + len(setup.radar)), math.nan)
    for k, p in enumerate(params):
        status, bound, _, _, broken, _ = evaluate_loop(setup, LOOPS[family](p, setup), setup.length_m)
        out[k, 0] = status
        out[k, 1] = broken
        out[k, 2:] = bound
    return out


def _ranking(res: np.ndarray) -> np.ndarray:
    """Candidates best first: those meeting every criterion by their worst bound, then the others
    by how long they break a criterion (radar-seconds); ties: the earlier candidate."""
    status = res[:, 0]
    worst = np.where(status == 0, np.max(res[:, 2:], axis=1), np.inf)
    broken = np.where(status == 0, 0.0, res[:, 1])
    return np.lexsort((np.arange(worst.size), worst, broken, status != 0))


# --- the search ------------------------------------------------------------------------------------

def search(setup: SearchSetup, executor) -> Tuple[str, np.ndarray, int, int, Dict[str, int]]:
    """Coarse grid of every family, then ``_ROUNDS`` rounds of a local grid (+-step, halving)
    around the ``_SEEDS`` best candidates (:func:`_ranking`: where none meets every criterion, the
    ones breaking them least); where no coarse candidate meets them, the best shapes with the
    centre moved (:data:`_CENTRE_SHIFTS`) before the rounds. Ties: the earlier candidate (deterministic). Returns (family, best
    parameters, candidates, feasible, rejections per reason); the best is returned even when no
    candidate meets every criterion (feasible = 0)."""
    seen: Dict[Tuple[str, Tuple[float, ...]], int] = {}
    fams: List[str] = []
    params: List[np.ndarray] = []
    results: List[np.ndarray] = []

    def run(family: str, grid: List[Tuple[float, ...]]) -> None:
        fresh = []
        for p in grid:
            key = (family, tuple(round(float(x), 9) for x in p))
            if key not in seen:
                seen[key] = len(seen)
                fresh.append(p)
        if fresh:
            arr = np.array(fresh, dtype=float)
            args = [(family, arr[first:first + count], setup) for first, count in chunk_ranges(len(arr), _CHUNK)]
            results.append(np.vstack(map_ordered(_evaluate_chunk, args, executor,
                                                 progress=lambda k: update(len(args[k][1])))))
            params.extend(arr)
            fams.extend([family] * len(fresh))

    with progress_bar(None, "route", "plan-route") as update:  # on a terminal only
        return _search_rounds(setup, run, seen, fams, params, results)


def _refine(run, fams, params, results) -> None:
    """``_ROUNDS`` rounds of a local grid (+-step, halving) around the ``_SEEDS`` best so far."""
    for round_ in range(_ROUNDS):
        res = np.vstack(results)
        for k in [int(i) for i in _ranking(res)[:_SEEDS] if np.isfinite(res[i, 1])]:
            family = fams[k]
            steps = np.asarray(FAMILIES[family]["step"]) / 2 ** round_
            offsets = itertools.product(*[(-s, 0.0, s) if s > 0 else (0.0,) for s in steps])
            run(family, [tuple(params[k] + np.asarray(o)) for o in offsets])


def _search_rounds(setup, run, seen, fams, params, results):
    """The body of :func:`search`: the coarse grids (where none meets every criterion, their best
    shapes again moved off the centroid), then the refinement rounds. The move only widens the
    search where the coarse grid has no feasible candidate: it cannot change a layout's result
    otherwise."""
    for family, spec in FAMILIES.items():
        run(family, list(itertools.product(*spec["grid"])))
    res = np.vstack(results)
    if not np.any(res[:, 0] == 0):
        for k in [int(i) for i in _ranking(res)[:_SHIFTED_SHAPES] if np.isfinite(res[i, 1])]:
            names = FAMILIES[fams[k]]["names"]
            east, north = names.index("center_east"), names.index("center_north")
            grid = []
            for de, dn in itertools.product(_CENTRE_SHIFTS, _CENTRE_SHIFTS):
                p = np.array(params[k], dtype=float)
                p[east] += de
                p[north] += dn
                grid.append(tuple(p))
            run(fams[k], grid)
    _refine(run, fams, params, results)
    res = np.vstack(results)
    status = res[:, 0].astype(np.int64)
    rejected = {name: int(np.count_nonzero(status & (1 << b))) for b, (name, _) in enumerate(REASONS)}
    feasible = int(np.count_nonzero(status == 0))
    best = int(_ranking(res)[0])
    if not np.isfinite(res[best, 1]):
        raise InputError(f"no candidate route could be built for this layout ({len(status)} tried)", field="--sites")
    return fams[best], params[best], len(status), feasible, rejected
