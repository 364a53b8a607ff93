"""Calibration guards: outputs refused before any work and without partial outputs, the eq. (5)
mode's default unknowns, the drone height's datum check, the route's ellipsoidal height column and
non-positive sigmas in the sites file."""

import csv
import json
import math

import numpy as np
import pytest

from fmcwnet import InputError, _core
from fmcwnet.calibration import (calibrate, calibrate_batch, make_batch_options, plan_route, read_plots, read_sites,
                                 simulate_flight, write_flight, write_route, write_sites)
from fmcwnet.calibration.batch_solve import RANGE_BIAS_EQ5_WARNING
from fmcwnet.calibration.montecarlo import paper_study

UNREACHABLE = ["--dask", "tcp://127.0.0.1:1", "--dask-timeout-s", "1"]


@pytest.fixture(scope="module")
def flight(tmp_path_factory):
    d = tmp_path_factory.mktemp("flight")
    write_flight(d, simulate_flight("triangle", 2))
    return d


# ---- outputs: refused up front, naming the flag, nothing written ------------------------------

def test_montecarlo_output_is_checked_before_connecting(run_cli, assert_one_line_error, tmp_path):
    afile = tmp_path / "afile"
    afile.write_text("x")
    # The scheduler is unreachable: an error naming -o (not --dask) shows the check came first.
    err = assert_one_line_error(run_cli("montecarlo", "--layout", "triangle", "--runs", "2", "-o", afile,
                                        *UNREACHABLE, timeout=60), "'-o'", "existing file")
    assert "dask" not in err.lower()
    out = tmp_path / "out"
    (out / "summary.json").mkdir(parents=True)
    for faults in ([], ["--faults", "none"]):
        err = assert_one_line_error(run_cli("montecarlo", "--layout", "triangle", "--runs", "2", *faults, "-o", out,
                                            *UNREACHABLE, timeout=60), "summary.json", "'-o'", "directory")
        assert "dask" not in err.lower()
    assert sorted(p.name for p in out.iterdir()) == ["summary.json"]  # no figure written


def test_plan_route_output_is_checked_before_connecting(run_cli, assert_one_line_error, tmp_path):
    sites = tmp_path / "sites.csv"
    write_sites(sites, ["R1", "R2", "R3"], np.asarray(_core.builtin_layout("triangle").site_enu_m))
    out = tmp_path / "plan"
    (out / "route.png").mkdir(parents=True)
    assert_one_line_error(run_cli("plan-route", "--sites", sites, "-o", out, *UNREACHABLE, timeout=60),
                          "route.png", "'-o'", "directory")
    assert_one_line_error(run_cli("plan-route", "--sites", sites, "-o", sites, *UNREACHABLE, timeout=60),
                          "'-o'", "existing file")
    assert sorted(p.name for p in out.iterdir()) == ["route.png"]


@pytest.mark.parametrize("flag", ["-o", "--plot"])
def test_calibrate_refuses_a_directory_as_output_and_writes_nothing(run_cli, assert_one_line_error, flight,
                                                                   tmp_path, flag):
    adir = tmp_path / "adir"
    adir.mkdir()
    other = {"-o": "--plot", "--plot": "-o"}[flag]
    fresh = tmp_path / "new" / "sub" / ("report.png" if other == "--plot" else "c.json")
    err = assert_one_line_error(run_cli("calibrate", flight / "sites.csv", flight / "plots.csv", flag, adir,
                                        other, fresh), f"'{flag}'", "directory")
    assert str(adir) in err
    assert not (tmp_path / "new").exists() and not any(adir.iterdir())


# ---- eq. (5) mode: range biases not fitted by default ----------------------------------------

def test_assumed_elevation_mode_fits_clock_only_by_default(flight):
    sites = read_sites(flight / "sites.csv")
    plots = read_plots(flight / "plots.csv", sites)
    assert not np.any(np.isfinite(plots.elevation_rad))  # 2D radars: eq. (5) applies to every plot
    e = math.radians(5.0)
    o = make_batch_options(sites, assumed_elevation_rad=e)
    assert o.estimate_clock_offset and not o.estimate_range_bias
    assert make_batch_options(sites).estimate_range_bias  # the other modes keep both
    r = calibrate_batch(sites, plots, assumed_elevation_rad=e)
    assert r.fit == ("clock",) and np.all(np.isnan(r.range_bias_m))
    assert RANGE_BIAS_EQ5_WARNING not in r.warnings
    asked = calibrate_batch(sites, plots, assumed_elevation_rad=e, fit=("clock", "range-bias"))
    assert asked.fit == ("clock", "range-bias") and RANGE_BIAS_EQ5_WARNING in asked.warnings
    assert RANGE_BIAS_EQ5_WARNING in asked.to_dict()["warnings"]
    assert RANGE_BIAS_EQ5_WARNING not in calibrate_batch(sites, plots).warnings


# ---- --drone-height-m in the sites' datum -----------------------------------------------------

def _geodetic_sites(path, radar, height_m):
    rows = [f"{r},{54.35 + 0.01 * k},{18.65 + 0.02 * (k % 2)},{height_m + k}" for k, r in enumerate(radar)]
    path.write_text("radar,lat_deg,lon_deg,height_m\n" + "\n".join(rows) + "\n")
    return path


@pytest.mark.parametrize("method", ["batch", "paper"])
def test_height_above_ground_with_geodetic_sites_is_refused(run_cli, assert_one_line_error, flight, tmp_path,
                                                            method):
    radar = read_sites(flight / "sites.csv").radar
    sites = _geodetic_sites(tmp_path / "geo.csv", radar, 300.0)  # ellipsoidal heights 300-302 m
    assert_one_line_error(run_cli("calibrate", sites, flight / "plots.csv", "--method", method,
                                  "--drone-height-m", "20"), "'--drone-height-m'", "vertical datum", "ellipsoidal")


def test_drone_height_plausibility_bounds(flight):
    sites = read_sites(flight / "sites.csv")
    plots = read_plots(flight / "plots.csv", sites)
    low, high = float(np.min(sites.enu_m[:, 2])), float(np.max(sites.enu_m[:, 2]))
    reach = float(np.max(plots.range_m))
    for h in (low - 100.5, high + reach + 1.0):
        for solve in (calibrate, calibrate_batch):
            with pytest.raises(InputError, match="--drone-height-m.*up coordinate"):
                solve(sites, plots, drone_height_m=h)
    truth = json.loads((flight / "truth.json").read_text())
    h = truth.get("drone_height_m", truth.get("route", {}).get("height_m"))
    r = calibrate_batch(sites, plots, drone_height_m=float(h))  # the true height passes the check
    assert r.height_mode == "fixed"


# ---- plan-route: the height to fly; --height-m > 0 ---------------------------------------------

@pytest.mark.parametrize("value", ["0", "-5"])
def test_plan_route_height_must_be_positive(run_cli, assert_one_line_error, tmp_path, value):
    sites = tmp_path / "sites.csv"
    write_sites(sites, ["R1", "R2", "R3"], np.asarray(_core.builtin_layout("triangle").site_enu_m))
    assert_one_line_error(run_cli("plan-route", "--sites", sites, "--height-m", value), "'--height-m'", "> 0")


def test_geodetic_route_csv_gives_the_ellipsoidal_height(tmp_path):
    path = tmp_path / "sites.csv"
    path.write_text("radar,lat_deg,lon_deg,height_m\nA,54.3500,18.6000,10\nB,54.3500,18.6308,12\n"
                    "C,54.3656,18.6154,11\n")
    plan = plan_route(path, max_length_m=4000.0)
    write_route(tmp_path / "out", plan, figure=False)
    with open(tmp_path / "out" / "route.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert list(rows[0]) == ["east_m", "north_m", "lat_deg", "lon_deg", "height_m"]
    geo = np.array([[float(r[k]) for k in ("lat_deg", "lon_deg", "height_m")] for r in rows])
    # Mapped back to the frame (origin A), every waypoint is at frame up = mean site up + 20 m, to 1 mm.
    enu, _ = _core.geodetic_to_enu(np.r_[54.35, geo[:, 0]], np.r_[18.6, geo[:, 1]], np.r_[10.0, geo[:, 2]], 0)
    up = float(np.mean(np.asarray(read_sites(path).enu_m)[:, 2])) + 20.0
    np.testing.assert_allclose(np.asarray(enu)[1:, 2], up, rtol=0, atol=1e-3)
    assert np.all((geo[:, 2] > 10.0 + 20.0) & (geo[:, 2] < 11.0 + 20.0 + 1.0))  # ~31 m + d^2/2R (< 0.5 m)


# ---- sigmas in the sites file must be positive -------------------------------------------------

@pytest.mark.parametrize("field, value", [("sigma_range_m", "0"), ("sigma_azimuth_deg", "0"),
                                          ("sigma_azimuth_deg", "-1")])
def test_non_positive_sigma_is_refused(run_cli, assert_one_line_error, tmp_path, field, value):
    path = tmp_path / "sites.csv"
    cells = {"sigma_range_m": ["1.0", "1.0", "1.0"], "sigma_azimuth_deg": ["1.0", "1.0", "1.0"]}
    cells[field][1] = value
    lines = [f"R{k + 1},{e},{n},0,{cells['sigma_range_m'][k]},{cells['sigma_azimuth_deg'][k]}"
             for k, (e, n) in enumerate([(0, 0), (1000, 0), (500, 800)])]
    path.write_text("radar,east_m,north_m,up_m,sigma_range_m,sigma_azimuth_deg\n" + "\n".join(lines) + "\n")
    with pytest.raises(InputError, match=rf"sites.csv: row 3, field '{field}': must be positive"):
        read_sites(path)
    # plan-route used to replace it silently by the default noise.
    assert_one_line_error(run_cli("plan-route", "--sites", path), "sites.csv", "row 3", f"'{field}'", "positive")


# ---- the chunked studies' counts: one check, naming the CLI flag -----------------------------

def test_study_counts_are_checked_in_one_place():
    with pytest.raises(InputError, match=r"runs \(--runs\).*>= 1"):
        paper_study("triangle", 0)
    with pytest.raises(InputError, match=r"threads \(--threads\).*0 = all cores"):
        paper_study("triangle", 2, threads=-1)
