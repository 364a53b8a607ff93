"""TI mmWave: the .cfg, DCA1000 bytes, TDM-MIMO frames and their motion compensation."""

import math

import numpy as np
import pytest

import fmcwnet.recording as recording
from fmcwnet import InputError, _core
from fmcwnet.detection import Target, detect, load_radar, radar_from_dict, simulate_frame
from fmcwnet.detection.tdm import compensate_tdm_motion, detect_tdm
from fmcwnet.recording.ti import (dca1000_bytes, radar_from_mmwave, read_mmwave_cfg, unpack_dca1000_frame,
                                  write_dca1000)

from conftest import DATA

CFG = DATA / "radars" / "ti_xwr18xx.cfg"
C = 299_792_458.0


@pytest.fixture(scope="module")
def ti():
    return load_radar(DATA / "radars" / "ti_xwr18xx.json")


def test_cfg_gives_the_waveform_of_the_preset(ti):
    cfg = read_mmwave_cfg(CFG)
    assert (cfg.chirp_tx, cfg.rx, cfg.loops, cfg.samples, cfg.complex_output) == ((0, 2), 4, 64, 128, True)
    assert cfg.frame_period_s == pytest.approx(0.05)
    w = radar_from_mmwave(cfg).waveform
    # The sampled sweep starts adcStartTime after the ramp: 77 GHz + 20 MHz/us * 6 us.
    assert w.carrier_hz == pytest.approx(77e9 + 20e12 * 6e-6)
    assert w.slope_hz_per_s == pytest.approx(20e12)
    assert w.chirp_interval_s == pytest.approx(2 * (4e-6 + 33e-6))  # one loop: Tx1 then Tx3
    assert (w.tx, w.rx, w.elements) == (2, 4, 8)
    assert w.spacing_m == pytest.approx(C / w.carrier_hz / 2)
    assert radar_from_mmwave(cfg).to_dict()["waveform"] == ti.to_dict()["waveform"]


@pytest.mark.parametrize("old, new, field", [
    ("chirpCfg 1 1 0 0 0 0 0 4", "chirpCfg 1 1 0 0 0 0 0 6", "chirpCfg.txEnable"),
    ("frameCfg 0 1 64 0 50 1 0", "frameCfg 0 1 64 0 x 1 0", "frameCfg.framePeriodicity"),
    ("channelCfg 15 5 0", "channelCfg 15 1 0", "channelCfg.txChannelEn"),
    ("profileCfg 0 77 4 6 33 0 0 20 1 128 5000 0 0 30", "profileCfg 0 77 4 6 20 0 0 20 1 128 5000 0 0 30",
     "profileCfg.rampEndTime"),
    ("frameCfg 0 1 64 0 50 1 0", "", "frameCfg"),
])
def test_bad_cfg_names_line_and_field(tmp_path, old, new, field):
    text = CFG.read_text()
    assert old in text
    bad = tmp_path / "bad.cfg"
    bad.write_text(text.replace(old, new))
    with pytest.raises(InputError) as err:
        read_mmwave_cfg(bad)
    assert err.value.field == field and str(bad) in str(err.value)
    if new:
        assert err.value.row == text.splitlines().index(old) + 1


def test_dca1000_layout_pairs_iq_then_receivers_then_transmitters(ti):
    # Hand-built bytes for one frame: every value encodes where it belongs.
    w = ti.waveform
    loops, tx, rx, n = w.chirps_per_frame, w.tx, w.rx, w.samples_per_chirp
    raw = np.empty((loops, tx, rx, n // 2, 4), dtype="<i2")
    for k in range(n // 2):
        raw[..., k, 0], raw[..., k, 1] = 2 * k, 2 * k + 1  # I0 I1
        raw[..., k, 2], raw[..., k, 3] = -(2 * k) - 1, -(2 * k + 1) - 1  # Q0 Q1
    raw += (np.arange(rx) * 1000)[None, None, :, None, None].astype("<i2")
    raw += (np.arange(tx) * 10000)[None, :, None, None, None].astype("<i2")
    frame = unpack_dca1000_frame(raw.reshape(-1), ti)
    assert frame.shape == (tx * rx, loops, n, 2)
    t, r = 1, 2
    v = t * rx + r  # virtual channel
    assert np.array_equal(frame[v, 5, :, 0], np.arange(n) + 1000 * r + 10000 * t)
    assert np.array_equal(frame[v, 5, :, 1], -np.arange(n) - 1 + 1000 * r + 10000 * t)
    assert dca1000_bytes(frame, ti) == raw.tobytes()


def _tdm_frames(radar, count, velocity=10.0):
    frames = []
    for k in range(count):
        cube = simulate_frame(radar, [Target(12.0 + velocity * 0.05 * k, math.radians(20), velocity, 25.0)],
                              seed=k + 1, dtype=np.complex128)
        scale = 2000.0 / np.abs(cube).max()
        frames.append(np.stack([np.rint(cube.real * scale), np.rint(cube.imag * scale)], -1).astype(np.int16))
    return np.stack(frames)


def test_simulated_tdm_capture_reads_back_bit_exactly(tmp_path, ti, run_cli):
    frames = _tdm_frames(ti, 3)
    capture = write_dca1000(tmp_path / "adc_data.bin", frames, ti)
    assert capture.stat().st_size == frames.size * 2
    with recording.open(capture, format="ti-dca1000", radar=ti, frame_period_s=0.05) as src:
        assert np.array_equal(np.stack([f for _, f in src.raw_frames()]), frames)
    out = tmp_path / "rec.h5"
    r = run_cli("import-capture", "--format", "ti-dca1000", capture, "--cfg", CFG, "-o", out, "--heading-deg", "10")
    assert r.returncode == 0, r.stderr
    with recording.open(out) as rec:
        assert rec.dtype == "int16" and rec.radar.waveform.tx == 2 and rec.heading_deg == 10.0
        assert np.allclose(rec.time_s, [0.0, 0.05, 0.1])
        assert np.array_equal(np.stack([rec.raw_frame(i) for i in range(3)]), frames)


def test_truncated_capture_is_one_clear_error(tmp_path, ti, run_cli, assert_one_line_error):
    frames = _tdm_frames(ti, 2)
    capture = write_dca1000(tmp_path / "adc_data.bin", frames, ti)
    capture.write_bytes(capture.read_bytes()[:-100])
    r = run_cli("import-capture", "--format", "ti-dca1000", capture, "--cfg", CFG, "-o", tmp_path / "rec.h5")
    assert_one_line_error(r, str(capture), "truncated")
    r = run_cli("import-capture", "--format", "ti-dca1000", capture, "--cfg", CFG, "--drop-partial-frame",
                "-o", tmp_path / "rec.h5")
    assert r.returncode == 0, r.stderr
    with recording.open(tmp_path / "rec.h5") as rec:
        assert len(rec) == 1 and np.array_equal(rec.raw_frame(0), frames[0])


def test_tdm_frame_carries_the_slot_doppler_phase(ti):
    # Independent of the estimators: virtual channel rx (transmitter 1, receiver 0) against channel 0
    # of a noiseless frame differs by the array phase of rx elements plus the Doppler over one slot.
    w = ti.waveform
    v, az = 10.0, math.radians(20.0)
    cube = simulate_frame(ti, [Target(12.0, az, v, 30.0)], noise=False, dtype=np.complex128)
    def phase_step(c):  # phase of channel rx relative to channel 0
        return np.angle(np.vdot(c[0], c[w.rx]))

    def close(a, b):
        return abs((a - b + math.pi) % (2 * math.pi) - math.pi) < 0.01

    # Array phase and the Doppler over one slot at the sweep's mean frequency (both phases follow
    # the instantaneous frequency f_0 + S t_n, conventions.md).
    centre_hz = w.carrier_hz + w.slope_hz_per_s * (w.samples_per_chirp - 1) / 2 * w.sample_period_s
    array_phase = 2 * math.pi * w.rx * w.spacing_m * centre_hz / 299_792_458.0 * math.sin(az)
    slot_phase = 2 * math.pi * 2 * v * centre_hz / 299_792_458.0 * w.slot_s
    assert close(phase_step(cube), array_phase + slot_phase)
    assert close(phase_step(compensate_tdm_motion(cube, ti, v)), array_phase)


@pytest.mark.parametrize("method", ["fft", "music"])
def test_tdm_motion_compensation_removes_the_azimuth_bias(ti, method):
    # A 10 m/s target at 20 deg, simulated with the exact moving-target model (the simulator's
    # default: coupling, migration, instantaneous frequency; conventions.md). Without compensation the slot phase biases the azimuth by degrees (FFT chain)
    # or splits it (MUSIC); with it the error is that of the same estimator on an 8-element array
    # sampled all at once (no TDM, same target, same noise draws). Table: docs/formats.md.
    truth = math.radians(20.0)
    bound = _core.crb(ti.waveform, _core.Detection(range_m=12.0, azimuth_rad=truth, radial_velocity_mps=10.0), 10.0).azimuth_rad
    doc = ti.to_dict()
    doc["waveform"]["rx"] = ti.waveform.elements
    del doc["waveform"]["tx"]
    at_once = radar_from_dict(doc)
    plain, compensated, reference = [], [], []
    for seed in range(1, 17):
        cube = simulate_frame(ti, [Target(12.0, truth, 10.0, 10.0)], seed=seed)
        plain.append(math.radians(detect(cube, ti, method).detections["azimuth_deg"][0]) - truth)
        compensated.append(math.radians(detect_tdm(cube, ti, method).detections["azimuth_deg"][0]) - truth)
        same = simulate_frame(at_once, [Target(12.0, truth, 10.0, 10.0)], seed=seed)
        reference.append(math.radians(detect(same, at_once, method).detections["azimuth_deg"][0]) - truth)

    def rmse(e):
        return float(np.sqrt(np.mean(np.square(e))))

    assert rmse(plain) > 20 * bound
    assert rmse(compensated) < 1.25 * rmse(reference)
