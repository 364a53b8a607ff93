"""The ranges of the core's integer types, checked where Python ints cross into C++.

The core validates every count against its own budgets (``fmcwnet/core/limits.hpp``: memory,
runs, plots, grid points, ...), naming the limit. A Python int beyond the C++ type never reaches
it (pybind11 would raise a bare ``TypeError``), so values bound for an ``int`` or a
``std::uint64_t`` are checked here first, with the field (a CLI flag or a file's key) named.
"""

from __future__ import annotations

from typing import Optional

from .errors import InputError

__all__ = ["INT_MAX", "UINT64_MAX", "check_int", "check_seed"]

INT_MAX = 2**31 - 1  # C++ int
UINT64_MAX = 2**64 - 1  # std::uint64_t (seeds)


def check_int(value: int, field: str, low: int = 0, high: int = INT_MAX, *, source: Optional[str] = None) -> int:
    """``value`` if ``low <= value <= high`` (default: a non-negative C++ int), else InputError."""
    if isinstance(value, bool) or not isinstance(value, int):
        raise InputError(f"must be an integer, got {value!r}", source=source, field=field)
    if not low <= value <= high:
        raise InputError(f"must be in [{low}, {high}], got {value}", source=source, field=field)
    return value


def check_seed(seed: int, field: str = "--seed") -> int:
    """A seed: the core's ``std::uint64_t``."""
    return check_int(seed, field, 0, UINT64_MAX)
