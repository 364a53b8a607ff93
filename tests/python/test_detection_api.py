"""fmcwnet.detection on simulated frames of the small radar: known range, azimuth and velocity found
within tolerances derived from the resolution (paper mode) and the CRB (zoom mode, FFT chain)."""

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from fmcwnet import InputError, _core
from fmcwnet.detection import (DETECTION_DTYPE, DetectionMaps, Target, check_cube, detect, load_radar,
                               plot_detection_maps, simulate_frame)

SMALL = Path(__file__).resolve().parents[2] / "data" / "radars" / "small.json"
TRUTH = Target(range_m=100.3, azimuth_rad=math.radians(12.0), radial_velocity_mps=5.3, snr_db=-10.0)


@pytest.fixture(scope="module")
def radar():
    return load_radar(SMALL)


@pytest.fixture(scope="module")
def frame(radar):
    return simulate_frame(radar, [TRUTH], seed=3, dtype=np.complex128)


def crb(radar, target):
    d = _core.Detection(range_m=target.range_m, azimuth_rad=target.azimuth_rad,
                        radial_velocity_mps=target.radial_velocity_mps)
    return _core.crb(radar.waveform, d, target.snr_db)


def errors(found, target):
    d = found.detections[0]
    return (abs(d["range_m"] - target.range_m), abs(d["radial_velocity_mps"] - target.radial_velocity_mps),
            abs(math.radians(d["azimuth_deg"]) - target.azimuth_rad))


def test_result_type(radar, frame):
    found = detect(frame, radar, "music")
    assert found.detections.dtype == DETECTION_DTYPE
    assert found.model_order == 1 and len(found) == 1
    assert (found.method, found.mode) == ("music", "paper")
    doc = found.to_dict()
    assert set(doc) == {"model_order", "detections"}
    assert set(doc["detections"][0]) == {"range_m", "azimuth_deg", "radial_velocity_mps", "power_db"}


def test_paper_mode_within_its_resolution(radar, frame):
    # The whole-band smoothed MUSIC sees an L1 x L2 x L3 aperture: resolution N/L1 and P/L2 FFT cells
    # (the "know the method's limits"); at -10 dB per sample (35 dB integrated) it must land
    # within a tenth of that cell, and the azimuth within a tenth of the two-element beam (sin units).
    w = radar.waveform
    l1, l2, l3 = radar.estimator.subarray
    dr, dv, da = errors(detect(frame, radar, "music", mode="paper"), TRUTH)
    assert dr < 0.1 * w.range_resolution_m * w.samples_per_chirp / l1
    assert dv < 0.1 * w.velocity_resolution_mps * w.chirps_per_frame / l2
    assert da * math.cos(TRUTH.azimuth_rad) < 0.1 * w.wavelength_m / (l3 * w.spacing_m)


@pytest.mark.parametrize("method,mode", [("music", "zoom"), ("fft", None)])
def test_zoom_and_fft_within_crb(radar, frame, method, mode):
    # Zoom mode reaches the CRB (issue: within 2x above threshold); the interpolated FFT peak and the
    # phase comparison come close. One seeded frame: 4 sigma of an estimator at twice the CRB.
    bound = crb(radar, TRUTH)
    dr, dv, da = errors(detect(frame, radar, method, mode=mode), TRUTH)
    assert dr < 8 * bound.range_m
    assert dv < 8 * bound.velocity_mps
    assert da < 8 * bound.azimuth_rad


@pytest.mark.parametrize("method,mode", [("music", "paper"), ("music", "zoom"), ("fft", None)])
def test_complex64_and_complex128_agree(radar, frame, method, mode):
    a = detect(frame, radar, method, mode=mode).detections
    b = detect(frame.astype(np.complex64), radar, method, mode=mode).detections
    assert len(a) == len(b)
    w = radar.waveform
    # float32 rounding (1e-7 relative on 35 dB integrated SNR) moves nothing by a thousandth of a cell
    np.testing.assert_allclose(a["range_m"], b["range_m"], atol=1e-3 * w.range_resolution_m)
    np.testing.assert_allclose(a["radial_velocity_mps"], b["radial_velocity_mps"],
                               atol=1e-3 * w.velocity_resolution_mps)
    np.testing.assert_allclose(a["azimuth_deg"], b["azimuth_deg"], atol=1e-2)


def test_two_drones_like_experiment_3(radar):
    # Choi 2018, Experiment 3 scaled to the small radar's 192 m: one receding, one approaching.
    targets = [Target(75.0, math.radians(8.8), 3.1, -5.0), Target(55.0, math.radians(-11.5), -3.0, -5.0)]
    cube = simulate_frame(radar, targets, seed=9)
    for method, mode in (("music", "zoom"), ("fft", None)):
        found = detect(cube, radar, method, mode=mode).detections
        assert len(found) == 2, (method, found)
        for t in targets:
            bound = crb(radar, t)
            i = int(np.argmin(np.abs(found["range_m"] - t.range_m)))
            assert abs(found["range_m"][i] - t.range_m) < 8 * bound.range_m, (method, found)
            assert abs(found["radial_velocity_mps"][i] - t.radial_velocity_mps) < 8 * bound.velocity_mps
            assert abs(math.radians(found["azimuth_deg"][i]) - t.azimuth_rad) < 8 * bound.azimuth_rad


def test_clutter_mitigation_keeps_the_drone(radar):
    # Section 6.1: a drone beside 45 dB stronger stationary clutter; after mean removal over chirps
    # the drone is found and no zero-Doppler return is left.
    target = Target(120.0, math.radians(5.0), 7.0, -5.0)
    clutter = [Target(60.0, 0.0, 0.0, 40.0), Target(140.0, math.radians(-10.0), 0.0, 40.0)]
    cube = simulate_frame(radar, [target], clutter, seed=4)
    mitigated = replace(radar, estimator=replace(radar.estimator, clutter="mean"))
    for method, mode in (("music", "zoom"), ("fft", None)):
        found = detect(cube, mitigated, method, mode=mode).detections
        near = np.abs(found["range_m"] - target.range_m) < 1.0
        assert near.sum() == 1, (method, found)
        cell = radar.waveform.velocity_resolution_mps
        assert abs(found["radial_velocity_mps"][near][0] - target.radial_velocity_mps) < cell
        assert np.all(np.abs(found["radial_velocity_mps"]) > cell), (method, found)


@pytest.mark.parametrize("method", ["music", "fft"])
def test_maps_and_plot(radar, frame, method, tmp_path):
    found = detect(frame, radar, method, maps=True)
    maps = found.maps
    assert isinstance(maps, DetectionMaps)
    assert maps.range_doppler.shape == (maps.range_m.size, maps.velocity_mps.size)
    assert maps.range_azimuth.shape == (maps.range_m.size, maps.azimuth_deg.size)
    assert np.all(np.isfinite(maps.range_doppler)) and np.all(np.isfinite(maps.range_azimuth))
    i, j = np.unravel_index(np.argmax(maps.range_doppler), maps.range_doppler.shape)
    w = radar.waveform
    cell_r = max(maps.range_m[1] - maps.range_m[0], w.range_resolution_m)
    assert abs(maps.range_m[i] - TRUTH.range_m) <= (w.samples_per_chirp / radar.estimator.subarray[0]
                                                   if method == "music" else 1) * cell_r
    out = tmp_path / "maps.png"
    plot_detection_maps(out, maps, found.detections, title="test")
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


BAD_CUBES = [
    ("not an array", [[[1j]]], "numpy array"),
    ("rank 2", np.zeros((64, 256), np.complex64), "rank 3"),
    ("rank 4", np.zeros((1, 2, 64, 256), np.complex64), "rank 3"),
    ("float64", np.zeros((2, 64, 256)), "complex64 or complex128"),
    ("int16", np.zeros((2, 64, 256), np.int16), "complex64 or complex128"),
    ("shape", np.zeros((2, 64, 255), np.complex64), "does not match the waveform"),
    ("rx", np.zeros((3, 64, 256), np.complex64), "does not match the waveform"),
]


@pytest.mark.parametrize("name,cube,text", BAD_CUBES, ids=[b[0] for b in BAD_CUBES])
def test_bad_cube(radar, name, cube, text):
    with pytest.raises(InputError, match=text) as err:
        detect(cube, radar)
    assert "'cube'" in str(err.value)


@pytest.mark.parametrize("value", [np.nan, np.inf, complex(0, -np.inf)])
def test_non_finite_sample(radar, frame, value):
    cube = frame.copy()
    cube[1, 7, 33] = value
    with pytest.raises(InputError, match=r"sample \(1, 7, 33\) is not finite"):
        detect(cube, radar, "fft")


def test_bad_method_and_mode(radar, frame):
    with pytest.raises(InputError, match="'method'"):
        detect(frame, radar, "capon")
    with pytest.raises(InputError, match="'mode'"):
        detect(frame, radar, "music", mode="turbo")


def test_check_cube_keeps_good_cubes(radar, frame):
    assert check_cube(frame, radar) is frame
    strided = np.zeros((2, 64, 512), np.complex64)[:, :, ::2]
    assert check_cube(strided, radar).flags.c_contiguous


@pytest.mark.parametrize("target,field,text", [
    (Target(0.0), "range_m", "unambiguous range"), (Target(500.0), "range_m", "unambiguous range"),
    (Target(50.0, math.radians(31.0)), "azimuth_deg", "field of view"),
    (Target(50.0, 0.0, 40.0), "radial_velocity_mps", "unambiguous velocity"),
    (Target(50.0, 0.0, float("nan")), "radial_velocity_mps", "finite"),
])
def test_simulate_rejects_aliased_targets(radar, target, field, text):
    with pytest.raises(InputError, match=text) as err:  # the core's one rule (check_scatterer)
        simulate_frame(radar, [target])
    assert (err.value.source, err.value.index, err.value.field) == ("targets", 0, field)


def test_simulate_rejects_moving_clutter(radar):
    with pytest.raises(InputError, match="stationary"):
        simulate_frame(radar, [], [Target(50.0, 0.0, 1.0)])


def test_simulate_is_seeded(radar):
    a = simulate_frame(radar, [TRUTH], seed=5)
    assert a.dtype == np.complex64 and a.shape == (2, 64, 256)
    np.testing.assert_array_equal(a, simulate_frame(radar, [TRUTH], seed=5))
    assert not np.array_equal(a, simulate_frame(radar, [TRUTH], seed=6))


EXPERIMENTS = {  # Choi 2018, section 6.2 (Figs. 17-19)
    "experiment 1": [Target(966.0, math.radians(13.5), -0.7, -20.0)],
    "experiment 2": [Target(1005.0, math.radians(4.5), 3.4, -20.0)],
    "experiment 3": [Target(339.0, math.radians(8.8), 3.1, -20.0), Target(247.0, math.radians(-11.5), -3.0, -20.0)],
}


@pytest.mark.parametrize("name", list(EXPERIMENTS))
def test_choi2018_preset_finds_the_papers_drones_in_clutter(name):
    # The shipped paper preset (zoom mode, subspace clutter mitigation) on the paper's drones beside
    # strong stationary clutter and Tx->Rx leakage; -20 dB per sample is 35 dB integrated.
    radar = load_radar(SMALL.parent / "choi2018.json")
    targets = EXPERIMENTS[name]
    clutter = [Target(150.0, 0.0, 0.0, 40.0), Target(600.0, math.radians(-5.0), 0.0, 35.0)]
    cube = simulate_frame(radar, targets, clutter, seed=2, leakage_snr_db=50.0)
    found = detect(cube, radar).detections
    assert len(found) == len(targets), found
    for t in targets:
        bound = crb(radar, t)
        i = int(np.argmin(np.abs(found["range_m"] - t.range_m)))
        assert abs(found["range_m"][i] - t.range_m) < 8 * bound.range_m, found
        assert abs(found["radial_velocity_mps"][i] - t.radial_velocity_mps) < 8 * bound.velocity_mps, found
        assert abs(math.radians(found["azimuth_deg"][i]) - t.azimuth_rad) < 8 * bound.azimuth_rad, found
