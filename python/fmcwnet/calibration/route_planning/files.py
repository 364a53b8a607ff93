"""Files of ``fmcwnet plan-route``: the written plan (route.csv, route_plan.json, route.png) and
the comparison route read from ``--compare``."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any, Iterable, List, Optional, Sequence, Tuple, Union

import numpy as np

from ... import _core
from ...errors import InputError
from ...files import read_csv_columns
from ...outputs import check_output_dir
from ..flight import load_layout
from ..io import _write_csv, write_json
from .results import RoutePlan
from .search import dedupe

__all__ = ["ROUTE_FILES", "check_route_output", "write_route", "load_route"]

PathLike = Union[str, os.PathLike]

ROUTE_FILES = ("route.csv", "route_plan.json", "route.png")


def check_route_output(out_dir: PathLike, inputs: Iterable[Optional[PathLike]], figure: bool = True) -> None:
    """Refuse an ``out_dir`` that is a file or whose route files would be refused (a directory, or
    one of ``inputs``), before any work and writing nothing (errors name ``-o``)."""
    check_output_dir(out_dir, ROUTE_FILES if figure else ROUTE_FILES[:2], inputs, field="-o")


def write_route(out_dir: PathLike, plan: RoutePlan, inputs: Sequence[Optional[PathLike]] = (),
                figure: bool = True) -> List[Path]:
    """Write ``route.csv`` (the flight's waypoints: ``east_m,north_m`` and ``lat_deg,lon_deg,height_m``
    (ellipsoidal) for geodetic sites), ``route_plan.json`` (:meth:`RoutePlan.to_dict`) and, with ``figure``,
    ``route.png`` into ``out_dir``; never over one of ``inputs``."""
    out = Path(out_dir)
    inputs = list(inputs) + plan.sources
    wp = plan.waypoints_en_m
    header = ["east_m", "north_m"]
    cols: List[Any] = [wp[:, 0], wp[:, 1]]
    if plan.waypoints_lat_lon_deg is not None:
        header += ["lat_deg", "lon_deg"]
        cols += [plan.waypoints_lat_lon_deg[:, 0], plan.waypoints_lat_lon_deg[:, 1]]
    if plan.waypoints_height_m is not None:
        header.append("height_m")  # ellipsoidal: the height to fly
        cols.append(plan.waypoints_height_m)
    check_route_output(out, inputs, figure)  # refuse before writing anything
    paths = [_write_csv(out / "route.csv", header, cols, inputs), write_json(out / "route_plan.json", plan.to_dict(), inputs)]
    if figure:
        from .figure import route_plan_figure

        paths.append(route_plan_figure(out / "route.png", plan, inputs))
    return paths


def load_route(spec: PathLike) -> Tuple[str, np.ndarray]:
    """A comparison route: a built-in layout name, a layout JSON file (its route) or a waypoints
    CSV with ``east_m,north_m`` (e.g. a ``route.csv`` of this tool) -> (name, (k, 2) waypoints)."""
    text = os.fspath(spec)
    if not Path(text).exists() and text not in _core.builtin_layout_names():
        known = ", ".join(_core.builtin_layout_names())
        raise InputError(f"unknown route '{text}': neither a built-in layout ({known}) nor a file", field="--compare")
    if text.lower().endswith(".csv"):
        t = read_csv_columns(spec, ["east_m", "north_m"])
        wp = np.column_stack([t["east_m"], t["north_m"]])
        if len(dedupe(wp)) < 2:
            raise InputError("need at least 2 distinct waypoints", source=spec, field="east_m")
        return Path(text).stem, wp
    layout, _ = load_layout(spec)
    return layout.name, np.asarray(layout.waypoints_en_m, dtype=float)
