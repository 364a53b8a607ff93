"""The malformed-input suite: one test per case of each class of the hostile-user review
(docs/reliability.md counts them). Every case must end in exit 2 with one line naming the file,
row or field -- or, for the paper method's failed assumptions, in a warning -- never in lost
data, a partial file, a traceback, a hang, or a silent wrong number."""

from __future__ import annotations

import json
import os
import struct
from pathlib import Path

import numpy as np
import pytest

from fmcwnet import InputError, _core
from fmcwnet.calibration.io import read_plots, read_sites
from fmcwnet.outputs import atomic_write, write_json

DATA = Path(__file__).resolve().parents[2] / "data"
SMALL_RADAR = DATA / "radars" / "small.json"

SITES = "radar,east_m,north_m,up_m\nR1,0,0,0\nR2,2000,0,0\nR3,1000,1732,0\n"
PLOTS = ("time_s,radar,range_m,azimuth_deg\n"
         "0.0,R1,1200,45\n0.0,R2,1300,300\n0.0,R3,1100,180\n")


@pytest.fixture
def flight(tmp_path, run_cli):
    out = tmp_path / "flight"
    run_cli("simulate-flight", "--layout", "triangle", "--seed", "3", "-o", out, check=True)
    return out


def _write(path: Path, text: str, encoding: str = "utf-8") -> Path:
    path.write_bytes(text.encode(encoding))
    return path


# ---- 1. data destroyed ------------------------------------------------------------------------

def test_output_hard_link_of_an_input_is_refused(tmp_path, flight, run_cli, assert_one_line_error):
    sites = flight / "sites.csv"
    link = tmp_path / "link.csv"
    os.link(sites, link)
    before = sites.read_bytes()
    proc = run_cli("calibrate", sites, flight / "plots.csv", "-o", link)
    assert_one_line_error(proc, "link.csv", "-o", "same file")
    assert sites.read_bytes() == before


def test_output_symlink_to_an_input_is_refused(tmp_path, flight, run_cli, assert_one_line_error):
    link = tmp_path / "link.csv"
    link.symlink_to(flight / "plots.csv")
    proc = run_cli("calibrate", flight / "sites.csv", flight / "plots.csv", "--plot", link.with_suffix(".png"),
                   "-o", link)
    assert_one_line_error(proc, "-o", "same file")


def test_np_save_suffix_cannot_overwrite_the_radar(tmp_path, run_cli, assert_one_line_error):
    radar = tmp_path / "R.npy"
    radar.write_bytes(SMALL_RADAR.read_bytes())  # a RADAR.json named R.npy
    before = radar.read_bytes()
    proc = run_cli("simulate-frame", "--radar", radar, "--target", "100,0,0", "-o", tmp_path / "R")
    assert_one_line_error(proc, "R.npy", "same file")
    assert radar.read_bytes() == before


def test_output_and_plot_naming_one_file(tmp_path, flight, run_cli, assert_one_line_error):
    out = tmp_path / "X.png"
    proc = run_cli("calibrate", flight / "sites.csv", flight / "plots.csv", "-o", out, "--plot", out)
    assert_one_line_error(proc, "-o and --plot name the same file")
    assert not out.exists()


# ---- 2. partial or corrupt files ----------------------------------------------------------------

def test_failed_write_leaves_the_old_file_and_no_temporary(tmp_path):
    out = tmp_path / "corrections.json"
    out.write_text("old\n")
    with pytest.raises(RuntimeError):
        with atomic_write(out) as fh:
            fh.write("half a fi")
            raise RuntimeError("disk full")
    assert out.read_text() == "old\n"
    assert [p.name for p in tmp_path.iterdir()] == ["corrections.json"]


def test_nan_statistics_are_written_as_null(tmp_path):
    out = write_json(tmp_path / "summary.json", {"worse_fraction": float("nan"), "x": [1.0, float("inf")],
                                                 "n": np.float64("nan")})
    assert json.loads(out.read_text()) == {"worse_fraction": None, "x": [1.0, None], "n": None}


def test_unknown_figure_format_is_refused_before_writing(tmp_path, flight, run_cli, assert_one_line_error):
    ok = tmp_path / "ok.json"
    proc = run_cli("calibrate", flight / "sites.csv", flight / "plots.csv", "-o", ok, "--plot", tmp_path / "x.xyz")
    assert_one_line_error(proc, "x.xyz", "--plot", "unknown figure format")
    assert not ok.exists()


def test_unwritable_output_folder_is_refused_before_the_work(tmp_path, flight, run_cli, assert_one_line_error):
    if os.geteuid() == 0:
        pytest.skip("root writes anywhere")
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(0o500)
    proc = run_cli("calibrate", flight / "sites.csv", flight / "plots.csv", "-o", locked / "c.json")
    assert_one_line_error(proc, "permission denied")


# ---- 3. tracebacks: integers and sizes beyond the types and budgets -----------------------------

@pytest.mark.parametrize("args, field", [
    (("montecarlo", "--layout", "triangle", "--runs", "3000000000"), "runs"),
    (("montecarlo", "--layout", "triangle", "--runs", "2000000000"), "runs"),
    # each chunk within the budget, their sum (30 GB of per-run results) not: refused before any chunk
    (("montecarlo", "--layout", "triangle", "--runs", "200000000", "--chunk-runs", "100000"), "--runs"),
    (("montecarlo", "--layout", "square", "--faults", "realistic", "--runs", "200000000", "--chunk-runs", "1000"),
     "--runs"),
    (("montecarlo", "--layout", "triangle", "--runs", "10", "--seed", "99999999999999999999"), "seed"),
    (("montecarlo", "--layout", "triangle", "--runs", "10", "--threads", "99999999999"), "threads"),
    (("simulate-flight", "--layout", "triangle", "--seed", "99999999999999999999", "-o", "OUT"), "--seed"),
])
def test_integers_beyond_the_core_types(tmp_path, run_cli, assert_one_line_error, args, field):
    args = [str(tmp_path / "out") if a == "OUT" else a for a in args]
    assert_one_line_error(run_cli(*args, timeout=120), field)


def _radar_doc(**waveform):
    doc = json.loads(SMALL_RADAR.read_text())
    doc["waveform"].update(waveform)
    return doc


@pytest.mark.parametrize("edit, field", [
    (lambda d: d["waveform"].update(samples_per_chirp=2**40), "waveform.samples_per_chirp"),
    (lambda d: d["waveform"].update(samples_per_chirp=2**28, sample_rate_hz=1e15), "waveform.samples_per_chirp"),
    (lambda d: d.setdefault("fft", {}).update(max_detections=10**20), "RADAR.json"),
])
def test_radar_json_integers(tmp_path, run_cli, assert_one_line_error, edit, field):
    doc = json.loads(SMALL_RADAR.read_text())
    edit(doc)
    radar = tmp_path / "RADAR.json"
    radar.write_text(json.dumps(doc))
    assert_one_line_error(run_cli("simulate-frame", "--radar", radar, "--target", "100,0,0", "-o", tmp_path / "c"),
                          field)


def test_400_digit_json_number(tmp_path, run_cli, assert_one_line_error):
    text = SMALL_RADAR.read_text().replace('"rx": 2', '"rx": ' + "9" * 400)
    radar = _write(tmp_path / "RADAR.json", text)
    assert_one_line_error(run_cli("simulate-frame", "--radar", radar, "--target", "100,0,0", "-o", tmp_path / "c"),
                          "RADAR.json", "waveform.rx", "400 digits")


def test_json_nan_and_infinity_are_refused(tmp_path, run_cli, assert_one_line_error):
    for token in ("NaN", "Infinity", "-Infinity", "1e999"):
        text = SMALL_RADAR.read_text().replace('"rx": 2', f'"rx": {token}')
        radar = _write(tmp_path / "RADAR.json", text)
        assert_one_line_error(run_cli("simulate-frame", "--radar", radar, "--target", "100,0,0",
                                      "-o", tmp_path / "c"), "RADAR.json", "waveform.rx")


def test_json_nan_in_a_layout_names_its_field(tmp_path, run_cli, assert_one_line_error):
    text = (DATA / "layouts" / "triangle.json").read_text()
    doc = json.loads(text)
    doc["radars"][1]["north_m"] = "@"
    layout = _write(tmp_path / "layout.json", json.dumps(doc).replace('"@"', "NaN"))
    proc = run_cli("simulate-flight", "--layout", layout, "-o", tmp_path / "out", timeout=60)
    assert_one_line_error(proc, "layout.json", "radars[1].north_m", "NaN")
    assert not (tmp_path / "out").exists()


def test_read_json_places_the_first_refused_value(tmp_path):
    from fmcwnet.files import read_json

    path = _write(tmp_path / "doc.json", '{"a": [1, {"b": Infinity}], "c": NaN, "d": ' + "9" * 30 + "}")
    with pytest.raises(InputError) as exc:
        read_json(path)
    assert exc.value.field == "a[1].b" and "Infinity" in str(exc.value)
    top = _write(tmp_path / "top.json", "NaN")
    with pytest.raises(InputError) as exc:
        read_json(top)
    assert exc.value.field is None and "NaN" in str(exc.value)
    duplicate = _write(tmp_path / "dup.json", '{"a": NaN, "a": 1}')  # overwritten: still refused
    with pytest.raises(InputError, match="NaN"):
        read_json(duplicate)


def _npy_header(header: bytes) -> bytes:
    pad = 16 - (10 + len(header) + 1) % 16
    body = header + b" " * pad + b"\n"
    return b"\x93NUMPY\x01\x00" + struct.pack("<H", len(body)) + body


@pytest.mark.parametrize("content, words", [
    (_npy_header(b"{'descr': '<c8', 'fortran_order': False, 'shape': (1024, 1024, 1048576), }"), "memory budget"),
    (_npy_header(b"{'descr': '<c8', 'fortran_order': False, 'shape': (2, 64, 256), }"), "truncated"),
    (_npy_header(b"{'descr': '<c8', 'fortran_order': False, 'shape': (2, 64, 256"), "bad header"),
    (b"\x93NUMPY\x01\x00\xff", "bad header"),
    (b"not numpy at all", "bad header"),
])
def test_npy_headers(tmp_path, run_cli, assert_one_line_error, content, words):
    cube = tmp_path / "cube.npy"
    cube.write_bytes(content)
    assert_one_line_error(run_cli("detect", cube, "--radar", SMALL_RADAR), "cube.npy", words)


def test_scan_rate_beyond_the_plot_budget(tmp_path, run_cli, assert_one_line_error, flight):
    proc = run_cli("plan-route", "--sites", flight / "sites.csv", "--scan-rate-hz", "1e9", timeout=120)
    assert_one_line_error(proc, "--scan-rate-hz", "limit")


# ---- 4. hangs: work bounded by construction -----------------------------------------------------

def _layout(tmp_path, edit):
    doc = json.loads((DATA / "layouts" / "triangle.json").read_text())
    edit(doc)
    path = tmp_path / "layout.json"
    path.write_text(json.dumps(doc))
    return path


@pytest.mark.parametrize("edit, field", [
    (lambda d: d["radars"][0].update(scan_phase_s=-1e12), "radars[0].scan_phase_s"),
    (lambda d: d["route"].update(speed_mps=1e-6), "route.speed_mps"),
    (lambda d: d["route"]["waypoints_en_m"].__setitem__(1, [1e300, 0.0]), "route.waypoints_en_m[1]"),
])
def test_layouts_that_would_hang(tmp_path, run_cli, assert_one_line_error, edit, field):
    layout = _layout(tmp_path, edit)
    proc = run_cli("simulate-flight", "--layout", layout, "-o", tmp_path / "out", timeout=60)
    assert_one_line_error(proc, "layout.json", field)


def test_scan_rate_that_would_hang_plan_route(flight, run_cli, assert_one_line_error):
    proc = run_cli("plan-route", "--sites", flight / "sites.csv", "--scan-rate-hz", "1e4", timeout=60)
    assert_one_line_error(proc, "--scan-rate-hz")


def test_damaged_hdf5_heap_that_would_hang_libhdf5(tmp_path, run_cli, assert_one_line_error):
    # a fuzzer's mutation: a global heap object of size 0, on which libhdf5's decode loops forever;
    # the attribute's type is read, its value never
    src = Path(__file__).resolve().parents[1] / "fuzz" / "findings" / "recording" / "global_heap_object_size_zero.h5"
    rec = tmp_path / "rec.h5"
    rec.write_bytes(src.read_bytes())
    proc = run_cli("detect-stream", rec, "-o", tmp_path / "plots.csv", timeout=60)
    assert_one_line_error(proc, "rec.h5", "variable-length")
    assert not (tmp_path / "plots.csv").exists()


def test_music_work_is_bounded_in_the_core():
    w = _core.Waveform()
    with pytest.raises(InputError) as err:  # refused where the options are made or used, never run
        _core.Detector(w, method="music", estimator=_core.MusicOptions(grid=(2**20,) * 3))
    assert err.value.field == "grid" and "limit" in err.value.reason
    with pytest.raises(InputError) as err:
        _core.Detector(w, method="music", estimator=_core.MusicOptions(subarray=(128, 16, 2)))
    assert err.value.field == "subarray"


def test_route_check_steps_are_bounded():
    with pytest.raises(InputError) as err:
        _core.check_route(_core.builtin_layout("triangle"), 1e-12)
    assert err.value.field == "step_s"


def test_subarray_over_the_limit_in_radar_json(tmp_path, run_cli, assert_one_line_error):
    doc = json.loads((DATA / "radars" / "choi2018.json").read_text())
    doc["estimator"]["subarray"] = [128, 16, 2]
    radar = tmp_path / "RADAR.json"
    radar.write_text(json.dumps(doc))
    cube = tmp_path / "cube.npy"
    w = doc["waveform"]
    np.save(cube, np.zeros((w["rx"], w["chirps_per_frame"], w["samples_per_chirp"]), np.complex64))
    assert_one_line_error(run_cli("detect", cube, "--radar", radar, timeout=60), "subarray")


# ---- 5. silently wrong: the paper method's assumptions ------------------------------------------

def test_paper_method_with_two_radars_warns(tmp_path, flight, run_cli):
    sites = _write(tmp_path / "sites.csv", "\n".join((flight / "sites.csv").read_text().splitlines()[:3]) + "\n")
    plots = tmp_path / "plots.csv"
    lines = (flight / "plots.csv").read_text().splitlines()
    plots.write_text("\n".join([lines[0]] + [ln for ln in lines[1:] if ",R3," not in ln]) + "\n")
    proc = run_cli("calibrate", sites, plots, "--method", "paper", "-o", tmp_path / "c.json")
    assert proc.returncode == 0, proc.stderr
    assert "no redundancy" in proc.stderr
    warnings = json.loads((tmp_path / "c.json").read_text())["warnings"]
    assert any("no redundancy" in w for w in warnings)
    # the batch solve's drone height moves the biases by several of the paper's standard errors
    assert "disagrees with the drone height the batch solve estimates" in proc.stderr
    assert any("disagrees with the drone height" in w for w in warnings)


def test_paper_method_elevation_checked_quietly_where_it_holds(flight, run_cli):
    proc = run_cli("calibrate", flight / "sites.csv", flight / "plots.csv", "--method", "paper")
    assert proc.returncode == 0, proc.stderr
    assert "warning" not in proc.stderr  # three radars spread out: the assumed 5 deg moves no bias


def test_huge_target_snr_is_refused(tmp_path, run_cli, assert_one_line_error):
    proc = run_cli("simulate-frame", "--radar", SMALL_RADAR, "--target", "100,0,0,1e308", "-o", tmp_path / "c")
    assert_one_line_error(proc, "--target 1")
    assert not (tmp_path / "c.npy").exists()


# ---- 6. unclear messages ------------------------------------------------------------------------

@pytest.mark.parametrize("encoding", ["latin-1", "utf-16"])
def test_encoding_errors_name_the_file(tmp_path, run_cli, assert_one_line_error, encoding):
    sites = _write(tmp_path / "sites.csv", SITES.replace("R1", "Ré1"), encoding)
    plots = _write(tmp_path / "plots.csv", PLOTS)
    assert_one_line_error(run_cli("calibrate", sites, plots), "sites.csv", "UTF-8")


def test_missing_header_is_named_as_such(tmp_path):
    path = _write(tmp_path / "plots.csv", "0.0,R1,1200,45\n0.5,R1,1200,45\n")
    sites = read_sites(_write(tmp_path / "sites.csv", SITES))
    with pytest.raises(InputError, match="no header row"):
        read_plots(path, sites)


def test_site_errors_name_the_sites_file(tmp_path):
    path = _write(tmp_path / "sites.csv", SITES + "R4,1e999,0,0\n")
    with pytest.raises(InputError) as err:
        read_sites(path)
    assert err.value.source == os.fspath(path) and err.value.row == 5


def test_core_errors_carry_the_file_row_and_column(tmp_path):
    sites = read_sites(_write(tmp_path / "sites.csv", SITES))
    path = _write(tmp_path / "plots.csv", PLOTS + "1.0,R2,-5,10\n")
    with pytest.raises(InputError) as err:
        read_plots(path, sites)
    assert (err.value.source, err.value.row, err.value.field) == (os.fspath(path), 5, "range_m")
    path = _write(tmp_path / "plots.csv", PLOTS + "1.0,R2,5,400\n")
    with pytest.raises(InputError) as err:
        read_plots(path, sites)
    assert (err.value.row, err.value.field) == (5, "azimuth_deg")


def test_no_internal_option_names_or_radians(tmp_path, flight, run_cli, assert_one_line_error):
    proc = run_cli("calibrate", flight / "sites.csv", flight / "plots.csv", "--assumed-elevation-deg", "95")
    err = assert_one_line_error(proc, "--assumed-elevation-deg", "deg")
    assert "_rad" not in err and "pi" not in err


def test_unknown_layout_keys_with_did_you_mean(tmp_path, run_cli, assert_one_line_error):
    layout = _layout(tmp_path, lambda d: d["route"].update(sped_mps=5.0))
    proc = run_cli("simulate-flight", "--layout", layout, "-o", tmp_path / "out")
    assert_one_line_error(proc, "route.sped_mps", "did you mean 'speed_mps'")


def test_unknown_radar_json_keys_with_did_you_mean(tmp_path, run_cli, assert_one_line_error):
    doc = json.loads(SMALL_RADAR.read_text())
    doc["waveform"]["carier_hz"] = doc["waveform"].pop("carrier_hz")
    radar = tmp_path / "RADAR.json"
    radar.write_text(json.dumps(doc))
    proc = run_cli("simulate-frame", "--radar", radar, "--target", "100,0,0", "-o", tmp_path / "c")
    assert_one_line_error(proc, "waveform.carier_hz", "did you mean 'carrier_hz'")


def test_typo_in_an_optional_csv_column(tmp_path):
    sites = read_sites(_write(tmp_path / "sites.csv", SITES))
    path = _write(tmp_path / "plots.csv", PLOTS.replace("azimuth_deg", "azimuth_deg,elevaton_deg")
                  .replace("45\n", "45,1\n").replace("300\n", "300,1\n").replace("180\n", "180,1\n"))
    with pytest.raises(InputError, match="did you mean 'elevation_deg'"):
        read_plots(path, sites)


def test_plot_interface_columns_are_accepted(tmp_path):
    sites = read_sites(_write(tmp_path / "sites.csv", SITES))
    text = "time_s,radar,range_m,azimuth_deg,radial_velocity_mps,power_db,track_id\n0.0,R1,1200,45,3.0,20.0,1\n"
    assert len(read_plots(_write(tmp_path / "plots.csv", text), sites)) == 1


# ---- the exit codes ------------------------------------------------------------------------------

def test_internal_errors_exit_1_with_one_line_and_debug_traceback(monkeypatch, capsys):
    from fmcwnet import cli
    from fmcwnet.calibration import cli as calibration_cli

    def broken(args):
        raise KeyError("a bug")

    parser = cli.build_parser()
    monkeypatch.setattr(cli, "build_parser", lambda: parser)
    for action in parser._subparsers._group_actions[0].choices.values():  # noqa: SLF001
        action.set_defaults(func=broken)
    assert calibration_cli  # the subcommands are registered
    assert cli.main(["simulate-flight", "--layout", "triangle", "-o", "x"]) == 1
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "internal error" in err and "Traceback" not in err
    assert cli.main(["--debug", "simulate-flight", "--layout", "triangle", "-o", "x"]) == 1
    assert "Traceback" in capsys.readouterr().err


def test_core_error_is_an_input_error_with_fields():
    with pytest.raises(InputError) as err:
        _core.check_plots(3, np.zeros(2), np.array([0, 7]), np.ones(2), np.zeros(2))
    assert isinstance(err.value, ValueError)
    assert (err.value.source, err.value.index, err.value.field) == ("plots", 1, "radar")
