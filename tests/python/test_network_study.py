"""The network study's summary table from known cases: heading errors against the truth, the
friend-only and after / bias-free ratio counts, and a radar that never saw the friend counted as not
within 3 std; the study's layouts show the friend to every radar within the recording."""

import math
import os
from pathlib import Path

import numpy as np

from fmcwnet.network.study import DEFAULT_LAYOUTS, layout_spec, summarize


def _case(layout, seed, radars, after, free, friend_only=None):
    variant = lambda rmse: {"intruder_rmse_m": rmse, "breaks": 0, "false_tracks": 1, "hours": 0.5,  # noqa: E731
                            "tracks": 3, "intruder_covered": {k: 1.0 for k in rmse}}
    return {"layout": layout, "seed": seed, "recording_s": 120.0,
            "stages_s": {"detect+track": 60.0, "calibrate": 0.1, "register": 10.0, "fuse": 9.9},
            "radars": [{"radar": f"R{i}", "bias_deg": b + e, "true_bias_deg": b, "std_deg": s, "z": e / s,
                        "registered_bias_deg": b + e / 4, "registered_std_deg": s / 2, "registered_z": e / s / 2}
                       for i, (b, e, s) in enumerate(radars)],
            "before": variant({"intruder1": 14.0, "intruder2": 12.0}), "friend-only": variant(friend_only or after),
            "after": variant(after), "true-clocks": variant(free), "bias-free": variant(free)}


def test_summary_table_from_known_cases():
    cases = [_case("square", 1, [(5.0, 0.1, 0.05), (-3.0, -0.31, 0.1), (2.0, math.nan, math.nan)],
                   {"intruder1": 1.2, "intruder2": 3.0}, {"intruder1": 1.0, "intruder2": 1.0},
                   {"intruder1": 1.6, "intruder2": 3.0}),
             _case("square", 2, [(1.0, 0.2, 0.1), (0.0, 0.0, 0.1), (4.0, 0.05, 0.1)],
                   {"intruder1": 0.5, "intruder2": math.nan}, {"intruder1": 0.4, "intruder2": 0.6})]
    lines = summarize(cases).splitlines()
    row = lines[2].split(" | ")
    assert row[0] == "| square" and row[1] == "2"
    # z friend: 2, -3.1, nan (never calibrated), 2, 0, 0.5; registered: half of each
    assert row[2] == "4/6 / 5/6"
    assert row[3] == "3.10 / 1.55"
    rms = math.sqrt((0.1 ** 2 + 0.31 ** 2 + 0.2 ** 2 + 0.0 + 0.05 ** 2) / 5)
    assert row[4] == f"{rms:.3f} / 0.310; {rms / 4:.3f} / {abs((-3.0 - 0.31 / 4) + 3.0):.3f}"
    # friend-only 1.6, 3.0, 1.25; after 1.2, 3.0, 1.25 over bias-free; true-clocks = bias-free (4 finite)
    assert row[6] == "1/3; 2/3; 4/4"
    assert row[8].startswith("2 / 2 / 2 / 2 / 2")  # false tracks per hour: 2 cases x 1 over 1 hour
    assert "| square | 1 | 120 | 60.0 | 0.10 | 10.0 | 9.9 | 1.50 |" in lines


REPO = Path(__file__).resolve().parents[2]
STUDY_S = 120.0  # the study's default recording
WORST_BIAS_DEG = (-15.0, 0.0, 15.0)  # the paper's largest heading errors shift every sector by up to 15 deg


def _friend_seen_fraction(layout):
    """Per radar and heading error: the fraction of the study's 0.5 s samples at which the friend
    is inside the radar's sector and instrumented range (what the simulator draws in its frames)."""
    from fmcwnet.detection.radar import load_radar
    from fmcwnet.network.scenario import draw_network, seen_by

    w = load_radar(REPO / "data" / "radars" / "network.json").waveform
    s = draw_network(layout, intruders=0, seed=1, duration_s=STUDY_S, waveform=w, fov_rad=2 * w.field_of_view_rad)
    times = np.arange(0.0, STUDY_S + 1e-9, 0.5)
    out = {}
    for bias in WORST_BIAS_DEG:
        s.bias_rad[:] = math.radians(bias)
        out[bias] = [np.mean([any(t.id == "friend" for t in seen_by(s, i, float(tt), w)) for tt in times])
                     for i in range(len(s.radar))]
    return out


def test_every_study_layout_shows_the_friend_to_every_radar_within_the_recording(monkeypatch):
    monkeypatch.chdir(REPO)  # the study's layout names resolve from the repository root
    layouts = DEFAULT_LAYOUTS.split(",")
    assert layouts == ["triangle", "square-network"]
    for name in layouts:
        for bias, fractions in _friend_seen_fraction(layout_spec(name)).items():
            assert min(fractions) >= 0.75, (name, bias, fractions)  # the triangle's worst: 0.77
    # the planned square flight: every radar sees the friend all the time, whatever its heading error
    assert all(min(f) == 1.0 for f in _friend_seen_fraction(layout_spec("square-network")).values())


def test_the_square_route_does_not_fit_the_study():
    # why the study flies square-network: the square's own 6.40 km route, in its first 120 s, is beyond
    # R3's instrumented range three quarters of the time and out of R2's or R4's sector at a 15 deg error
    seen = _friend_seen_fraction("square")
    assert max(f[2] for f in seen.values()) <= 0.3  # R3
    assert seen[-15.0][1] <= 0.15 and seen[15.0][3] <= 0.15  # R2, R4


def test_layout_spec_resolves_the_repository_layouts(monkeypatch, tmp_path):
    monkeypatch.chdir(REPO)
    assert layout_spec("triangle") == "triangle"  # built-in
    assert layout_spec("square-network") == os.path.join("data", "layouts", "square-network.json")
    own = tmp_path / "mine.json"
    own.write_text("{}")
    assert layout_spec(os.fspath(own)) == os.fspath(own)  # a file as given
    assert layout_spec("no-such-layout") == "no-such-layout"  # left for the loader's error
