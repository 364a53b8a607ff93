"""Calibration bindings and Python API against independent truth (Nowak 2019).

Truth: simulated flights with known biases; the numpy reference of the printed equations
(fmcwnet.calibration.reference); closed-form geodesy.
"""

import json
import math

import numpy as np
import pytest

from fmcwnet import _core
from fmcwnet.calibration.flight import flight_area_heading_deg
from fmcwnet.calibration import (Plots, Sites, calibrate, draw_scenario, load_layout, make_options, read_plots,
                                 read_sites, simulate_flight, write_flight)
from fmcwnet.calibration.reference import reference_calibrate, reference_solve_epoch

WGS84_A = 6378137.0


def _scenario(name="triangle", rate_hz=1.0, sigma_range_m=0.0, sigma_azimuth_deg=0.0, bias_deg=(5.1, -10.3, 14.5),
              phase_s=0.25, layout=None):
    layout = layout or _core.builtin_layout(name)
    n = len(layout.radar_ids)
    full = lambda v: np.broadcast_to(np.asarray(v, dtype=float), (n,)).copy()  # noqa: E731
    return _core.FlightScenario(layout, full(rate_hz), full(sigma_range_m), np.deg2rad(full(sigma_azimuth_deg)),
                                np.deg2rad(np.asarray(bias_deg[:n], dtype=float)), full(phase_s))


def _tables(layout, data, site_north_offset=None, elevation=None):
    n = len(layout.radar_ids)
    sites = Sites(radar=list(layout.radar_ids), enu_m=np.asarray(layout.site_enu_m),
                  north_offset_rad=np.zeros(n) if site_north_offset is None else site_north_offset,
                  sigma_range_m=np.full(n, np.nan), sigma_azimuth_rad=np.full(n, np.nan))
    p = data["time_s"].size
    plots = Plots(time_s=data["time_s"], radar=data["radar"].astype(np.int64), range_m=data["range_m"],
                  azimuth_rad=data["azimuth_rad"], elevation_rad=np.full(p, np.nan) if elevation is None else elevation)
    return sites, plots


def _wrap(a):
    return np.remainder(np.asarray(a) + np.pi, 2 * np.pi) - np.pi


@pytest.mark.parametrize("name", ["triangle", "square"])
def test_noise_free_flight_gives_the_exact_bias(name):
    # Same scan times for all radars (no interpolation), known drone height (exact eq. 5), tight
    # iteration: the only error left is floating point.
    sc = _scenario(name, bias_deg=(5.1, -10.3, 14.5, -2.0))
    data = _core.simulate_flight(sc, 7)
    sites, plots = _tables(sc.layout, data)
    opt = make_options(drone_height_m=sc.layout.height_m)
    opt.convergence_m = 1e-9
    r = calibrate(sites, plots, options=opt)
    assert r.epochs > 500
    np.testing.assert_allclose(_wrap(r.bias_rad - sc.bias_rad), 0.0, atol=1e-9)
    np.testing.assert_allclose(r.correction_rad, -r.bias_rad)
    # The paper's 1 m stopping rule: the last step leaves a position error ~ step^2 / D << 1 mm,
    # i.e. < 1e-6 rad of azimuth at the ~300 m closest approach.
    paper = calibrate(sites, plots, drone_height_m=sc.layout.height_m)
    np.testing.assert_allclose(_wrap(paper.bias_rad - sc.bias_rad), 0.0, atol=1e-6)


def test_bias_across_plus_minus_180_is_exact():
    sc = _scenario(bias_deg=(179.5, -179.5, 180.0))
    data = _core.simulate_flight(sc, 3)
    sites, plots = _tables(sc.layout, data)
    r = calibrate(sites, plots, drone_height_m=sc.layout.height_m)
    np.testing.assert_allclose(_wrap(r.bias_rad - sc.bias_rad), 0.0, atol=1e-6)
    assert np.all(np.abs(r.bias_rad) > np.deg2rad(179))


@pytest.mark.parametrize("seed", [11, 12])
def test_noisy_flight_within_3_sigma_of_sigma_over_sqrt_m(seed):
    # No interpolation (common scan times): epochs are independent. The per-epoch error is the
    # azimuth noise plus the position error over the distance; that term is at most
    # 2 sigma_range / D_min (HDOP <= 2 on these routes) -> sigma_eff bounds the spread.
    sigma_r, sigma_a = 1.0, 1.0
    sc = _scenario(rate_hz=1.0, sigma_range_m=sigma_r, sigma_azimuth_deg=sigma_a, bias_deg=(-7.0, 3.0, 12.0))
    data = _core.simulate_flight(sc, seed)
    sites, plots = _tables(sc.layout, data)
    r = calibrate(sites, plots, drone_height_m=sc.layout.height_m)
    d_min = np.min(data["true_range_m"])
    sigma_eff = math.hypot(math.radians(sigma_a), 2 * sigma_r / d_min)
    bound = 3 * sigma_eff / np.sqrt(r.epochs_used)
    err = np.abs(_wrap(r.bias_rad - sc.bias_rad))
    assert np.all(err < bound), (np.rad2deg(err), np.rad2deg(bound))
    # The reported standard error estimates the same quantity.
    np.testing.assert_allclose(r.std_rad, math.radians(sigma_a) / np.sqrt(r.epochs_used), rtol=0.15)


@pytest.mark.parametrize("name,seed", [("triangle", 21), ("square", 22)])
def test_core_matches_the_numpy_reference_of_the_printed_equations(name, seed):
    # The paper's scenario: different scan rates and phases (interpolation, eq. 25), assumed 5 deg
    # elevation, noise. Same epochs; the reference solves the full 2n x (n+2) system of eq. (19).
    layout, sensors = load_layout(name)
    sc = draw_scenario(layout, seed, sensors)
    data = _core.simulate_flight(sc, seed)
    sites, plots = _tables(layout, data)
    r = calibrate(sites, plots)
    members = np.isfinite(r.epoch_bias_rad)
    ref = reference_calibrate(sites.enu_m, sites.north_offset_rad, plots.time_s, plots.radar, plots.range_m,
                              plots.azimuth_rad, r.epoch_time_s, members)
    np.testing.assert_allclose(_wrap(ref.epoch_bias_rad[members] - r.epoch_bias_rad[members]), 0.0, atol=1e-10)
    np.testing.assert_allclose(ref.drone_en_m, r.drone_en_m, atol=1e-6)
    np.testing.assert_array_equal(ref.iterations, r.epoch_iterations)
    np.testing.assert_allclose(_wrap(ref.bias_rad - r.bias_rad), 0.0, atol=1e-12)


def test_reference_epoch_solver_recovers_an_exact_epoch():
    site = np.array([[0.0, 0.0], [2000.0, 0.0], [1000.0, 1732.05]])
    drone = np.array([900.0, 500.0])
    bias = np.deg2rad([4.0, -9.0, 13.0])
    rel = drone - site
    dist = np.hypot(rel[:, 0], rel[:, 1])
    az = np.arctan2(rel[:, 0], rel[:, 1]) + bias
    p, delta, it = reference_solve_epoch(site, dist, az, convergence_m=1e-9)
    np.testing.assert_allclose(p, drone, atol=1e-6)
    np.testing.assert_allclose(delta, bias, atol=1e-12)


def test_two_radars_calibrate():
    # Any number of radars >= 2: with 2, every epoch needs both (min_radars lowered to 2).
    lay = _core.builtin_layout("triangle")
    two = _core.Layout("pair", list(lay.radar_ids[:2]), np.asarray(lay.site_enu_m)[:2], np.asarray(lay.waypoints_en_m))
    sc = _scenario(layout=two, bias_deg=(6.0, -4.0))
    data = _core.simulate_flight(sc, 5)
    sites, plots = _tables(two, data)
    r = calibrate(sites, plots, drone_height_m=two.height_m)
    np.testing.assert_allclose(_wrap(r.bias_rad - sc.bias_rad), 0.0, atol=1e-6)


def test_measured_elevation_is_used():
    sc = _scenario(bias_deg=(2.0, -3.0, 4.0))
    data = _core.simulate_flight(sc, 8)
    enu = np.asarray(sc.layout.site_enu_m)
    elev = np.arcsin((sc.layout.height_m - enu[data["radar"], 2]) / data["true_range_m"])
    sites, plots = _tables(sc.layout, data, elevation=elev)
    r = calibrate(sites, plots)  # the measured elevation replaces the assumed 5 deg
    np.testing.assert_allclose(_wrap(r.bias_rad - sc.bias_rad), 0.0, atol=1e-6)
    np.testing.assert_allclose(_wrap(r.epoch_bias_rad - sc.bias_rad), 0.0, atol=1e-5)
    # With the assumed 5 deg (true: 1-4 deg) every distance is ~0.4 % short: per-epoch errors of
    # ~D * 0.004 / D_baseline ~ 1e-3 rad, which the symmetric route averages out of the bias.
    assumed = calibrate(*_tables(sc.layout, data))
    assert np.nanmax(np.abs(_wrap(assumed.epoch_bias_rad - sc.bias_rad))) > 1e-3


def test_apply_corrections_is_eq_24():
    sc = _scenario()
    data = _core.simulate_flight(sc, 2)
    sites, plots = _tables(sc.layout, data)
    r = calibrate(sites, plots, drone_height_m=sc.layout.height_m)
    from fmcwnet.calibration import apply_corrections

    corrected = apply_corrections(plots, r)
    np.testing.assert_allclose(_wrap(corrected - data["true_azimuth_rad"]), 0.0, atol=1e-6)


def test_geodetic_to_enu_against_spherical_geometry():
    lat0, lon0 = 60.0, 18.0
    dlat, dlon = 0.02, 0.04
    enu, north = _core.geodetic_to_enu(np.array([lat0, lat0 + dlat, lat0]), np.array([lon0, lon0, lon0 + dlon]),
                                       np.array([10.0, 10.0, 10.0]), 0)
    enu = np.asarray(enu)
    # Radii of curvature of WGS84 at lat0 (meridian M, prime vertical N).
    e2 = 6.69437999014e-3
    s = math.sin(math.radians(lat0))
    n_rad = WGS84_A / math.sqrt(1 - e2 * s * s)
    m_rad = n_rad * (1 - e2) / (1 - e2 * s * s)
    assert enu[0] == pytest.approx([0, 0, 0], abs=1e-9)
    assert enu[1, 1] == pytest.approx(m_rad * math.radians(dlat), rel=1e-3)
    assert enu[2, 0] == pytest.approx(n_rad * math.cos(math.radians(lat0)) * math.radians(dlon), rel=1e-3)
    # Meridian convergence: about dlon * sin(lat), positive east of the origin's meridian
    # (north there points slightly west... in the frame: azimuth of the site's north).
    assert abs(north[2]) == pytest.approx(math.radians(dlon) * s, rel=1e-2)
    assert north[0] == pytest.approx(0.0, abs=1e-12) and north[1] == pytest.approx(0.0, abs=1e-9)


def test_geodetic_sites_account_for_meridian_convergence(tmp_path):
    # Sites given by lat/lon at 60 deg N; each radar measures from true north at its own site.
    lat = np.array([60.0, 60.0, 60.0155])
    lon = np.array([18.0, 18.036, 18.018])
    h = np.zeros(3)
    enu, north = (np.asarray(x) for x in _core.geodetic_to_enu(lat, lon, h, 0))
    centre = enu[:, :2].mean(axis=0)
    tri = _core.builtin_layout("triangle")
    offset = centre - np.asarray(tri.site_enu_m)[:, :2].mean(axis=0)
    layout = _core.Layout("geo", ["A", "B", "C"], enu, np.asarray(tri.waypoints_en_m) + offset)
    bias = np.deg2rad([3.0, -6.0, 9.0])
    # The simulator measures from the frame's north; a radar at the site measures from its own
    # north, i.e. bias_true = bias_frame + north_offset.
    sc = _scenario(layout=layout, bias_deg=np.rad2deg(bias))
    data = _core.simulate_flight(sc, 4)
    rows = "".join(f"{r},{float(a)!r},{float(o)!r},0\n" for r, a, o in zip("ABC", lat, lon))
    (tmp_path / "sites.csv").write_text("radar,lat_deg,lon_deg,height_m\n" + rows)
    from fmcwnet.calibration.io import write_plots

    write_plots(tmp_path / "plots.csv", ["A", "B", "C"], data["time_s"], data["radar"], data["range_m"],
                data["azimuth_rad"])
    sites = read_sites(tmp_path / "sites.csv")
    assert sites.geodetic
    np.testing.assert_allclose(sites.north_offset_rad, north)
    assert np.max(np.abs(north)) > np.deg2rad(0.02)
    plots = read_plots(tmp_path / "plots.csv", sites)
    # Drone height in the geodetic datum: 20 m in the frame is 20 m + the earth's drop under the
    # frame (d^2 / 2R <= 0.3 m here); its effect on eq. (5) is < 0.02 m, i.e. < 1e-4 rad.
    r = calibrate(sites, plots, drone_height_m=layout.height_m)
    err = _wrap(r.bias_rad - (bias + north))
    assert np.max(np.abs(err)) < np.max(np.abs(north)) / 10, np.rad2deg(err)


@pytest.mark.parametrize("name", ["triangle", "square"])
def test_builtin_layouts_equal_their_json_files(data_dir, name):
    builtin = _core.builtin_layout(name)
    from_file, sensors = load_layout(data_dir / "layouts" / f"{name}.json")
    # The files add each radar's set-up heading toward the flight area (for sector radars only).
    toward = flight_area_heading_deg(builtin)
    assert [set(s) for s in sensors] == [{"heading_deg"}] * len(builtin.radar_ids)
    np.testing.assert_allclose([s["heading_deg"] for s in sensors], toward, atol=0.05)
    assert list(from_file.radar_ids) == list(builtin.radar_ids)
    np.testing.assert_array_equal(np.asarray(from_file.site_enu_m), np.asarray(builtin.site_enu_m))
    np.testing.assert_array_equal(np.asarray(from_file.waypoints_en_m), np.asarray(builtin.waypoints_en_m))
    assert (from_file.speed_mps, from_file.height_m, from_file.detection_range_m) == \
        (builtin.speed_mps, builtin.height_m, builtin.detection_range_m)


@pytest.mark.parametrize("name,duration", [("triangle", 670.0), ("square", 640.0)])
def test_routes_have_the_papers_flight_times(name, duration):
    lay = _core.builtin_layout(name)
    assert lay.duration_s == pytest.approx(duration, abs=1.0)
    assert lay.route_length_m == pytest.approx(10.0 * duration, abs=10.0)


def test_simulated_flight_round_trips_through_the_files(tmp_path):
    flight = simulate_flight("triangle", 5)
    write_flight(tmp_path, flight)
    sites = read_sites(tmp_path / "sites.csv")
    plots = read_plots(tmp_path / "plots.csv", sites)
    np.testing.assert_array_equal(plots.time_s, flight.data["time_s"])
    np.testing.assert_array_equal(plots.range_m, flight.data["range_m"])
    np.testing.assert_allclose(_wrap(plots.azimuth_rad - flight.data["azimuth_rad"]), 0.0, atol=1e-13)
    np.testing.assert_allclose(sites.sigma_range_m, flight.scenario.sigma_range_m)
    truth = json.loads((tmp_path / "truth.json").read_text())
    assert [r["radar"] for r in truth["radars"]] == sites.radar
    np.testing.assert_allclose([r["bias_deg"] for r in truth["radars"]], np.rad2deg(flight.scenario.bias_rad))
    assert truth["route"]["waypoints_en_m"] == np.asarray(flight.scenario.layout.waypoints_en_m).tolist()


def test_paper_sets_are_drawn_for_unspecified_sensors():
    lay = _core.builtin_layout("square")
    sc = draw_scenario(lay, 3, [{"bias_deg": 1.5}, {}, {}, {"scan_rate_hz": 0.25}])
    assert math.degrees(sc.bias_rad[0]) == pytest.approx(1.5)
    assert sc.scan_rate_hz[3] == 0.25
    assert set(np.asarray(sc.scan_rate_hz)[:3]) <= {2.0, 1.0, 1.5, 0.5}
    assert set(np.round(np.rad2deg(sc.sigma_azimuth_rad), 9)) <= {0.8, 1.0, 1.2, 1.4}
    assert np.all(np.abs(np.rad2deg(sc.bias_rad)) <= 15.0)


def test_montecarlo_is_deterministic_across_threads():
    a = _core.montecarlo("triangle", 24, 9, 1)
    b = _core.montecarlo("triangle", 24, 9, 2)
    np.testing.assert_array_equal(np.asarray(a.before_rad), np.asarray(b.before_rad))
    np.testing.assert_array_equal(np.asarray(a.after_rad), np.asarray(b.after_rad))
    before = np.asarray(a.before_rad)
    assert before.shape == (24, 3) and np.all(np.abs(before) <= np.deg2rad(15))


def test_montecarlo_after_error_is_small():
    # Under the paper's own error model the method does far better than its Table 1 (3.4 deg):
    # the per-epoch noise (<= 1.4 deg) averages over hundreds of epochs.
    r = _core.montecarlo("square", 60, 4, 0)
    after = np.asarray(r.after_rad)
    assert np.all(np.isfinite(after))
    assert np.std(np.rad2deg(after)) < 0.2
