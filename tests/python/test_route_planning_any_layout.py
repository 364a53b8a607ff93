"""Route planning on any layout: an irregular 5-radar layout with one radar inside the others (no
loop centred on the sites meets the criteria; a moved one does), one no route can satisfy, and
sector radars. Where none meets every criterion the planner returns the best route found and lists
the stretches that break one; each listed stretch is checked against the route's geometry computed
here from the waypoints (independent of the planner's sampling)."""

import math

import numpy as np
import pytest

from fmcwnet.calibration import plan_route, read_sites, write_sites

IRREGULAR_EN_M = [(0.0, 0.0), (2600.0, 300.0), (2200.0, 2500.0), (-300.0, 1900.0), (1000.0, 1100.0)]


def _route_state(waypoints_en_m, speed_mps, t):
    """Position (east, north) and velocity on the polyline at time t (constant speed)."""
    wp = np.asarray(waypoints_en_m)
    legs = np.linalg.norm(np.diff(wp, axis=0), axis=1)
    start = np.concatenate([[0.0], np.cumsum(legs)]) / speed_mps
    k = min(int(np.searchsorted(start, t, side="right")) - 1, len(legs) - 1)
    u = (wp[k + 1] - wp[k]) / legs[k]
    return wp[k] + u * speed_mps * (t - start[k]), u * speed_mps


def _check_stretch(plan, sites, x, height_up_m, heading=None, fov=None):
    """The stretch's middle breaks its criterion for its radar, by the geometry computed here."""
    i = sites.radar.index(x["radar"])
    mid = 0.5 * (x["start_s"] + x["end_s"])
    p, v = _route_state(plan.waypoints_en_m, plan.speed_mps, mid)
    los = np.array([p[0] - sites.enu_m[i, 0], p[1] - sites.enu_m[i, 1], height_up_m - sites.enu_m[i, 2]])
    d = np.linalg.norm(los)
    if x["criterion"] == "coverage":
        az = math.atan2(los[0], los[1])
        outside = fov is not None and abs(math.remainder(az - heading[i], 2 * math.pi)) > fov[i] / 2
        assert d > plan.detection_range_m or outside
    elif x["criterion"] == "distance":
        assert d < plan.min_distance_m
    elif x["criterion"] == "radial-speed":
        assert abs(los[:2] @ v / d) < plan.min_radial_speed_mps
    else:
        assert x["criterion"] == "approach"


@pytest.fixture(scope="module")
def irregular_sites(tmp_path_factory):
    path = tmp_path_factory.mktemp("irregular") / "sites.csv"
    write_sites(path, [f"R{i + 1}" for i in range(5)], np.array([[e, n, 0.0] for e, n in IRREGULAR_EN_M]))
    return read_sites(path)


@pytest.mark.parametrize("min_radial_speed_mps", [2.5, 0.5])
def test_irregular_layout_gets_a_route_meeting_the_criteria(irregular_sites, min_radial_speed_mps):
    """No loop centred on the sites meets the distance rule (R5 sits at the centroid): the planner
    moves the centre and finds one that does; its distance and range, computed here from the
    waypoints every second, hold for every radar."""
    plan = plan_route(irregular_sites, min_radial_speed_mps=min_radial_speed_mps)
    assert plan.feasible > 0 and not plan.route.violations and not plan.route.stretches
    assert math.isfinite(plan.route.worst_crb_rad)
    for t in np.arange(0.0, plan.duration_s, 1.0):
        p, _ = _route_state(plan.waypoints_en_m, plan.speed_mps, t)
        d = np.hypot(*(p - irregular_sites.enu_m[:, :2]).T)
        slant = np.hypot(d, plan.height_m - irregular_sites.enu_m[:, 2])
        assert np.all(slant >= plan.min_distance_m - 1.0) and np.all(slant <= plan.detection_range_m)
    assert "meets the criteria" in plan.format_report()


def test_layout_no_route_satisfies_gets_the_best_route_with_its_broken_stretches(irregular_sites):
    """A minimum distance no route over these sites can keep (1.2 km from every radar, R5 among
    them): the best route found is planned, and every stretch it lists breaks its criterion by the
    geometry computed here."""
    plan = plan_route(irregular_sites, min_distance_m=1200.0)
    assert plan.waypoints_en_m.shape[0] >= 3 and math.isfinite(plan.route.worst_crb_rad)
    assert plan.feasible == 0 and plan.route.violations  # the case the planner used to refuse
    listed = {x["criterion"] for x in plan.route.stretches}
    assert listed == set(plan.route.violations) - {"bound"}
    for x in plan.route.stretches:
        assert x["radar"] in irregular_sites.radar and 0.0 <= x["start_s"] <= x["end_s"] <= plan.duration_s
        _check_stretch(plan, irregular_sites, x, plan.height_m)
    report = plan.format_report()
    assert "none does" in report and "breaks " in report


def test_sector_radars_are_planned_for(tmp_path):
    """Triangle sites as 60 deg sector radars facing the centre: the bound counts only plots inside
    each sector, and every stretch outside a sector is listed as coverage."""
    enu = np.array([[0.0, 0.0, 0.0], [2000.0, 0.0, 0.0], [1000.0, 1732.05, 0.0]])
    heading = np.deg2rad([60.0, 300.0, 180.0])
    fov = np.deg2rad([60.0] * 3)
    path = tmp_path / "sites.csv"
    write_sites(path, ["R1", "R2", "R3"], enu, heading_rad=heading, fov_rad=fov)
    sites = read_sites(path)
    assert np.allclose(sites.heading_rad, heading) and np.allclose(sites.fov_rad, fov)
    sector = plan_route(sites)
    omni = plan_route(_omni(tmp_path, enu))
    assert np.all(sector.route.plots <= omni.route.plots)
    for x in sector.route.stretches:
        _check_stretch(sector, sites, x, sector.height_m, heading, fov)
    # the figure draws the sectors planned for, and the plan carries them
    from fmcwnet.calibration.route_planning.figure import route_plan_figure

    assert np.allclose(sector.heading_rad, heading) and np.allclose(sector.fov_rad, fov)
    assert route_plan_figure(tmp_path / "route.png", sector).stat().st_size > 10000


def _omni(tmp_path, enu):
    path = tmp_path / "omni.csv"
    write_sites(path, ["R1", "R2", "R3"], enu)
    return path
