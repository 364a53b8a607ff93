"""The network end to end on the command line: simulate-network writes the recordings, sites and
truth in the agreed formats; network recovers every radar's heading error within 3 standard
errors of the simulated truth and its fused intruder tracks are closer to the truth after
calibration than before. Frames come from the core simulator (12-bit ADC, clutter, noise) and
pass through the real detector and per-radar tracker."""

import csv
from pathlib import Path
import json

import h5py
import numpy as np
import pytest

from fmcwnet.network import TruthTrack, score_tracks
from fmcwnet.network.fusion import TRACKS_COLUMNS

from conftest import DATA

DURATION_S = 40.0


def _fmcwnet(*args):
    """``fmcwnet ARGS`` in a fresh process; its stdout (the test fails on a non-zero exit)."""
    import os
    import subprocess
    import sys

    proc = subprocess.run([sys.executable, "-m", "fmcwnet", *(str(a) for a in args)], capture_output=True, text=True,
                          timeout=900, env={**os.environ, "MPLBACKEND": "Agg"})
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return proc.stdout


def _fmcwnet_refused(*args):
    """``fmcwnet ARGS`` that must refuse: exit 2 and one line on stderr (returned)."""
    import os
    import subprocess
    import sys

    proc = subprocess.run([sys.executable, "-m", "fmcwnet", *(str(a) for a in args)], capture_output=True, text=True,
                          timeout=900, env={**os.environ, "MPLBACKEND": "Agg"})
    assert proc.returncode == 2, proc.stdout + proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in proc.stderr, proc.stderr
    return lines[0]


@pytest.fixture(scope="module")
def simulated(tmp_path_factory):
    out = tmp_path_factory.mktemp("network")
    sim, res = out / "sim", out / "out"
    _fmcwnet("simulate-network", "--layout", "triangle", "--duration-s", DURATION_S, "--intruders", 2, "--seed", 3,
             "--radar", DATA / "radars" / "network.json", "-o", sim)
    stdout = _fmcwnet("network", sim, "-o", res, "--drone-track", sim / "friend_gnss.csv", "--no-progress")
    return sim, res, stdout


def test_simulate_network_writes_the_agreed_formats(simulated):
    sim, _, _ = simulated
    truth = json.loads((sim / "truth.json").read_text())
    assert set(truth) == {"radars", "friend", "intruders"}
    assert [set(r) for r in truth["radars"]] == [{"radar", "bias_deg", "heading_deg", "clock_offset_s"}] * 3
    assert set(truth["friend"]) == {"time_s", "east_m", "north_m", "up_m"}
    assert len(truth["intruders"]) == 2 and all(set(m) == {"id", "time_s", "east_m", "north_m", "up_m"}
                                                for m in truth["intruders"])
    with open(sim / "sites.csv", newline="") as fh:
        sites = list(csv.DictReader(fh))
    assert [s["radar"] for s in sites] == ["R1", "R2", "R3"]
    assert [round(float(s["heading_deg"])) for s in sites] == [60, 300, 180]  # toward the flight area
    with h5py.File(sim / "R1.h5", "r") as f:
        frames = f["frames"]
        assert frames.dtype == np.int16 and frames.shape[-1] == 2 and frames.shape[0] == 81
        assert int(np.abs(frames[0]).max()) <= 2047  # 12-bit ADC
        assert f["time_s"][1] - f["time_s"][0] == pytest.approx(0.5)


def test_network_recovers_the_heading_errors_and_fuses_better_after(simulated):
    sim, res, stdout = simulated
    truth = json.loads((sim / "truth.json").read_text())
    corrections = json.loads((res / "corrections.json").read_text())
    for r, t in zip(corrections["radars"], truth["radars"]):
        assert abs(r["bias_deg"] - t["bias_deg"]) < 3 * r["std_deg"], (r, t)
        assert abs(r["clock_offset_s"] - t["clock_offset_s"]) < 3 * r["clock_offset_std_s"] + 0.02, (r, t)
    with open(res / "tracks.csv", newline="") as fh:
        reader = csv.reader(fh)
        assert tuple(next(reader)) == TRACKS_COLUMNS
        assert sum(1 for _ in reader) > 0
    geo = json.loads((res / "tracks.geojson").read_text())
    assert geo["type"] == "FeatureCollection" and geo["features"]
    assert (res / "map.png").stat().st_size > 10000 and (res / "plots.csv").is_file()
    assert "x real time" in stdout


def test_calibration_improves_the_fused_intruders(simulated):
    """The chain's plots fused with the raw headings and with the chain's corrections, scored
    against the simulated intruders."""
    import math

    from fmcwnet.calibration import read_sites
    from fmcwnet.network import Corrections, fuse
    from fmcwnet.network.pipeline import read_plots_rows

    sim, res, _ = simulated
    sites = read_sites(sim / "sites.csv")
    with open(res / "plots.csv", newline="") as fh:
        rows = [(float(r["time_s"]), r["radar"], float(r["range_m"]), float(r["azimuth_deg"]),
                 float(r["radial_velocity_mps"]), float(r["power_db"]), int(r["track_id"])) for r in csv.DictReader(fh)]
    p = read_plots_rows(rows, sites)
    cal = json.loads((res / "corrections.json").read_text())["radars"]
    after_c = Corrections(np.radians([r["correction_deg"] for r in cal]), np.array([r["clock_offset_s"] for r in cal]),
                          np.array([r["range_bias_m"] for r in cal]))
    truth = json.loads((sim / "truth.json").read_text())
    truths = [TruthTrack(m["id"], np.asarray(m["time_s"]), np.column_stack([m["east_m"], m["north_m"], m["up_m"]]))
              for m in truth["intruders"]]
    truths.append(TruthTrack("friend", np.asarray(truth["friend"]["time_s"]),
                             np.column_stack([truth["friend"][k] for k in ("east_m", "north_m", "up_m")])))
    scores = {}
    for name, c in (("before", Corrections.none(3)), ("after", after_c)):
        tracks = fuse(sites, p.time_s, p.radar, p.range_m, p.azimuth_rad, p.radial_velocity_mps, c)
        scores[name] = score_tracks(tracks, truths)
    before, after = scores["before"], scores["after"]
    seen = [t.id for t in truths[:-1] if math.isfinite(after.rmse_m[t.id])]
    assert seen, after
    for k in seen:
        assert after.rmse_m[k] < 15.0, after  # ~0.7 deg azimuth noise at up to 1 km, fused over radars
        assert not math.isfinite(before.rmse_m[k]) or before.rmse_m[k] > after.rmse_m[k], (before, after)
    assert after.false_tracks < before.false_tracks, (before, after)  # the ghosts of the raw headings


def test_network_on_dask_writes_the_same_outputs(simulated, tmp_path):
    """``--dask ADDRESS``: the radars run on the workers of a Dask scheduler (here an in-process
    LocalCluster, the CLI a separate process reaching it over TCP); every output but the map is
    byte for byte the local run's (each radar's detector on one thread either way)."""
    import logging

    distributed = pytest.importorskip("distributed")
    sim, res, _ = simulated
    out = tmp_path / "dask"
    with distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=False, protocol="tcp",
                                  host="127.0.0.1", dashboard_address=":0", silence_logs=logging.ERROR) as cluster:
        _fmcwnet("network", sim, "-o", out, "--drone-track", sim / "friend_gnss.csv", "--no-progress",
                 "--dask", cluster.scheduler_address)
    for name in ("plots.csv", "corrections.json", "tracks.csv", "tracks.geojson"):
        assert (out / name).read_bytes() == (res / name).read_bytes(), name
    assert (out / "map.png").stat().st_size > 10000


def test_network_registers_the_norths_unless_told_not_to(simulated, tmp_path):
    """corrections.json's registration section: per radar the fused north within 3 std of the
    truth and no wider than the friend calibration's; --no-registration leaves it out."""
    sim, res, stdout = simulated
    truth = json.loads((sim / "truth.json").read_text())
    reg = json.loads((res / "corrections.json").read_text())["registration"]["radars"]
    for r, t in zip(reg, truth["radars"]):
        assert abs(-r["correction_deg"] - t["bias_deg"]) < 3 * r["std_deg"], (r, t)
        assert r["std_deg"] <= r["friend_std_deg"] + 1e-12, r
    assert any(line.startswith("register ") for line in stdout.splitlines())
    out = tmp_path / "plain"
    stdout = _fmcwnet("network", sim, "-o", out, "--drone-track", sim / "friend_gnss.csv", "--no-progress",
                      "--no-registration")
    assert "registration" not in json.loads((out / "corrections.json").read_text())
    assert not any(line.startswith("register ") for line in stdout.splitlines())
    assert "calibrate + fuse)" in stdout  # the chain's stages as run


def test_network_in_zoom_mode_recovers_the_heading_errors(simulated, tmp_path):
    sim, _, _ = simulated
    out = tmp_path / "zoom"
    _fmcwnet("network", sim, "-o", out, "--method", "zoom", "--no-progress")
    truth = json.loads((sim / "truth.json").read_text())
    corrections = json.loads((out / "corrections.json").read_text())
    for r, t in zip(corrections["radars"], truth["radars"]):
        assert abs(r["bias_deg"] - t["bias_deg"]) < 3 * r["std_deg"], (r, t)


def test_network_refuses_its_recordings_directory_and_leaves_nothing_behind_a_bad_recording(simulated, tmp_path):
    """-o the recordings' own directory: refused naming -o, the recordings untouched; a truncated
    recording: refused naming it, and no output folder is left behind."""
    import hashlib
    import shutil

    sim, _, _ = simulated
    digest = {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sim.iterdir()}
    line = _fmcwnet_refused("network", sim, "-o", sim, "--no-progress")
    assert "-o" in line and "recordings' directory" in line, line
    assert {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sim.iterdir()} == digest

    bad = tmp_path / "bad"
    bad.mkdir()
    for name in ("sites.csv", "R1.h5", "R2.h5", "R3.h5"):
        shutil.copy(sim / name, bad / name)
    with open(bad / "R2.h5", "r+b") as fh:
        fh.truncate(1 << 20)
    line = _fmcwnet_refused("network", bad, "-o", tmp_path / "out", "--no-progress")
    assert "R2.h5" in line, line
    assert not (tmp_path / "out").exists()


def test_network_refuses_a_dask_scheduler_that_refuses_at_once(simulated, tmp_path):
    """A --dask port that refuses the connection fails at once (not after --dask-timeout-s, here far
    beyond the subprocess' own timeout), naming --dask; a bad --dask-timeout-s names itself."""
    pytest.importorskip("distributed")
    sim, _, _ = simulated
    line = _fmcwnet_refused("network", sim, "-o", tmp_path / "out", "--no-progress", "--dask", "tcp://127.0.0.1:1",
                            "--dask-timeout-s", "100000")
    assert "--dask" in line and "127.0.0.1:1" in line, line
    for bad in ("0", "-1", "nan", "inf"):
        line = _fmcwnet_refused("network", sim, "-o", tmp_path / "out", "--dask-timeout-s", bad)
        assert "--dask-timeout-s" in line, (bad, line)
    assert not (tmp_path / "out").exists()


def test_simulate_network_finds_its_bundled_preset_from_any_folder(tmp_path, monkeypatch):
    """The default --radar is the network preset installed with the package, wherever the
    command runs (not only from the repository root)."""
    from fmcwnet.detection.radar import load_radar, preset_path

    monkeypatch.chdir(tmp_path)
    path = preset_path("network")
    assert path != "data/radars/network.json"
    assert json.loads(Path(path).read_text()) == json.loads((DATA / "radars" / "network.json").read_text())
    load_radar(path)


def test_simulate_network_gnss_noise_is_an_option(tmp_path):
    """--gnss-sigma-m scales the friend's GNSS log noise (the same seed draws the same unit noise:
    the logs' errors against the truth differ by the ratio) and leaves the recordings as they are;
    a value out of range is refused naming it."""
    import hashlib

    logs = {}
    for sigma in (1.0, 0.02):
        out = tmp_path / f"s{sigma}"
        _fmcwnet("simulate-network", "--layout", "triangle", "--duration-s", 2, "--seed", 5, "--gnss-sigma-m", sigma,
                 "-o", out)
        truth = json.loads((out / "truth.json").read_text())
        with open(out / "friend_gnss.csv", newline="") as fh:
            rows = list(csv.DictReader(fh))
        t = np.array([float(r["time_s"]) for r in rows])
        err = np.column_stack([np.array([float(r[k]) for r in rows]) - np.interp(t, truth["friend"]["time_s"],
                                                                                 truth["friend"][k])
                               for k in ("east_m", "north_m", "up_m")])
        logs[sigma] = err, hashlib.sha256((out / "R1.h5").read_bytes()).hexdigest()
    (a, ha), (b, hb) = logs[1.0], logs[0.02]
    assert ha == hb
    assert np.allclose(b, 0.02 * a, atol=2e-3)  # the log's 1 mm rounding
    assert np.std(a[:, :2]) > 0.3 and np.std(a[:, 2]) > 2 * 0.3
    line = _fmcwnet_refused("simulate-network", "--layout", "triangle", "--duration-s", 2, "--gnss-sigma-m", "nan",
                            "-o", tmp_path / "bad")
    assert "--gnss-sigma-m" in line, line


def test_network_takes_the_gnss_accuracy_of_the_drone_track(simulated, tmp_path):
    """--drone-track-sigma-m: the calibration's track prior is the receiver's accuracy. The
    simulated log has 1 m noise; told so (instead of the default 2 m), every clock offset's std
    shrinks and each clock stays within 3 std of the truth. Bad values and the flag without a
    track are refused naming it."""
    sim, res, _ = simulated
    truth = {r["radar"]: r for r in json.loads((sim / "truth.json").read_text())["radars"]}
    out = tmp_path / "sigma1"
    _fmcwnet("network", sim, "-o", out, "--drone-track", sim / "friend_gnss.csv", "--drone-track-sigma-m", 1.0,
             "--no-progress", "--no-registration")
    told = json.loads((out / "corrections.json").read_text())["radars"]
    default = json.loads((res / "corrections.json").read_text())["radars"]
    for r, d in zip(told, default):
        assert r["clock_offset_std_s"] < 0.8 * d["clock_offset_std_s"], (r, d)
        assert abs(r["clock_offset_s"] - truth[r["radar"]]["clock_offset_s"]) < 3 * r["clock_offset_std_s"], r
    for args in (["--drone-track", sim / "friend_gnss.csv", "--drone-track-sigma-m", -1],
                 ["--drone-track-sigma-m", 1.0]):
        line = _fmcwnet_refused("network", sim, "-o", tmp_path / "bad", *args)
        assert "--drone-track-sigma-m" in line, line
