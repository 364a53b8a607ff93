"""Fused tracks against the truth of a simulated network (docs/network.md, the study): each track
assigned to the truth target it follows, position RMSE per target, track breaks and false tracks."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Dict, List, Sequence

import numpy as np

from .fusion import FusedTracks

__all__ = ["TruthTrack", "TrackScore", "score_tracks"]


@dataclass
class TruthTrack:
    """A true target's trajectory (true time, frame ENU)."""

    id: str
    time_s: np.ndarray
    enu_m: np.ndarray  # (k, 3)

    def at(self, t: np.ndarray) -> np.ndarray:
        """East/north at times t (NaN outside its time span)."""
        t = np.asarray(t, float)
        out = np.column_stack([np.interp(t, self.time_s, self.enu_m[:, j]) for j in range(2)])
        out[(t < self.time_s[0]) | (t > self.time_s[-1])] = np.nan
        return out


@dataclass
class TrackScore:
    """Per truth target: horizontal position RMSE over the updates of its tracks, its tracks, its
    breaks (tracks - 1) and the fraction of its time span it is tracked. ``false_tracks``: tracks
    following no truth target; ``hours``: the time span scored."""

    rmse_m: Dict[str, float]
    tracks: Dict[str, int]
    breaks: Dict[str, int]
    covered: Dict[str, float]
    false_tracks: int
    hours: float

    @property
    def breaks_per_hour(self) -> float:
        return sum(self.breaks.values()) / self.hours if self.hours > 0 else math.nan

    @property
    def false_tracks_per_hour(self) -> float:
        return self.false_tracks / self.hours if self.hours > 0 else math.nan


def score_tracks(tracks: FusedTracks, truths: Sequence[TruthTrack], *, associate_m: float = 60.0,
                 covered_gap_s: float = 2.0) -> TrackScore:
    """Assign every fused track to the truth target with the smallest median horizontal distance
    over its updates, if that is below ``associate_m`` (else it is a false track); then score."""
    assigned: Dict[str, List[int]] = {t.id: [] for t in truths}
    false_tracks = 0
    for tid in np.unique(tracks.track_id):
        rows = tracks.of(int(tid))
        best, best_d = None, math.inf
        for truth in truths:
            d = np.linalg.norm(truth.at(tracks.time_s[rows]) - tracks.enu_m[rows, :2], axis=1)
            if np.count_nonzero(np.isfinite(d)) * 2 < d.size:
                continue  # the track lives mostly outside this target's time span
            med = float(np.nanmedian(d))
            if med < best_d:
                best, best_d = truth.id, med
        if best is not None and best_d <= associate_m:
            assigned[best].append(int(tid))
        else:
            false_tracks += 1
    rmse, count, breaks, covered = {}, {}, {}, {}
    for truth in truths:
        ids = assigned[truth.id]
        rows = np.flatnonzero(np.isin(tracks.track_id, ids))
        d = np.linalg.norm(truth.at(tracks.time_s[rows]) - tracks.enu_m[rows, :2], axis=1)
        d = d[np.isfinite(d)]
        rmse[truth.id] = float(np.sqrt(np.mean(d ** 2))) if d.size else math.nan
        count[truth.id] = len(ids)
        breaks[truth.id] = max(len(ids) - 1, 0)
        t = np.sort(tracks.time_s[rows])
        span = truth.time_s[-1] - truth.time_s[0]
        steps = np.diff(t)
        covered[truth.id] = float(np.sum(steps[steps <= covered_gap_s]) / span) if span > 0 and t.size else 0.0
    t_all = np.concatenate([t.time_s for t in truths]) if truths else tracks.time_s
    hours = float(t_all.max() - t_all.min()) / 3600.0 if t_all.size else 0.0
    return TrackScore(rmse_m=rmse, tracks=count, breaks=breaks, covered=covered, false_tracks=false_tracks,
                      hours=hours)
