"""The streaming detector: :class:`Detector` wraps the core's ``Detector`` (validated and planned
once, a persistent worker pool), ``process(cube)`` per frame with the GIL released and no copy of
a C-contiguous cube."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Dict, Iterator, Optional

import numpy as np

from .. import _core
from ..errors import InputError
from .radar import Radar

__all__ = ["DETECTION_DTYPE", "Detector", "FrameDetections", "METHODS"]

# Detector methods: the paper's MUSIC, the zoomed MUSIC chain, the FFT + CFAR chain.
METHODS = ("music", "zoom", "fft")

# One detection: range (m), azimuth (deg, positive toward element 0), radial velocity (m/s,
# positive = receding) and power (dB).
DETECTION_DTYPE = np.dtype([("range_m", "f8"), ("azimuth_deg", "f8"), ("radial_velocity_mps", "f8"),
                            ("power_db", "f8")])


@dataclass
class FrameDetections:
    """What a detector found in one frame (list-like: ``len``, indexing and iteration give the
    detections).

    ``detections`` is a structured array of :data:`DETECTION_DTYPE`, strongest first;
    ``method`` is "music" or "fft" and ``mode`` "paper", "zoom" (MUSIC) or "cfar" (FFT);
    ``model_order`` is K (MDL/AIC or the given K for MUSIC, the number of detections for the zoom
    and FFT chains); ``objects`` and ``windows_dropped``: zoom only, the objects found and those
    beyond the ``max_windows`` budget (not zoomed); ``extended_fits``: zoom only, detections of
    extended targets (refined coarsely, ``RefineOptions.max_joint_group``); ``maps`` holds the range-Doppler and
    range-azimuth maps when :func:`fmcwnet.detection.detect` was asked for them.
    """

    model_order: int
    detections: np.ndarray
    method: str
    mode: str
    objects: int = 0
    windows_dropped: int = 0
    extended_fits: int = 0
    maps: Optional[Any] = field(default=None)

    def __len__(self) -> int:
        return len(self.detections)

    def __getitem__(self, i: Any) -> Any:
        return self.detections[i]

    def __iter__(self) -> Iterator[Any]:
        return iter(self.detections)

    def to_dict(self) -> Dict[str, Any]:
        """The detections.json document."""
        return {"model_order": int(self.model_order),
                "detections": [{name: float(d[name]) for name in DETECTION_DTYPE.names} for d in self.detections]}


# Detector method -> (FrameDetections.method, .mode): the CLI's method and the MUSIC mode.
_LABELS = {"music": ("music", "paper"), "zoom": ("music", "zoom"), "fft": ("fft", "cfar")}


class Detector:
    """Detector of one radar: construct once, then :meth:`process` one frame after another.

    ``method`` "music" (the paper's MUSIC), "zoom" or "fft"; default: the radar's estimator mode
    ("paper" -> "music", "zoom" -> "zoom"). ``threads`` 0 = all cores; results are the same on any
    number. Frames may be processed from several Python threads (one after the other).
    """

    def __init__(self, radar: Radar, threads: int = 0, *, method: Optional[str] = None) -> None:
        if method is None:
            method = radar.estimator.method
        if method not in METHODS:
            raise InputError(f"must be one of {', '.join(METHODS)}, got {method!r}", field="method")
        if isinstance(threads, bool) or not isinstance(threads, int) or threads < 0:
            raise InputError(f"must be an integer >= 0 (0 = all cores), got {threads!r}", field="threads")
        est = radar.estimator
        try:
            self._detector = _core.Detector(radar.waveform, method, est.music_options(threads),
                                            radar.fft.fft_options(est.clutter, threads), radar.zoom.zoom_options(),
                                            threads)
        except ValueError as exc:
            raise InputError(str(exc), source=radar.source) from None
        self.radar = radar
        self.method = method

    @property
    def threads(self) -> int:
        """Threads in use (0 resolved to the number of cores)."""
        return int(self._detector.threads)

    def process(self, cube: np.ndarray) -> FrameDetections:
        """Detections of one frame: complex64 / complex128 (L, P, N) or int16 (L, P, N, 2) I/Q
        pairs; a C-contiguous array is read in place."""
        try:
            result = self._detector.process(cube)
        except ValueError as exc:
            raise InputError(str(exc), field="cube") from None
        return frame_detections(result, self.method)


def frame_detections(result: Any, method: str) -> FrameDetections:
    """A core DetectionResult as :class:`FrameDetections`."""
    table = np.array([(d.range_m, math.degrees(d.azimuth_rad), d.radial_velocity_mps, d.power_db)
                      for d in result.detections], dtype=DETECTION_DTYPE)
    label, mode = _LABELS[method]
    return FrameDetections(model_order=int(result.model_order), detections=table, method=label, mode=mode,
                           objects=int(result.objects),
                           windows_dropped=int(result.windows_dropped), extended_fits=int(result.extended_fits))
