"""Calibration route planning (docs/route-planning.md): :mod:`.planner` plans and evaluates routes,
:mod:`.search` holds the candidate families and the coarse-to-fine grid, :mod:`.results` the plan
and its report, :mod:`.files` the written plan and the ``--compare`` route, :mod:`.figure` the plot."""

from .files import ROUTE_FILES, check_route_output
from .planner import (
    MAX_FLIGHT_S,
    P99_SIGMAS,
    PAPER_FLIGHT_S,
    RouteEvaluation,
    RoutePlan,
    check_settings,
    evaluate_route,
    load_route,
    plan_route,
    shortest_plan,
    write_route,
)

__all__ = [
    "RouteEvaluation",
    "RoutePlan",
    "plan_route",
    "shortest_plan",
    "evaluate_route",
    "check_settings",
    "write_route",
    "load_route",
    "check_route_output",
    "ROUTE_FILES",
    "P99_SIGMAS",
    "PAPER_FLIGHT_S",
    "MAX_FLIGHT_S",
]
