"""Batch calibration on a network wider than any radar's reach: 8 radars spread over 12 km, where
the friend drone is seen by one, two or three radars at a time. Every plot of the friend drone
counts (none dropped as outside the friend track), the stretches one radar sees alone carry the
trajectory, and every bias is recovered within 3 of its standard errors (truth: the simulated
biases)."""

import json

import numpy as np
import pytest

from fmcwnet.calibration import calibrate_batch, read_plots, read_sites, simulate_flight, write_flight

# Sites over 12 km, irregularly spaced: the gaps leave stretches of the route seen by one radar only.
SITES_EN_M = [(0.0, 0.0), (1500.0, 700.0), (3300.0, -500.0), (5000.0, 600.0), (7000.0, -300.0), (8500.0, 800.0),
              (10300.0, -400.0), (12000.0, 300.0)]
DETECTION_RANGE_M = 1600.0


def wide_layout(path):
    """An 8-radar layout over 12 km and a zigzag route along it, out and back."""
    radars = [{"radar": f"R{i + 1}", "east_m": e, "north_m": n, "up_m": 0.0, "scan_rate_hz": 1.0,
               "sigma_range_m": 1.0, "sigma_azimuth_deg": 1.0} for i, (e, n) in enumerate(SITES_EN_M)]
    east = np.arange(-300.0, 12301.0, 700.0)
    out = [[float(e), 250.0 if k % 2 else -250.0] for k, e in enumerate(east)]
    back = [[float(e), -n] for e, n in reversed(out[:-1])]
    doc = {"name": "wide", "radars": radars, "detection_range_m": DETECTION_RANGE_M,
           "route": {"waypoints_en_m": out + back, "speed_mps": 12.0, "height_m": 40.0}}
    path.write_text(json.dumps(doc))
    return path


def coverage(flight):
    """Per plot: how many radars have the drone within their detection range at that instant."""
    d = flight.data
    sites = np.asarray(flight.scenario.layout.site_enu_m)
    dist = np.linalg.norm(d["drone_enu_m"][:, None, :] - sites[None, :, :], axis=2)
    return np.count_nonzero(dist <= DETECTION_RANGE_M, axis=1)


def turn_times_s(flight):
    """Times at which the simulated drone turns (its inner waypoints): the polyline turns at once."""
    layout = flight.scenario.layout
    wp = np.asarray(layout.waypoints_en_m)
    return np.cumsum(np.linalg.norm(np.diff(wp, axis=0), axis=1))[:-1] / layout.speed_mps


@pytest.fixture(scope="module", params=[1, 2, 3])
def wide_flight(request, tmp_path_factory):
    tmp = tmp_path_factory.mktemp("wide")
    flight = simulate_flight(wide_layout(tmp / "wide.json"), request.param)
    write_flight(tmp, flight)
    sites = read_sites(tmp / "sites.csv")
    plots = read_plots(tmp / "plots.csv", sites)
    return flight, sites, plots, calibrate_batch(sites, plots)


def test_the_wide_network_has_stretches_seen_by_one_radar(wide_flight):
    flight = wide_flight[0]
    seen = coverage(flight)
    assert np.all(seen >= 1)
    assert np.mean(seen == 1) > 0.1 and np.mean(seen == 2) > 0.1  # partial coverage is the point of the case


def test_every_friend_plot_counts_and_biases_within_three_std(wide_flight):
    flight, sites, plots, result = wide_flight
    assert int(result.rejected_outside_track.sum()) == 0
    # The gate rejects only plots at the drone's instantaneous turns (the spline's motion prior
    # cannot follow a corner: a cubic B-spline with 1 s knots bends over +-2 s; the built-in
    # layouts show the same ~0.3 %), never for coverage.
    gated = plots.time_s[result.plot_status == 1]
    assert gated.size < 0.01 * len(plots)
    assert np.all(np.min(np.abs(gated[:, None] - turn_times_s(flight)[None, :]), axis=1) <= 2.0)
    err = np.remainder(result.bias_rad - np.asarray(flight.scenario.bias_rad) + np.pi, 2 * np.pi) - np.pi
    assert np.all(np.abs(err) < 3 * result.std_rad), (np.rad2deg(err), np.rad2deg(result.std_rad))


def test_lone_radar_plots_keep_the_trajectory(wide_flight):
    """Where one radar alone sees the drone, the fitted trajectory follows the truth to within one
    plot's cross-range error at the edge of the reach (1 deg at the detection range)."""
    flight, sites, plots, result = wide_flight
    lone = coverage(flight) == 1
    t = plots.time_s[lone] + np.nan_to_num(result.clock_offset_s)[plots.radar[lone]]
    fitted = np.asarray(result.core.trajectory_at(np.ascontiguousarray(t)))
    err = np.linalg.norm(fitted - flight.data["drone_enu_m"][lone, :2], axis=1)
    cross_m = np.deg2rad(1.0) * DETECTION_RANGE_M
    assert np.sqrt(np.mean(err ** 2)) < cross_m, np.sqrt(np.mean(err ** 2))
