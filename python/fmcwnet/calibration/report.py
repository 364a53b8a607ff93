"""How calibration results are reported by both methods: angles as degrees text and JSON values,
right-aligned tables, the columns against a simulated flight's truth and the 99 % Gaussian factor."""

from __future__ import annotations

import math
from statistics import NormalDist
from typing import List, Optional, Sequence

from .._core import wrap_angle

__all__ = ["num", "deg_or_none", "deg_text", "table", "TRUTH_HEAD", "truth_cells", "P99_SIGMAS"]

TRUTH_HEAD = ["true_bias_deg", "error_deg", "error/std"]
P99_SIGMAS = NormalDist().inv_cdf(0.995)  # |N(0, s)| <= 2.576 s with probability 0.99 (Gaussian)


def num(x: float) -> Optional[float]:
    """A number for JSON; ``None`` (null) when not finite."""
    return float(x) if math.isfinite(float(x)) else None


def deg_or_none(x: float) -> Optional[float]:
    """Radians as degrees for JSON; ``None`` (null) when not finite."""
    return math.degrees(float(x)) if math.isfinite(float(x)) else None


def deg_text(x: float, digits: int, sign: str = "") -> str:
    """Radians as degrees text (``nan`` when not finite)."""
    return f"{math.degrees(float(x)):{sign}.{digits}f}" if math.isfinite(float(x)) else "nan"


def truth_cells(bias_rad: float, std_rad: float, true_bias_rad: float) -> List[str]:
    """The cells under :data:`TRUTH_HEAD`: the true bias, the error left and error / std."""
    err = wrap_angle(bias_rad - true_bias_rad)
    ratio = f"{err / std_rad:+.2f}" if math.isfinite(err) and std_rad > 0 else "-"
    return [deg_text(true_bias_rad, 4, "+"), deg_text(err, 4, "+"), ratio]


def table(head: Sequence[str], rows: Sequence[Sequence[str]], *, sep: str = "  ", pad: int = 0,
          min_width: int = 0, label: bool = False) -> List[str]:
    """Right-aligned columns: the header line, then one line per row. Each column is as wide as
    its longest cell plus ``pad`` (at least ``min_width``), columns joined by ``sep``; with
    ``label`` the first column (the row names) is left-aligned."""
    widths = [max(min_width, *(len(c) + pad for c in [h, *(r[k] for r in rows)])) for k, h in enumerate(head)]

    def line(cells: Sequence[str]) -> str:
        return sep.join(c.ljust(w) if label and k == 0 else c.rjust(w) for k, (c, w) in enumerate(zip(cells, widths)))

    return [line(head)] + [line(row) for row in rows]
