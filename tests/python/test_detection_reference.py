"""The numpy implementation of eqs. (16)-(22) as an independent check of fmcwnet's MUSIC spectrum."""

import math
from pathlib import Path

import numpy as np
import pytest

from fmcwnet import _core
from fmcwnet.detection import Estimator, Target, load_radar, simulate_frame
from fmcwnet.detection.reference import (model_order, music_reference, music_spectrum_direct,
                                         smoothed_autocorrelation, spectrum_peaks)

C = 299_792_458.0
SMALL = Path(__file__).resolve().parents[2] / "data" / "radars" / "small.json"


def beat_cube(waveform, targets, noise_std, seed):
    """The beat model of docs/conventions.md written out in numpy (independent of the core simulator)."""
    L, P, N = waveform.rx, waveform.chirps_per_frame, waveform.samples_per_chirp
    lam = C / waveform.carrier_hz
    d = waveform.element_spacing_m or lam
    slope = waveform.bandwidth_hz / waveform.chirp_s
    l, p, n = np.meshgrid(np.arange(L), np.arange(P), np.arange(N), indexing="ij")
    rng = np.random.default_rng(seed)
    y = noise_std * (rng.standard_normal((L, P, N)) + 1j * rng.standard_normal((L, P, N))) / math.sqrt(2)
    for r, az, v, amp in targets:
        fb, fv = 2 * slope * r / C, 2 * v / lam
        y = y + amp * np.exp(2j * np.pi * (fb * n / waveform.sample_rate_hz + fv * p * waveform.chirp_interval_s
                                           + d / lam * math.sin(az) * l) + 1j * rng.uniform(0, 2 * np.pi))
    return y


@pytest.fixture(scope="module")
def small():
    return load_radar(SMALL)


def test_autocorrelation_is_the_sum_of_outer_products():
    rng = np.random.default_rng(3)
    cube = rng.standard_normal((2, 5, 7)) + 1j * rng.standard_normal((2, 5, 7))
    sub = (3, 2, 2)
    r, m = smoothed_autocorrelation(cube, sub)
    want = np.zeros((12, 12), complex)
    for n in range(7 - 3 + 1):
        for p in range(5 - 2 + 1):
            y = np.array([cube[i3, p + i2, n + i1] for i3 in range(2) for i2 in range(2) for i1 in range(3)])
            want += np.outer(y, y.conj())  # eq. (16), stacking of eq. (17)
    assert m == 5 * 4
    np.testing.assert_allclose(r, want, rtol=1e-12, atol=1e-12)


def test_mdl_counts_the_tones():
    lam = np.r_[50.0, 20.0, np.full(30, 1.0)] + np.linspace(0, 0.01, 32)
    assert model_order(lam, 1000, "mdl") == 2
    assert model_order(lam, 1000, "aic") == 2
    assert model_order(np.full(16, 1.0), 1000) == 0


def test_reference_recovers_numpy_beat_model(small):
    # Paper mode, high SNR: within a fraction of the paper-mode resolution (L1 / L2 aperture).
    w = small.waveform
    truth = (100.3, math.radians(12.0), 6.1, 1.0)
    cube = beat_cube(w, [truth], 0.1, seed=5)
    ref = music_reference(cube, w, (8, 8, 2), (128, 32, 32), order="mdl")
    assert ref.model_order == 1
    res_r = w.range_resolution_m * w.samples_per_chirp / 8
    res_v = w.velocity_resolution_mps * w.chirps_per_frame / 8
    assert abs(ref.range_m[0] - truth[0]) < 0.1 * res_r
    assert abs(ref.radial_velocity_mps[0] - truth[2]) < 0.1 * res_v
    assert abs(math.degrees(ref.azimuth_rad[0] - truth[1])) < 1.0


@pytest.mark.parametrize("clutter,forward_backward", [("none", False), ("none", True), ("mean", False)])
def test_fmcwnet_spectrum_matches_numpy(small, clutter, forward_backward):
    w = small.waveform
    targets = [Target(80.0, math.radians(-8.0), 5.0, 0.0), Target(120.0, math.radians(15.0), -9.0, -3.0)]
    cube = simulate_frame(small, targets, seed=11, dtype=np.complex128)
    est = Estimator(subarray=(6, 5, 2), grid=(64, 32, 16), model_order=2, clutter=clutter,
                    forward_backward=forward_backward, mode="paper")
    ours = _core.music_spectrum(cube, w, est.music_options(threads=1), "fast")
    assert ours.model_order == 2
    work = cube - cube.mean(axis=1, keepdims=True) if clutter == "mean" else cube
    r, _ = smoothed_autocorrelation(work, est.subarray, forward_backward)
    _, vectors = np.linalg.eigh(r)
    ref = music_spectrum_direct(vectors[:, ::-1][:, :2], est.subarray, est.grid)
    values = np.asarray(ours.values)
    assert values.shape == ref.shape
    np.testing.assert_allclose(values, ref, rtol=1e-7)
    # and the grid axes map as eq. (22) corrected says
    fq = np.arange(64) / 64
    np.testing.assert_allclose(ours.range_m, C * fq * w.sample_rate_hz / (2 * w.slope_hz_per_s), rtol=1e-12)
    fg = (np.arange(32) - 16) / 32
    np.testing.assert_allclose(ours.radial_velocity_mps, fg / w.chirp_interval_s * w.wavelength_m / 2, rtol=1e-12,
                               atol=1e-12)


def test_peaks_wrap_along_doppler_and_azimuth():
    s = np.ones((8, 6, 4))
    s[3, 0, 0] = 10.0  # on the edge of both centred axes: g = -3, w = -2
    s[5, 3, 2] = 5.0
    peaks = spectrum_peaks(s, 2)
    assert [(round(p[0]), round(p[1]), round(p[2])) for p in peaks] == [(3, -3, -2), (5, 0, 0)]
