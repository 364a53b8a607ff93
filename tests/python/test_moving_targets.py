"""Moving targets against the exact de-chirp (fmcwnet.detection.reference.dechirped_cube, written from
the physics alone): the core's simulator reproduces it, and every estimator finds a moving target at
its frame-start range and velocity, the zoom mode at the CRB (docs/detection.md, "Signal model")."""

import copy
import json
import math
from pathlib import Path

import numpy as np
import pytest

from fmcwnet import InputError, _core
from fmcwnet.detection import Target, detect, load_radar, radar_from_dict, simulate_frame
from fmcwnet.detection.reference import dechirped_cube


RADARS = Path(__file__).resolve().parents[2] / "data" / "radars"


@pytest.fixture(scope="module")
def preset():
    return load_radar(RADARS / "choi2018.json")


@pytest.fixture(scope="module")
def small():
    return load_radar(RADARS / "small.json")


def _crb(radar, t):
    d = _core.Detection(range_m=t.range_m, azimuth_rad=t.azimuth_rad, radial_velocity_mps=t.radial_velocity_mps)
    return _core.crb(radar.waveform, d, t.snr_db)


@pytest.mark.parametrize("name", ["small", "preset"])
def test_core_simulator_is_the_exact_dechirp(name, small, preset):
    # Same target, no noise: the two cubes differ only by the (random) constant beat phase.
    radar = small if name == "small" else preset
    vmax = radar.waveform.max_velocity_mps
    for t in (Target(range_m=120.0, azimuth_rad=math.radians(-17.0), radial_velocity_mps=-0.9 * vmax, snr_db=0.0),
              Target(range_m=180.0, azimuth_rad=math.radians(25.0), radial_velocity_mps=0.6 * vmax, snr_db=0.0)):
        ref = dechirped_cube(radar.waveform, [t], seed=1, noise=False)
        core = simulate_frame(radar, [t], seed=1, dtype=np.complex128, noise=False)
        rotation = ref[0, 0, 0] / core[0, 0, 0]
        assert abs(abs(rotation) - 1.0) < 1e-9
        assert np.max(np.abs(ref - rotation * core)) < 1e-6


def test_separable_model_is_what_the_model_section_switches_off(small):
    # With every term off the core simulator is the stationary-range contract, which the exact de-chirp
    # of a moving target is not: the model section changes the data the simulator makes.
    doc = small.to_dict()
    doc["model"] = {"range_doppler_coupling": False, "range_migration": False, "instantaneous_frequency": False}
    flat = radar_from_dict(doc)
    t = Target(range_m=150.0, azimuth_rad=0.2, radial_velocity_mps=20.0, snr_db=0.0)
    ref = dechirped_cube(small.waveform, [t], seed=1, noise=False)
    core = simulate_frame(flat, [t], seed=1, dtype=np.complex128, noise=False)
    rotation = ref[0, 0, 0] / core[0, 0, 0]
    assert np.max(np.abs(ref - rotation * core)) > 0.5


def test_model_section_parsed_validated_and_round_tripped(small):
    doc = small.to_dict()
    assert "model" not in doc  # all terms on: the default, not written
    assert small.waveform.model == _core.SignalModel()
    doc["model"] = {"range_migration": False}
    radar = radar_from_dict(doc)
    m = radar.waveform.model
    assert (m.range_doppler_coupling, m.range_migration, m.instantaneous_frequency) == (True, False, True)
    assert radar.to_dict()["model"] == {"range_migration": False}
    assert radar_from_dict(json.loads(json.dumps(radar.to_dict()))).waveform.model == m
    for bad, field in (({"range_migraton": False}, "model.range_migraton"),
                       ({"range_migration": "no"}, "model.range_migration"),
                       ([], "model")):
        d = copy.deepcopy(doc)
        d["model"] = bad
        with pytest.raises(InputError) as err:
            radar_from_dict(d, source="r.json")
        assert err.value.field == field


def _trials(radar, velocities, seeds, snr_db, seed0):
    """Targets drawn over the field (range 200-1400 m, |azimuth| <= 25 deg) at each velocity."""
    rng = np.random.default_rng(seed0)
    for v in velocities:
        for s in range(seeds):
            yield (Target(range_m=float(rng.uniform(200.0, 1400.0)),
                          azimuth_rad=math.radians(float(rng.uniform(-25.0, 25.0))), radial_velocity_mps=v,
                          snr_db=snr_db), seed0 * 1000 + len(velocities) * s + velocities.index(v))


def _normalised_errors(radar, trials, method, mode=None):
    """Per trial: (v, error / CRB for range, velocity, azimuth) of the detection nearest the truth."""
    out = []
    for t, seed in trials:
        cube = dechirped_cube(radar.waveform, [t], seed=seed)
        found = detect(cube, radar, method, mode=mode, threads=2).detections
        assert len(found) >= 1, (t, seed)
        i = int(np.argmin(np.abs(found["range_m"] - t.range_m)))
        b = _crb(radar, t)
        out.append((t.radial_velocity_mps, (found["range_m"][i] - t.range_m) / b.range_m,
                    (found["radial_velocity_mps"][i] - t.radial_velocity_mps) / b.velocity_mps,
                    (math.radians(found["azimuth_deg"][i]) - t.azimuth_rad) / b.azimuth_rad))
    return np.array(out)


def _bias_fit(e, vmax):
    """Least-squares bias model e = b0 + b1 (v / vmax) per quantity: returns (b0, b1) rows (CRB units), so a
    bias that grows with velocity (coupling, migration, Doppler scale) cannot cancel between signs."""
    a = np.column_stack([np.ones(len(e)), e[:, 0] / vmax])
    coef, *_ = np.linalg.lstsq(a, e[:, 1:], rcond=None)
    return coef


def test_zoom_preset_at_the_crb_up_to_the_unambiguous_velocity(preset):
    # 5 velocities x 16 frames at -15 dB per sample (the preset's 600 m drone of the accuracy issue):
    # the standard error of the fitted bias terms is ~0.11 and ~0.16 CRB, of RMSE/CRB ~8 %.
    # Longer per-velocity sweep: test_zoom_preset_per_velocity (slow).
    # (The preset mitigates stationary clutter: a target at zero Doppler is removed with it, so the slowest
    # velocity here is a tenth of the limit, 3 Doppler cells.)
    vmax = preset.waveform.max_velocity_mps
    velocities = [-0.95 * vmax, -0.5 * vmax, 0.1 * vmax, 0.5 * vmax, 0.95 * vmax]
    e = _normalised_errors(preset, list(_trials(preset, velocities, 16, -15.0, 7)), "music", "zoom")
    b0, b1 = _bias_fit(e, vmax)
    assert abs(b0[0]) <= 0.5 and abs(b1[0]) <= 0.5, (b0, b1)  # range bias <= 0.5 CRB
    assert np.all(np.abs(b0) <= 0.5) and np.all(np.abs(b1) <= 0.5), (b0, b1)
    rmse = np.sqrt(np.mean(e[:, 1:] ** 2, axis=0))
    assert np.all(rmse <= 1.2), rmse


@pytest.mark.slow
def test_zoom_preset_per_velocity(preset):
    # Per velocity, 100 frames: bias standard error 0.1 CRB, RMSE/CRB 7 %.
    vmax = preset.waveform.max_velocity_mps
    for v in np.array([-0.95, -0.75, -0.5, -0.25, -0.1, 0.1, 0.25, 0.5, 0.75, 0.95]) * vmax:
        e = _normalised_errors(preset, list(_trials(preset, [float(v)], 100, -15.0, 11)), "music", "zoom")
        bias = np.mean(e[:, 1:], axis=0)
        rmse = np.sqrt(np.mean(e[:, 1:] ** 2, axis=0))
        assert abs(bias[0]) <= 0.5, (v, bias)
        assert np.all(rmse <= 1.2), (v, rmse)


@pytest.mark.parametrize("radar_name,method,mode", [("preset", "fft", None), ("small", "music", "paper"),
                                                    ("small", "fft", None)])
def test_paper_mode_and_fft_chain_free_of_the_coupling_bias(radar_name, method, mode, small, preset):
    # Without the model a target at the unambiguous velocity would be v_max (f_0 / S + T_frame / 2) away:
    # 0.41 resolution cells (0.31 m) for the preset, 0.24 cells for the small radar. With it, what is left
    # of the bias over velocity must be well under the methods' resolution-based accuracy: a twentieth of
    # a range resolution cell and of a velocity resolution cell (Hann-window scalloping alone is 0.02 cell).
    radar = small if radar_name == "small" else preset
    w = radar.waveform
    vmax = w.max_velocity_mps
    velocities = [-0.9 * vmax, 0.1 * vmax, 0.9 * vmax]  # 0.1: away from the preset's clutter notch
    trials = list(_trials(radar, velocities, 6, 0.0, 5))
    if radar_name == "small":
        trials = [(Target(range_m=30.0 + t.range_m / 10.0, azimuth_rad=t.azimuth_rad,
                          radial_velocity_mps=t.radial_velocity_mps, snr_db=t.snr_db), s) for t, s in trials]
    out = []
    for t, seed in trials:
        found = detect(dechirped_cube(w, [t], seed=seed), radar, method, mode=mode, threads=2).detections
        i = int(np.argmin(np.abs(found["range_m"] - t.range_m)))
        out.append((t.radial_velocity_mps, (found["range_m"][i] - t.range_m) / w.range_resolution_m,
                    (found["radial_velocity_mps"][i] - t.radial_velocity_mps) / w.velocity_resolution_mps,
                    0.0))
    b0, b1 = _bias_fit(np.array(out), vmax)
    uncorrected = vmax * (w.carrier_hz / w.slope_hz_per_s + 0.5 * w.frame_duration_s) / w.range_resolution_m
    assert 0.05 < 0.25 * uncorrected  # the test separates corrected from uncorrected
    assert abs(b1[0]) <= 0.05, (b0, b1, uncorrected)
    assert abs(b1[1]) <= 0.05, (b0, b1)
