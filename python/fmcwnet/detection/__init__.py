"""Drone detection with a 24 GHz FMCW radar (Choi et al. 2018), on numpy cubes of shape (L, P, N).

- :func:`load_radar` / :func:`radar_from_dict`: RADAR.json (waveform + estimator settings), validated.
- :class:`Detector`: the streaming detector of one radar (construct once, ``process(cube)`` per
  frame; complex or int16 I/Q cubes, GIL released, no copy of C-contiguous input).
- :func:`detect`: one frame through a :class:`Detector`: smoothed 3D autocorrelation + MUSIC (modes "paper" and "zoom") or the FFT + CFAR
  chain; returns :class:`FrameDetections` (a structured array of range_m, azimuth_deg,
  radial_velocity_mps, power_db, plus the model order).
- :func:`simulate_frame`: beat samples of point targets and stationary clutter in white noise.
- :func:`plot_detection_maps`: range-Doppler and range-azimuth maps with the detections marked.
- :mod:`fmcwnet.detection.reference`: a plain numpy implementation of eqs. (16)-(22) (the check).
- :mod:`fmcwnet.detection.study`: RMSE against the Cramer-Rao bound over an SNR sweep.
"""

from .api import Target, check_cube, detect, load_cube, simulate_frame
from .detector import DETECTION_DTYPE, Detector, FrameDetections
from .fftconfig import FftConfig
from .zoomconfig import ZoomConfig
from .maps import DetectionMaps
from .plotting import plot_detection_maps
from .radar import Estimator, Radar, load_radar, radar_from_dict

__all__ = ["DETECTION_DTYPE", "Detector", "FrameDetections", "Target", "check_cube", "detect", "load_cube", "simulate_frame",
           "FftConfig", "ZoomConfig", "DetectionMaps", "plot_detection_maps", "Estimator", "Radar", "load_radar",
           "radar_from_dict"]
