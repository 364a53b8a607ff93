"""Text shared by the calibration tables of both methods: angles as degrees text, right-aligned
columns and the columns against a simulated flight's truth."""

from __future__ import annotations

import math
from typing import List, Optional, Sequence

__all__ = ["wrap", "deg_or_none", "deg_text", "table", "TRUTH_HEAD", "truth_cells"]

TRUTH_HEAD = ["true_bias_deg", "error_deg", "error/std"]


def wrap(a: float) -> float:
    """An angle in radians wrapped to [-pi, pi]."""
    return math.remainder(float(a), 2.0 * math.pi)


def deg_or_none(x: float) -> Optional[float]:
    """Radians as degrees for JSON; ``None`` (null) when not finite."""
    return math.degrees(float(x)) if math.isfinite(float(x)) else None


def deg_text(x: float, digits: int, sign: str = "") -> str:
    """Radians as degrees text (``nan`` when not finite)."""
    return f"{math.degrees(float(x)):{sign}.{digits}f}" if math.isfinite(float(x)) else "nan"


def truth_cells(bias_rad: float, std_rad: float, true_bias_rad: float) -> List[str]:
    """The cells under :data:`TRUTH_HEAD`: the true bias, the error left and error / std."""
    err = wrap(bias_rad - true_bias_rad)
    ratio = f"{err / std_rad:+.2f}" if math.isfinite(err) and std_rad > 0 else "-"
    return [deg_text(true_bias_rad, 4, "+"), deg_text(err, 4, "+"), ratio]


def table(head: Sequence[str], rows: Sequence[Sequence[str]]) -> List[str]:
    """Right-aligned columns: the header line, then one line per row."""
    widths = [max(len(h), *(len(r[k]) for r in rows)) for k, h in enumerate(head)]
    lines = ["  ".join(h.rjust(w) for h, w in zip(head, widths))]
    lines += ["  ".join(c.rjust(w) for c, w in zip(row, widths)) for row in rows]
    return lines
