"""fmcwnet.detection.Detector: the streaming wrapper of the core Detector (construct once, process per
frame): same result as detect(), int16 I/Q pairs equal the same values in complex64, threads do not
change the bits, a non-contiguous cube is accepted, bad input is an InputError naming the field."""

import math
from pathlib import Path

import numpy as np
import pytest

from fmcwnet import InputError
from fmcwnet.detection import Detector, FrameDetections, Target, detect, load_radar, simulate_frame

SMALL = Path(__file__).resolve().parents[2] / "data" / "radars" / "small.json"
DRONES = [Target(60.0, math.radians(8.0), 3.0, -5.0), Target(140.0, math.radians(-11.0), -4.0, -5.0)]


@pytest.fixture(scope="module")
def radar():
    return load_radar(SMALL)


@pytest.fixture(scope="module")
def frame(radar):
    return simulate_frame(radar, DRONES, seed=4, dtype=np.complex64)


@pytest.mark.parametrize("method", ["music", "zoom", "fft"])
def test_streamed_frames_equal_detect_and_find_both_drones(radar, frame, method):
    detector = Detector(radar, threads=2, method=method)
    first = detector.process(frame)
    again = detector.process(frame)
    assert isinstance(first, FrameDetections)
    np.testing.assert_array_equal(first.detections, again.detections)
    mode = {"music": "paper", "zoom": "zoom"}.get(method)
    one_shot = detect(frame, radar, "fft" if method == "fft" else "music", mode=mode, threads=2)
    np.testing.assert_array_equal(first.detections, one_shot.detections)
    for target in DRONES:
        assert np.min(np.abs(first.detections["range_m"] - target.range_m)) < 3.0
    assert len(list(first)) == len(first) == 2


def test_int16_pairs_equal_complex64_and_threads_do_not_change_bits(radar, frame):
    iq = np.clip(np.round(np.stack([frame.real, frame.imag], axis=-1) * 60.0), -2048, 2047).astype(np.int16)
    as_complex = (iq[..., 0] + 1j * iq[..., 1]).astype(np.complex64)
    one = Detector(radar, threads=1, method="zoom")
    two = Detector(radar, threads=2, method="zoom")
    a = one.process(iq)
    np.testing.assert_array_equal(a.detections, two.process(as_complex).detections)
    np.testing.assert_array_equal(a.detections, one.process(as_complex).detections)
    assert one.threads == 1 and two.threads == 2


def test_non_contiguous_cube_is_copied_and_gives_the_same_result(radar, frame):
    detector = Detector(radar, threads=1, method="fft")
    wide = np.zeros(frame.shape[:2] + (2 * frame.shape[2],), dtype=np.complex64)
    wide[..., ::2] = frame
    np.testing.assert_array_equal(detector.process(wide[..., ::2]).detections, detector.process(frame).detections)


def test_bad_input_names_the_field(radar, frame):
    with pytest.raises(InputError, match="method"):
        Detector(radar, method="turbo")
    with pytest.raises(InputError, match="threads"):
        Detector(radar, threads=-1)
    detector = Detector(radar, threads=1, method="fft")
    with pytest.raises(InputError, match="cube"):
        detector.process(frame[:, :, :-1])
    bad = frame.copy()
    bad[1, 2, 3] = np.nan
    with pytest.raises(InputError, match=r"\(1, 2, 3\)"):
        detector.process(bad)


@pytest.mark.parametrize("method", ["music", "zoom", "fft"])
def test_detections_do_not_depend_on_the_cube_scale(radar, method):
    # Scaling the cube scales signal and noise alike: every threshold is relative, so the same
    # drones at the same place, their power shifted by 20 log10(scale). (An absolute deflation test in
    # the tridiagonal eigen-solver once gave a cube scaled by 1e-20 other model orders and a
    # spurious detection.)
    cube = simulate_frame(radar, [Target(130.0, math.radians(-15.0), -6.5, 20.0),
                                  Target(80.0, math.radians(10.0), 4.2, 20.0)], seed=3, dtype=np.complex128)
    detector = Detector(radar, threads=1, method=method)
    base = detector.process(cube).detections
    assert len(base) == 2
    for scale in (1e-20, 1e20):
        got = detector.process(cube * scale).detections
        assert len(got) == len(base), scale
        for name in ("range_m", "azimuth_deg", "radial_velocity_mps"):  # rounding, far below the CRB
            np.testing.assert_allclose(got[name], base[name], rtol=0, atol=1e-6, err_msg=f"{name} at {scale}")
        np.testing.assert_allclose(got["power_db"], base["power_db"] + 20.0 * math.log10(scale), atol=1e-6)
