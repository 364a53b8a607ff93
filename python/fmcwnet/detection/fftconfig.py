"""The optional ``"fft"`` section of RADAR.json: settings of the conventional chain (windowed range
and Doppler FFTs, 2D CFAR, phase-comparison azimuth). Every key is optional; defaults below.

    "fft": {"range_window": "hann", "doppler_window": "hann",  # rectangular | hann | hamming | blackman
            "range_padding": 1, "doppler_padding": 1,          # FFT length = padding * N (or * P)
            "cfar": "ca",                                      # ca (cell averaging) | os (ordered statistic)
            "guard": [2, 2], "train": [8, 4],                  # cells each side: [range, Doppler]
            "pfa": 1e-6, "os_rank_fraction": 0.75,             # false alarms per cell; OS rank k / M
            "max_detections": 0}                               # 0 = every CFAR cluster
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any, Dict, Tuple

from .. import _core

__all__ = ["FftConfig", "fft_config_from_dict"]

WINDOWS = ("rectangular", "hann", "hamming", "blackman")
CFAR_KINDS = ("ca", "os")


@dataclass(frozen=True)
class FftConfig:
    """Settings of the FFT + CFAR chain (the ``"fft"`` section of RADAR.json)."""

    range_window: str = "hann"
    doppler_window: str = "hann"
    range_padding: int = 1
    doppler_padding: int = 1
    cfar: str = "ca"
    guard: Tuple[int, int] = (2, 2)
    train: Tuple[int, int] = (8, 4)
    pfa: float = 1e-6
    os_rank_fraction: float = 0.75
    max_detections: int = 0

    def to_dict(self) -> Dict[str, Any]:
        """The keys that differ from the defaults, as they appear in RADAR.json."""
        default = FftConfig()
        out: Dict[str, Any] = {}
        for f in fields(self):
            value = getattr(self, f.name)
            if value != getattr(default, f.name):
                out[f.name] = list(value) if isinstance(value, tuple) else value
        return out

    def fft_options(self, clutter: str = "none", threads: int = 0) -> "_core.FftOptions":
        """These settings as the core's FftOptions; any clutter mitigation other than "none"
        removes the mean over chirps before the FFTs (section 6.1's first step)."""
        rd = _core.RangeDopplerOptions(range_window=self.range_window, doppler_window=self.doppler_window,
                                       range_padding=self.range_padding, doppler_padding=self.doppler_padding,
                                       remove_chirp_mean=clutter != "none")
        cfar = _core.CfarOptions(kind=self.cfar, guard_range=self.guard[0], guard_doppler=self.guard[1],
                                 train_range=self.train[0], train_doppler=self.train[1], pfa=self.pfa,
                                 os_rank_fraction=self.os_rank_fraction, threads=threads)
        return _core.FftOptions(map=rd, cfar=cfar, max_detections=self.max_detections)


def fft_config_from_dict(doc: Any, v: Any) -> FftConfig:
    """Validate the ``"fft"`` section with the RADAR.json validator ``v`` (errors name the key)."""
    keys = tuple(f.name for f in fields(FftConfig))
    sec = v.section(doc, "fft", (), keys)
    out: Dict[str, Any] = {}
    for key in ("range_window", "doppler_window"):
        if key in sec:
            out[key] = v.choice(sec[key], f"fft.{key}", WINDOWS)
    for key in ("range_padding", "doppler_padding"):
        if key in sec:
            out[key] = v.number(sec[key], f"fft.{key}", "int")
    if "cfar" in sec:
        out["cfar"] = v.choice(sec["cfar"], "fft.cfar", CFAR_KINDS)
    if "guard" in sec:
        out["guard"] = v.integers(sec["guard"], "fft.guard", 2, 0)
    if "train" in sec:
        out["train"] = v.integers(sec["train"], "fft.train", 2, 1)
    if "pfa" in sec:
        out["pfa"] = v.number(sec["pfa"], "fft.pfa", "fraction")
    if "os_rank_fraction" in sec:
        out["os_rank_fraction"] = v.number(sec["os_rank_fraction"], "fft.os_rank_fraction", "fraction")
    if "max_detections" in sec:
        m = sec["max_detections"]
        if isinstance(m, bool) or not isinstance(m, int) or m < 0:
            raise v.fail("fft.max_detections", f"must be an integer >= 0 (0 = all), got {m!r}")
        out["max_detections"] = m
    return FftConfig(**out)
