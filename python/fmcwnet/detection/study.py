"""Accuracy study: RMSE of range, radial velocity and azimuth against the Cramer-Rao bound over an
SNR sweep, for MUSIC in the paper and zoom modes and for the FFT + CFAR chain (same frames for all).

Each trial simulates one target whose range, velocity and azimuth are drawn uniformly within one
FFT resolution cell around a base target (so no method profits from a target on its grid), with
its own seeded phase and noise. The detection of each method nearest to the truth is associated
with it; it counts as a hit when it lies within the gate (half a paper-mode resolution cell in
range and velocity, N / (2 L1) and P / (2 L2) FFT cells). RMSEs are over the hits; the
hit fraction is reported beside them.
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

import numpy as np

from .. import _core
from .api import Target, detect, simulate_frame
from .radar import Radar
from .reference import dechirped_cube

__all__ = ["METHODS", "StudyPoint", "VelocityPoint", "accuracy_study", "velocity_study", "write_csv",
           "velocity_table", "plot_study"]

# (name, detect method, MUSIC mode)
METHODS: Tuple[Tuple[str, str, Optional[str]], ...] = (
    ("music-paper", "music", "paper"),
    ("music-zoom", "music", "zoom"),
    ("fft", "fft", None),
)


class _Association:
    """The detection that is the simulated target: the nearest in (range, velocity) cells, if within
    half the smoothing subarray's cell in both."""

    def __init__(self, radar: Radar):
        w = radar.waveform
        self.res_r, self.res_v = w.range_resolution_m, w.velocity_resolution_mps
        l1, l2, _ = radar.estimator.subarray
        self.gate_r = 0.5 * self.res_r * w.samples_per_chirp / l1
        self.gate_v = 0.5 * self.res_v * w.chirps_per_frame / l2

    def __call__(self, found: np.ndarray, truth: Target) -> Optional[Tuple[int, np.ndarray, np.ndarray]]:
        """(index, range errors, velocity errors) of the hit, or None."""
        dr = found["range_m"] - truth.range_m
        dv = found["radial_velocity_mps"] - truth.radial_velocity_mps
        i = int(np.argmin((dr / self.res_r) ** 2 + (dv / self.res_v) ** 2))
        return (i, dr, dv) if abs(dr[i]) <= self.gate_r and abs(dv[i]) <= self.gate_v else None


class _Hits:
    """The share of trials that found the target (``hits`` / ``trials``, 0 without trials)."""

    trials: int
    hits: int

    @property
    def hit_fraction(self) -> float:
        return self.hits / self.trials if self.trials else 0.0


@dataclass
class StudyPoint(_Hits):
    """One method at one SNR (per sample per element, dB). RMSEs over the hits; CRB standard deviations."""

    method: str
    snr_db: float
    trials: int
    hits: int
    rmse_range_m: float
    rmse_velocity_mps: float
    rmse_azimuth_deg: float
    crb_range_m: float
    crb_velocity_mps: float
    crb_azimuth_deg: float
    seconds_per_frame: float


def accuracy_study(radar: Radar, snrs_db: Sequence[float], trials: int, *, seed: int = 1,
                   base: Target = Target(range_m=100.0, azimuth_rad=math.radians(10.0), radial_velocity_mps=4.0),
                   methods: Sequence[Tuple[str, str, Optional[str]]] = METHODS, threads: int = 0,
                   progress: Optional[Callable[[str], None]] = None) -> List[StudyPoint]:
    """Run the sweep; trial t at SNR index s uses simulator seed ``seed * 1_000_003 + s * 10_007 + t``."""
    w = radar.waveform
    res_r, res_v = w.range_resolution_m, w.velocity_resolution_mps
    associate = _Association(radar)
    sin_step = w.wavelength_m / (w.elements * w.spacing_m)  # one DFT cell across the array, in sin(phi)
    points: List[StudyPoint] = []
    for s, snr in enumerate(snrs_db):
        errors: Dict[str, List[Tuple[float, float, float]]] = {m[0]: [] for m in methods}
        elapsed = {m[0]: 0.0 for m in methods}
        for t in range(trials):
            frame_seed = seed * 1_000_003 + s * 10_007 + t
            rng = np.random.default_rng(frame_seed)
            sin_az = math.sin(base.azimuth_rad) + rng.uniform(-0.5, 0.5) * sin_step
            truth = Target(range_m=base.range_m + rng.uniform(0.0, res_r),
                           azimuth_rad=math.asin(max(-1.0, min(1.0, sin_az))),
                           radial_velocity_mps=base.radial_velocity_mps + rng.uniform(0.0, res_v), snr_db=snr)
            cube = simulate_frame(radar, [truth], seed=frame_seed, dtype=np.complex128)
            for name, method, mode in methods:
                t0 = time.perf_counter()
                found = detect(cube, radar, method, mode=mode, threads=threads).detections
                elapsed[name] += time.perf_counter() - t0
                if len(found) == 0:
                    continue
                hit = associate(found, truth)
                if hit is not None:
                    i, dr, dv = hit
                    errors[name].append((dr[i], dv[i], found["azimuth_deg"][i] - math.degrees(truth.azimuth_rad)))
        bound = _core.crb(w, _core.Detection(range_m=base.range_m, azimuth_rad=base.azimuth_rad,
                                             radial_velocity_mps=base.radial_velocity_mps), snr)
        for name, _, _ in methods:
            e = np.array(errors[name]).reshape(-1, 3)
            rmse = np.sqrt(np.mean(e ** 2, axis=0)) if len(e) else np.full(3, np.nan)
            points.append(StudyPoint(method=name, snr_db=float(snr), trials=trials, hits=len(e),
                                     rmse_range_m=float(rmse[0]), rmse_velocity_mps=float(rmse[1]),
                                     rmse_azimuth_deg=float(rmse[2]), crb_range_m=bound.range_m,
                                     crb_velocity_mps=bound.velocity_mps,
                                     crb_azimuth_deg=math.degrees(bound.azimuth_rad),
                                     seconds_per_frame=elapsed[name] / max(trials, 1)))
            if progress is not None:
                p = points[-1]
                progress(f"{name:12s} SNR {snr:6.1f} dB  hits {p.hits:4d}/{trials}  "
                         f"range {p.rmse_range_m:.3g} m (CRB {p.crb_range_m:.3g})  "
                         f"velocity {p.rmse_velocity_mps:.3g} m/s (CRB {p.crb_velocity_mps:.3g})  "
                         f"azimuth {p.rmse_azimuth_deg:.3g} deg (CRB {p.crb_azimuth_deg:.3g})")
    return points


@dataclass
class VelocityPoint(_Hits):
    """One method at one radial velocity: bias and RMSE over the hits, in SI units and in units of each
    frame's own CRB (frame start, the radar's model), and the hit fraction."""

    method: str
    velocity_mps: float
    snr_db: float
    trials: int
    hits: int
    bias_range_m: float
    bias_velocity_mps: float
    bias_azimuth_deg: float
    bias_range_crb: float
    bias_velocity_crb: float
    bias_azimuth_crb: float
    rmse_range_crb: float
    rmse_velocity_crb: float
    rmse_azimuth_crb: float
    crb_range_m: float
    crb_velocity_mps: float
    crb_azimuth_deg: float


def velocity_study(radar: Radar, velocities: Sequence[float], trials: int, *, snr_db: float = -15.0,
                   seed: int = 1, base: Target = Target(range_m=600.0, azimuth_rad=math.radians(5.0)),
                   methods: Sequence[Tuple[str, str, Optional[str]]] = METHODS, threads: int = 0,
                   dtype: Any = np.complex128,
                   progress: Optional[Callable[[str], None]] = None) -> List[VelocityPoint]:
    """Bias and RMSE against the CRB over radial velocity, on the exact de-chirp of a moving target
    (:func:`fmcwnet.detection.reference.dechirped_cube`, independent of the core's simulator and model).

    Trial t at velocity index k: range ``base.range_m`` + U(0, one range cell), sin(azimuth) within half
    a DFT cell of the base azimuth, the velocity exactly ``velocities[k]``; cube seed
    ``seed * 1_000_003 + k * 10_007 + t``. Association and gate as in :func:`accuracy_study`.
    ``dtype`` complex64 rounds each cube to single precision (the detectors' float path, what a radar
    host hands over) before it is detected.
    """
    w = radar.waveform
    res_r = w.range_resolution_m
    associate = _Association(radar)
    sin_step = w.wavelength_m / (w.elements * w.spacing_m)
    points: List[VelocityPoint] = []
    for k, v in enumerate(velocities):
        errors: Dict[str, List[Tuple[float, ...]]] = {m[0]: [] for m in methods}
        for t in range(trials):
            frame_seed = seed * 1_000_003 + k * 10_007 + t
            rng = np.random.default_rng(frame_seed)
            sin_az = math.sin(base.azimuth_rad) + rng.uniform(-0.5, 0.5) * sin_step
            truth = Target(range_m=base.range_m + rng.uniform(0.0, res_r),
                           azimuth_rad=math.asin(max(-1.0, min(1.0, sin_az))), radial_velocity_mps=float(v),
                           snr_db=snr_db)
            bound = _core.crb(w, _core.Detection(range_m=truth.range_m, azimuth_rad=truth.azimuth_rad,
                                                 radial_velocity_mps=truth.radial_velocity_mps), snr_db)
            cube = dechirped_cube(w, [truth], seed=frame_seed).astype(dtype, copy=False)
            for name, method, mode in methods:
                found = detect(cube, radar, method, mode=mode, threads=threads).detections
                if len(found) == 0:
                    continue
                hit = associate(found, truth)
                if hit is not None:
                    i, dr, dv = hit
                    da = math.radians(found["azimuth_deg"][i]) - truth.azimuth_rad
                    errors[name].append((dr[i], dv[i], math.degrees(da), dr[i] / bound.range_m,
                                         dv[i] / bound.velocity_mps, da / bound.azimuth_rad, bound.range_m,
                                         bound.velocity_mps, math.degrees(bound.azimuth_rad)))
        for name, _, _ in methods:
            e = np.array(errors[name]).reshape(-1, 9)
            mean = e.mean(axis=0) if len(e) else np.full(9, np.nan)
            rms = np.sqrt(np.mean(e[:, 3:6] ** 2, axis=0)) if len(e) else np.full(3, np.nan)
            p = VelocityPoint(method=name, velocity_mps=float(v), snr_db=float(snr_db), trials=trials, hits=len(e),
                              bias_range_m=float(mean[0]), bias_velocity_mps=float(mean[1]),
                              bias_azimuth_deg=float(mean[2]), bias_range_crb=float(mean[3]),
                              bias_velocity_crb=float(mean[4]), bias_azimuth_crb=float(mean[5]),
                              rmse_range_crb=float(rms[0]), rmse_velocity_crb=float(rms[1]),
                              rmse_azimuth_crb=float(rms[2]), crb_range_m=float(mean[6]),
                              crb_velocity_mps=float(mean[7]), crb_azimuth_deg=float(mean[8]))
            points.append(p)
            if progress is not None:
                progress(f"{name:12s} v {v:+7.2f} m/s  hits {p.hits:4d}/{trials}  bias/CRB "
                         f"{p.bias_range_crb:+.2f} {p.bias_velocity_crb:+.2f} {p.bias_azimuth_crb:+.2f}  RMSE/CRB "
                         f"{p.rmse_range_crb:.2f} {p.rmse_velocity_crb:.2f} {p.rmse_azimuth_crb:.2f}")
    return points


def velocity_table(points: Sequence[VelocityPoint]) -> str:
    """A Markdown table of :func:`velocity_study` points (bias in mm, mm/s, deg and in CRB; RMSE in CRB)."""
    rows = ["| method | v (m/s) | hits | range bias mm (CRB) | velocity bias mm/s (CRB) | azimuth bias deg (CRB) "
            "| RMSE/CRB range, velocity, azimuth |", "|---|---|---|---|---|---|---|"]
    for p in points:
        rows.append(f"| {p.method} | {p.velocity_mps:+.2f} | {p.hits}/{p.trials} "
                    f"| {1e3 * p.bias_range_m:+.1f} ({p.bias_range_crb:+.2f}) "
                    f"| {1e3 * p.bias_velocity_mps:+.2f} ({p.bias_velocity_crb:+.2f}) "
                    f"| {p.bias_azimuth_deg:+.3f} ({p.bias_azimuth_crb:+.2f}) "
                    f"| {p.rmse_range_crb:.2f}, {p.rmse_velocity_crb:.2f}, {p.rmse_azimuth_crb:.2f} |")
    return "\n".join(rows) + "\n"


def write_csv(path: str, points: Sequence[Any]) -> None:
    """One row per point (method and SNR or velocity), the point's fields as columns."""
    import csv

    names = list(asdict(points[0]).keys()) + ["hit_fraction"]
    from ..outputs import atomic_write

    with atomic_write(path, newline="") as fh:
        out = csv.writer(fh)
        out.writerow(names)
        for p in points:
            row = asdict(p)
            out.writerow([row[n] for n in names[:-1]] + [p.hit_fraction])


def plot_study(path: str, points: Sequence[StudyPoint], title: str = "") -> None:
    """RMSE (markers) and CRB (black line) against SNR for range, velocity and azimuth, plus the
    hit fraction; log scale; matplotlib's Agg canvas only. RMSEs from fewer than half the frames
    (below the detection threshold) are not drawn: a few lucky hits say nothing about accuracy."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(13.0, 3.8), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(1, 4)
    quantities = (("range_m", "range RMSE (m)"), ("velocity_mps", "velocity RMSE (m/s)"),
                  ("azimuth_deg", "azimuth RMSE (deg)"))
    names = list(dict.fromkeys(p.method for p in points))
    markers = dict(zip(names, "osd^v"))
    for ax, (key, label) in zip(axes, quantities):
        for name in names:
            sel = [p for p in points if p.method == name]
            ax.semilogy([p.snr_db for p in sel],
                        [getattr(p, "rmse_" + key) if p.hit_fraction >= 0.5 else np.nan for p in sel],
                        marker=markers[name], linestyle="-", label=name)
        sel = [p for p in points if p.method == names[0]]
        ax.semilogy([p.snr_db for p in sel], [getattr(p, "crb_" + key) for p in sel], "k-", lw=2, label="CRB")
        ax.set_xlabel("SNR per sample and element (dB)")
        ax.set_ylabel(label)
        ax.grid(True, which="both", alpha=0.3)
    for name in names:
        sel = [p for p in points if p.method == name]
        axes[3].plot([p.snr_db for p in sel], [p.hit_fraction for p in sel], marker=markers[name], label=name)
    axes[3].set_xlabel("SNR per sample and element (dB)")
    axes[3].set_ylabel("hit fraction")
    axes[3].set_ylim(-0.05, 1.05)
    axes[3].grid(True, alpha=0.3)
    axes[0].legend(fontsize=8)
    if title:
        fig.suptitle(title, fontsize=10)
    from ..outputs import save_figure

    save_figure(fig, path)

