"""RADAR.json: the waveform and the estimator settings of one radar, read and validated.

Layout (SI units, degrees only in names saying so)::

    {"waveform":  {"carrier_hz", "bandwidth_hz", "chirp_s", "chirp_interval_s", "sample_rate_hz",
                   "samples_per_chirp", "chirps_per_frame", "rx", "element_spacing_m",
                   optional: "sampling" ("complex" | "real"), "stated_field_of_view_deg",
                   "required_max_range_m", "tx" (TDM-MIMO transmitters, default 1)},
     "estimator": {"subarray": [L1, L2, L3], "grid": [Q, G, W], "model_order": "mdl" | "aic" | K,
                   "clutter": "none" | "mean" | "subspace", "forward_backward": bool,
                   "mode": "paper" | "zoom"},
     "fft":       optional, the FFT + CFAR chain (see fmcwnet.detection.fftconfig),
     "zoom":      optional, the zoom method: windows' grid, budget (see fmcwnet.detection.zoomconfig),
     "model":     optional, the beat-signal model of the data: {"range_doppler_coupling",
                  "range_migration", "instantaneous_frequency"}, each true or false, all true by
                  default (the physics of raw data; false only for data compensated for that term)}

``carrier_hz`` is the frequency at the start of the sweep. Reported ranges and velocities refer to
the frame start (docs/detection.md, "Signal model").

(L1, Q along fast time; L2, G along chirps; L3, W along antennas.) Unknown keys are rejected with
a message naming the key. The format is documented in docs/detection-cli.md.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from typing import Any, Dict, Mapping, Optional, Tuple, Union

from .. import _core
from ..errors import InputError
from ..files import did_you_mean, read_json
from ..limits import INT_MAX
from .fftconfig import FftConfig, fft_config_from_dict
from .zoomconfig import ZoomConfig, zoom_config_from_dict

__all__ = ["Estimator", "Radar", "load_radar", "radar_from_dict", "preset_path"]

SPEED_OF_LIGHT = 299_792_458.0  # m/s, as kSpeedOfLight of the core
MAX_GRID_POINTS = 1 << 26  # 64 Mi pseudo-spectrum values (512 MiB of doubles): refuse larger grids

_MODEL_ORDERS = ("mdl", "aic")
_CLUTTER = ("none", "mean", "subspace")
_MODES = ("paper", "zoom")
_SAMPLING = ("complex", "real")
# The terms of the exact de-chirped phase (the core's SignalModel, tone_map.hpp), all on by default.
_MODEL_FIELDS = ("range_doppler_coupling", "range_migration", "instantaneous_frequency")


@dataclass(frozen=True)
class Estimator:
    """MUSIC settings (Choi 2018, section 4): sub-array sizes eq. (17), grid eq. (19), model order
    (MDL, AIC or a fixed K), clutter mitigation (section 6.1), forward-backward averaging and the
    mode: "paper" (the published whole-band method) or "zoom" (coarse cells, zoomed MUSIC, NLS)."""

    subarray: Tuple[int, int, int] = (8, 8, 2)
    grid: Tuple[int, int, int] = (512, 128, 64)
    model_order: Union[str, int] = "mdl"
    clutter: str = "none"
    forward_backward: bool = False
    mode: str = "paper"

    def music_options(self, threads: int = 0) -> "_core.MusicOptions":
        """These settings as the core's MusicOptions (the mode picks the Detector's method)."""
        return _core.MusicOptions(subarray=self.subarray, grid=self.grid, model_order=self.model_order,
                                  clutter=self.clutter, forward_backward=self.forward_backward, threads=threads)

    @property
    def method(self) -> str:
        """The core Detector's method for this mode: "music" (paper) or "zoom"."""
        return "music" if self.mode == "paper" else "zoom"


@dataclass(frozen=True)
class Radar:
    """One radar as read from RADAR.json: the core :class:`Waveform` (validated), the MUSIC
    :class:`Estimator` settings and the FFT-chain settings; ``source`` is the file it came from."""

    waveform: "_core.Waveform"
    estimator: Estimator = field(default_factory=Estimator)
    fft: FftConfig = field(default_factory=FftConfig)
    zoom: ZoomConfig = field(default_factory=ZoomConfig)
    source: Optional[str] = None

    def to_dict(self) -> Dict[str, Any]:
        """The RADAR.json document of this radar (optional keys only where set)."""
        w = self.waveform
        wf: Dict[str, Any] = {k: getattr(w, k) for k in _WAVEFORM_FIELDS}
        if w.sampling != "complex":
            wf["sampling"] = w.sampling
        if w.stated_field_of_view_rad is not None:
            wf["stated_field_of_view_deg"] = math.degrees(w.stated_field_of_view_rad)
        if w.required_max_range_m is not None:
            wf["required_max_range_m"] = w.required_max_range_m
        if w.tx != 1:
            wf["tx"] = w.tx
        e = self.estimator
        doc: Dict[str, Any] = {"waveform": wf,
               "estimator": {"subarray": list(e.subarray), "grid": list(e.grid), "model_order": e.model_order,
                             "clutter": e.clutter, "forward_backward": e.forward_backward, "mode": e.mode}}
        fft = self.fft.to_dict()
        if fft:
            doc["fft"] = fft
        zoom = self.zoom.to_dict()
        if zoom:
            doc["zoom"] = zoom
        model = {k: getattr(w.model, k) for k in _MODEL_FIELDS if not getattr(w.model, k)}
        if model:
            doc["model"] = model
        return doc


def preset_path(name: str) -> str:
    """The bundled RADAR.json preset ``name`` (``choi2018``, ``network``, ``small``, ``ti_xwr18xx``):
    ``data/radars/<name>.json`` where run from the repository, else the copy installed with the
    package (``fmcwnet/radars/``)."""
    here = os.path.join("data", "radars", f"{name}.json")
    if os.path.isfile(here):
        return here
    return os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "radars", f"{name}.json")


def load_radar(path: Union[str, os.PathLike]) -> Radar:
    """Read and validate a RADAR.json file; errors are :class:`InputError` naming file and field."""
    return radar_from_dict(read_json(path), source=os.fspath(path))


def radar_from_dict(doc: Any, source: Optional[str] = None) -> Radar:
    """Validate a RADAR.json document (already parsed) and return a :class:`Radar`."""
    v = _Validator(source)
    top = v.section(doc, "", ("waveform", "estimator"), ("fft", "zoom", "model"))
    wf = v.section(top["waveform"], "waveform", tuple(_WAVEFORM_FIELDS), _WAVEFORM_OPTIONAL)
    values: Dict[str, Any] = {k: v.number(wf[k], f"waveform.{k}", kind) for k, kind in _WAVEFORM_FIELDS.items()}
    if "sampling" in wf:
        values["sampling"] = v.choice(wf["sampling"], "waveform.sampling", _SAMPLING)
    if "stated_field_of_view_deg" in wf:
        fov = v.number(wf["stated_field_of_view_deg"], "waveform.stated_field_of_view_deg", "float")
        values["stated_field_of_view_rad"] = math.radians(fov)
    if "required_max_range_m" in wf:
        values["required_max_range_m"] = v.number(wf["required_max_range_m"], "waveform.required_max_range_m",
                                                  "float")
    if "tx" in wf:
        values["tx"] = v.number(wf["tx"], "waveform.tx", "int")
    if "model" in top:
        section = v.section(top["model"], "model", (), _MODEL_FIELDS)
        values["model"] = _core.SignalModel(**{k: v.boolean(section[k], f"model.{k}") for k in section})
    waveform = _core.Waveform(**values)
    try:
        waveform.validate()  # the core's checks (source "waveform", the field in the file's terms)
    except InputError as exc:
        raise InputError(exc.reason, source=source, field=_dotted("waveform", exc.field or "")) from None
    est = v.section(top["estimator"], "estimator", _ESTIMATOR_FIELDS)
    estimator = Estimator(
        subarray=v.triple(est["subarray"], "estimator.subarray"),
        grid=v.triple(est["grid"], "estimator.grid"),
        model_order=v.model_order(est["model_order"]),
        clutter=v.choice(est["clutter"], "estimator.clutter", _CLUTTER),
        forward_backward=v.boolean(est["forward_backward"], "estimator.forward_backward"),
        mode=v.choice(est["mode"], "estimator.mode", _MODES),
    )
    v.check_estimator(estimator, waveform)
    fft = fft_config_from_dict(top["fft"], v) if "fft" in top else FftConfig()
    zoom = ZoomConfig()
    if "zoom" in top:
        zoom = zoom_config_from_dict(top["zoom"], v)
        try:  # the core's checks of the zoom settings (DetectorOptions::validate), as the Detector runs them
            _core.Detector(waveform, "zoom", estimator.music_options(1), fft.fft_options(estimator.clutter, 1),
                           zoom.zoom_options(), 1)
        except InputError as exc:
            raise InputError(exc.reason, source=source, field=exc.field and _dotted(exc.source or "", exc.field)) \
                from None
    return Radar(waveform=waveform, estimator=estimator, fft=fft, zoom=zoom, source=source)


# Field name -> "float" (positive, finite), "int" (>= 1) or "spacing" (>= 0, 0 = one wavelength).
_WAVEFORM_FIELDS = {
    "carrier_hz": "float",
    "bandwidth_hz": "float",
    "chirp_s": "float",
    "chirp_interval_s": "float",
    "sample_rate_hz": "float",
    "samples_per_chirp": "int",
    "chirps_per_frame": "int",
    "rx": "int",
    "element_spacing_m": "spacing",
}
_WAVEFORM_OPTIONAL = ("sampling", "stated_field_of_view_deg", "required_max_range_m", "tx")
_ESTIMATOR_FIELDS = ("subarray", "grid", "model_order", "clutter", "forward_backward", "mode")


class _Validator:
    """Type and range checks of JSON values; every error names the file and the dotted field."""

    def __init__(self, source: Optional[str]) -> None:
        self.source = source

    def fail(self, field_name: str, message: str) -> InputError:
        return InputError(message, source=self.source, field=field_name or None)

    def section(self, obj: Any, name: str, required: Tuple[str, ...],
                optional: Tuple[str, ...] = ()) -> Mapping[str, Any]:
        what = f"section '{name}'" if name else "the document"
        if not isinstance(obj, dict):
            raise self.fail(name, f"{what} must be a JSON object, got {_json_type(obj)}")
        allowed = required + optional
        for key in obj:
            if key not in allowed:
                raise self.fail(_dotted(name, key),
                                f"unknown key{did_you_mean(key, allowed)} (allowed in {what}: {', '.join(allowed)})")
        for key in required:
            if key not in obj:
                raise self.fail(_dotted(name, key), "missing")
        return obj

    def number(self, x: Any, name: str, kind: str) -> Union[int, float]:
        if kind == "int":
            if isinstance(x, bool) or not isinstance(x, int):
                raise self.fail(name, f"must be an integer, got {_json_type(x)} {x!r}")
            if not 1 <= x <= INT_MAX:
                raise self.fail(name, f"must be in [1, {INT_MAX}], got {x}")
            return int(x)
        if isinstance(x, bool) or not isinstance(x, (int, float)):
            raise self.fail(name, f"must be a number, got {_json_type(x)} {x!r}")
        x = float(x)
        if not math.isfinite(x):
            raise self.fail(name, f"must be finite, got {x}")
        if kind == "spacing":
            if x < 0:
                raise self.fail(name, f"must be >= 0 (0 = one wavelength), got {x}")
        elif kind == "fraction":
            if not 0 < x < 1:
                raise self.fail(name, f"must be in (0, 1), got {x}")
        elif x <= 0:
            raise self.fail(name, f"must be positive, got {x}")
        return x

    def integers(self, x: Any, name: str, count: int, minimum: int) -> Tuple[int, ...]:
        if not isinstance(x, list) or len(x) != count:
            raise self.fail(name, f"must be a list of {count} integers, got {x!r}")
        out = []
        for i, e in enumerate(x):
            if isinstance(e, bool) or not isinstance(e, int):
                raise self.fail(name, f"entry {i} must be an integer, got {_json_type(e)} {e!r}")
            if not minimum <= e <= INT_MAX:
                raise self.fail(name, f"entry {i} must be in [{minimum}, {INT_MAX}], got {e}")
            out.append(int(e))
        return tuple(out)

    def triple(self, x: Any, name: str) -> Tuple[int, int, int]:
        a, b, c = self.integers(x, name, 3, 1)
        return (a, b, c)

    def choice(self, x: Any, name: str, allowed: Tuple[str, ...]) -> str:
        if not isinstance(x, str) or x not in allowed:
            raise self.fail(name, f"must be one of {', '.join(repr(a) for a in allowed)}, got {x!r}")
        return x

    def boolean(self, x: Any, name: str) -> bool:
        if not isinstance(x, bool):
            raise self.fail(name, f"must be true or false, got {x!r}")
        return x

    def model_order(self, x: Any) -> Union[str, int]:
        name = "estimator.model_order"
        if isinstance(x, str):
            return self.choice(x, name, _MODEL_ORDERS)
        if isinstance(x, bool) or not isinstance(x, int):
            raise self.fail(name, f"must be 'mdl', 'aic' or a positive integer K, got {x!r}")
        if not 1 <= x <= INT_MAX:
            raise self.fail(name, f"must be in [1, {INT_MAX}], got {x}")
        return int(x)

    def check_estimator(self, e: Estimator, w: "_core.Waveform") -> None:
        names = ("L1 (fast time)", "L2 (chirps)", "L3 (antennas)")
        dims = (("waveform.samples_per_chirp", w.samples_per_chirp), ("waveform.chirps_per_frame", w.chirps_per_frame),
                ("waveform.tx x waveform.rx", w.elements))
        for size, name, (dim_name, dim) in zip(e.subarray, names, dims):
            if size > dim:
                raise self.fail("estimator.subarray", f"{name} = {size} is larger than the cube ({dim_name} = {dim})")
        m = e.subarray[0] * e.subarray[1] * e.subarray[2]
        if m < 2:
            raise self.fail("estimator.subarray", "L1 * L2 * L3 must be at least 2")
        if isinstance(e.model_order, int) and e.model_order >= m:
            raise self.fail("estimator.model_order",
                            f"K = {e.model_order} must be below L1 * L2 * L3 = {m} (a noise subspace is needed)")
        points = e.grid[0] * e.grid[1] * e.grid[2]
        if points > MAX_GRID_POINTS:
            raise self.fail("estimator.grid", f"{points} grid points exceed the limit of {MAX_GRID_POINTS}")


def _dotted(section: str, key: str) -> str:
    return f"{section}.{key}" if section else key


def _json_type(x: Any) -> str:
    if x is None:
        return "null"
    if isinstance(x, bool):
        return "boolean"
    if isinstance(x, (int, float)):
        return "number"
    if isinstance(x, str):
        return "string"
    if isinstance(x, list):
        return "array"
    if isinstance(x, dict):
        return "object"
    return type(x).__name__
