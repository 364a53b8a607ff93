"""Property tests (hypothesis): geodesy round trips, angle wrapping, reader round trips and the
invariances of calibration -- rotating the whole network, shifting time or reordering the plots
leaves the corrections unchanged (the truth here is the symmetry itself, not a stored number)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fmcwnet import _core
from fmcwnet.calibration.flight import draw_scenario
from fmcwnet.calibration.io import read_plots, read_sites, write_plots, write_sites

FAST = settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
finite = st.floats(allow_nan=False, allow_infinity=False)


# ---- geodesy -----------------------------------------------------------------------------------

@FAST
@given(lat=st.floats(-80, 80), lon=st.floats(-179.9, 179.9), h=st.floats(-100, 3000),
       offsets=st.lists(st.tuples(st.floats(-20e3, 20e3), st.floats(-20e3, 20e3), st.floats(-50, 500)),
                        min_size=1, max_size=4))
def test_geodetic_enu_round_trip(lat, lon, h, offsets):
    enu = np.array(offsets, dtype=float)
    geo = np.asarray(_core.enu_to_geodetic(lat, lon, h, enu))
    lats = np.concatenate([[lat], geo[:, 0]])
    lons = np.concatenate([[lon], geo[:, 1]])
    hs = np.concatenate([[h], geo[:, 2]])
    back, north = _core.geodetic_to_enu(lats, lons, hs, 0)
    np.testing.assert_allclose(np.asarray(back)[1:], enu, atol=1e-6)
    assert abs(np.asarray(north)[0]) < 1e-12  # the origin's north is the frame's north


wrap = _core.wrap_angle  # the one angle wrap

# ---- angle wrapping ------------------------------------------------------------------------------

@FAST
@given(a=st.floats(-1e6, 1e6), k=st.integers(-1000, 1000))
def test_wrap_is_periodic_and_in_range(a, k):
    w = float(wrap(a))
    assert -math.pi < w <= math.pi  # the one wrap, onto (-pi, pi] (docs/conventions.md)
    assert abs(wrap(w - wrap(a + 2 * math.pi * k))) < 1e-6  # the same angle (float rounding of 2 pi k)
    assert math.isclose(math.cos(w), math.cos(a), abs_tol=1e-9) and math.isclose(math.sin(w), math.sin(a),
                                                                                   abs_tol=1e-9)


@FAST
@given(a=st.lists(st.floats(-50, 50), min_size=1, max_size=20))
def test_corrections_use_the_one_wrap(a):
    a = np.asarray(a)
    core = np.asarray(_core.apply_corrections(a, np.zeros(a.size, dtype=np.int64), np.zeros(1)))
    np.testing.assert_allclose(np.cos(core - wrap(a)), 1.0, atol=1e-12)
    assert np.all((core >= -math.pi) & (core <= math.pi))


# ---- reader round trips --------------------------------------------------------------------------

ids = st.lists(st.text(alphabet="ABCDEFGHJKLMNPRSTUVWXYZ0123456789", min_size=1, max_size=6), min_size=2,
               max_size=5, unique=True)


@FAST
@given(radar=ids, data=st.data())
def test_sites_and_plots_round_trip(tmp_path_factory, radar, data):
    folder = tmp_path_factory.mktemp("rt")
    n = len(radar)
    enu = np.array(data.draw(st.lists(st.tuples(st.floats(-5e4, 5e4), st.floats(-5e4, 5e4), st.floats(-100, 1000)),
                                      min_size=n, max_size=n)))
    sr = np.array(data.draw(st.lists(st.floats(0.01, 50), min_size=n, max_size=n)))
    sa = np.radians(data.draw(st.lists(st.floats(0.01, 5), min_size=n, max_size=n)))
    write_sites(folder / "sites.csv", radar, enu, sr, sa)
    sites = read_sites(folder / "sites.csv")
    assert sites.radar == radar
    np.testing.assert_array_equal(sites.enu_m, enu)
    np.testing.assert_allclose(sites.sigma_range_m, sr, rtol=0)
    np.testing.assert_allclose(sites.sigma_azimuth_rad, sa, rtol=1e-15)
    p = data.draw(st.integers(1, 30))
    t = np.array(data.draw(st.lists(st.floats(-1e5, 1e5), min_size=p, max_size=p)))
    which = np.array(data.draw(st.lists(st.integers(0, n - 1), min_size=p, max_size=p)), dtype=np.int64)
    rng = np.array(data.draw(st.lists(st.floats(0.5, 2e4), min_size=p, max_size=p)))
    az = np.radians(data.draw(st.lists(st.floats(0, 359.99), min_size=p, max_size=p)))
    write_plots(folder / "plots.csv", radar, t, which, rng, az)
    plots = read_plots(folder / "plots.csv", sites)
    np.testing.assert_array_equal(plots.time_s, t)
    np.testing.assert_array_equal(plots.radar, which)
    np.testing.assert_array_equal(plots.range_m, rng)
    np.testing.assert_allclose(np.cos(plots.azimuth_rad - az), 1.0, atol=1e-14)


# ---- calibration invariances ---------------------------------------------------------------------

def _flight(seed: int):
    layout = _core.builtin_layout("triangle")
    d = _core.simulate_flight(draw_scenario(layout, seed), seed)
    return layout, {k: np.asarray(v) for k, v in d.items()}


def _paper(enu, d):
    r = _core.calibrate(enu, np.zeros(len(enu)), d["time_s"], d["radar"].astype(np.int64), d["range_m"],
                        d["azimuth_rad"])
    return r.radar_columns()["correction_rad"]


def _batch(enu, d):
    r = _core.calibrate_batch(enu, np.zeros(len(enu)), d["time_s"], d["radar"].astype(np.int64), d["range_m"],
                              d["azimuth_rad"])
    return np.array([x.correction_rad for x in r.radars])


@pytest.fixture(scope="module")
def flight():
    return _flight(5)


@settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(theta=st.floats(-math.pi, math.pi))
def test_rotating_the_whole_network_keeps_the_corrections(flight, theta):
    layout, d = flight
    enu = np.asarray(layout.site_enu_m)
    c, s = math.cos(theta), math.sin(theta)
    # A rotation by theta clockwise seen from above (azimuths are clockwise from north): every
    # true bearing grows by theta, so every measured azimuth does too.
    rot = np.array([[c, s, 0], [-s, c, 0], [0, 0, 1]])
    moved = dict(d, azimuth_rad=d["azimuth_rad"] + theta)
    np.testing.assert_allclose(np.cos(_paper(enu @ rot.T, moved) - _paper(enu, d)), 1.0, atol=1e-12)


@settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(shift=st.floats(-1e5, 1e5))
def test_shifting_time_keeps_the_corrections(flight, shift):
    layout, d = flight
    enu = np.asarray(layout.site_enu_m)
    moved = dict(d, time_s=d["time_s"] + shift)
    np.testing.assert_allclose(_paper(enu, moved), _paper(enu, d), atol=1e-8)


@settings(max_examples=5, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(seed=st.integers(0, 2**32 - 1))
def test_reordering_the_plots_keeps_the_corrections(flight, seed):
    layout, d = flight
    enu = np.asarray(layout.site_enu_m)
    order = np.random.default_rng(seed).permutation(d["time_s"].size)
    shuffled = {k: (v[order] if np.ndim(v) == 1 and v.size == order.size else v) for k, v in d.items()}
    np.testing.assert_allclose(_paper(enu, shuffled), _paper(enu, d), atol=1e-12)
    np.testing.assert_allclose(_batch(enu, shuffled), _batch(enu, d), atol=1e-9)
