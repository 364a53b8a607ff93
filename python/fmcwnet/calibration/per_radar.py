"""Each radar's answer of both calibration methods, in one shape: the fields of the core's
``RadarCalibration`` that a method fills (its result's ``radar_columns()``, one field table in the
bindings) as arrays over the radars, and the corrections.json record written from them by one rule:
an angle ``name_rad`` as ``name_deg`` in degrees, a number ``null`` when not finite, an east/north
pair as a list (docs/calibration.md)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Dict, List

import numpy as np

__all__ = ["PerRadar", "json_key", "json_value"]


def json_key(name: str) -> str:
    """The corrections.json key of a per-radar field: ``_rad`` -> ``_deg``."""
    return name[: -len("_rad")] + "_deg" if name.endswith("_rad") else name


def json_value(name: str, value: Any) -> Any:
    """A per-radar field's value for JSON: degrees for ``_rad``, ``None`` when not finite, lists of pairs."""
    if np.ndim(value):
        return [json_value(name, v) for v in value]
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    x = float(value)
    if not math.isfinite(x):
        return None
    return math.degrees(x) if name.endswith("_rad") else x


@dataclass
class PerRadar:
    """Per radar in site order: ``radar`` (the ids) and ``columns`` (field name -> array over the
    radars, :class:`_core.RadarCalibration`'s fields that the method fills). Each column is also an
    attribute: ``result.bias_rad``, ``result.std_rad``, ..."""

    radar: List[str]
    columns: Dict[str, np.ndarray]

    def __getattr__(self, name: str) -> np.ndarray:
        columns = self.__dict__.get("columns")
        if columns is not None and name in columns:
            return columns[name]
        raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")

    def radar_records(self) -> List[Dict[str, Any]]:
        """The corrections.json ``radars`` list: per radar its id and every column (:func:`json_key`)."""
        return [{"radar": r, **{json_key(k): json_value(k, v[i]) for k, v in self.columns.items()}}
                for i, r in enumerate(self.radar)]
