"""The network study's summary table from known cases: heading errors against the truth, the
after / bias-free ratio count, and a radar that never saw the friend counted as not within 3 std."""

import math

from fmcwnet.network.study import summarize


def _case(layout, seed, radars, after, free):
    variant = lambda rmse: {"intruder_rmse_m": rmse, "breaks": 0, "false_tracks": 1, "hours": 0.5,  # noqa: E731
                            "tracks": 3, "intruder_covered": {k: 1.0 for k in rmse}}
    return {"layout": layout, "seed": seed, "recording_s": 120.0,
            "stages_s": {"detect+track": 60.0, "calibrate": 0.1, "fuse": 19.9},
            "radars": [{"radar": f"R{i}", "bias_deg": b + e, "true_bias_deg": b, "std_deg": s, "z": e / s}
                       for i, (b, e, s) in enumerate(radars)],
            "before": variant({"intruder1": 14.0, "intruder2": 12.0}), "after": variant(after),
            "bias-free": variant(free)}


def test_summary_table_from_known_cases():
    cases = [_case("square", 1, [(5.0, 0.1, 0.05), (-3.0, -0.31, 0.1), (2.0, math.nan, math.nan)],
                   {"intruder1": 1.2, "intruder2": 3.0}, {"intruder1": 1.0, "intruder2": 1.0}),
             _case("square", 2, [(1.0, 0.2, 0.1), (0.0, 0.0, 0.1), (4.0, 0.05, 0.1)],
                   {"intruder1": 0.5, "intruder2": math.nan}, {"intruder1": 0.4, "intruder2": 0.6})]
    lines = summarize(cases).splitlines()
    row = lines[2].split(" | ")
    assert row[0] == "| square" and row[1] == "2"
    assert row[2] == "4/6"  # z: 2, -3.1, nan (never calibrated), 2, 0, 0.5
    assert row[3] == "3.10"
    rms = math.sqrt((0.1 ** 2 + 0.31 ** 2 + 0.2 ** 2 + 0.0 + 0.05 ** 2) / 5)
    assert row[4] == f"{rms:.3f} / 0.310"
    assert row[6] == "2/3"  # 1.2, 3.0, 1.25 after / bias-free
    assert row[8].startswith("2 / 2 / 2")  # false tracks per hour: 2 cases x 1 over 1 hour
    assert "| square | 1 | 120 | 60.0 | 0.10 | 19.9 | 1.50 |" in lines
