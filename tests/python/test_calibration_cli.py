"""The calibration command line: every form, the output files, and every bad-input case."""

import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

from fmcwnet.calibration import simulate_flight, write_flight

SUMMARY_STATS = {"mean_deg", "std_deg", "best_deg", "worst_deg", "above_6deg_fraction"}


@pytest.fixture(scope="module")
def flight_dir(tmp_path_factory):
    """A simulated flight over the triangle (sites.csv, plots.csv, truth.json)."""
    d = tmp_path_factory.mktemp("flight")
    write_flight(d, simulate_flight("triangle", 3))
    return d


def _lines(path):
    return path.read_text().splitlines()


def _write(path, lines):
    path.write_text("\n".join(lines) + "\n")
    return path


def _edit_cell(src, dst, row, column, value):
    """Copy CSV ``src`` to ``dst`` with one cell (file row number, header = 1) replaced."""
    lines = _lines(src)
    header = lines[0].split(",")
    cells = lines[row - 1].split(",")
    cells[header.index(column)] = value
    lines[row - 1] = ",".join(cells)
    return _write(dst, lines)


# ---- the forms -------------------------------------------------------------------------------

def test_simulate_flight_writes_the_three_files(run_cli, tmp_path):
    proc = run_cli("simulate-flight", "--layout", "square", "--seed", "4", "-o", tmp_path / "out", check=True)
    for name in ("sites.csv", "plots.csv", "truth.json"):
        assert (tmp_path / "out" / name).is_file(), proc.stdout
    truth = json.loads((tmp_path / "out" / "truth.json").read_text())
    assert truth["layout"] == "square" and truth["seed"] == 4
    assert [r["radar"] for r in truth["radars"]] == ["R1", "R2", "R3", "R4"]
    for r in truth["radars"]:
        assert {"bias_deg", "sigma_range_m", "sigma_azimuth_deg", "scan_rate_hz", "scan_phase_s"} <= set(r)
        assert r["scan_rate_hz"] in (2.0, 1.0, 1.5, 0.5) and abs(r["bias_deg"]) <= 15
    assert truth["route"]["duration_s"] == pytest.approx(640, abs=1)
    assert _lines(tmp_path / "out" / "plots.csv")[0] == "time_s,radar,range_m,azimuth_deg"


def test_simulate_flight_is_seeded(run_cli, tmp_path):
    for k in (1, 2):
        run_cli("simulate-flight", "--layout", "triangle", "--seed", "8", "-o", tmp_path / str(k), check=True)
    assert (tmp_path / "1" / "plots.csv").read_bytes() == (tmp_path / "2" / "plots.csv").read_bytes()


def test_simulate_flight_from_a_layout_file(run_cli, data_dir, tmp_path):
    run_cli("simulate-flight", "--layout", data_dir / "layouts" / "triangle.json", "-o", tmp_path, check=True)
    assert json.loads((tmp_path / "truth.json").read_text())["layout"] == "triangle"


def test_calibrate_prints_and_writes_corrections(run_cli, flight_dir, tmp_path):
    # The paper's method (no longer the default): its schema, plus the batch method's crb_deg (null).
    out = tmp_path / "corrections.json"
    proc = run_cli("calibrate", flight_dir / "sites.csv", flight_dir / "plots.csv", "-o", out, "--method", "paper",
                   check=True)
    assert "correction_deg" in proc.stdout and "R1" in proc.stdout
    doc = json.loads(out.read_text())
    assert set(doc) == {"radars", "method", "epochs", "warnings"}
    assert doc["method"] == "paper" and doc["epochs"] > 100 and isinstance(doc["warnings"], list)
    truth = json.loads((flight_dir / "truth.json").read_text())
    for r, t in zip(doc["radars"], truth["radars"]):
        assert set(r) == {"radar", "bias_deg", "correction_deg", "std_deg", "epochs_used", "residual_rms_azimuth_deg",
                          "residual_rms_range_m"}
        assert r["radar"] == t["radar"]
        assert r["correction_deg"] == pytest.approx(-r["bias_deg"])
        # Assumed 5 deg elevation (paper default), noise: well inside 0.5 deg of the truth.
        assert abs(r["bias_deg"] - t["bias_deg"]) < 0.5


def test_calibrate_against_truth_with_the_report_figure(run_cli, flight_dir, tmp_path):
    png = tmp_path / "report.png"
    proc = run_cli("calibrate", flight_dir / "sites.csv", flight_dir / "plots.csv", "--truth",
                   flight_dir / "truth.json", "--plot", png, "--drone-height-m", "20", "--method", "paper", check=True)
    assert "true_bias_deg" in proc.stdout and "error_deg" in proc.stdout
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 20000


def test_calibrate_assumed_elevation_changes_the_distances(run_cli, flight_dir, tmp_path):
    a, b = tmp_path / "a.json", tmp_path / "b.json"
    run_cli("calibrate", flight_dir / "sites.csv", flight_dir / "plots.csv", "-o", a, check=True)
    run_cli("calibrate", flight_dir / "sites.csv", flight_dir / "plots.csv", "-o", b, "--assumed-elevation-deg", "1",
            check=True)
    bias_a = [r["bias_deg"] for r in json.loads(a.read_text())["radars"]]
    bias_b = [r["bias_deg"] for r in json.loads(b.read_text())["radars"]]
    assert bias_a != bias_b


def test_montecarlo_prints_tables_and_writes_summary_and_figures(run_cli, tmp_path):
    proc = run_cli("montecarlo", "--layout", "triangle", "--runs", "40", "--seed", "2", "--threads", "2",
                   "-o", tmp_path, check=True)
    for text in ("Mean value", "Standard deviation", "Best", "Worst", "before calibration", "got worse", "> 6 deg"):
        assert text in proc.stdout, text
    s = json.loads((tmp_path / "summary.json").read_text())
    assert {"layout", "runs", "elapsed_s", "radars"} <= set(s)
    assert s["layout"] == "triangle" and s["runs"] == 40 and s["elapsed_s"] > 0
    assert [r["radar"] for r in s["radars"]] == ["R1", "R2", "R3"]
    for r in s["radars"]:
        assert {"radar", "before", "after", "worse_fraction"} <= set(r)
        assert set(r["before"]) == SUMMARY_STATS and set(r["after"]) == SUMMARY_STATS
        assert 0 <= r["worse_fraction"] <= 1
        assert r["after"]["std_deg"] < r["before"]["std_deg"]
    for name in ("before", "after", "improvement", "deteriorated_initial", "improved_initial"):
        assert (tmp_path / f"{name}.png").stat().st_size > 10000, name


def test_montecarlo_is_deterministic_and_prints_without_output_dir(run_cli):
    a = run_cli("montecarlo", "--layout", "square", "--runs", "12", "--threads", "1", check=True).stdout
    b = run_cli("montecarlo", "--layout", "square", "--runs", "12", "--threads", "2", check=True).stdout
    strip = lambda text: [l for l in text.splitlines() if " runs in " not in l]  # noqa: E731,E741
    assert strip(a) == strip(b)


@pytest.mark.slow
@pytest.mark.parametrize("layout", ["triangle", "square"])
def test_the_full_paper_study(run_cli, tmp_path, layout):
    run_cli("montecarlo", "--layout", layout, "-o", tmp_path, check=True, timeout=1800)
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["runs"] == 95000
    for r in s["radars"]:
        assert r["after"]["std_deg"] <= 0.1
        assert r["before"]["std_deg"] == pytest.approx(30 / math.sqrt(12), rel=0.01)


# ---- bad input: exit 2, one line, naming file, row and field ---------------------------------

def _calibrate(run_cli, sites, plots, *extra):
    return run_cli("calibrate", sites, plots, *extra)


def test_missing_file(run_cli, assert_one_line_error, flight_dir, tmp_path):
    assert_one_line_error(_calibrate(run_cli, tmp_path / "nope.csv", flight_dir / "plots.csv"), "nope.csv",
                          "file not found")


def test_sites_missing_coordinate_columns(run_cli, assert_one_line_error, flight_dir, tmp_path):
    bad = _write(tmp_path / "sites.csv", ["radar,east_m,north_m", "R1,0,0", "R2,2000,0", "R3,1000,1732"])
    assert_one_line_error(_calibrate(run_cli, bad, flight_dir / "plots.csv"), "sites.csv", "row 1",
                          "lat_deg,lon_deg,height_m", "east_m,north_m,up_m")


def test_plots_missing_column(run_cli, assert_one_line_error, flight_dir, tmp_path):
    lines = [",".join(l.split(",")[:3]) for l in _lines(flight_dir / "plots.csv")]  # noqa: E741
    bad = _write(tmp_path / "plots.csv", lines)
    assert_one_line_error(_calibrate(run_cli, flight_dir / "sites.csv", bad), "plots.csv", "row 1", "azimuth_deg")


def test_non_numeric_value(run_cli, assert_one_line_error, flight_dir, tmp_path):
    bad = _edit_cell(flight_dir / "plots.csv", tmp_path / "plots.csv", 5, "range_m", "abc")
    assert_one_line_error(_calibrate(run_cli, flight_dir / "sites.csv", bad), "plots.csv", "row 5", "range_m", "abc")


@pytest.mark.parametrize("value", ["nan", "inf", "-inf"])
def test_non_finite_value(run_cli, assert_one_line_error, flight_dir, tmp_path, value):
    bad = _edit_cell(flight_dir / "sites.csv", tmp_path / "sites.csv", 3, "east_m", value)
    assert_one_line_error(_calibrate(run_cli, bad, flight_dir / "plots.csv"), "sites.csv", "row 3", "east_m",
                          "not finite")


def test_unknown_radar_in_plots(run_cli, assert_one_line_error, flight_dir, tmp_path):
    bad = _edit_cell(flight_dir / "plots.csv", tmp_path / "plots.csv", 7, "radar", "R9")
    assert_one_line_error(_calibrate(run_cli, flight_dir / "sites.csv", bad), "plots.csv", "row 7", "radar", "R9")


def test_fewer_than_two_radars(run_cli, assert_one_line_error, flight_dir, tmp_path):
    bad = _write(tmp_path / "sites.csv", _lines(flight_dir / "sites.csv")[:2])
    assert_one_line_error(_calibrate(run_cli, bad, flight_dir / "plots.csv"), "sites.csv", "radar",
                          "at least 2 radars")


def test_duplicate_radar_id(run_cli, assert_one_line_error, flight_dir, tmp_path):
    bad = _edit_cell(flight_dir / "sites.csv", tmp_path / "sites.csv", 4, "radar", "R1")
    assert_one_line_error(_calibrate(run_cli, bad, flight_dir / "plots.csv"), "sites.csv", "row 4", "radar",
                          "duplicate radar id 'R1'")


@pytest.mark.parametrize("name,lines", [("empty.csv", []), ("header_only.csv", ["radar,east_m,north_m,up_m"])])
def test_empty_sites_file(run_cli, assert_one_line_error, flight_dir, tmp_path, name, lines):
    bad = tmp_path / name
    bad.write_text("\n".join(lines))
    assert_one_line_error(_calibrate(run_cli, bad, flight_dir / "plots.csv"), name)


def test_empty_plots_file(run_cli, assert_one_line_error, flight_dir, tmp_path):
    bad = tmp_path / "plots.csv"
    bad.write_text("")
    assert_one_line_error(_calibrate(run_cli, flight_dir / "sites.csv", bad), "plots.csv", "empty file")


def test_no_common_epochs(run_cli, assert_one_line_error, flight_dir, tmp_path):
    # Each radar sees the drone in its own time window only.
    lines = _lines(flight_dir / "plots.csv")
    header = lines[0].split(",")
    t, r = header.index("time_s"), header.index("radar")
    out = [lines[0]]
    for line in lines[1:]:
        cells = line.split(",")
        k = int(cells[r][1:]) - 1
        if 200 * k <= float(cells[t]) < 200 * k + 150:
            out.append(line)
    bad = _write(tmp_path / "plots.csv", out)
    assert_one_line_error(_calibrate(run_cli, flight_dir / "sites.csv", bad, "--method", "paper"), "plots.csv",
                          "no common epochs")
    assert_one_line_error(_calibrate(run_cli, flight_dir / "sites.csv", bad), "plots.csv", "too few epochs")


@pytest.mark.parametrize("value", ["0", "-12.5"])
def test_non_positive_range(run_cli, assert_one_line_error, flight_dir, tmp_path, value):
    bad = _edit_cell(flight_dir / "plots.csv", tmp_path / "plots.csv", 9, "range_m", value)
    assert_one_line_error(_calibrate(run_cli, flight_dir / "sites.csv", bad), "plots.csv", "row 9", "range_m", "> 0")


def test_azimuth_out_of_range(run_cli, assert_one_line_error, flight_dir, tmp_path):
    bad = _edit_cell(flight_dir / "plots.csv", tmp_path / "plots.csv", 6, "azimuth_deg", "400")
    assert_one_line_error(_calibrate(run_cli, flight_dir / "sites.csv", bad), "plots.csv", "row 6", "azimuth_deg")


@pytest.mark.parametrize("value", ["90", "-95"])
def test_elevation_out_of_range(run_cli, assert_one_line_error, flight_dir, tmp_path, value):
    lines = _lines(flight_dir / "plots.csv")
    lines = [lines[0] + ",elevation_deg"] + [l + ",1.0" for l in lines[1:]]  # noqa: E741
    src = _write(tmp_path / "with_elevation.csv", lines)
    bad = _edit_cell(src, tmp_path / "plots.csv", 11, "elevation_deg", value)
    assert_one_line_error(_calibrate(run_cli, flight_dir / "sites.csv", bad), "plots.csv", "row 11", "elevation_deg")


def test_two_plots_of_one_radar_at_one_time(run_cli, assert_one_line_error, flight_dir, tmp_path):
    # The paper's method (the batch solve takes them: two targets in one scan; the gate decides).
    lines = _lines(flight_dir / "plots.csv")
    bad = _write(tmp_path / "plots.csv", lines + [lines[4]])
    err = assert_one_line_error(_calibrate(run_cli, flight_dir / "sites.csv", bad, "--method", "paper"), "plots.csv",
                                "time_s",
                                "repeats", f"row {len(lines) + 1}")
    assert "plot " not in err  # file rows, not the core's 0-based indices


def test_drone_height_above_a_range(run_cli, assert_one_line_error, flight_dir, tmp_path):
    # As high above the (up 0) sites as the longest plot range (still plausible for the datum check,
    # which refuses only heights beyond the highest site + the longest range): every other slant
    # range is shorter than the height difference.
    from fmcwnet.files import read_csv_columns

    height = str(math.floor(float(np.max(read_csv_columns(flight_dir / "plots.csv", ["range_m"])["range_m"]))))
    err = assert_one_line_error(_calibrate(run_cli, flight_dir / "sites.csv", flight_dir / "plots.csv",
                                           "--drone-height-m", height, "--method", "paper"), "plots.csv", "row ",
                                "range_m")
    assert "drone" in err
    # The batch solve: no plot fits a drone that high.
    assert_one_line_error(_calibrate(run_cli, flight_dir / "sites.csv", flight_dir / "plots.csv",
                                     "--drone-height-m", height), "plots.csv", "cannot calibrate")


def test_bad_assumed_elevation(run_cli, assert_one_line_error, flight_dir):
    assert_one_line_error(_calibrate(run_cli, flight_dir / "sites.csv", flight_dir / "plots.csv",
                                     "--assumed-elevation-deg", "95"), "--assumed-elevation-deg")


def test_elevation_and_height_are_exclusive(run_cli, assert_one_line_error, flight_dir):
    assert_one_line_error(_calibrate(run_cli, flight_dir / "sites.csv", flight_dir / "plots.csv",
                                     "--assumed-elevation-deg", "5", "--drone-height-m", "20"), "not allowed with")


def test_output_never_overwrites_an_input(run_cli, assert_one_line_error, flight_dir, tmp_path):
    plots = tmp_path / "plots.csv"
    plots.write_bytes((flight_dir / "plots.csv").read_bytes())
    before = plots.read_bytes()
    assert_one_line_error(_calibrate(run_cli, flight_dir / "sites.csv", plots, "-o", plots), "overwrite")
    assert_one_line_error(_calibrate(run_cli, flight_dir / "sites.csv", plots, "--plot", plots), "overwrite")
    assert plots.read_bytes() == before


def test_bad_sigma_in_sites(run_cli, assert_one_line_error, flight_dir, tmp_path):
    bad = _edit_cell(flight_dir / "sites.csv", tmp_path / "sites.csv", 2, "sigma_range_m", "-1")
    assert_one_line_error(_calibrate(run_cli, bad, flight_dir / "plots.csv"), "sites.csv", "row 2", "sigma_range_m")


def test_bad_latitude(run_cli, assert_one_line_error, flight_dir, tmp_path):
    bad = _write(tmp_path / "sites.csv", ["radar,lat_deg,lon_deg,height_m", "R1,54.3,18.6,10", "R2,95,18.6,10",
                                          "R3,54.31,18.62,10"])
    assert_one_line_error(_calibrate(run_cli, bad, flight_dir / "plots.csv"), "sites.csv", "row 3", "lat_deg")


def test_bad_truth_file(run_cli, assert_one_line_error, flight_dir, tmp_path):
    truth = tmp_path / "truth.json"
    truth.write_text('{"radars": [{"radar": "R1", "bias_deg": 1.0}]}')
    assert_one_line_error(_calibrate(run_cli, flight_dir / "sites.csv", flight_dir / "plots.csv", "--truth", truth),
                          "truth.json", "R2")


@pytest.mark.parametrize("edit,field", [
    (lambda d: d.pop("route"), "route"),
    (lambda d: d["radars"][1].pop("north_m"), "radars[1].north_m"),
    (lambda d: d["radars"][0].update(scan_rate_hz=0), "radars[0].scan_rate_hz"),
    (lambda d: d["route"].update(waypoints_en_m=[[0, 0]]), "route.waypoints_en_m"),
    (lambda d: d["route"].update(speed_mps="fast"), "route.speed_mps"),
])
def test_bad_layout_file(run_cli, assert_one_line_error, data_dir, tmp_path, edit, field):
    doc = json.loads((data_dir / "layouts" / "triangle.json").read_text())
    edit(doc)
    bad = tmp_path / "layout.json"
    bad.write_text(json.dumps(doc))
    assert_one_line_error(run_cli("simulate-flight", "--layout", bad, "-o", tmp_path / "out"), "layout.json", field)


def test_unknown_layout(run_cli, assert_one_line_error, tmp_path):
    assert_one_line_error(run_cli("simulate-flight", "--layout", "hexagon", "-o", tmp_path), "hexagon")
    assert_one_line_error(run_cli("montecarlo", "--layout", "hexagon", "--runs", "2"), "hexagon")


@pytest.mark.parametrize("args,field", [(["--runs", "0"], "--runs"), (["--threads", "-1"], "--threads"),
                                        (["--seed", "-3"], "--seed"), (["--runs", "many"], "--runs")])
def test_bad_montecarlo_options(run_cli, assert_one_line_error, args, field):
    assert_one_line_error(run_cli("montecarlo", "--layout", "triangle", *args), field)


def test_negative_seed_for_simulate_flight(run_cli, assert_one_line_error, tmp_path):
    assert_one_line_error(run_cli("simulate-flight", "--layout", "triangle", "--seed", "-1", "-o", tmp_path), "--seed")


def test_every_plot_row_is_checked(flight_dir):
    # A row far down the file is still named (not only the first rows).
    from fmcwnet import InputError
    from fmcwnet.calibration import read_plots, read_sites

    sites = read_sites(flight_dir / "sites.csv")
    lines = _lines(flight_dir / "plots.csv")
    last = len(lines)
    bad = _edit_cell(flight_dir / "plots.csv", flight_dir.parent / "last_row_bad.csv", last, "azimuth_deg", "x")
    with pytest.raises(InputError) as exc:
        read_plots(bad, sites)
    assert exc.value.row == last and exc.value.field == "azimuth_deg"
    assert np.isfinite(read_plots(flight_dir / "plots.csv", sites).azimuth_rad).all()


def test_radar_without_plots_is_reported_not_guessed(run_cli, tmp_path):
    # Square network, R3's plots removed: R3 gets no correction (null) and a warning; the rest
    # still calibrate from the epochs of three radars.
    write_flight(tmp_path, simulate_flight("square", 6))
    lines = _lines(tmp_path / "plots.csv")
    _write(tmp_path / "plots.csv", [l for l in lines if ",R3," not in l])  # noqa: E741
    truth = json.loads((tmp_path / "truth.json").read_text())
    for method, count in (("paper", "epochs_used"), ("batch", "plots_used")):
        out = tmp_path / f"{method}.json"
        proc = run_cli("calibrate", tmp_path / "sites.csv", tmp_path / "plots.csv", "-o", out, "--plot",
                       tmp_path / f"{method}.png", "--method", method, check=True)
        assert "warning: radar R3" in proc.stdout
        doc = json.loads(out.read_text())
        r3 = doc["radars"][2]
        assert r3["radar"] == "R3" and r3["bias_deg"] is None and r3[count] == 0 and r3["std_deg"] is None
        assert any("R3" in w for w in doc["warnings"])
        for r, t in zip(doc["radars"], truth["radars"]):
            if r["radar"] != "R3":
                assert abs(r["bias_deg"] - t["bias_deg"]) < 0.5


def test_routes_figure(tmp_path):
    # The command of docs/calibration.md that draws docs/figures/routes.png.
    out = tmp_path / "routes.png"
    proc = subprocess.run([sys.executable, "-W", "error", "-m", "fmcwnet.calibration.plotting", "routes", str(out)],
                          capture_output=True, text=True, env=dict(os.environ, MPLBACKEND="Agg"))
    assert proc.returncode == 0, proc.stderr
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
