"""The batch calibration from Python and the command line: the binding on a simulated
flight with a known clock offset, `calibrate` (batch by default) against the truth, the drone GNSS
track (absolute clock offsets), and bad input. Tolerances: 4 standard errors of each estimate."""

import json
import math

import numpy as np
import pytest

from fmcwnet import _core
from fmcwnet.calibration import (BatchCalibration, calibrate_batch, parse_fit, read_drone_track, read_plots,
                                 read_sites, simulate_flight, write_flight, write_plots, write_sites)

ORIGIN = (54.35, 18.65, 10.0)  # lat_deg, lon_deg, height_m of R1 (the frame origin) in the geodetic tests
CLOCK_OFFSET_S = 0.3  # injected into R2's time stamps: radar time = true time - offset


def _flight_files(tmp_path, layout="triangle", seed=3):
    write_flight(tmp_path, simulate_flight(layout, seed))
    return tmp_path / "sites.csv", tmp_path / "plots.csv", json.loads((tmp_path / "truth.json").read_text())


# ---- (a) the binding ------------------------------------------------------------------------

def test_binding_recovers_biases_and_clock_offsets_within_their_errors():
    flight = simulate_flight("triangle", 5)
    layout, d = flight.scenario.layout, flight.data
    f = _core.apply_faults(layout, d["time_s"], d["radar"], d["range_m"], d["azimuth_rad"], d["drone_enu_m"],
                           "clock", 11)
    offsets = np.asarray(f["clock_offset_s"])
    assert np.all(np.abs(offsets) > 0)
    enu = np.asarray(layout.site_enu_m)
    sigma_r, sigma_a = np.asarray(flight.scenario.sigma_range_m), np.asarray(flight.scenario.sigma_azimuth_rad)
    o = _core.BatchOptions()
    o.estimate_clock_offset = True
    r = _core.calibrate_batch(enu, np.zeros(3), f["time_s"], f["radar"], f["range_m"], f["azimuth_rad"], None,
                              sigma_r, sigma_a, o).radar_columns()
    err = np.remainder(r["bias_rad"] - np.asarray(flight.scenario.bias_rad) + np.pi, 2 * np.pi) - np.pi
    assert np.all(np.abs(err) < 4 * r["std_rad"]), (np.rad2deg(err), np.rad2deg(r["std_rad"]))
    # Clock offsets relative to radar 0, each within 4 of its standard errors.
    clock_err = r["clock_offset_s"] - (offsets - offsets[0])
    assert clock_err[0] == 0.0
    assert np.all(np.abs(clock_err[1:]) < 4 * r["clock_offset_std_s"][1:]), clock_err
    # The standard errors are the bound: at the estimate, and at the truth (_core.batch_crb).
    np.testing.assert_allclose(r["std_rad"], r["crb_rad"], rtol=0.05)
    t = np.arange(0.0, layout.duration_s + 0.5, 0.5)
    bound = _core.batch_crb(enu, np.zeros(3), sigma_r, sigma_a, f["true_time_s"], f["radar"], t, layout.drone_enu_at(t), o)
    np.testing.assert_allclose(r["std_rad"], bound["bias_rad"], rtol=0.05)


def test_python_api_names_radars_and_counts_plots(tmp_path):
    sites_csv, plots_csv, truth = _flight_files(tmp_path)
    sites = read_sites(sites_csv)
    plots = read_plots(plots_csv, sites)
    result = calibrate_batch(sites, plots, fit=())
    assert isinstance(result, BatchCalibration) and result.method == "batch" and result.fit == ()
    assert result.radar == ["R1", "R2", "R3"]
    assert np.array_equal(result.plots, np.bincount(plots.radar, minlength=3))
    assert np.array_equal(result.plots_used + result.rejected_gate + result.rejected_outside_track, result.plots)
    assert result.height_mode == "estimated" and abs(result.drone_height_m - 20.0) < 4 * result.drone_height_std_m
    bias = np.deg2rad([r["bias_deg"] for r in truth["radars"]])
    assert np.all(np.abs(result.bias_rad - bias) < 4 * result.std_rad)
    with pytest.raises(ValueError, match="not both"):
        calibrate_batch(sites, plots, options=_core.BatchOptions(), fit=("clock",))


def test_parse_fit():
    assert parse_fit("clock,range-bias") == ("clock", "range-bias")
    assert parse_fit("range-bias, clock") == ("clock", "range-bias")
    assert parse_fit("none") == ()
    with pytest.raises(ValueError, match="--fit"):
        parse_fit("clock,height")


# ---- (b) the command line: batch by default, paper on request --------------------------------

def test_calibrate_defaults_to_batch_and_writes_std_and_crb(run_cli, tmp_path):
    run_cli("simulate-flight", "--layout", "square", "--seed", "2", "-o", tmp_path, check=True)
    out, png = tmp_path / "corrections.json", tmp_path / "report.png"
    proc = run_cli("calibrate", tmp_path / "sites.csv", tmp_path / "plots.csv", "-o", out, "--truth",
                   tmp_path / "truth.json", "--plot", png, check=True)
    for text in ("crb_deg", "error/std", "rejected", "relative to radar R1", "drone height"):
        assert text in proc.stdout, text
    doc = json.loads(out.read_text())
    assert doc["method"] == "batch" and doc["fit"] == ["clock", "range-bias"] and doc["clock_reference"] == "R1"
    assert {"warnings", "drone_height_m", "drone_height_std_m", "chi2", "chi2_dof", "height"} <= set(doc)
    truth = json.loads((tmp_path / "truth.json").read_text())
    for r, t in zip(doc["radars"], truth["radars"]):
        assert r["radar"] == t["radar"]
        assert {"bias_deg", "correction_deg", "std_deg", "crb_deg", "clock_offset_s", "clock_offset_std_s",
                "range_bias_m", "range_bias_std_m", "sigma_range_m", "sigma_azimuth_deg", "sigma_estimated", "plots",
                "plots_used", "rejected_gate", "rejected_outside_track"} <= set(r)
        assert r["correction_deg"] == pytest.approx(-r["bias_deg"])
        assert r["std_deg"] == pytest.approx(r["crb_deg"], rel=0.05)
        assert abs(r["bias_deg"] - t["bias_deg"]) < 4 * r["std_deg"], (r, t)
        # The sites file gives the noise: used as given.
        assert not r["sigma_estimated"] and r["sigma_range_m"] == pytest.approx(t["sigma_range_m"])
        # No clock offset or range bias in this flight: both found zero within their errors.
        assert abs(r["range_bias_m"]) < 4 * r["range_bias_std_m"]
        assert r["clock_offset_s"] == 0.0 or abs(r["clock_offset_s"]) < 4 * r["clock_offset_std_s"]
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 20000


def test_paper_method_keeps_its_schema_and_shares_the_common_keys(run_cli, tmp_path):
    sites, plots, _ = _flight_files(tmp_path)
    docs = {}
    for method in ("paper", "batch"):
        run_cli("calibrate", sites, plots, "--method", method, "-o", tmp_path / f"{method}.json", check=True)
        docs[method] = json.loads((tmp_path / f"{method}.json").read_text())
    assert set(docs["paper"]) == {"radars", "method", "epochs", "warnings"} and docs["paper"]["method"] == "paper"
    common = {"radar", "bias_deg", "correction_deg", "std_deg", "residual_rms_azimuth_deg", "residual_rms_range_m"}
    for p, b in zip(docs["paper"]["radars"], docs["batch"]["radars"]):
        assert set(p) == common | {"epochs_used"}
        assert common <= set(b) and b["crb_deg"] > 0
        assert abs(p["bias_deg"] - b["bias_deg"]) < 4 * math.hypot(p["std_deg"], b["std_deg"])


def test_fit_none_and_noise_estimated_when_the_sites_do_not_give_it(run_cli, tmp_path):
    sites, plots, truth = _flight_files(tmp_path)
    bare = tmp_path / "bare_sites.csv"
    bare.write_text("\n".join(",".join(line.split(",")[:4]) for line in sites.read_text().splitlines()) + "\n")
    out = tmp_path / "c.json"
    proc = run_cli("calibrate", bare, plots, "--fit", "none", "-o", out, check=True)
    assert "noise estimated from the residuals" in proc.stdout and "clock_offset_s" not in proc.stdout
    doc = json.loads(out.read_text())
    assert doc["fit"] == [] and doc["clock_reference"] is None
    for r, t in zip(doc["radars"], truth["radars"]):
        assert r["sigma_estimated"] and r["clock_offset_s"] is None and r["range_bias_m"] is None
        # Robust scale of >= 335 residuals: relative standard error <= 6.4 %, so 25 % is 4 of them.
        # (The range noise of a 0.5 Hz radar comes out low, by 10-30 %: its few ranges are partly
        # absorbed by the trajectory; docs/calibration.md, "Command line".)
        assert r["sigma_azimuth_deg"] == pytest.approx(t["sigma_azimuth_deg"], rel=0.25)
        if t["scan_rate_hz"] >= 1.0:
            assert r["sigma_range_m"] == pytest.approx(t["sigma_range_m"], rel=0.25)
        assert abs(r["bias_deg"] - t["bias_deg"]) < 4 * r["std_deg"]


# ---- (c) the drone's GNSS track: absolute clock offsets ---------------------------------------

def _enu_to_geodetic(enu, origin=ORIGIN):
    """Invert _core.geodetic_to_enu around ``origin`` by fixed-point iteration (metres -> degrees
    on a sphere as the step; converges to well below a millimetre)."""
    enu = np.atleast_2d(np.asarray(enu, dtype=float))
    lat = np.full(len(enu), origin[0])
    lon = np.full(len(enu), origin[1])
    h = np.full(len(enu), origin[2])
    for _ in range(8):
        got, _ = _core.geodetic_to_enu(np.r_[origin[0], lat], np.r_[origin[1], lon], np.r_[origin[2], h], 0)
        d = enu - np.asarray(got)[1:]
        lat = lat + np.degrees(d[:, 1] / 6.371e6)
        lon = lon + np.degrees(d[:, 0] / (6.371e6 * np.cos(np.radians(lat))))
        h = h + d[:, 2]
    return lat, lon, h


def _geodetic_flight(tmp_path):
    """The example network in lat/lon, plots with R2's clock late by CLOCK_OFFSET_S, and the
    drone's GNSS log (1 Hz, 0.5 m noise per axis) from the true route."""
    flight = simulate_flight("triangle", 7)
    layout, d = flight.scenario.layout, flight.data
    ids = list(layout.radar_ids)
    lat, lon, h = _enu_to_geodetic(layout.site_enu_m)
    sites_csv = tmp_path / "sites.csv"
    sites_csv.write_text("radar,lat_deg,lon_deg,height_m,sigma_range_m,sigma_azimuth_deg\n" + "".join(
        f"{r},{float(a)!r},{float(o)!r},{float(x)!r},{float(sr)!r},{math.degrees(sa)!r}\n" for r, a, o, x, sr, sa in
        zip(ids, lat, lon, h, flight.scenario.sigma_range_m, flight.scenario.sigma_azimuth_rad)))
    sites = read_sites(sites_csv)
    np.testing.assert_allclose(sites.enu_m, layout.site_enu_m, atol=1e-3)
    # Each radar measures from true north at its own site: remove the meridian convergence the
    # simulator (frame north) does not know of.
    azimuth = d["azimuth_rad"] - sites.north_offset_rad[d["radar"]]
    stamps = d["time_s"] - np.where(d["radar"] == 1, CLOCK_OFFSET_S, 0.0)
    plots_csv = write_plots(tmp_path / "plots.csv", ids, stamps, d["radar"], d["range_m"], azimuth)
    t = np.arange(0.0, layout.duration_s + 1.0, 1.0)
    truth_enu = layout.drone_enu_at(t) + np.random.default_rng(7).normal(0.0, 0.5, (t.size, 3))
    glat, glon, gh = _enu_to_geodetic(truth_enu)
    track_csv = tmp_path / "gnss.csv"
    track_csv.write_text("time_s,lat_deg,lon_deg,height_m\n" + "".join(
        f"{float(a)!r},{float(b)!r},{float(c)!r},{float(e)!r}\n" for a, b, c, e in zip(t, glat, glon, gh)))
    return sites_csv, plots_csv, track_csv, np.asarray(flight.scenario.bias_rad), truth_enu


def test_drone_track_gives_absolute_clock_offsets(run_cli, tmp_path):
    sites_csv, plots_csv, track_csv, bias, truth_enu = _geodetic_flight(tmp_path)
    sites = read_sites(sites_csv)
    track = read_drone_track(track_csv, sites)
    np.testing.assert_allclose(track.enu_m, truth_enu, atol=1e-3)  # the same frame as the sites
    out = tmp_path / "c.json"
    proc = run_cli("calibrate", sites_csv, plots_csv, "--drone-track", track_csv, "-o", out, check=True)
    assert "absolute, against the drone track" in proc.stdout
    doc = json.loads(out.read_text())
    assert doc["clock_reference"] == "drone track"
    for i, r in enumerate(doc["radars"]):
        true_offset = CLOCK_OFFSET_S if r["radar"] == "R2" else 0.0
        assert abs(r["clock_offset_s"] - true_offset) < 4 * r["clock_offset_std_s"], r
        assert r["clock_offset_std_s"] > 0
        assert abs(r["bias_deg"] - math.degrees(bias[i])) < 4 * r["std_deg"], r
    # Drone height: ellipsoidal, about the origin's 10 m + 20 m of the route.
    assert abs(doc["drone_height_m"] - (ORIGIN[2] + 20.0)) < 1.0


def test_drone_track_in_enu_for_enu_sites(tmp_path):
    sites_csv, _, _ = _flight_files(tmp_path)
    sites = read_sites(sites_csv)
    (tmp_path / "gnss.csv").write_text("time_s,east_m,north_m,up_m\n0,1000,500,20\n1,1005,500,20\n")
    track = read_drone_track(tmp_path / "gnss.csv", sites)
    assert np.array_equal(track.enu_m, [[1000, 500, 20], [1005, 500, 20]]) and list(track.time_s) == [0, 1]


# ---- (d) bad input: exit 2, one line naming file, row and field --------------------------------

@pytest.fixture(scope="module")
def enu_flight(tmp_path_factory):
    d = tmp_path_factory.mktemp("batch_flight")
    write_flight(d, simulate_flight("triangle", 3))
    return d


GOOD_TRACK = ["time_s,east_m,north_m,up_m", "0,1000,500,20", "1,1005,500,20", "2,1010,500,20"]


@pytest.mark.parametrize("lines,must", [
    (["time_s,east_m,north_m", "0,1,2", "1,2,3"], ["row 1", "east_m,north_m,up_m"]),
    (["east_m,north_m,up_m", "1,2,3", "2,3,4"], ["row 1", "time_s"]),
    (GOOD_TRACK[:3] + ["1,1010,500,20"], ["row 4", "field 'time_s'", "must increase"]),
    (GOOD_TRACK[:2] + ["1,nan,500,20"], ["row 3", "field 'east_m'", "not finite"]),
    (GOOD_TRACK[:2], ["at least 2 rows"]),
    (["time_s,lat_deg,lon_deg,height_m", "0,54.3,18.6,30", "1,54.3,18.6,30"], ["row 1", "east_m,north_m,up_m"]),
])
def test_bad_drone_track(run_cli, assert_one_line_error, enu_flight, tmp_path, lines, must):
    bad = tmp_path / "gnss.csv"
    bad.write_text("\n".join(lines) + "\n")
    assert_one_line_error(run_cli("calibrate", enu_flight / "sites.csv", enu_flight / "plots.csv", "--drone-track",
                                  bad), "gnss.csv", *must)


def test_bad_geodetic_drone_track(tmp_path):
    from fmcwnet import InputError

    sites_csv = tmp_path / "sites.csv"
    sites_csv.write_text("radar,lat_deg,lon_deg,height_m\nR1,54.3,18.6,10\nR2,54.3,18.63,10\n")
    sites = read_sites(sites_csv)
    bad = tmp_path / "gnss.csv"
    bad.write_text("time_s,lat_deg,lon_deg,height_m\n0,54.3,18.6,30\n1,91,18.6,30\n")
    with pytest.raises(InputError) as exc:
        read_drone_track(bad, sites)
    assert exc.value.row == 3 and exc.value.field == "lat_deg" and "gnss.csv" in str(exc.value)


def test_site_prior_covers_surveyed_site_errors(run_cli, tmp_path):
    """Reported sites off by 1.5 m: with --site-sigma-m the fitted offsets and the biases are within
    4 of their standard errors, and the standard errors grow over the exact-site ones."""
    sites_csv, plots_csv, truth = _flight_files(tmp_path, "square", 8)
    sites = read_sites(sites_csv)
    offset = np.array([[1.5, -1.5], [-1.5, 1.5], [1.5, 1.5], [-1.5, -1.5]])  # true - reported
    reported = sites.enu_m.copy()
    reported[:, :2] -= offset
    write_sites(tmp_path / "reported.csv", sites.radar, reported, sites.sigma_range_m, sites.sigma_azimuth_rad)
    outs = {}
    for name, extra in (("exact", []), ("prior", ["--site-sigma-m", "1.5"])):
        run_cli("calibrate", tmp_path / "reported.csv", plots_csv, "-o", tmp_path / f"{name}.json", *extra, check=True)
        outs[name] = json.loads((tmp_path / f"{name}.json").read_text())["radars"]
    for i, (a, b) in enumerate(zip(outs["exact"], outs["prior"])):
        assert b["std_deg"] > a["std_deg"]
        err = b["bias_deg"] - truth["radars"][i]["bias_deg"]
        assert abs(err) < 4 * b["std_deg"], (i, err, b["std_deg"])
        for k, axis in enumerate(("east", "north")):
            assert abs(b["site_offset_m"][k] - offset[i, k]) < 4 * b["site_offset_std_m"][k], (i, axis, b["site_offset_m"])
        assert a["site_offset_m"] == [None, None]


@pytest.mark.parametrize("args,field", [
    (["--method", "paper", "--drone-track", "gnss.csv"], "--drone-track"),
    (["--method", "paper", "--fit", "clock"], "--fit"),
    (["--method", "paper", "--site-sigma-m", "0.5"], "--site-sigma-m"),
    (["--site-sigma-m", "-1"], "--site-sigma-m"),
    (["--site-sigma-m", "nan"], "--site-sigma-m"),
    (["--fit", "clock,height"], "--fit"),
    (["--fit", ""], "--fit"),
])
def test_batch_only_options_and_bad_fit(run_cli, assert_one_line_error, enu_flight, args, field):
    err = assert_one_line_error(run_cli("calibrate", enu_flight / "sites.csv", enu_flight / "plots.csv", *args), field)
    assert "Traceback" not in err


def test_method_choices(run_cli, enu_flight):
    proc = run_cli("calibrate", enu_flight / "sites.csv", enu_flight / "plots.csv", "--method", "magic")
    assert proc.returncode == 2 and "--method" in proc.stderr and len(proc.stderr.strip().splitlines()) == 1


def test_zero_sigma_in_sites_names_the_row(run_cli, assert_one_line_error, enu_flight, tmp_path):
    lines = (enu_flight / "sites.csv").read_text().splitlines()
    cells = lines[2].split(",")
    cells[lines[0].split(",").index("sigma_range_m")] = "0"
    lines[2] = ",".join(cells)
    bad = tmp_path / "sites.csv"
    bad.write_text("\n".join(lines) + "\n")
    assert_one_line_error(run_cli("calibrate", bad, enu_flight / "plots.csv"), "sites.csv", "row 3",
                          "field 'sigma_range_m'", "positive")
