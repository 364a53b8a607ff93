"""Registration of the network's norths on targets of opportunity (docs/network.md).

The friend drone's calibration (Nowak et al. 2019) leaves each radar's north off by its standard
error (0.05-0.3 deg in the network study). Every other target the network tracks carries the same
information: the other radars' ranges fix where it is, so each radar's bearings of it measure
what is left of that radar's heading error. This is the registration of multi-radar trackers
(targets seen by several radars estimate the radars' biases), done per radar against the picture
the *other* radars make:

1. fuse the plots of every radar but ``i`` (the corrections as they stand);
2. pair radar ``i``'s plots that are not the friend's with those fused tracks: at the plot's
   true time, the track whose slant range from the site is within ``range_gate_m`` of the plot's
   range (a plot that two tracks could explain is skipped);
3. the bearing residuals (bearing of the track minus the plot's corrected azimuth), gated at
   ``azimuth_gate_deg`` about their mean and re-averaged until the kept set is stable, give the
   change of radar ``i``'s north; its standard error is that of the mean with the variance
   inflated for the correlation of consecutive residuals of one track (lag-1 autocorrelation);
4. the friend's north and this one are combined by inverse variance (they use disjoint plots).
   A radar the friend never calibrated (no correction) gets this one alone, first searched
   within ``search_gate_deg`` (the paper's heading errors: up to 15 deg), and joins the fusion.

The other radars' norths enter step 1 only through their bearings, which the fusion weighs
against the ranges at ``sigma_azimuth_rad`` (1 deg: 26 m across at 1.5 km against 1.5 m in range):
a 0.3 deg error of theirs moves the fused position by centimetres. Clock offsets and range biases
are not registered: these 2D radars' tracks sit at an assumed height, which puts up to metres into
the range residuals (intruders at 67-72 m against the fusion's 50 m gave range "biases" of
1.5-2.6 m against a truth of 0 in a trial of the study's square, seed 9), while bearings do not
depend on the height.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional

import numpy as np

from ..executors import map_ordered
from .fusion import Corrections, FusedTracks, FusionOptions, fuse

__all__ = ["RegistrationOptions", "Registration", "register_on_targets"]

METHOD = "targets of opportunity, leave-one-radar-out fusion"


@dataclass
class RegistrationOptions:
    """Pairing gates and the statistics of the registration (SI inside, ``_deg`` where said)."""

    range_gate_m: float = 10.0  # |plot slant range - that of the fused track| to pair them
    azimuth_gate_deg: float = 2.0  # |bearing residual - the radar's north change| kept
    search_gate_deg: float = 20.0  # a radar without a friend correction: its north searched this wide
    min_plots: int = 40  # fewer paired plots: no registration for that radar
    max_track_gap_s: float = 2.0  # a track's position is interpolated across gaps up to this

    def validate(self) -> None:
        for name in ("range_gate_m", "azimuth_gate_deg", "search_gate_deg", "max_track_gap_s"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ValueError(f"RegistrationOptions.{name} must be a positive number, got {v!r}")
        if not (isinstance(self.min_plots, int) and self.min_plots >= 4):
            raise ValueError(f"RegistrationOptions.min_plots must be an integer >= 4, got {self.min_plots!r}")


@dataclass
class Registration:
    """Per radar (site order): the friend calibration's north correction and standard error, the
    targets' estimate of it and its standard error (NaN: none), the plots paired for it, and the
    combined corrections the fused picture uses (``corrections``: clocks and range biases as the
    friend calibration gave them)."""

    radar: List[str]
    friend_correction_rad: np.ndarray
    friend_std_rad: np.ndarray
    targets_correction_rad: np.ndarray
    targets_std_rad: np.ndarray
    plots_used: np.ndarray
    corrections: Corrections
    options: RegistrationOptions = field(default_factory=RegistrationOptions)

    def to_dict(self) -> Dict[str, Any]:
        """The ``registration`` section of corrections.json (degrees; ``null`` where none)."""

        def deg(x: float) -> Optional[float]:
            return math.degrees(float(x)) if math.isfinite(float(x)) else None

        c = self.corrections
        return {"method": METHOD, "radars": [
            {"radar": r, "correction_deg": deg(c.correction_rad[i]), "std_deg": deg(c.correction_std_rad[i]),
             "friend_correction_deg": deg(self.friend_correction_rad[i]),
             "friend_std_deg": deg(self.friend_std_rad[i]),
             "targets_correction_deg": deg(self.targets_correction_rad[i]),
             "targets_std_deg": deg(self.targets_std_rad[i]), "plots_used": int(self.plots_used[i])}
            for i, r in enumerate(self.radar)]}


    def format_table(self) -> str:
        """Per radar: the friend's north correction, the targets', the combined (deg, with std)."""

        def cell(x: float, s: float) -> str:
            return f"{math.degrees(x):+.4f} +- {math.degrees(s):.4f}" if math.isfinite(x) else "-"

        c = self.corrections
        head = f"{'radar':<8}{'friend_correction_deg':>26}{'targets_correction_deg':>26}{'plots':>7}" \
               f"{'correction_deg':>26}"
        lines = ["registration on the other targets (" + METHOD + ")", head]
        for i, r in enumerate(self.radar):
            lines.append(f"{r:<8}{cell(self.friend_correction_rad[i], self.friend_std_rad[i]):>26}"
                         f"{cell(self.targets_correction_rad[i], self.targets_std_rad[i]):>26}"
                         f"{int(self.plots_used[i]):>7}{cell(c.correction_rad[i], c.correction_std_rad[i]):>26}")
        return "\n".join(lines)


def _fuse_without(sites: Any, time_s: np.ndarray, radar: np.ndarray, range_m: np.ndarray, azimuth_rad: np.ndarray,
                  radial_velocity_mps: np.ndarray, corrections: Corrections, options: FusionOptions,
                  left_out: int) -> FusedTracks:
    """The picture of every radar but ``left_out`` (module level: runs on any executor)."""
    keep = radar != left_out
    return fuse(sites, time_s[keep], radar[keep], range_m[keep], azimuth_rad[keep], radial_velocity_mps[keep],
                corrections, options)


def _track_positions(tracks: FusedTracks, t: np.ndarray, max_gap_s: float) -> np.ndarray:
    """(tracks, len(t), 2) east/north of every track at the times ``t`` (NaN where a track is not
    alive or has a gap longer than ``max_gap_s`` around the time)."""
    ids = np.unique(tracks.track_id)
    out = np.full((ids.size, t.size, 2), np.nan)
    for k, tid in enumerate(ids):
        rows = tracks.of(int(tid))
        rows = rows[np.argsort(tracks.time_s[rows], kind="stable")]
        tt = tracks.time_s[rows]
        if tt.size < 2:
            continue
        j = np.searchsorted(tt, t)
        alive = (j > 0) & (j < tt.size)
        jj = np.clip(j, 1, tt.size - 1)
        alive &= (tt[jj] - tt[jj - 1]) <= max_gap_s
        for axis in range(2):
            out[k, :, axis] = np.where(alive, np.interp(t, tt, tracks.enu_m[rows, axis]), np.nan)
    return out


def _inflation(residual: np.ndarray) -> float:
    """(1 + rho) / (1 - rho) for rho the lag-1 autocorrelation of ``residual`` (in track, time
    order), at least 1: the variance of a mean of correlated residuals over that of independent
    ones."""
    x = residual - residual.mean()
    if x.size < 3 or not np.any(x):
        return 1.0
    rho = min(max(float(np.dot(x[:-1], x[1:]) / np.dot(x, x)), 0.0), 0.95)
    return (1.0 + rho) / (1.0 - rho)


def _north_change(sites: Any, plots: Any, mine: np.ndarray, picture: FusedTracks, c: Corrections, i: int,
                  fo: FusionOptions, o: RegistrationOptions) -> tuple:
    """Radar ``i``'s plots ``mine`` against ``picture``: the change of its north (from its
    correction, or from 0 where it has none), its standard error and the plots kept."""
    none = (math.nan, math.nan, 0)
    t = plots.time_s[mine] + c.clock_offset_s[i]
    pos = _track_positions(picture, t, o.max_track_gap_s)  # (tracks, plots, 2)
    site = np.asarray(sites.enu_m, float)[i]
    d = pos - site[:2]
    slant = np.sqrt(d[..., 0] ** 2 + d[..., 1] ** 2 + (fo.target_up_m - site[2]) ** 2)
    close = np.abs(slant - (plots.range_m[mine] - c.range_bias_m[i])) < o.range_gate_m  # NaN: False
    cols = np.flatnonzero(close.sum(axis=0) == 1)  # a plot two tracks could explain is skipped
    if cols.size == 0:
        return none
    k = np.argmax(close, axis=0)[cols]
    dd = d[k, cols]
    calibrated = math.isfinite(c.correction_rad[i])
    north = c.correction_rad[i] if calibrated else 0.0
    az = plots.azimuth_rad[mine[cols]] + north + sites.north_offset_rad[i]
    res = np.angle(np.exp(1j * (np.arctan2(dd[:, 0], dd[:, 1]) - az)))  # bearing from north, clockwise
    order = np.lexsort((t[cols], k))
    res = res[order]
    gate = math.radians(o.azimuth_gate_deg)
    centre = 0.0
    if not calibrated:  # the densest 2 x azimuth_gate of the residuals within the search gate
        wide = res[np.abs(res) < math.radians(o.search_gate_deg)]
        if wide.size == 0:
            return none
        counts = [np.count_nonzero(np.abs(wide - w) < gate) for w in wide]
        centre = float(np.median(wide[np.abs(wide - wide[int(np.argmax(counts))]) < gate]))
    keep = np.abs(res - centre) < gate
    for _ in range(10):  # re-centre the gate on the kept residuals until the kept set is stable
        if not keep.any():
            return none
        centre = float(np.mean(res[keep]))
        again = np.abs(res - centre) < gate
        if np.array_equal(again, keep):
            break
        keep = again
    kept = res[keep]
    if kept.size < o.min_plots:
        return math.nan, math.nan, int(kept.size)
    std = float(np.std(kept, ddof=1)) * math.sqrt(_inflation(kept) / kept.size)
    return centre, std, int(kept.size)


def register_on_targets(sites: Any, plots: Any, friend: np.ndarray, corrections: Corrections,
                        fusion_options: Optional[FusionOptions] = None,
                        options: Optional[RegistrationOptions] = None, executor=None) -> Registration:
    """Refine the norths of ``corrections`` (the friend calibration's,
    :meth:`Corrections.from_calibration`) with every radar's plots of the other targets against
    the leave-one-out fused picture (the module docstring). ``plots``: a
    :class:`~fmcwnet.network.pipeline.PlotTable`; ``friend``: bool per plot (the friend
    calibration's plots, not used again)."""
    o = options or RegistrationOptions()
    o.validate()
    fo = fusion_options or FusionOptions()
    n = len(sites)
    radar = np.asarray(plots.radar, np.int64)
    friend = np.asarray(friend, bool)
    c0 = np.asarray(corrections.correction_rad, float)
    s0 = (np.asarray(corrections.correction_std_rad, float) if corrections.correction_std_rad is not None
          else np.full(n, math.nan))
    arrays = (plots.time_s, radar, plots.range_m, plots.azimuth_rad, plots.radial_velocity_mps)
    pictures = map_ordered(_fuse_without, [(sites, *arrays, corrections, fo, i) for i in range(n)], executor)
    estimate = np.full(n, math.nan)
    estimate_std = np.full(n, math.nan)
    used = np.zeros(n, np.int64)
    combined, combined_std = c0.copy(), s0.copy()
    for i in range(n):
        mine = np.flatnonzero((radar == i) & ~friend)
        if mine.size == 0 or len(pictures[i]) == 0:
            continue
        change, std, used[i] = _north_change(sites, plots, mine, pictures[i], corrections, i, fo, o)
        if not (math.isfinite(change) and std > 0):
            continue
        calibrated = math.isfinite(c0[i])
        estimate[i] = (c0[i] if calibrated else 0.0) + change
        estimate_std[i] = std
        if calibrated and math.isfinite(s0[i]) and s0[i] > 0:
            w0, w1 = 1.0 / s0[i] ** 2, 1.0 / std ** 2
            combined[i] = (w0 * c0[i] + w1 * estimate[i]) / (w0 + w1)
            combined_std[i] = 1.0 / math.sqrt(w0 + w1)
        elif not calibrated:  # registered by the targets alone
            combined[i], combined_std[i] = estimate[i], std
    out = Corrections(combined, np.asarray(corrections.clock_offset_s, float),
                      np.asarray(corrections.range_bias_m, float), combined_std)
    return Registration(radar=list(sites.radar), friend_correction_rad=c0, friend_std_rad=s0,
                        targets_correction_rad=estimate, targets_std_rad=estimate_std, plots_used=used,
                        corrections=out, options=o)
