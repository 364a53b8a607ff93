"""``fmcwnet network DIR -o OUT``: every radar's recording -> plots (detect-stream, radars in
parallel on an Executor) -> the friend drone's plots -> batch north calibration -> corrections
applied -> one fused air picture (Stone Soup), with the time and real-time factor of each stage
(docs/network.md)."""

from __future__ import annotations

import math
import os
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, Optional, Sequence, Tuple, Union

import numpy as np

from ..calibration.io import DroneTrack, Plots, Sites, read_drone_track, read_sites, write_json
from ..errors import InputError
from ..executors import map_ordered
from ..files import read_json
from ..outputs import atomic_write, check_output_dir
from .fusion import TRACKS_COLUMNS, Corrections, FusedTracks, FusionOptions, fuse, tracks_geojson, tracks_rows

__all__ = ["NetworkRun", "run_network", "read_plots_rows", "friend_plots", "OUTPUTS"]

PathLike = Union[str, os.PathLike]
OUTPUTS = ("plots.csv", "corrections.json", "tracks.csv", "tracks.geojson", "map.png")
CHAIN_STAGES = ("detect+track", "calibrate", "register", "fuse")  # the real-time chain; the raw fusion only feeds the map
# |plot range - range to the GNSS position|: clock offsets up to 0.5 s at 10 m/s (5 m) plus GNSS noise. Wider
# lets an intruder flying near the friend in range win a radar's vote (seen at 20 m in the study).
FRIEND_RANGE_GATE_M = 8.0
FRIEND_AZIMUTH_GATE_DEG = 20.0  # heading errors up to 15 deg (the paper's), plus noise


@dataclass
class PlotTable:
    """Every radar's plots (the plots CSV), SI inside; ``radar`` indexes the sites."""

    time_s: np.ndarray
    radar: np.ndarray
    range_m: np.ndarray
    azimuth_rad: np.ndarray
    radial_velocity_mps: np.ndarray
    power_db: np.ndarray
    track_id: np.ndarray  # per-radar tracker id

    def __len__(self) -> int:
        return int(self.time_s.size)

    def subset(self, mask: np.ndarray) -> "PlotTable":
        return PlotTable(*(getattr(self, f)[mask] for f in self.__dataclass_fields__))

    def as_calibration_plots(self) -> Plots:
        return Plots(time_s=self.time_s, radar=self.radar, range_m=self.range_m, azimuth_rad=self.azimuth_rad,
                     elevation_rad=np.full(len(self), math.nan))


@dataclass
class NetworkRun:
    """What ``fmcwnet network`` did: the plots, the friend's, the calibration, the fused tracks
    before and after it, and per stage (wall seconds, real-time factor)."""

    sites: Sites
    plots: PlotTable
    friend: np.ndarray  # bool per plot
    calibration: Any
    registration: Any  # a registration.Registration, or None (register=False)
    before: FusedTracks
    after: FusedTracks
    recording_s: float
    options: FusionOptions = field(default_factory=FusionOptions)
    stages: Dict[str, float] = field(default_factory=dict)

    def stage_table(self) -> str:
        lines = [f"{'stage':<16}{'wall_s':>9}{'x real time':>13}"]
        for name, wall in self.stages.items():
            rtf = self.recording_s / wall if wall > 0 else math.inf
            lines.append(f"{name:<16}{wall:>9.2f}{rtf:>13.1f}")
        total = sum(w for name, w in self.stages.items() if name in CHAIN_STAGES)
        lines.append(f"{'chain':<16}{total:>9.2f}{(self.recording_s / total if total else math.inf):>13.1f}"
                     f"   ({self.recording_s:.0f} s of recording, {len(self.sites)} radars; "
                     f"{' + '.join(s for s in CHAIN_STAGES if s in self.stages)})")
        return "\n".join(lines)


def _detect_one(path: str, heading_deg: float, method: str, threads: int, progress: bool) -> Tuple[list, float]:
    """One radar's plots and its recording's duration (module level: runs on any executor)."""
    from ..streaming import StreamStats, detect_stream

    stats = StreamStats()
    rows = detect_stream(path, heading_deg=heading_deg, method=method, threads=threads, progress=progress,
                         stats=stats)
    return [tuple(r) for r in rows], stats.radar_s


def read_plots_rows(rows: Sequence[Sequence[Any]], sites: Sites) -> PlotTable:
    """PlotRow tuples (``time_s, radar, range_m, azimuth_deg, radial_velocity_mps, power_db,
    track_id``) -> :class:`PlotTable` against ``sites``."""
    index = sites.index()
    cols = list(zip(*rows)) if rows else [[]] * 7
    return PlotTable(time_s=np.asarray(cols[0], float), radar=np.asarray([index[r] for r in cols[1]], np.int64),
                     range_m=np.asarray(cols[2], float), azimuth_rad=np.radians(np.asarray(cols[3], float)),
                     radial_velocity_mps=np.asarray(cols[4], float), power_db=np.asarray(cols[5], float),
                     track_id=np.asarray(cols[6], np.int64))


def _majority_by_track(plots: PlotTable, votes: np.ndarray) -> np.ndarray:
    """Extend per-plot friend votes to whole per-radar tracks (a track is the friend's when most
    of its plots are)."""
    friend = np.zeros(len(plots), bool)
    for r in np.unique(plots.radar):
        for tid in np.unique(plots.track_id[plots.radar == r]):
            mine = (plots.radar == r) & (plots.track_id == tid)
            if np.mean(votes[mine]) > 0.5:
                friend |= mine
    return friend


def friend_plots(plots: PlotTable, sites: Sites, drone_track: Optional[DroneTrack]) -> np.ndarray:
    """Which plots are the friend drone's. With its GNSS track: plots whose range matches the
    range to the logged position within :data:`FRIEND_RANGE_GATE_M` and whose azimuth is within
    :data:`FRIEND_AZIMUTH_GATE_DEG` of its bearing (before calibration); then whole per-radar
    tracks by majority. Without: every plot (the batch calibration's own initialization picks
    the friend track and gates the rest)."""
    if drone_track is None:
        return np.ones(len(plots), bool)
    t = drone_track.time_s
    p = np.column_stack([np.interp(plots.time_s, t, drone_track.enu_m[:, j]) for j in range(3)])
    inside = (plots.time_s >= t[0] - 1.0) & (plots.time_s <= t[-1] + 1.0)
    d = p - sites.enu_m[plots.radar]
    rng = np.linalg.norm(d, axis=1)
    bearing = np.arctan2(d[:, 0], d[:, 1]) - sites.north_offset_rad[plots.radar]
    daz = np.abs(np.angle(np.exp(1j * (plots.azimuth_rad - bearing))))
    votes = inside & (np.abs(plots.range_m - rng) < FRIEND_RANGE_GATE_M) & (daz < math.radians(FRIEND_AZIMUTH_GATE_DEG))
    return _majority_by_track(plots, votes)


def _fuse(sites: Sites, plots: PlotTable, corrections: Corrections, options: FusionOptions,
          progress: bool) -> FusedTracks:
    return fuse(sites, plots.time_s, plots.radar, plots.range_m, plots.azimuth_rad, plots.radial_velocity_mps,
                corrections, options, progress=progress)


def run_network(directory: PathLike, out_dir: PathLike, *, drone_track: Optional[PathLike] = None,
                drone_track_sigma_m: Optional[float] = None, executor=None, method: str = "music",
                progress: bool = False, threads: Optional[int] = None,
                fusion_options: Optional[FusionOptions] = None, figure: bool = True,
                register: bool = True) -> NetworkRun:
    """The chain on ``directory`` (``sites.csv`` with ``heading_deg``, ``<radar>.h5`` per radar;
    ``truth.json`` drawn on the map when present); writes :data:`OUTPUTS` into ``out_dir``.
    ``drone_track_sigma_m``: its GNSS accuracy (the batch solve's track prior; default 2 m).
    ``threads``: the detector's per radar (default: 1 on an executor, else every core).
    ``register``: refine the friend calibration's norths on the other targets
    (:mod:`.registration`; the fused picture uses the combined norths)."""
    from ..calibration.batch_solve import calibrate_batch
    from ..calibration.solve import check_calibration_flags
    from ..streaming import write_plot_rows

    check_calibration_flags("batch", None, None, 0.0, drone_track_sigma_m, drone_track)  # before any work
    src = Path(directory)
    sites_path = src / "sites.csv"
    sites = read_sites(sites_path)
    if sites.heading_rad is None or np.any(np.isnan(sites.heading_rad)):
        raise InputError("every radar needs its heading_deg (the recordings' azimuths are from boresight)",
                         source=sites_path, field="heading_deg")
    recordings = [src / f"{r}.h5" for r in sites.radar]
    for p in recordings:
        if not p.is_file():
            raise InputError("recording not found (one <radar>.h5 per radar of sites.csv)", source=p)
    inputs = [sites_path, *recordings] + ([Path(drone_track)] if drone_track is not None else [])
    out = check_output_dir(out_dir, OUTPUTS, inputs, field="-o")  # checked before any work
    if out.exists() and out.resolve() == src.resolve():
        raise InputError("is the recordings' directory: write the outputs to another one", source=out, field="-o")
    # The folder is made by the first output written (atomic_path), after the recordings were read.
    track = read_drone_track(drone_track, sites) if drone_track is not None else None
    stages: Dict[str, float] = {}

    start = time.perf_counter()
    if threads is None:
        threads = 1 if executor is not None else 0
    args = [(os.fspath(p), math.degrees(sites.heading_rad[i]), method, threads, progress)
            for i, p in enumerate(recordings)]
    results = map_ordered(_detect_one, args, executor)
    rows = [r for radar_rows, _ in results for r in radar_rows]
    rows.sort(key=lambda r: (r[0], r[1]))
    recording_s = max(s for _, s in results)
    write_plot_rows(out / "plots.csv", [_plot_row(r) for r in rows], [sites_path, *recordings])
    plots = read_plots_rows(rows, sites)
    stages["detect+track"] = time.perf_counter() - start

    start = time.perf_counter()
    friend = friend_plots(plots, sites, track)
    calibration = calibrate_batch(sites, plots.subset(friend).as_calibration_plots(), drone_track=track,
                                  track_sigma_m=drone_track_sigma_m)
    used = np.flatnonzero(friend)[np.asarray(calibration.plot_status) == 0]
    votes = np.zeros(len(plots), bool)
    votes[used] = True
    friend = _majority_by_track(plots, votes)
    stages["calibrate"] = time.perf_counter() - start

    options = fusion_options or FusionOptions()
    corrections = Corrections.from_calibration(calibration)
    registration = None
    record = calibration.to_dict()
    if register:
        from .registration import register_on_targets

        start = time.perf_counter()
        registration = register_on_targets(sites, plots, friend, corrections, options, executor=executor)
        corrections = registration.corrections
        record["registration"] = registration.to_dict()
        stages["register"] = time.perf_counter() - start
    write_json(out / "corrections.json", record, [sites_path])
    start = time.perf_counter()
    after = _fuse(sites, plots, corrections, options, progress)
    stages["fuse"] = time.perf_counter() - start
    start = time.perf_counter()
    before = _fuse(sites, plots, Corrections.none(len(sites)), options, progress)
    stages["fuse raw (map)"] = time.perf_counter() - start
    _write_tracks(out, after, sites)
    run = NetworkRun(sites=sites, plots=plots, friend=friend, calibration=calibration, registration=registration,
                     before=before, after=after,
                     recording_s=recording_s, options=options, stages=stages)
    if figure:
        from .mapping import network_map
        truth_path = src / "truth.json"
        network_map(out / "map.png", run, read_json(truth_path) if truth_path.is_file() else None)
    return run


def _plot_row(r: Sequence[Any]):
    from ..streaming import PlotRow
    return PlotRow(*r)


def _write_tracks(out: Path, tracks: FusedTracks, sites: Sites) -> None:
    import csv

    with atomic_write(out / "tracks.csv", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(TRACKS_COLUMNS)
        for row in tracks_rows(tracks, sites):
            w.writerow(["" if isinstance(v, float) and not math.isfinite(v) else
                        (v if isinstance(v, (int, np.integer)) else f"{float(v):.3f}") for v in row])
    write_json(out / "tracks.geojson", tracks_geojson(tracks, sites))
