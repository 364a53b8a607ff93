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
