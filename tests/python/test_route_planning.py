"""Route planning (fmcwnet plan-route): criteria, bound against the built-in routes, the 1/sqrt(T)
law, executors, CLI and bad input. The bound of a route is recomputed here independently with
``_core.batch_crb`` on plots at every scan time (docs/route-planning.md)."""

import concurrent.futures
import csv
import math

import numpy as np
import pytest

from fmcwnet import _core
from fmcwnet.calibration import evaluate_route, plan_route, read_sites, write_sites
from fmcwnet.calibration.route_planning import P99_SIGMAS

SIGMA_RANGE_M, SIGMA_AZIMUTH_DEG, SCAN_HZ = 1.2, 1.4, 0.5  # the defaults: the paper's worst values
MIN_RADIAL_MPS, MIN_DISTANCE_M = 2.5, 100.0


def _sites_csv(tmp_path_factory, name):
    layout = _core.builtin_layout(name)
    path = tmp_path_factory.mktemp(name) / "sites.csv"
    write_sites(path, list(layout.radar_ids), np.asarray(layout.site_enu_m))
    return path, layout


def _fly(waypoints, length_m):
    """The closed route flown repeatedly and cut at length_m (an independent implementation)."""
    wp = np.asarray(waypoints, float)
    out, left = [wp[0]], length_m
    while left > 1e-9:
        for a, b in zip(wp[:-1], wp[1:]):
            seg = float(np.linalg.norm(b - a))
            if seg >= left:
                out.append(a + (b - a) * left / seg)
                left = 0.0
                break
            out.append(b)
            left -= seg
    return np.array(out)


def _worst_bound(layout, waypoints, length_m, fit=("clock", "range-bias")):
    """Worst radar's bias CRB (deg) and plots per radar for the route flown length_m."""
    site = np.asarray(layout.site_enu_m)
    n = site.shape[0]
    lay = _core.Layout("t", list(layout.radar_ids), site, _fly(waypoints, length_m), 10.0, 20.0, 2500.0)
    duration = lay.duration_s
    truth_t = np.append(np.arange(0.0, duration, 0.5), duration)
    t = np.arange(0.0, duration + 1e-9, 1.0 / SCAN_HZ)
    times = np.tile(t, n)
    radar = np.repeat(np.arange(n, dtype=np.int64), t.size)
    order = np.argsort(times, kind="stable")
    options = _core.BatchOptions()
    options.estimate_clock_offset = "clock" in fit
    options.estimate_range_bias = "range-bias" in fit
    c = _core.batch_crb(site, np.zeros(n), np.full(n, SIGMA_RANGE_M), np.full(n, math.radians(SIGMA_AZIMUTH_DEG)),
                   times[order], radar[order], truth_t, np.ascontiguousarray(lay.drone_enu_at(truth_t)), options)
    return math.degrees(float(np.max(c["bias_rad"]))), t.size


@pytest.fixture(scope="module", params=["triangle", "square"])
def planned(request, tmp_path_factory):
    path, layout = _sites_csv(tmp_path_factory, request.param)
    plan = plan_route(path, max_length_m=layout.route_length_m, compare_en_m=np.asarray(layout.waypoints_en_m))
    return path, layout, plan


def test_planned_route_meets_the_criteria(planned):
    _, layout, plan = planned
    assert plan.route.length_m == pytest.approx(layout.route_length_m)
    lay = _core.Layout("p", list(layout.radar_ids), np.asarray(layout.site_enu_m), plan.waypoints_en_m, 10.0, 20.0,
                       2500.0)
    assert lay.route_length_m == pytest.approx(layout.route_length_m, rel=1e-9)
    report = _core.check_route(lay, 0.1, 5.0)
    assert np.all(report["max_distance_m"] <= 2500.0)  # point 1: common coverage
    assert np.all(report["min_distance_m"] >= MIN_DISTANCE_M)
    assert np.all(report["min_abs_radial_speed_mps"] >= MIN_RADIAL_MPS)  # point 2
    assert np.all(report["min_radial_speed_mps"] <= -MIN_RADIAL_MPS)  # point 4: approached ...
    assert np.all(report["max_radial_speed_mps"] >= MIN_RADIAL_MPS)  # ... and receded from
    assert plan.route.violations == [] and plan.compare.violations == []


def test_planned_bound_is_at_most_the_builtin_routes(planned):
    _, layout, plan = planned
    planned_deg, plots = _worst_bound(layout, plan.waypoints_en_m, layout.route_length_m)
    builtin_deg, _ = _worst_bound(layout, np.asarray(layout.waypoints_en_m), layout.route_length_m)
    assert planned_deg == pytest.approx(math.degrees(plan.route.worst_crb_rad), rel=1e-9)
    assert builtin_deg == pytest.approx(math.degrees(plan.compare.worst_crb_rad), rel=1e-9)
    assert planned_deg <= builtin_deg
    # Within the common coverage every radar sees every scan: the bound is near sigma_az / sqrt(plots);
    # the extra unknowns (clock offsets, range biases) cost the rest, by geometry.
    assert SIGMA_AZIMUTH_DEG / math.sqrt(plots) <= planned_deg < 1.1 * SIGMA_AZIMUTH_DEG / math.sqrt(plots)


def test_time_to_target_follows_the_inverse_sqrt_law(planned):
    _, layout, plan = planned
    r = plan.route
    target_deg = math.degrees(plan.target_rad)
    law = r.duration_s * (P99_SIGMAS * r.worst_crb_rad / plan.target_rad) ** 2
    assert r.time_to_target_p99_s == pytest.approx(law)
    # A flight of several laps: the direct evaluation there meets the law within a few %.
    direct_deg, _ = _worst_bound(layout, plan.route.loop_en_m, r.time_to_target_p99_s * 10.0)
    assert direct_deg * P99_SIGMAS == pytest.approx(target_deg, rel=0.03)
    assert math.degrees(r.crb_at_target_p99_rad) == pytest.approx(direct_deg, rel=1e-9)
    # The shortest flight on this loop found by bisection meets the goal there.
    assert math.isfinite(r.flown_to_target_s)
    assert _worst_bound(layout, plan.route.loop_en_m, r.flown_to_target_s * 10.0)[0] <= target_deg


def test_without_extra_unknowns_geometry_does_not_matter(planned):
    path, layout, _ = planned
    e = evaluate_route(path, np.asarray(layout.waypoints_en_m), max_length_m=layout.route_length_m, fit=())
    # Ranges (1.2 m) fix the track far better than azimuths (1.4 deg = 24 m at 1 km): each plot's
    # azimuth gives the bias its full information, 1 / sigma_az^2.
    np.testing.assert_allclose(e.efficiency(np.full(len(e.plots), math.radians(SIGMA_AZIMUTH_DEG))), 1.0, atol=0.005)


def test_executor_gives_identical_results(tmp_path_factory):
    path, layout = _sites_csv(tmp_path_factory, "triangle")
    local = plan_route(path, max_length_m=4000.0)
    with concurrent.futures.ThreadPoolExecutor(2) as executor:
        remote = plan_route(path, max_length_m=4000.0, executor=executor)
    a, b = local.to_dict(), remote.to_dict()
    a["search"].pop("elapsed_s")
    b["search"].pop("elapsed_s")
    assert a == b
    np.testing.assert_array_equal(local.waypoints_en_m, remote.waypoints_en_m)


def test_geodetic_sites_give_lat_lon_waypoints(tmp_path):
    path = tmp_path / "sites.csv"
    path.write_text("radar,lat_deg,lon_deg,height_m\nA,54.3500,18.6000,10\nB,54.3500,18.6308,12\n"
                    "C,54.3656,18.6154,11\n")
    plan = plan_route(path, max_length_m=4000.0)
    out = tmp_path / "out"
    from fmcwnet.calibration import write_route

    written = write_route(out, plan, figure=False)
    assert [p.name for p in written] == ["route.csv", "route_plan.json"]
    with open(out / "route.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert list(rows[0]) == ["east_m", "north_m", "lat_deg", "lon_deg", "height_m"]
    lat = np.array([float(r["lat_deg"]) for r in rows])
    lon = np.array([float(r["lon_deg"]) for r in rows])
    en = np.array([[float(r["east_m"]), float(r["north_m"])] for r in rows])
    np.testing.assert_array_equal(en, plan.waypoints_en_m)
    # The drone flies at frame up = mean site up + 20 m; taken as one ellipsoidal height 10 m + up
    # (the origin's), the height is off by < d^2 / 2R (0.5 m at d = 2.5 km), which moves east/north
    # by < 0.5 m * d / R = 0.2 mm: the written lat/lon must map back within 1 mm.
    up = float(np.mean(np.asarray(read_sites(path).enu_m)[:, 2])) + plan.height_m
    enu, _ = _core.geodetic_to_enu(np.r_[54.35, lat], np.r_[18.6, lon], np.r_[10.0, np.full(lat.size, 10.0 + up)], 0)
    np.testing.assert_allclose(np.asarray(enu)[1:, :2], en, rtol=0, atol=1e-3)


def test_cli_writes_route_figure_and_prints_accuracy(tmp_path, run_cli):
    layout = _core.builtin_layout("square")
    sites = tmp_path / "sites.csv"
    write_sites(sites, list(layout.radar_ids), np.asarray(layout.site_enu_m), np.full(4, 0.8),
                np.radians([1.0, 1.2, 1.4, 0.8]))
    out = tmp_path / "plan"
    proc = run_cli("plan-route", "--sites", sites, "--max-length-m", 4000, "--compare", "square", "-o", out,
                   check=True)
    for name in ("route.csv", "route_plan.json", "route.png"):
        assert (out / name).stat().st_size > 0
    for text in ("R1", "R4", "crb_deg planned", "crb_deg square", "flight time 6 min 40 s",
                 "99 % within 0.1 deg", "the paper flies 10 min 40 s"):
        assert text in proc.stdout, (text, proc.stdout)
    header = (out / "route.csv").read_text().splitlines()[0]
    assert header == "east_m,north_m"


@pytest.mark.parametrize("args, field", [
    (["--max-length-m", "-5"], "--max-length-m"),
    (["--speed-mps", "0"], "--speed-mps"),
    (["--sigma-azimuth-deg", "nan"], "--sigma-azimuth-deg"),
    (["--min-radial-speed-mps", "12"], "--min-radial-speed-mps"),
    (["--fit", "clocks"], "--fit"),
    (["--compare", "hexagon"], "--compare"),
    (["--dask", "tcp://127.0.0.1:1", "--dask-timeout-s", "1"], "--dask"),
    # Every argument is checked before connecting to the scheduler (which would fail first).
    (["--max-length-m", "-5", "--dask", "tcp://127.0.0.1:1", "--dask-timeout-s", "1"], "--max-length-m"),
    (["--speed-mps", "0", "--dask", "tcp://127.0.0.1:1", "--dask-timeout-s", "1"], "--speed-mps"),
    (["--target-deg", "0", "--dask", "tcp://127.0.0.1:1", "--dask-timeout-s", "1"], "--target-deg"),
])
def test_cli_bad_arguments(tmp_path, run_cli, assert_one_line_error, args, field):
    sites = tmp_path / "sites.csv"
    write_sites(sites, ["R1", "R2", "R3"], np.asarray(_core.builtin_layout("triangle").site_enu_m))
    assert_one_line_error(run_cli("plan-route", "--sites", sites, *args), f"'{field}'")


def test_cli_bad_sites(tmp_path, run_cli, assert_one_line_error):
    one = tmp_path / "one.csv"
    one.write_text("radar,east_m,north_m,up_m\nR1,0,0,0\n")
    assert_one_line_error(run_cli("plan-route", "--sites", one), "one.csv", "'radar'", "at least 2 radars")
    assert_one_line_error(run_cli("plan-route", "--sites", tmp_path / "missing.csv"), "missing.csv", "not found")
    garbled = tmp_path / "garbled.csv"
    garbled.write_text("radar,east_m,north_m,up_m\nR1,0,0,0\nR2,abc,0,0\n")
    assert_one_line_error(run_cli("plan-route", "--sites", garbled), "garbled.csv", "row 3", "'east_m'")
