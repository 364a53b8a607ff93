"""`fmcwnet simulate-frame` and `fmcwnet detect` end to end, and their one-line errors."""

import json
import subprocess

import numpy as np
import pytest
from conftest import DATA, _cli_prefix

TARGETS = [("80,10,4.2,-5", (80.0, 10.0, 4.2)), ("130,-15,-6.5,-5", (130.0, -15.0, -6.5))]


@pytest.fixture(scope="module")
def frame(tmp_path_factory):
    """A frame of the small radar with two targets, written by the CLI (module scope: written once)."""
    radar = DATA / "radars" / "small.json"
    cube = tmp_path_factory.mktemp("frame") / "cube.npy"
    args = ["simulate-frame", "--radar", radar, "--seed", "5", "-o", cube]
    for text, _ in TARGETS:
        args += ["--target", text]
    proc = subprocess.run(_cli_prefix() + [str(a) for a in args], capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    assert "2 target(s)" in proc.stdout
    return radar, cube


def test_simulate_frame_writes_the_cube(frame):
    _, cube = frame
    y = np.load(cube, allow_pickle=False)
    assert y.dtype == np.complex64 and y.shape == (2, 64, 256)


@pytest.mark.parametrize("method", ["music", "fft"])
def test_detect_end_to_end(run_cli, frame, tmp_path, method):
    radar, cube = frame
    out, png = tmp_path / "sub" / "detections.json", tmp_path / "maps.png"
    proc = run_cli("detect", cube, "--radar", radar, "--method", method, "-o", out, "--plot", png, check=True)
    assert "range_m" in proc.stdout and "model order" in proc.stdout
    doc = json.loads(out.read_text())
    assert set(doc) == {"model_order", "detections"}
    assert doc["model_order"] == 2
    found = doc["detections"]
    assert len(found) == 2
    for d in found:
        assert set(d) == {"range_m", "azimuth_deg", "radial_velocity_mps", "power_db"}
    for _, (r, az, v) in TARGETS:
        d = min(found, key=lambda d: abs(d["range_m"] - r))
        # the small radar's paper-mode MUSIC (its default mode) resolves N / L1 = 32 range cells of
        # 0.75 m and P / L2 = 8 Doppler cells of 0.98 m/s: a tenth of that; FFT: one cell.
        tol_r, tol_v = (2.4, 0.8) if method == "music" else (0.75, 0.98)
        assert abs(d["range_m"] - r) < tol_r and abs(d["radial_velocity_mps"] - v) < tol_v, (method, d)
        assert abs(d["azimuth_deg"] - az) < 3.0, (method, d)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_detect_without_outputs_prints_the_table(run_cli, frame):
    radar, cube = frame
    proc = run_cli("detect", cube, "--radar", radar, check=True)
    assert "2 detection(s)" in proc.stdout


def _write_radar(tmp_path, data_dir, edit):
    doc = json.loads((data_dir / "radars" / "small.json").read_text())
    edit(doc)
    path = tmp_path / "radar.json"
    path.write_text(json.dumps(doc))
    return path


def test_detect_bad_inputs(run_cli, assert_one_line_error, frame, tmp_path, data_dir):
    radar, cube = frame
    check = assert_one_line_error
    check(run_cli("detect", tmp_path / "none.npy", "--radar", radar), "none.npy", "file not found")
    check(run_cli("detect", cube, "--radar", tmp_path / "none.json"), "none.json", "file not found")
    bad_json = tmp_path / "bad.json"
    bad_json.write_text("{")
    check(run_cli("detect", cube, "--radar", bad_json), "invalid JSON")
    unknown = _write_radar(tmp_path, data_dir, lambda d: d["estimator"].update(smoothing=3))
    check(run_cli("detect", cube, "--radar", unknown), "estimator.smoothing", "unknown key")
    missing = _write_radar(tmp_path, data_dir, lambda d: d["waveform"].pop("rx"))
    check(run_cli("detect", cube, "--radar", missing), "waveform.rx", "missing")
    zero_grid = _write_radar(tmp_path, data_dir, lambda d: d["estimator"].update(grid=[0, 128, 64]))
    check(run_cli("detect", cube, "--radar", zero_grid), "estimator.grid")
    big_sub = _write_radar(tmp_path, data_dir, lambda d: d["estimator"].update(subarray=[8, 8, 4]))
    check(run_cli("detect", cube, "--radar", big_sub), "estimator.subarray", "larger than the cube")

    y = np.load(cube)
    cases = {
        "float.npy": np.abs(y),
        "rank2.npy": y[0],
        "shape.npy": y[:, :32],
        "nan.npy": np.where(np.arange(y.size).reshape(y.shape) == 77, np.nan, y).astype(np.complex64),
        "object.npy": np.array([{"a": 1}], dtype=object),
    }
    texts = {"float.npy": "complex64 or complex128", "rank2.npy": "rank 3", "shape.npy": "does not match",
             "nan.npy": "non-finite", "object.npy": "not a readable .npy"}
    for name, arr in cases.items():
        np.save(tmp_path / name, arr, allow_pickle=True)
        check(run_cli("detect", tmp_path / name, "--radar", radar), name, texts[name])
    (tmp_path / "text.npy").write_text("hello")
    check(run_cli("detect", tmp_path / "text.npy", "--radar", radar), "not a readable .npy")
    check(run_cli("detect", cube, "--radar", radar, "--method", "capon"), "invalid choice")
    check(run_cli("detect", cube), "--radar")


def test_outputs_never_overwrite_inputs(run_cli, assert_one_line_error, frame, tmp_path):
    radar, cube = frame
    before = cube.read_bytes()
    assert_one_line_error(run_cli("detect", cube, "--radar", radar, "-o", cube), "overwrite an input")
    assert_one_line_error(run_cli("detect", cube, "--radar", radar, "--plot", radar), "overwrite an input")
    same = tmp_path / "x.out"
    assert_one_line_error(run_cli("detect", cube, "--radar", radar, "-o", same, "--plot", same), "same file")
    assert_one_line_error(run_cli("simulate-frame", "--radar", radar, "--target", "50,0,0", "-o", radar),
                          "overwrite an input")
    assert cube.read_bytes() == before


@pytest.mark.parametrize("args,text", [
    (["--target", "50,0"], "--target 1"),
    (["--target", "50,0,0,1,2"], "R_M,AZ_DEG,V_MPS"),
    (["--target", "50,north,0"], "not a number"),
    (["--target", "50,0,0", "--target", "50,0,nan"], "--target 2"),
    (["--target", "900,0,0"], "unambiguous range"),
    (["--target", "50,45,0"], "field of view"),
    (["--target", "50,0,100"], "radial_velocity_mps"),
    (["--clutter", "30,x"], "--clutter"),
    (["--clutter", "-5"], "clutter 1"),
    ([], "at least one --target"),
    (["--target", "50,0,0", "--seed", "-1"], "--seed"),
    (["--target", "50,0,0", "--seed", "one"], "invalid int"),
])
def test_simulate_bad_inputs(run_cli, assert_one_line_error, data_dir, tmp_path, args, text):
    proc = run_cli("simulate-frame", "--radar", data_dir / "radars" / "small.json", *args, "-o", tmp_path / "c.npy")
    assert_one_line_error(proc, text)
    assert not (tmp_path / "c.npy").exists()


def test_simulate_with_clutter(run_cli, data_dir, tmp_path):
    out = tmp_path / "c.npy"
    proc = run_cli("simulate-frame", "--radar", data_dir / "radars" / "small.json", "--target", "90,5,6",
                   "--clutter", "40,150", "--seed", "2", "-o", out, check=True)
    assert "2 clutter return(s)" in proc.stdout
    y = np.load(out)
    # 40 dB stationary returns dominate the frame's power; the mean over chirps holds them
    assert np.mean(np.abs(y.mean(axis=1)) ** 2) > 1000.0
