"""Range-Doppler and range-azimuth maps of one frame, for plots like Choi 2018, Figs. 17-19.

MUSIC: max projections of the whole-band 3D pseudo-spectrum (eq. (20) corrected) over azimuth and
over Doppler, as the paper draws them. FFT: the range-Doppler power map of the conventional chain
(summed over the elements) and, beside it, the zero-padded azimuth DFT across the elements at each
range-Doppler cell, maximised over Doppler.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Optional

import numpy as np

from .. import _core

if TYPE_CHECKING:  # pragma: no cover
    from .radar import Radar

__all__ = ["DetectionMaps", "music_maps", "fft_maps"]


@dataclass
class DetectionMaps:
    """Two 2D maps of one frame, in dB, on their axes (SI units except the azimuth axis in degrees).

    ``range_doppler[i, j]`` is at (``range_m[i]``, ``velocity_mps[j]``) and ``range_azimuth[i, j]``
    at (``range_m[i]``, ``azimuth_deg[j]``). ``label`` says what the maps show.
    """

    range_m: np.ndarray
    velocity_mps: np.ndarray
    azimuth_deg: np.ndarray
    range_doppler: np.ndarray
    range_azimuth: np.ndarray
    label: str = ""


def music_maps(cube: np.ndarray, radar: "Radar", threads: int = 0) -> DetectionMaps:
    """Max projections of the paper-mode pseudo-spectrum on the estimator's grid (fast evaluation)."""
    spectrum = _core.music_spectrum(cube, radar.waveform, radar.estimator.music_options(threads), "fast")
    azimuth = np.degrees(np.asarray(spectrum.azimuth_rad))
    keep = np.isfinite(azimuth)  # grid points beyond +-90 deg (d < lambda / 2) map to no angle
    return DetectionMaps(range_m=np.asarray(spectrum.range_m),
                         velocity_mps=np.asarray(spectrum.radial_velocity_mps),
                         azimuth_deg=azimuth[keep],
                         range_doppler=_db(spectrum.range_doppler()),
                         range_azimuth=_db(np.asarray(spectrum.range_azimuth())[:, keep]),
                         label=f"whole-band MUSIC pseudo-spectrum, K = {spectrum.model_order}")


def fft_maps(cube: np.ndarray, radar: "Radar", threads: int = 0, azimuth_bins: Optional[int] = None) -> DetectionMaps:
    """FFT power maps; the azimuth DFT has ``azimuth_bins`` points (default: the estimator's W)."""
    w = radar.waveform
    options = radar.fft.fft_options(radar.estimator.clutter, threads)
    rd = _core.range_doppler_map(cube, w, options.map)
    spectrum = np.asarray(rd.spectrum)  # (L, P_fft, N_fft), Doppler centred
    valid = int(rd.valid_range_bins)
    range_m = np.asarray(rd.range_m(w))[:valid]
    velocity = np.asarray(rd.radial_velocity_mps(w))
    bins = azimuth_bins or radar.estimator.grid[2]
    spatial = (np.arange(bins) - bins // 2) / bins  # cycles per element
    sin_az = spatial * w.wavelength_m / w.spacing_m
    keep = np.abs(sin_az) <= 1.0
    # matched filter across the elements: sum_l X_l exp(-j 2 pi nu l) (beat model of docs/conventions.md)
    steer = np.exp(-2j * np.pi * np.outer(spatial[keep], np.arange(spectrum.shape[0])))  # (W', L)
    beam = np.einsum("al,lmk->amk", steer, spectrum[:, :, :valid])  # (W', P_fft, valid)
    return DetectionMaps(range_m=range_m, velocity_mps=velocity, azimuth_deg=np.degrees(np.arcsin(sin_az[keep])),
                         range_doppler=_db(np.asarray(rd.power)[:, :valid].T),
                         range_azimuth=_db((np.abs(beam) ** 2).max(axis=1).T),
                         label="FFT power")


def _db(values: np.ndarray) -> np.ndarray:
    v = np.asarray(values, dtype=float)
    tiny = np.finfo(float).tiny
    return 10.0 * np.log10(np.maximum(v, tiny))

