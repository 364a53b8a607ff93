"""One line on where a Python benchmark ran: CPU model and count, how the extension was built,
and the load average (docs: every figure is reported with machine, build flags and load)."""

from __future__ import annotations

import os
import platform
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def _extension_build() -> str:
    """The fmcwnet extension's CMake build type and FMCWNET_NATIVE, from the pip build's cache."""
    caches = sorted((REPO / "build").glob("cp3*/CMakeCache.txt"))
    if not caches:
        return "extension build unknown"
    values = {}
    for line in caches[-1].read_text().splitlines():
        for key in ("CMAKE_BUILD_TYPE", "FMCWNET_NATIVE", "CMAKE_CXX_FLAGS"):
            if line.startswith(key + ":"):
                values[key] = line.split("=", 1)[1]
    return (f"extension {values.get('CMAKE_BUILD_TYPE', '?')}, FMCWNET_NATIVE={values.get('FMCWNET_NATIVE', '?')}"
            f"{', CXXFLAGS ' + values['CMAKE_CXX_FLAGS'] if values.get('CMAKE_CXX_FLAGS') else ''}")


def load() -> str:
    return "load average " + " ".join(f"{x:.2f}" for x in os.getloadavg())


def describe() -> str:
    return f"machine: {_cpu_model()}, {os.cpu_count()} CPUs; {_extension_build()}; {load()}"
