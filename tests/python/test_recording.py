"""Recordings: HDF5 round trip, the npy and raw-int16 readers, atomic writes, bad files, the simulator."""

import json
import h5py
import numpy as np
import pytest

import fmcwnet.recording as recording
from fmcwnet import InputError
from fmcwnet.detection import Target, detect, load_radar

from conftest import DATA


@pytest.fixture(scope="module")
def radar():
    return load_radar(DATA / "radars" / "small.json")


def _frames(radar, count, seed=3):
    w = radar.waveform
    rng = np.random.default_rng(seed)
    shape = (count, w.rx, w.chirps_per_frame, w.samples_per_chirp)
    return (rng.standard_normal(shape) + 1j * rng.standard_normal(shape)).astype(np.complex64)


def test_hdf5_round_trip_is_bit_exact(tmp_path, radar):
    frames = _frames(radar, 5)
    times = 100.0 + 0.05 * np.arange(5)
    site = {"lat_deg": 52.1, "lon_deg": 21.0, "height_m": 110.0}
    path = recording.write(tmp_path / "rec.h5", radar, frames, times, radar_id="r1", site=site, heading_deg=30.0)
    with recording.open(path) as rec:
        assert (len(rec), rec.radar_id, rec.site, rec.heading_deg, rec.dtype) == (5, "r1", site, 30.0, "complex64")
        assert rec.radar.to_dict() == radar.to_dict()
        got = list(rec)
    assert np.array_equal([t for t, _ in got], times)
    assert np.array_equal(np.stack([c for _, c in got]), frames)
    with h5py.File(path, "r") as f:  # one frame per chunk: frame-by-frame reads touch one chunk each
        assert f["frames"].chunks == (1,) + frames.shape[1:]
        # text attributes are fixed-length UTF-8: no variable-length value, so no global heap to decode
        assert not any(f.attrs.get_id(name).dtype.hasobject for name in f.attrs)
    assert b"GCOL" not in path.read_bytes()


def test_variable_length_attributes_are_refused_unread(tmp_path, radar):
    path = recording.write(tmp_path / "rec.h5", radar, _frames(radar, 2), [0.0, 0.1], radar_id="r1")
    with h5py.File(path, "r+") as f:  # as recordings were written before: a variable-length string
        text = f.attrs["radar_id"].decode()
        del f.attrs["radar_id"]
        f.attrs["radar_id"] = text
    with pytest.raises(InputError, match="variable-length") as err:  # libhdf5 reads those without bounds
        recording.open(path)
    assert err.value.field == "radar_id"


def test_int16_recording_keeps_adc_counts(tmp_path, radar):
    w = radar.waveform
    iq = np.random.default_rng(1).integers(-2048, 2048, size=(3, w.rx, w.chirps_per_frame, w.samples_per_chirp, 2),
                                           dtype=np.int16)
    path = recording.write(tmp_path / "rec.h5", radar, iq, [0.0, 0.1, 0.2], radar_id="r1", dtype="int16")
    with recording.open(path) as rec:
        assert rec.dtype == "int16"
        assert np.array_equal(rec.raw_frame(2), iq[2])
        cube = rec.frame(2)
    assert cube.dtype == np.complex64
    assert np.array_equal(cube, iq[2, ..., 0] + 1j * iq[2, ..., 1].astype(np.float32))


def test_npy_stack_and_raw_int16_readers(tmp_path, radar):
    frames = _frames(radar, 4)
    np.save(tmp_path / "stack.npy", frames)
    with recording.open(tmp_path / "stack.npy", radar=radar, frame_period_s=0.05) as rec:
        assert np.allclose(rec.time_s, 0.05 * np.arange(4))
        assert np.array_equal(rec.frame(3), frames[3])
    iq = np.stack([frames.real, frames.imag], axis=-1).round().astype("<i2")  # (F, L, P, N, C)
    raw = np.ascontiguousarray(np.transpose(iq, (0, 2, 1, 3, 4)))  # stored F, P, L, N, C
    raw.tofile(tmp_path / "capture.bin")
    with recording.open(tmp_path / "capture.bin", format="raw-int16", radar=radar, layout="FPLNC",
                        time_s=[0, 1, 2, 3]) as rec:
        assert np.array_equal(rec.raw_frame(1), iq[1])
    (tmp_path / "short.bin").write_bytes(raw.tobytes()[:-2])
    with pytest.raises(InputError, match="whole number of frames"):
        recording.open(tmp_path / "short.bin", format="raw-int16", radar=radar, frame_period_s=1.0)


def test_writer_is_atomic(tmp_path, radar):
    path = tmp_path / "rec.h5"
    path.write_bytes(b"precious")
    with pytest.raises(RuntimeError):
        with recording.Writer(path, radar, radar_id="r1") as w:
            w.append(0.0, _frames(radar, 1)[0])
            raise RuntimeError("capture died")
    assert path.read_bytes() == b"precious"
    assert [p.name for p in tmp_path.iterdir()] == ["rec.h5"]  # no temporary file left behind
    with recording.Writer(path, radar, radar_id="r1") as w:
        w.append(0.0, _frames(radar, 1)[0])
        with pytest.raises(InputError, match="not after"):
            w.append(0.0, _frames(radar, 1)[0])
        with pytest.raises(InputError, match="shape"):
            w.append(1.0, _frames(radar, 1)[0][:, :3])
    with recording.open(path) as rec:
        assert len(rec) == 1


def _damage(path, how):
    with h5py.File(path, "r+") as f:
        if how == "times":
            f["time_s"][2] = f["time_s"][1]
        elif how == "attribute":
            del f.attrs["radar_json"]
        elif how == "shape":
            data = f["frames"][:, :, :10]
            del f["frames"]
            f["frames"] = data
        elif how == "radar":
            doc = json.loads(f.attrs["radar_json"])
            doc["waveform"]["rx"] = 0
            f.attrs["radar_json"] = np.bytes_(json.dumps(doc).encode())  # fixed-length, as the writer's
        elif how == "extent":  # a billion frames declared in a small file (chunks never written)
            f["frames"].resize(10**9, axis=0)
            f["time_s"].resize(10**9, axis=0)
        elif how == "chunks":  # one chunk of 1024 frames: every read would load 256 MiB
            shape = f["frames"].shape
            del f["frames"]
            f.create_dataset("frames", shape=shape, maxshape=(None,) + shape[1:], chunks=(1024,) + shape[1:],
                             dtype=np.complex64)
        elif how == "time type":
            del f["time_s"]
            f["time_s"] = np.array([b"0", b"1", b"2", b"3"], dtype=h5py.string_dtype())


@pytest.mark.parametrize("how, message", [
    ("extent", "time_s.*memory budget"),
    ("chunks", "frames.*a read may load"),
    ("time type", "time_s.*numbers"),
    ("times", "time_s.*must increase: frame 2"),
    ("attribute", "radar_json.*missing attribute"),
    ("shape", "frames.*must have shape"),
    ("radar", "waveform.rx"),
    ("truncated", "truncated"),
])
def test_bad_recordings_are_one_clear_error(tmp_path, radar, how, message):
    path = recording.write(tmp_path / "rec.h5", radar, _frames(radar, 4), [0, 1, 2, 3], radar_id="r1")
    if how == "truncated":
        data = path.read_bytes()
        path.write_bytes(data[: len(data) // 2])
    else:
        _damage(path, how)
    with pytest.raises(InputError, match=message) as err:
        with recording.open(path) as rec:
            list(rec)
    assert str(path) in str(err.value) and "\n" not in str(err.value)


def test_simulated_targets_move_at_their_radial_velocity(tmp_path, radar):
    # Independent truth: a target at R0 moving at v is at R0 + v t_k at the start of frame k.
    targets = [Target(range_m=40.0, azimuth_rad=np.radians(-10), radial_velocity_mps=8.0, snr_db=20.0)]
    path = recording.simulate_recording(tmp_path / "rec.h5", radar, targets, frames=11, frame_period_s=0.5, seed=4)
    w = radar.waveform
    resolution_m = 299_792_458.0 / (2 * w.bandwidth_hz)
    with recording.open(path) as rec:
        for k in (0, 10):
            t, cube = rec.time_s[k], rec.frame(k)
            found = detect(cube, rec.radar, "fft").detections
            assert abs(found["range_m"][0] - (40.0 + 8.0 * t)) < resolution_m / 2
            assert abs(found["radial_velocity_mps"][0] - 8.0) < 0.5


def test_simulate_recording_checks_before_simulating(tmp_path, radar):
    with pytest.raises(InputError, match="must stay inside"):
        recording.simulate_recording(tmp_path / "rec.h5", radar, [Target(range_m=180.0, radial_velocity_mps=5.0)],
                                     frames=100, frame_period_s=0.1)
    assert not list(tmp_path.iterdir())


def test_simulate_recording_cli(tmp_path, run_cli, assert_one_line_error):
    out = tmp_path / "rec.h5"
    r = run_cli("simulate-recording", "--radar", DATA / "radars" / "small.json", "--target", "30,5,2,20",
            "--clutter", "60", "--frames", "3", "--frame-period-s", "0.05", "--heading-deg", "90", "-o", out)
    assert r.returncode == 0, r.stderr
    with recording.open(out) as rec:
        assert len(rec) == 3 and rec.heading_deg == 90.0
    r = run_cli("simulate-recording", "--radar", DATA / "radars" / "small.json", "--target", "30,5,2",
                "--frames", "3", "--frame-period-s", "0.0001", "-o", tmp_path / "b.h5")
    assert_one_line_error(r, "frame_period_s")
