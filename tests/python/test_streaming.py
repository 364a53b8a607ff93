"""detect-stream: recording -> detector -> tracker -> plots, against the simulated truth."""

import csv
import math

import numpy as np
import pytest

import fmcwnet.recording as recording
from fmcwnet import _core
from fmcwnet.detection import Target, load_radar
from fmcwnet.streaming import PLOT_COLUMNS, detect_stream

from conftest import DATA

PERIOD_S = 0.05
FRAMES = 60
HEADING_DEG = 300.0
DRONES = [Target(range_m=30.0, azimuth_rad=math.radians(-10.0), radial_velocity_mps=1.5, snr_db=10.0),
          Target(range_m=40.0, azimuth_rad=math.radians(15.0), radial_velocity_mps=-1.5, snr_db=10.0)]
CLUTTER = [Target(range_m=r, snr_db=40.0) for r in (50.0, 80.0)]


@pytest.fixture(scope="module")
def crossing(tmp_path_factory):
    """Two drones crossing in range (35 m at t = 1.67 s) beside two stationary clutter returns."""
    radar = load_radar(DATA / "radars" / "small.json")
    path = tmp_path_factory.mktemp("stream") / "rec.h5"
    recording.simulate_recording(path, radar, DRONES, clutter=CLUTTER, frames=FRAMES, frame_period_s=PERIOD_S,
                                 seed=5, radar_id="north", heading_deg=HEADING_DEG)
    return radar, path


def _truth(obj, t):
    return obj.range_m + obj.radial_velocity_mps * t, math.degrees(obj.azimuth_rad) + HEADING_DEG


@pytest.fixture(scope="module")
def plots(crossing):
    return detect_stream(crossing[1], method="zoom")  # the Detector's zoom mode (small.json says paper)


def _by_truth(rows):
    """Each plot assigned to the nearest truth object (range and range rate): independent of the tracker."""
    objects = DRONES + CLUTTER
    ids = {i: set() for i in range(len(objects))}
    errors = {i: [] for i in range(len(DRONES))}
    for r in rows:
        dist = [abs(r.range_m - _truth(o, r.time_s)[0]) + abs(r.radial_velocity_mps - o.radial_velocity_mps)
                for o in objects]
        i = int(np.argmin(dist))
        assert dist[i] < 1.0, r
        ids[i].add(r.track_id)
        if i < len(DRONES):
            rng, az = _truth(objects[i], r.time_s)
            errors[i].append((r.range_m - rng, (r.azimuth_deg - az + 180.0) % 360.0 - 180.0,
                              r.radial_velocity_mps - objects[i].radial_velocity_mps))
    return ids, {i: np.asarray(e) for i, e in errors.items()}


def test_each_object_is_one_unbroken_track(plots):
    assert plots and {r.radar for r in plots} == {"north"}
    ids, errors = _by_truth(plots)
    assert all(len(v) == 1 for v in ids.values()), ids  # one track each, never broken or swapped
    assert len({next(iter(v)) for v in ids.values()}) == len(ids)
    for e in errors.values():
        assert len(e) >= FRAMES - 3  # confirmed on the third frame (3 of 5), then a plot every frame


def _crb(radar, drone):
    return _core.crb(radar.waveform, _core.Detection(range_m=drone.range_m, azimuth_rad=drone.azimuth_rad,
                                                     radial_velocity_mps=drone.radial_velocity_mps),
                     drone.snr_db)  # the radar's signal model (coupling included) is in the waveform


# The plots are the detector's measurements; the target is an RMSE within 2 x CRB on every axis. Zoom
# mode reaches ~1 x CRB on all three; the small preset's paper mode gives range ~3.3 x CRB (its grid's
# range estimate), azimuth ~1.1 x, range rate ~1.7 x (docs/tracking.md).
@pytest.mark.parametrize("axis, name", [(0, "range"), (1, "azimuth"), (2, "velocity")])
def test_plot_errors_within_twice_the_crb(crossing, plots, axis, name):
    radar, _ = crossing
    _, errors = _by_truth(plots)
    for i, drone in enumerate(DRONES):
        b = _crb(radar, drone)
        bound = (b.range_m, math.degrees(b.azimuth_rad), b.velocity_mps)[axis]
        rmse = float(np.sqrt(np.mean(errors[i][:, axis] ** 2)))
        assert rmse < 2 * bound, (name, i, rmse, bound)


def test_update_period_thins_plots_and_heading_override(crossing):
    _, path = crossing
    every = detect_stream(path, method="fft")
    thinned = detect_stream(path, method="fft", update_period_s=0.2, heading_deg=0.0)
    per_track = {}
    for r in thinned:
        per_track.setdefault(r.track_id, []).append(r.time_s)
    assert all(np.all(np.diff(t) >= 0.2 - 1e-9) for t in per_track.values())
    assert len(thinned) < len(every) / 3
    assert min(r.azimuth_deg for r in every) > 270.0 or max(r.azimuth_deg for r in every) < 30.0
    assert all(r.azimuth_deg < 20.0 or r.azimuth_deg > 340.0 for r in thinned)  # boresight-relative, wrapped


def test_cli_plots_feed_calibrate_columns(crossing, tmp_path, run_cli, assert_one_line_error):
    _, path = crossing
    out = tmp_path / "plots.csv"
    sites = tmp_path / "sites.csv"
    sites.write_text("radar,east_m,north_m,up_m,heading_deg\nnorth,0,0,0,90\nsouth,100,0,0,270\n")
    r = run_cli("detect-stream", path, "--sites", sites, "--method", "fft", "-o", out)
    assert r.returncode == 0, r.stderr
    with open(out, newline="") as fh:
        table = list(csv.DictReader(fh))
    assert tuple(table[0]) == PLOT_COLUMNS
    drone = [float(t["azimuth_deg"]) for t in table if abs(float(t["radial_velocity_mps"]) + 1.5) < 0.5]
    assert drone and abs(np.mean(drone) - 105.0) < 1.0  # heading 90 from SITES.csv + 15 deg off boresight
    # Bad recordings and inputs: one line, exit 2, nothing written.
    bad = tmp_path / "bad.h5"
    bad.write_bytes(path.read_bytes()[:4000])
    assert_one_line_error(run_cli("detect-stream", bad, "-o", tmp_path / "p2.csv"), str(bad), "truncated")
    assert_one_line_error(run_cli("detect-stream", path, "--update-period-s", "-1", "-o", tmp_path / "p3.csv"),
                          "update_period_s")
    sites.write_text("radar,east_m,north_m,up_m,heading_deg\nother,0,0,0,90\n")
    assert_one_line_error(run_cli("detect-stream", path, "--sites", sites, "-o", tmp_path / "p4.csv"), "north")
    assert not any(p.name.startswith(("p2", "p3", "p4", ".p")) for p in tmp_path.iterdir())


def test_interrupt_keeps_a_valid_shorter_plots_file(crossing, tmp_path, monkeypatch):
    from fmcwnet import cli
    from fmcwnet.streaming import frames, stream

    _, path = crossing
    real = frames.frame_detector

    def interrupted_after_20(radar, method, threads):
        detect, calls = real(radar, method, threads), [0]

        def run(cube):
            calls[0] += 1
            if calls[0] > 20:
                raise KeyboardInterrupt
            return detect(cube)
        return run

    monkeypatch.setattr(stream, "frame_detector", interrupted_after_20)
    out = tmp_path / "plots.csv"
    assert cli.main(["detect-stream", str(path), "--method", "fft", "-o", str(out)]) == 130
    with open(out, newline="") as fh:
        table = list(csv.DictReader(fh))
    assert table and max(float(t["time_s"]) for t in table) == pytest.approx(19 * PERIOD_S)
    assert [p.name for p in tmp_path.iterdir()] == ["plots.csv"]


def test_tracker_options_are_validated_by_name():
    from fmcwnet.streaming import as_tracker_options

    assert as_tracker_options({"confirm_hits": 2}).confirm_hits == 2
    with pytest.raises(ValueError, match="tracker.confirm_hit: unknown option"):
        as_tracker_options({"confirm_hit": 2})
    with pytest.raises(ValueError, match="tracker.max_misses"):
        as_tracker_options({"max_misses": 0})


def test_cli_asterix_output_matches_the_csv(crossing, tmp_path, run_cli):
    from fmcwnet.asterix import CAT010_RANGE_LSB_M, THETA_LSB_DEG, read_asterix_reports

    _, path = crossing
    out, ast = tmp_path / "plots.csv", tmp_path / "plots.ast"
    r = run_cli("detect-stream", path, "--method", "fft", "-o", out, "--asterix", ast, "--sac", "3", "--sic", "4")
    assert r.returncode == 0, r.stderr
    with open(out, newline="") as fh:
        table = list(csv.DictReader(fh))
    reports = read_asterix_reports(ast)
    assert len(reports) == len(table)
    for row, rep in zip(table, reports):
        assert (rep.sac, rep.sic, rep.track_id) == (3, 4, int(row["track_id"]))
        assert abs(rep.range_m - float(row["range_m"])) <= CAT010_RANGE_LSB_M
        assert abs((rep.azimuth_deg - float(row["azimuth_deg"]) + 180) % 360 - 180) <= THETA_LSB_DEG


def test_tdm_radar_zoom_plots_within_twice_the_crb(tmp_path):
    # A TDM-MIMO radar (the TI preset: 2 transmitters) in zoom mode: the motion-compensated path.
    # One target at 12 m, 20 deg, receding at 10 m/s (the slot phase would bias the azimuth by degrees).
    ti = load_radar(DATA / "radars" / "ti_xwr18xx.json")
    target = Target(12.0, math.radians(20.0), 10.0, 10.0)
    path = tmp_path / "tdm.h5"
    recording.simulate_recording(path, ti, [target], frames=20, frame_period_s=0.01, seed=3, radar_id="ti",
                                 heading_deg=0.0)
    rows = detect_stream(path, method="zoom")
    assert len(rows) >= 17 and {r.track_id for r in rows} == {1}  # confirmed on the third frame, then every one
    b = _crb(ti, target)
    range_error = [r.range_m - (target.range_m + target.radial_velocity_mps * r.time_s) for r in rows]
    azimuth_error = [r.azimuth_deg - 20.0 for r in rows]
    assert np.sqrt(np.mean(np.square(range_error))) < 2 * b.range_m
    assert np.sqrt(np.mean(np.square(azimuth_error))) < 2 * math.degrees(b.azimuth_rad)
