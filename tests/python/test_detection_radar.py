"""RADAR.json: the shipped radars load; every malformed field is an InputError naming it."""

import copy
import json
import math

import pytest

from fmcwnet import InputError
from fmcwnet.detection import FftConfig, ZoomConfig, load_radar, radar_from_dict


@pytest.fixture
def small_doc(data_dir):
    return json.loads((data_dir / "radars" / "small.json").read_text())


def test_shipped_radars_load(data_dir):
    small = load_radar(data_dir / "radars" / "small.json")
    assert (small.waveform.rx, small.waveform.chirps_per_frame, small.waveform.samples_per_chirp) == (2, 64, 256)
    assert small.estimator.subarray == (8, 8, 2)
    paper = load_radar(data_dir / "radars" / "choi2018.json")
    w = paper.waveform
    # Section 5: 24.025-24.225 GHz, 12.5 MHz ADC, two elements one wavelength apart (+-30 deg), 1.5 km
    assert (w.carrier_hz, w.bandwidth_hz, w.sample_rate_hz, w.rx) == (24.025e9, 200e6, 12.5e6, 2)
    assert w.max_range_m >= 1500.0
    assert math.degrees(w.field_of_view_rad) == pytest.approx(30.0, abs=0.01)
    assert w.required_max_range_m == 1500.0


def test_round_trip(data_dir):
    for name in ("small.json", "choi2018.json"):
        radar = load_radar(data_dir / "radars" / name)
        again = radar_from_dict(json.loads(json.dumps(radar.to_dict())))
        assert again.to_dict() == radar.to_dict()
        assert again.estimator == radar.estimator


def test_fft_section(small_doc):
    doc = copy.deepcopy(small_doc)
    doc["fft"] = {"cfar": "os", "guard": [1, 1], "train": [6, 3], "pfa": 1e-5, "range_window": "hamming"}
    radar = radar_from_dict(doc)
    assert radar.fft == FftConfig(cfar="os", guard=(1, 1), train=(6, 3), pfa=1e-5, range_window="hamming")
    assert radar_from_dict(radar.to_dict()).fft == radar.fft


def test_zoom_section(small_doc):
    doc = copy.deepcopy(small_doc)
    doc["zoom"] = {"grid": [64, 32, 16], "max_windows": 2, "stopband_db": 60.0}
    radar = radar_from_dict(doc)
    assert radar.zoom == ZoomConfig(grid=(64, 32, 16), max_windows=2, stopband_db=60.0)
    assert radar_from_dict(radar.to_dict()).zoom == radar.zoom
    options = radar.zoom.zoom_options()
    assert (options.grid, options.max_windows, options.stopband_db) == ((64, 32, 16), 2, 60.0)
    assert "zoom" not in radar_from_dict(small_doc).to_dict()  # defaults are not written


def _set(doc, dotted, value):
    *path, last = dotted.split(".")
    node = doc
    for key in path:
        node = node[key]
    if value is _DELETE:
        del node[last]
    else:
        node[last] = value


_DELETE = object()

BAD = [
    ("waveform", _DELETE, "waveform", "missing"),
    ("estimator", _DELETE, "estimator", "missing"),
    ("extra", 1, "extra", "unknown key"),
    ("waveform.carrier_hz", _DELETE, "waveform.carrier_hz", "missing"),
    ("waveform.colour", "red", "waveform.colour", "unknown key"),
    ("estimator.window", "hann", "estimator.window", "unknown key"),
    ("waveform.carrier_hz", "24e9", "waveform.carrier_hz", "must be a number"),
    ("waveform.carrier_hz", -1.0, "waveform.carrier_hz", "positive"),
    ("waveform.bandwidth_hz", True, "waveform.bandwidth_hz", "must be a number"),
    ("waveform.samples_per_chirp", 256.5, "waveform.samples_per_chirp", "integer"),
    ("waveform.rx", 0, "waveform.rx", "must be in [1, "),
    ("waveform.element_spacing_m", -0.01, "waveform.element_spacing_m", ">= 0"),
    ("waveform.chirp_interval_s", 1e-6, "waveform.chirp_interval_s", "chirp_s"),
    ("waveform.sample_rate_hz", 1e6, "samples_per_chirp", "chirp_s"),
    ("waveform.sampling", "iq", "waveform.sampling", "'complex', 'real'"),
    ("waveform.stated_field_of_view_deg", 60.0, "element_spacing_m", "ambiguous"),
    ("waveform.required_max_range_m", 5000.0, "required_max_range_m", "sample_rate_hz"),
    ("estimator.subarray", [8, 8], "estimator.subarray", "list of 3 integers"),
    ("estimator.subarray", [8, 8, 3], "estimator.subarray", "larger than the cube"),
    ("estimator.subarray", [300, 8, 2], "estimator.subarray", "larger than the cube"),
    ("estimator.subarray", [8, 65, 2], "estimator.subarray", "larger than the cube"),
    ("estimator.subarray", [8, "8", 2], "estimator.subarray", "entry 1 must be an integer"),
    ("estimator.subarray", [1, 1, 1], "estimator.subarray", "at least 2"),
    ("estimator.grid", [512, 0, 64], "estimator.grid", "entry 1 must be in [1, "),
    ("estimator.grid", [1 << 12, 1 << 12, 1 << 8], "estimator.grid", "exceed the limit"),
    ("estimator.model_order", "bic", "estimator.model_order", "'mdl', 'aic'"),
    ("estimator.model_order", 0, "estimator.model_order", "must be in [1, "),
    ("estimator.model_order", 128, "estimator.model_order", "below L1 * L2 * L3"),
    ("estimator.model_order", 2.0, "estimator.model_order", "positive integer"),
    ("estimator.clutter", "median", "estimator.clutter", "'none', 'mean', 'subspace'"),
    ("estimator.forward_backward", "yes", "estimator.forward_backward", "true or false"),
    ("estimator.mode", "fast", "estimator.mode", "'paper', 'zoom'"),
    ("estimator", [1, 2], "estimator", "JSON object"),
    ("fft", {"window": "hann"}, "fft.window", "unknown key"),
    ("fft", {"cfar": "go"}, "fft.cfar", "'ca', 'os'"),
    ("fft", {"pfa": 1.5}, "fft.pfa", "(0, 1)"),
    ("fft", {"train": [8]}, "fft.train", "list of 2 integers"),
    ("fft", {"max_detections": -1}, "fft.max_detections", ">= 0"),
    ("zoom", {"windows": 4}, "zoom.windows", "did you mean 'max_windows'"),
    ("zoom", {"grid": [128, 64]}, "zoom.grid", "list of 3 integers"),
    ("zoom", {"grid": [1 << 12, 1 << 12, 1 << 8]}, "zoom.grid", "exceed the limit"),
    ("zoom", {"max_windows": 0}, "zoom.max_windows", "must be in [1, "),
    ("zoom", {"range_decimation": -1}, "zoom.range_decimation", "0 = automatic"),
    ("zoom", {"range_decimation": 300}, "zoom.range_decimation", "fewer than the sub-array"),
    ("zoom", {"stopband_db": 5.0}, "zoom.stopband_db", ""),
]


@pytest.mark.parametrize("path,value,field,text", BAD, ids=[f"{b[0]}={b[1]!r}"[:60] for b in BAD])
def test_bad_radar_names_the_field(small_doc, path, value, field, text):
    doc = copy.deepcopy(small_doc)
    _set(doc, path, value)
    with pytest.raises(InputError) as err:
        radar_from_dict(doc, source="radar.json")
    message = str(err.value)
    assert message.startswith("radar.json: "), message
    assert field in message and text in message, message
    assert "\n" not in message


def test_not_an_object():
    with pytest.raises(InputError, match="must be a JSON object"):
        radar_from_dict([1, 2, 3])


def test_file_errors(tmp_path):
    with pytest.raises(InputError, match="file not found"):
        load_radar(tmp_path / "none.json")
    bad = tmp_path / "bad.json"
    bad.write_text("{ not json")
    with pytest.raises(InputError, match="invalid JSON"):
        load_radar(bad)
