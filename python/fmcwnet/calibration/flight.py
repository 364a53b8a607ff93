"""Simulated calibration flights (Nowak 2019, section 3): layouts, sensor settings, truth.json.

A layout is a built-in name (``triangle``, ``square``; the same as data/layouts/<name>.json) or a
JSON file of that format: ``{"name", "radars": [{"radar", "east_m", "north_m", "up_m"}],
"route": {"waypoints_en_m": [[e, n], ...], "speed_mps", "height_m"}, "detection_range_m"}``.
Each radar may also fix its sensor settings (``scan_rate_hz``, ``sigma_range_m``,
``sigma_azimuth_deg``, ``bias_deg``, ``scan_phase_s``); those not given are drawn from the paper's
sets, the bias uniformly in +-15 deg, by the C++ Monte Carlo's generator: the flight of seed ``S``
is run ``S`` of ``fmcwnet montecarlo`` (its default ``--seed 1``), settings and noise alike.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence, Union

import numpy as np

from .. import _core
from ..errors import InputError
from ..files import check_keys, read_json
from ..outputs import check_output_dir
from .io import write_json, write_plots, write_sites

__all__ = ["load_layout", "draw_scenario", "SimulatedFlight", "simulate_flight", "write_flight", "read_truth",
           "PAPER_SCAN_RATES_HZ", "PAPER_SIGMA_RANGE_M", "PAPER_SIGMA_AZIMUTH_DEG", "PAPER_MAX_BIAS_DEG"]

PathLike = Union[str, os.PathLike]

# Section 3, points 2e-2h, as the C++ Monte Carlo draws them (MonteCarloOptions; degrees for display).
_PAPER_SETS = _core.paper_sensor_sets()
PAPER_SCAN_RATES_HZ = tuple(_PAPER_SETS["scan_rate_set_hz"])
PAPER_SIGMA_RANGE_M = tuple(_PAPER_SETS["sigma_range_set_m"])
PAPER_SIGMA_AZIMUTH_DEG = tuple(round(math.degrees(a), 12) for a in _PAPER_SETS["sigma_azimuth_set_rad"])
PAPER_MAX_BIAS_DEG = round(math.degrees(_PAPER_SETS["max_bias_rad"]), 12)
# The Monte Carlo study whose runs simulate-flight writes (fmcwnet montecarlo's default --seed).
STUDY_SEED = 1

_SENSOR_KEYS = ("scan_rate_hz", "sigma_range_m", "sigma_azimuth_deg", "bias_deg", "scan_phase_s")
_SECTOR_KEYS = ("heading_deg", "fov_deg")  # a sector radar's set-up boresight (from true north) and field of view


def _number(obj: Dict[str, Any], key: str, source: PathLike, where: str, default: Optional[float] = None,
            positive: bool = False) -> float:
    if key not in obj:
        if default is None:
            raise InputError("missing", source=source, field=f"{where}{key}")
        return default
    v = obj[key]
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise InputError(f"not a finite number: {v!r}", source=source, field=f"{where}{key}")
    if positive and not v > 0:
        raise InputError(f"must be > 0, got {v!r}", source=source, field=f"{where}{key}")
    return float(v)


def load_layout(spec: PathLike) -> "tuple[_core.Layout, List[Dict[str, float]]]":
    """A built-in layout name or a layout JSON file -> (``_core.Layout``, per-radar sensor settings
    given in the file: a dict per radar, possibly empty; a sector radar's ``heading_deg`` and
    ``fov_deg`` among them)."""
    text = os.fspath(spec)
    if text in _core.builtin_layout_names() and not Path(text).is_file():
        layout = _core.builtin_layout(text)
        return layout, [{} for _ in layout.radar_ids]
    if not Path(text).exists():
        known = ", ".join(_core.builtin_layout_names())
        raise InputError(f"unknown layout '{text}': neither a built-in one ({known}) nor a file", field="--layout")
    doc = read_json(spec)
    if not isinstance(doc, dict):
        raise InputError("expected a JSON object", source=spec)
    check_keys(doc, _LAYOUT_KEYS, source=spec)
    radars = doc.get("radars")
    if not isinstance(radars, list) or len(radars) < 2:
        raise InputError("need a list of at least 2 radars", source=spec, field="radars")
    ids: List[str] = []
    enu = np.zeros((len(radars), 3))
    sensors: List[Dict[str, float]] = []
    for i, r in enumerate(radars):
        where = f"radars[{i}]."
        if not isinstance(r, dict):
            raise InputError("expected an object", source=spec, field=f"radars[{i}]")
        check_keys(r, _RADAR_KEYS + _SENSOR_KEYS + _SECTOR_KEYS, source=spec, where=f"radars[{i}]")
        rid = r.get("radar")
        if not isinstance(rid, str) or not rid.strip():
            raise InputError("missing or empty radar id", source=spec, field=f"{where}radar")
        if rid.strip() in ids:
            raise InputError(f"duplicate radar id '{rid.strip()}'", source=spec, field=f"{where}radar")
        ids.append(rid.strip())
        enu[i] = [_number(r, k, spec, where, 0.0 if k == "up_m" else None) for k in ("east_m", "north_m", "up_m")]
        sensors.append({k: _number(r, k, spec, where, positive=k in ("scan_rate_hz", "fov_deg"))
                        for k in _SENSOR_KEYS + _SECTOR_KEYS if k in r})
        if sensors[-1].get("fov_deg", 0.0) > 360.0:
            raise InputError(f"must be in (0, 360], got {sensors[-1]['fov_deg']:g}", source=spec, field=f"{where}fov_deg")
        for k in ("sigma_range_m", "sigma_azimuth_deg"):
            if k in sensors[-1] and sensors[-1][k] < 0:
                raise InputError(f"must be >= 0, got {sensors[-1][k]!r}", source=spec, field=f"{where}{k}")
    route = doc.get("route")
    if not isinstance(route, dict):
        raise InputError("missing route object", source=spec, field="route")
    check_keys(route, _ROUTE_KEYS, source=spec, where="route")
    waypoints = _waypoints(route.get("waypoints_en_m"), spec, "route.waypoints_en_m")
    name = doc.get("name", Path(text).stem)
    if not isinstance(name, str):
        raise InputError(f"must be a string, got {name!r}"[:200], source=spec, field="name")
    try:  # the core's checks of a layout (and of the work its route implies)
        layout = _core.Layout(name, ids, enu, waypoints,
                              _number(route, "speed_mps", spec, "route.", 10.0, positive=True),
                              _number(route, "height_m", spec, "route.", 20.0),
                              _number(doc, "detection_range_m", spec, "", 2500.0, positive=True))
    except InputError as exc:
        raise _layout_error(exc, spec) from None
    return layout, sensors


_LAYOUT_KEYS = ("name", "description", "design", "radars", "route", "detection_range_m")  # design, description: text
_RADAR_KEYS = ("radar", "east_m", "north_m", "up_m")
_ROUTE_KEYS = ("waypoints_en_m", "speed_mps", "height_m")
# The core's layout sources/fields -> the file's keys.
_LAYOUT_FIELDS = {("layout", "radars"): "radars", ("layout", "speed_mps"): "route.speed_mps",
                  ("layout", "height_m"): "route.height_m", ("layout", "waypoints"): "route.waypoints_en_m",
                  ("layout", "detection_range_m"): "detection_range_m"}


def _layout_error(exc: InputError, spec: PathLike) -> InputError:
    """A core layout error named by the file's keys: ``radars[i].east_m``, ``route.waypoints_en_m[k]``."""
    if exc.source == "layout radars" and exc.index is not None:
        field = f"radars[{exc.index}].{'east_m,north_m,up_m' if exc.field == 'enu_m' else exc.field}"
    elif exc.source == "layout waypoints" and exc.index is not None:
        field = f"route.waypoints_en_m[{exc.index}]"
    else:
        field = _LAYOUT_FIELDS.get((exc.source or "", exc.field or ""), exc.field)
    return InputError(exc.reason, source=spec, field=field)


def flight_area_heading_deg(layout: "_core.Layout") -> np.ndarray:
    """Each radar's boresight toward the layout's flight area (the drone's mean position over the
    route, i.e. the length-weighted centre of its legs), degrees from north: the set-up heading of
    a radar whose layout gives none."""
    wp = np.asarray(layout.waypoints_en_m, dtype=float)
    legs = np.linalg.norm(np.diff(wp, axis=0), axis=1)
    centre = (legs[:, None] * 0.5 * (wp[1:] + wp[:-1])).sum(axis=0) / legs.sum()
    d = centre - np.asarray(layout.site_enu_m, dtype=float)[:, :2]
    return np.mod(np.degrees(np.arctan2(d[:, 0], d[:, 1])), 360.0)


def draw_scenario(layout: "_core.Layout", seed: int, sensors: Optional[Sequence[Dict[str, float]]] = None
                  ) -> "_core.FlightScenario":
    """Sensor settings for one flight: those in ``sensors`` (per radar), the others those of Monte Carlo
    run ``seed`` (``_core.run_settings``); scan phases not given are drawn by the simulator."""
    drawn = _core.run_settings(layout, seed, STUDY_SEED)
    n = len(layout.radar_ids)
    sensors = list(sensors) if sensors is not None else [{} for _ in range(n)]
    value = {"scan_rate_hz": np.array(drawn.scan_rate_hz, dtype=float),
             "sigma_range_m": np.array(drawn.sigma_range_m, dtype=float),
             "sigma_azimuth_rad": np.array(drawn.sigma_azimuth_rad, dtype=float),
             "bias_rad": np.array(drawn.bias_rad, dtype=float),
             "scan_phase_s": np.array(drawn.scan_phase_s, dtype=float)}
    given = {"scan_rate_hz": ("scan_rate_hz", float), "sigma_range_m": ("sigma_range_m", float),
             "sigma_azimuth_deg": ("sigma_azimuth_rad", math.radians), "bias_deg": ("bias_rad", math.radians),
             "scan_phase_s": ("scan_phase_s", float)}
    for i, s in enumerate(sensors):  # the sector keys (heading_deg, fov_deg) are the layout's, not drawn
        for key in _SENSOR_KEYS:
            if key in s:
                name, convert = given[key]
                value[name][i] = convert(s[key])
    return _core.FlightScenario(layout, value["scan_rate_hz"], value["sigma_range_m"], value["sigma_azimuth_rad"],
                                value["bias_rad"], value["scan_phase_s"])


@dataclass
class SimulatedFlight:
    """One simulated flight: the scenario, its seed and the simulator's output arrays."""

    scenario: "_core.FlightScenario"
    seed: int
    data: Dict[str, np.ndarray]  # see _core.simulate_flight

    def truth(self) -> Dict[str, Any]:
        """The truth.json payload."""
        s, layout, d = self.scenario, self.scenario.layout, self.data
        counts = np.bincount(d["radar"], minlength=len(layout.radar_ids))
        radars = [{"radar": r, "bias_deg": math.degrees(s.bias_rad[i]), "sigma_range_m": float(s.sigma_range_m[i]),
                   "sigma_azimuth_deg": math.degrees(s.sigma_azimuth_rad[i]), "scan_rate_hz": float(s.scan_rate_hz[i]),
                   "scan_phase_s": float(d["scan_phase_s"][i]), "plots": int(counts[i])}
                  for i, r in enumerate(layout.radar_ids)]
        return {"layout": layout.name, "seed": self.seed, "radars": radars,
                "route": {"waypoints_en_m": np.asarray(layout.waypoints_en_m).tolist(), "speed_mps": layout.speed_mps,
                          "height_m": layout.height_m, "length_m": layout.route_length_m,
                          "duration_s": layout.duration_s},
                "detection_range_m": layout.detection_range_m,
                "elevation": "not measured (2D radars); the drone flies at route.height_m in the sites' up coordinate"}


def simulate_flight(layout: PathLike, seed: int = 1) -> SimulatedFlight:
    """Simulate a calibration flight over ``layout`` (a built-in name or a layout JSON file): Monte Carlo
    run ``seed`` (settings the layout file fixes replace the drawn ones; the noise stays the run's)."""
    lay, sensors = load_layout(layout)
    try:
        scenario = draw_scenario(lay, seed, sensors)
        data = _core.simulate_run(scenario, seed, STUDY_SEED)
    except InputError as exc:
        builtin = os.fspath(layout) in _core.builtin_layout_names()
        source = "--layout " + os.fspath(layout) if builtin else layout
        if exc.source == "scenario radars" and exc.index is not None:
            key = "sigma_azimuth_deg" if exc.field == "sigma_azimuth_rad" else exc.field
            raise InputError(exc.reason, source=source, field=f"radars[{exc.index}].{key}") from None
        raise InputError(exc.reason, source=source, field=exc.field) from None
    return SimulatedFlight(scenario=scenario, seed=seed, data={k: np.asarray(v) for k, v in data.items()})


def write_flight(out_dir: PathLike, flight: SimulatedFlight, inputs: Sequence[Optional[PathLike]] = ()) -> List[Path]:
    """Write ``sites.csv``, ``plots.csv`` and ``truth.json`` into ``out_dir``."""
    out = Path(out_dir)
    s, d = flight.scenario, flight.data
    ids = list(s.layout.radar_ids)
    paths = [out / name for name in FLIGHT_FILES]
    check_output_dir(out, FLIGHT_FILES, inputs, field="-o")  # all three refused before writing one
    write_sites(paths[0], ids, np.asarray(s.layout.site_enu_m), np.asarray(s.sigma_range_m),
                np.asarray(s.sigma_azimuth_rad), inputs=inputs)
    write_plots(paths[1], ids, d["time_s"], d["radar"], d["range_m"], d["azimuth_rad"], inputs=inputs)
    write_json(paths[2], flight.truth(), inputs)
    return paths


FLIGHT_FILES = ("sites.csv", "plots.csv", "truth.json")  # written by write_flight


def read_truth(path: PathLike, radar: Sequence[str]) -> Dict[str, Any]:
    """Read truth.json; returns ``{"bias_rad": (n,) in the order of radar, "route_en_m": (k, 2) or None}``."""
    doc = read_json(path)
    entries = doc.get("radars") if isinstance(doc, dict) else None
    if not isinstance(entries, list):
        raise InputError("missing list of radars", source=path, field="radars")
    bias: Dict[str, float] = {}
    for i, e in enumerate(entries):
        if not isinstance(e, dict) or not isinstance(e.get("radar"), str):
            raise InputError("expected an object with a radar id", source=path, field=f"radars[{i}]")
        bias[e["radar"]] = math.radians(_number(e, "bias_deg", path, f"radars[{i}]."))
    missing = [r for r in radar if r not in bias]
    if missing:
        raise InputError(f"no truth for radar '{missing[0]}'", source=path, field="radars")
    route = doc.get("route", {}).get("waypoints_en_m") if isinstance(doc.get("route"), dict) else None
    return {"bias_rad": np.array([bias[r] for r in radar]),
            "route_en_m": None if route is None else _waypoints(route, path, "route.waypoints_en_m")}


def _waypoints(value: Any, path: PathLike, field: str) -> np.ndarray:
    """A JSON list of [east, north] pairs of finite numbers -> (k, 2) array (InputError otherwise)."""
    ok = isinstance(value, list) and all(
        isinstance(p, list) and len(p) == 2 and all(isinstance(x, (int, float)) and not isinstance(x, bool)
                                                    for x in p) for p in value)
    points = np.asarray(value, dtype=float) if ok else np.empty((0, 2))
    if not ok or points.shape[0] < 2 or not np.all(np.isfinite(points)):
        raise InputError("need at least 2 [east, north] pairs of finite numbers", source=path, field=field)
    return points
