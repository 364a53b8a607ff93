"""The optional ``"zoom"`` section of RADAR.json: settings of the zoom method (the core's
ZoomOptions, zoom.hpp). Every key is optional; defaults below.

    "zoom": {"grid": [128, 64, 32],          # the windows' MUSIC grid (estimator.grid is the paper's whole band)
             "max_windows": 8,               # objects zoomed per frame, strongest first (the rest counted)
             "max_peaks_per_window": 4, "max_model_order": 8,
             "range_decimation": 0, "doppler_decimation": 0,  # 0 = automatic
             "snapshot_ratio": 2.0, "stopband_db": 50.0}

Ranges are checked by the core when the Detector is built (errors name ``zoom.<key>``).
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any, Dict, Tuple

from .. import _core
from ..limits import INT_MAX

__all__ = ["ZoomConfig", "zoom_config_from_dict"]


@dataclass(frozen=True)
class ZoomConfig:
    """Settings of the zoom method (the ``"zoom"`` section of RADAR.json)."""

    grid: Tuple[int, int, int] = (128, 64, 32)
    max_windows: int = 8
    max_peaks_per_window: int = 4
    max_model_order: int = 8
    range_decimation: int = 0
    doppler_decimation: int = 0
    snapshot_ratio: float = 2.0
    stopband_db: float = 50.0

    def to_dict(self) -> Dict[str, Any]:
        """The keys that differ from the defaults, as they appear in RADAR.json."""
        default = ZoomConfig()
        return {f.name: list(getattr(self, f.name)) if f.name == "grid" else getattr(self, f.name)
                for f in fields(self) if getattr(self, f.name) != getattr(default, f.name)}

    def zoom_options(self) -> "_core.ZoomOptions":
        """These settings as the core's ZoomOptions."""
        o = _core.ZoomOptions()
        for f in fields(self):
            setattr(o, f.name, getattr(self, f.name))
        return o


_INTEGERS = ("max_windows", "max_peaks_per_window", "max_model_order")
_DECIMATIONS = ("range_decimation", "doppler_decimation")
_NUMBERS = ("snapshot_ratio", "stopband_db")


def zoom_config_from_dict(doc: Any, v: Any) -> ZoomConfig:
    """Validate the ``"zoom"`` section with the RADAR.json validator ``v`` (errors name the key)."""
    sec = v.section(doc, "zoom", (), tuple(f.name for f in fields(ZoomConfig)))
    out: Dict[str, Any] = {}
    if "grid" in sec:
        out["grid"] = v.triple(sec["grid"], "zoom.grid")
    for key in _INTEGERS:
        if key in sec:
            out[key] = v.number(sec[key], f"zoom.{key}", "int")
    for key in _DECIMATIONS:
        if key in sec:
            d = sec[key]
            if isinstance(d, bool) or not isinstance(d, int) or not 0 <= d <= INT_MAX:
                raise v.fail(f"zoom.{key}", f"must be an integer in [0, {INT_MAX}] (0 = automatic), got {d!r}")
            out[key] = d
    for key in _NUMBERS:
        if key in sec:
            out[key] = v.number(sec[key], f"zoom.{key}", "float")
    return ZoomConfig(**out)
