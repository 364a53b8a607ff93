"""A straightforward numpy implementation of Choi 2018, eqs. (16)-(22), corrected per docs/conventions.md.

Independent of the C++ core: it is the check of fmcwnet's spectrum in the tests and the baseline
of bench/python/bench_detection.py. Nothing here is fast on purpose: the autocorrelation is the
sum of eq. (16) written as one product of the snapshot matrix, the EVD is ``np.linalg.eigh``, and
the pseudo-spectrum of eq. (20) is evaluated steering vector by steering vector over the grid
(``spectrum="direct"``) or, as a numpy user would speed it up, by one zero-padded FFT per
signal-subspace vector (``spectrum="fft"``, :func:`music_spectrum_fft`; the baseline of
bench/python/bench_detector.py).

Snapshot ordering (eq. (17), one order kept everywhere): index ``i = (i3 * L2 + i2) * L1 + i1``
with i1 along fast time, i2 along chirps, i3 along antennas, so the steering vector of eq. (19)
is ``s_w (antennas) kron s_g (chirps) kron s_q (fast time)``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Iterable, List, Tuple, Union

import numpy as np

from .radar import SPEED_OF_LIGHT

__all__ = [
    "smoothed_autocorrelation",
    "model_order",
    "music_spectrum_direct",
    "music_spectrum_fft",
    "grid_frequencies",
    "spectrum_peaks",
    "ReferenceResult",
    "music_reference",
    "dechirped_cube",
]


def smoothed_autocorrelation(cube: np.ndarray, subarray: Tuple[int, int, int],
                             forward_backward: bool = False) -> Tuple[np.ndarray, int]:
    """Eq. (16): R = sum over (l, p, n) of y_{l,p,n} y_{l,p,n}^H, with y stacked as in eq. (17).

    Returns ``(R, snapshots)``; R is not normalised by the number of snapshots. With
    ``forward_backward``, R <- (R + J conj(R) J) / 2 (J the exchange matrix).
    """
    l1, l2, l3 = subarray
    m = l1 * l2 * l3
    windows = np.lib.stride_tricks.sliding_window_view(np.asarray(cube, dtype=np.complex128), (l3, l2, l1))
    r = np.zeros((m, m), dtype=np.complex128)
    count = 0
    for p in range(windows.shape[1]):  # one chirp offset at a time: the snapshot copy stays small
        snapshots = windows[:, p].reshape(-1, m)  # rows y^T, column index (i3*L2 + i2)*L1 + i1
        r += snapshots.T @ snapshots.conj()
        count += snapshots.shape[0]
    if forward_backward:
        r = 0.5 * (r + r[::-1, ::-1].conj())
    return r, count


def model_order(eigenvalues: np.ndarray, snapshots: int, criterion: str = "mdl") -> int:
    """Number of signals by MDL or AIC (Wax and Kailath 1985, the paper's ref. [27]).

    ``eigenvalues`` in any order; the criterion is minimised over k = 0 .. M-1.
    """
    lam = np.sort(np.maximum(np.asarray(eigenvalues, dtype=float), 0.0))[::-1]
    m = lam.size
    lam = np.maximum(lam, lam[0] * 1e-300 if lam[0] > 0 else 1e-300)
    best_k, best = 0, np.inf
    for k in range(m):
        tail = lam[k:]
        log_ratio = np.mean(np.log(tail)) - np.log(np.mean(tail))  # log(geometric / arithmetic mean)
        likelihood = -snapshots * (m - k) * log_ratio
        if criterion == "mdl":
            value = likelihood + 0.5 * k * (2 * m - k) * np.log(snapshots)
        else:
            value = 2.0 * likelihood + 2.0 * k * (2 * m - k)
        if value < best:
            best_k, best = k, value
    return best_k


def grid_frequencies(grid: Tuple[int, int, int]) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Eq. (19) grids as spatial frequencies in cycles per sample: q/Q for q = 0..Q-1 (fast time),
    g/G and w/W for g, w = -G/2..G/2-1, -W/2..W/2-1 (chirps, antennas)."""
    q, g, w = grid
    return np.arange(q) / q, (np.arange(g) - g // 2) / g, (np.arange(w) - w // 2) / w


def music_spectrum_direct(signal_subspace: np.ndarray, subarray: Tuple[int, int, int],
                          grid: Tuple[int, int, int]) -> np.ndarray:
    """Eq. (20) corrected: P = 1 / (||a||^2 - ||Us^H a||^2), a = s_w kron s_g kron s_q (eq. (19)).

    Returns an array of shape (Q, G, W) over :func:`grid_frequencies`. Every grid point gets its own
    steering vector (built one range bin at a time, all Doppler x azimuth points at once).
    """
    l1, l2, l3 = subarray
    m = l1 * l2 * l3
    fq, fg, fw = grid_frequencies(grid)
    us_conj = np.asarray(signal_subspace, dtype=np.complex128).conj()
    s_q = np.exp(2j * np.pi * fq[:, None] * np.arange(l1))  # (Q, L1), eq. (19)
    s_g = np.exp(2j * np.pi * fg[:, None] * np.arange(l2))  # (G, L2)
    s_w = np.exp(2j * np.pi * fw[:, None] * np.arange(l3))  # (W, L3)
    doppler_azimuth = s_g[:, None, None, :, None] * s_w[None, :, :, None, None]  # (G, W, L3, L2, 1)
    out = np.empty(grid, dtype=float)
    for iq in range(grid[0]):
        steering = (doppler_azimuth * s_q[iq]).reshape(grid[1] * grid[2], m)  # one row per (g, w)
        projection = np.abs(steering @ us_conj) ** 2  # |s^H u_k|^2 = |a^T conj(u_k)|^2
        out[iq] = (1.0 / np.maximum(m - projection.sum(axis=1), 1e-12 * m)).reshape(grid[1], grid[2])
    return out


def music_spectrum_fft(signal_subspace: np.ndarray, subarray: Tuple[int, int, int],
                       grid: Tuple[int, int, int]) -> np.ndarray:
    """Eq. (20) corrected as :func:`music_spectrum_direct`, with a^T conj(u_k) over the whole grid
    from one zero-padded inverse FFT of conj(u_k) (shape (L3, L2, L1) padded to (W, G, Q)); the
    grid of :func:`grid_frequencies` (Doppler and azimuth centred). Shape (Q, G, W)."""
    l1, l2, l3 = subarray
    m = l1 * l2 * l3
    q, g, w = grid
    projection = np.zeros((w, g, q))
    for u in np.asarray(signal_subspace, dtype=np.complex128).T:
        padded = np.zeros((w, g, q), dtype=np.complex128)
        padded[:l3, :l2, :l1] = u.conj().reshape(l3, l2, l1)
        projection += np.abs(np.fft.ifftn(padded) * (w * g * q)) ** 2  # sum_i e^{+j 2 pi f i} conj(u)_i
    projection = np.fft.fftshift(projection, axes=(0, 1))  # g, w from -G/2, -W/2
    return (1.0 / np.maximum(m - projection, 1e-12 * m)).transpose(2, 1, 0)


def spectrum_peaks(spectrum: np.ndarray, count: int) -> List[Tuple[float, float, float, float]]:
    """Eq. (21): the ``count`` largest local maxima of a (Q, G, W) spectrum, strongest first.

    Neighbourhoods wrap along Doppler and azimuth (and along range too: complex fast-time
    frequencies are periodic). Each peak is refined by a parabola through log P along each axis.
    Returns ``(q, g, w, value)`` with fractional indices in grid units (g, w centred: 0 = DC).
    """
    logp = np.log(spectrum)
    is_max = np.ones(spectrum.shape, dtype=bool)
    for dq in (-1, 0, 1):
        for dg in (-1, 0, 1):
            for dw in (-1, 0, 1):
                if dq or dg or dw:
                    shifted = np.roll(logp, (dq, dg, dw), axis=(0, 1, 2))
                    is_max &= logp >= shifted
    idx = np.argwhere(is_max)
    order = np.argsort(logp[is_max])[::-1][:count]
    peaks = []
    shape = spectrum.shape
    for q, g, w in idx[order]:
        frac = []
        for axis, i in enumerate((q, g, w)):
            lo, hi = [q, g, w], [q, g, w]
            lo[axis] = (i - 1) % shape[axis]
            hi[axis] = (i + 1) % shape[axis]
            a, b, c = logp[tuple(lo)], logp[q, g, w], logp[tuple(hi)]
            den = a - 2 * b + c
            frac.append(0.5 * (a - c) / den if den < 0 else 0.0)
        peaks.append((q + frac[0], g - shape[1] // 2 + frac[1], w - shape[2] // 2 + frac[2],
                      float(spectrum[q, g, w])))
    return peaks


@dataclass
class ReferenceResult:
    """What :func:`music_reference` found: model order, spectrum and detections (SI units)."""

    model_order: int
    spectrum: np.ndarray  # (Q, G, W)
    range_m: np.ndarray
    azimuth_rad: np.ndarray
    radial_velocity_mps: np.ndarray
    power_db: np.ndarray  # pseudo-spectrum value at the peak, dB


def music_reference(cube: np.ndarray, waveform: Any, subarray: Tuple[int, int, int],
                    grid: Tuple[int, int, int], order: Union[str, int] = "mdl",
                    forward_backward: bool = False, clutter: str = "none",
                    spectrum: str = "direct") -> ReferenceResult:
    """Eqs. (16)-(22) end to end on one frame of shape (L, P, N): the paper's mode. ``waveform``
    is anything with the RADAR.json waveform fields (e.g. the core Waveform); ``spectrum``
    "direct" (:func:`music_spectrum_direct`) or "fft" (:func:`music_spectrum_fft`)."""
    cube = np.asarray(cube, dtype=np.complex128)
    if clutter == "mean":  # section 6.1: remove the zero-Doppler part (mean over chirps)
        cube = cube - cube.mean(axis=1, keepdims=True)
    elif clutter != "none":
        raise ValueError(f"reference: clutter {clutter!r} not available (none | mean)")
    r, snapshots = smoothed_autocorrelation(cube, subarray, forward_backward)
    eigenvalues, eigenvectors = np.linalg.eigh(r)  # eq. (18), ascending
    k = order if isinstance(order, int) else model_order(eigenvalues, snapshots, order)
    k = max(k, 1)
    evaluate = {"direct": music_spectrum_direct, "fft": music_spectrum_fft}[spectrum]
    values = evaluate(eigenvectors[:, ::-1][:, :k], subarray, grid)
    peaks = np.array(spectrum_peaks(values, k)).reshape(-1, 4)
    q, g, w = grid
    slope = waveform.bandwidth_hz / waveform.chirp_s  # S = B / T_sym, Hz/s (eq. (1) erratum)
    wavelength = SPEED_OF_LIGHT / waveform.carrier_hz
    spacing = waveform.element_spacing_m or wavelength
    # eq. (22) corrected: index -> spatial frequency -> f_b = 2 S R / c, f_v = 2 v / lambda, (d/lambda) sin
    range_m = SPEED_OF_LIGHT * (peaks[:, 0] / q * waveform.sample_rate_hz) / (2.0 * slope)
    velocity = peaks[:, 1] / g / waveform.chirp_interval_s * wavelength / 2.0
    sin_az = np.clip(peaks[:, 2] / w * wavelength / spacing, -1.0, 1.0)
    return ReferenceResult(model_order=k, spectrum=values, range_m=range_m, azimuth_rad=np.arcsin(sin_az),
                           radial_velocity_mps=velocity, power_db=10 * np.log10(peaks[:, 3]))


def dechirped_cube(waveform: Any, targets: Iterable[Any], seed: int = 1, noise: bool = True) -> np.ndarray:
    """The exact de-chirp of moving point targets (docs/conventions.md, "Beat signal"), written from the
    physics alone, independent of the core's simulator and model: the check of every estimator.

    Sample n of chirp p on element l is taken at ``t = p T_PRI + n T_s`` from the frame start
    (``t_n = n T_s`` from the chirp start). A target at range ``R(t) = R_0 + v t`` and azimuth phi
    returns with the delay ``tau(t) = 2 R(t) / c + l d sin(phi) / c`` (element l sits at
    ``x_l = -l d``); the de-chirp ``tx conj(rx)`` of the chirp ``exp(j 2 pi (f_0 t + S t^2 / 2))``
    (``f_0`` = carrier_hz, the start of the sweep) has the phase
    ``2 pi (f_0 tau + S tau t_n - S tau^2 / 2)``, residual video phase included. Each target has
    amplitude ``sqrt(10^(snr_db / 10))`` over unit-power complex white noise and a uniform random
    phase (seeded). ``targets``: anything with range_m, azimuth_rad, radial_velocity_mps, snr_db.
    Returns complex128 of shape (L, P, N).
    """
    c = SPEED_OF_LIGHT
    slope = waveform.bandwidth_hz / waveform.chirp_s
    f0 = waveform.carrier_hz
    spacing = waveform.element_spacing_m or c / f0
    big_l, big_p, big_n = waveform.elements, waveform.chirps_per_frame, waveform.samples_per_chirp
    t_n = np.arange(big_n) / waveform.sample_rate_hz
    t_p = np.arange(big_p) * waveform.chirp_interval_s
    rng = np.random.default_rng(seed)
    cube = np.zeros((big_l, big_p, big_n), dtype=np.complex128)
    for tgt in targets:
        tau0 = 2.0 * tgt.range_m / c
        l = np.arange(big_l)[:, None, None]
        t = t_p[None, :, None] + t_n[None, None, :]
        # tau - tau0 kept apart so that the large constant phase f_0 tau0 does not cost precision.
        dtau = 2.0 * tgt.radial_velocity_mps * t / c + l * spacing * np.sin(tgt.azimuth_rad) / c
        tau = tau0 + dtau
        cycles = f0 * dtau + slope * tau * t_n[None, None, :] - 0.5 * slope * dtau * (tau + tau0)
        amplitude = np.sqrt(10.0 ** (tgt.snr_db / 10.0)) * np.exp(1j * rng.uniform(-np.pi, np.pi))
        cube += amplitude * np.exp(2j * np.pi * (cycles - np.round(cycles)))
    if noise:
        cube += np.sqrt(0.5) * (rng.standard_normal(cube.shape) + 1j * rng.standard_normal(cube.shape))
    return cube
