"""ASTERIX through libasterix: byte vectors from the specifications, CSV -> ASTERIX -> CSV within one
LSB, the midnight wrap, and calibrate reading PLOTS.ast."""

import csv
import json
import math

import numpy as np
import pytest

from fmcwnet.asterix import (CAT010_RANGE_LSB_M, CAT048_RANGE_LSB_M, THETA_LSB_DEG, TIME_LSB_S, AsterixPlotWriter,
                             is_asterix, read_asterix_reports, unwrap_time_of_day)
from fmcwnet.streaming import PlotRow


def test_libasterix_reproduces_its_published_example():
    # The datablocks of the libasterix README example (CAT034 north marker / sector crossings, CAT048 plot).
    import asterix.generated as gen

    c034, c048 = gen.Cat_034_1_29, gen.Cat_048_1_32
    blocks = [
        c034.create([c034.cv_record.create({"000": 1, "010": (("SAC", 1), ("SIC", 2))})]),
        c034.create([c034.cv_record.create({"000": 2, "010": (("SAC", 1), ("SIC", 2)), "020": (0.0, "°")})]),
        c048.create([c048.cv_record.create({"010": (("SAC", 1), ("SIC", 2)),
                                            "040": (("RHO", (10.0, "NM")), ("THETA", (45.0, "°"))),
                                            "070": (0, 0, 0, 0, ("MODE3A", "7777"))})]),
        c034.create([c034.cv_record.create({"000": 2, "010": (("SAC", 1), ("SIC", 2)), "020": (45.0, "°")})]),
    ]
    wire = b"".join(b.unparse().to_bytes() for b in blocks)
    assert wire.hex() == "220007c0010201220008d00102020030000c9801020a0020000fff220008d001020220"


def test_plot_bytes_follow_the_specifications(tmp_path):
    # One plot: SAC 1, SIC 2, 1000.5 s after midnight, 18,520 m (10 NM), 45 deg, track 5; a geodetic site.
    # Expected octets written out from the CAT034 1.29 / CAT048 1.32 / CAT010 1.1 UAPs and LSBs.
    path = tmp_path / "p.ast"
    site = {"lat_deg": 52.1, "lon_deg": 21.0, "height_m": 100.0}
    with AsterixPlotWriter(path, sac=1, sic=2, site=site) as w:
        w.write(PlotRow(1000.5, "r", 18520.0, 45.0, 3.0, 20.0, 5))
    cat034 = ("22" "0013" "e110"        # CAT034, length 19, FSPEC: I034/010, 000, 030, FX; 120
              "0102" "01" "01f440"      # SAC/SIC; north marker; ToD 1000.5 s * 128
              "0064" "250c84" "0eeeef")  # I034/120: 100 m; 52.1 deg, 21 deg in 180 / 2^23
    cat048 = ("30" "0012" "f112"        # CAT048, length 18, FSPEC: I048/010, 140, 020, 040, FX; 161, 170
              "0102" "01f440" "20"      # SAC/SIC; ToD; TYP 1 = single PSR detection
              "0a00" "2000"             # RHO 10 NM * 256; THETA 45 deg * 2^16 / 360
              "0005"                    # I048/161: 4 spare bits, TRN 5
              "20")                     # I048/170: CNF 0 confirmed, RAD 01 PSR track, DOU, MAH, CDM 0, FX 0
    cat010 = ("0a" "0012" "f520"        # CAT010, length 18, FSPEC: 010, 000, 020, 140, 040, FX; 161
              "0102" "01" "60"          # SAC/SIC; target report; TYP 3 = PSR
              "01f440" "4858" "2000"    # ToD; RHO 18520 m in 1 m; THETA
              "0005")                   # track number 5
    assert path.read_bytes().hex() == cat034 + cat048 + cat010
    assert is_asterix(path)


def test_csv_asterix_csv_round_trip_within_one_lsb(tmp_path):
    rng = np.random.default_rng(2)
    rows = [PlotRow(float(t), "r1", float(r), float(a), 0.0, 20.0, int(k))
            for t, r, a, k in zip(np.sort(rng.uniform(0, 300, 200)), rng.uniform(5, 3000, 200),
                                  rng.uniform(0, 360, 200), rng.integers(1, 40, 200))]
    path = tmp_path / "p.ast"
    with AsterixPlotWriter(path, sac=7, sic=9) as w:
        for r in rows:
            w.write(r)
    back = read_asterix_reports(path)  # CAT010 preferred: 1 m range
    assert len(back) == len(rows)
    for r, b in zip(rows, back):
        assert (b.sac, b.sic, b.category, b.track_id) == (7, 9, 10, r.track_id)
        assert abs(b.time_of_day_s - r.time_s) <= TIME_LSB_S
        assert abs(b.range_m - r.range_m) <= CAT010_RANGE_LSB_M
        assert abs((b.azimuth_deg - r.azimuth_deg + 180) % 360 - 180) <= THETA_LSB_DEG
    only48 = tmp_path / "p48.ast"  # the CAT048 blocks alone: 1/256 NM range
    data = path.read_bytes()
    blocks, pos = [], 0
    while pos < len(data):
        n = int.from_bytes(data[pos + 1:pos + 3], "big")
        if data[pos] == 48:
            blocks.append(data[pos:pos + n])
        pos += n
    only48.write_bytes(b"".join(blocks))
    for r, b in zip(rows, read_asterix_reports(only48)):
        assert b.category == 48 and abs(b.range_m - r.range_m) <= CAT048_RANGE_LSB_M
        assert b.track_id == r.track_id


def test_cat048_carries_the_track_number_and_status(tmp_path):
    # Decoded by libasterix itself (not our reader): I048/161 TRN and I048/170 CNF/RAD per record.
    import asterix.generated as gen
    from asterix.base import Bits, RawDatablock

    path = tmp_path / "p.ast"
    with AsterixPlotWriter(path, sac=1, sic=2) as w:
        for k, track in enumerate((1, 17, 4095)):
            w.write(PlotRow(10.0 + k, "r", 500.0, 30.0, 0.0, 0.0, track))
    data, pos, seen = path.read_bytes(), 0, []
    while pos < len(data):
        n = int.from_bytes(data[pos + 1:pos + 3], "big")
        if data[pos] == 48:
            (block,) = RawDatablock.parse(Bits.from_bytes(data[pos:pos + n]))[:1]
            for rec in gen.Cat_048_1_32.cv_uap.parse(block.get_raw_records()):
                status = rec.get_item("170").variation
                seen.append((rec.get_item("161").variation.get_item("TRN").as_uint(),
                             status.get_item("CNF").variation.as_uint(), status.get_item("RAD").variation.as_uint()))
        pos += n
    assert seen == [(1, 0, 1), (17, 0, 1), (4095, 0, 1)]  # confirmed (CNF 0), PSR track (RAD 1)


def test_time_of_day_wraps_at_midnight(tmp_path):
    times = [86399.0, 86399.5, 86400.25, 86401.0]  # radar clock crossing midnight
    path = tmp_path / "p.ast"
    with AsterixPlotWriter(path, sac=1, sic=1) as w:
        for t in times:
            w.write(PlotRow(t, "r", 100.0, 10.0, 0.0, 0.0, 1))
    tod = [r.time_of_day_s for r in read_asterix_reports(path)]
    assert tod[2] == pytest.approx(0.25)
    assert np.allclose(unwrap_time_of_day(tod), times)


def test_bad_asterix_is_one_clear_error(tmp_path):
    from fmcwnet import InputError

    path = tmp_path / "p.ast"
    with AsterixPlotWriter(path, sac=1, sic=1) as w:
        w.write(PlotRow(1.0, "r", 100.0, 10.0, 0.0, 0.0, 1))
    path.write_bytes(path.read_bytes()[:-3])
    assert not is_asterix(path)
    with pytest.raises(InputError, match="truncated"):
        read_asterix_reports(path)


def test_calibrate_reads_plots_ast_by_content(tmp_path, run_cli):
    flight = tmp_path / "flight"
    run_cli("simulate-flight", "--layout", "triangle", "-o", flight, check=True)
    with open(flight / "sites.csv", newline="") as fh:
        sites = list(csv.DictReader(fh))
    codes = {s["radar"]: (10, 20 + i) for i, s in enumerate(sites)}
    with open(flight / "sites.csv", newline="") as fh, open(tmp_path / "sites.csv", "w", newline="") as out:
        reader = csv.reader(fh)
        writer = csv.writer(out)
        writer.writerow(next(reader) + ["sac", "sic"])
        for row in reader:
            writer.writerow(row + list(codes[row[0]]))
    with open(flight / "plots.csv", newline="") as fh:
        plots = list(csv.DictReader(fh))
    writers = {}
    for name, (sac, sic) in codes.items():
        writers[name] = AsterixPlotWriter(tmp_path / f"{name}.ast", sac=sac, sic=sic)
    for p in plots:
        writers[p["radar"]].write(PlotRow(float(p["time_s"]), p["radar"], float(p["range_m"]),
                                          float(p["azimuth_deg"]), 0.0, 0.0, 1))
    for w in writers.values():
        w.close()
    ast = tmp_path / "plots.ast"
    ast.write_bytes(b"".join((tmp_path / f"{n}.ast").read_bytes() for n in codes))
    a = run_cli("calibrate", tmp_path / "sites.csv", flight / "plots.csv", "-o", tmp_path / "csv.json")
    b = run_cli("calibrate", tmp_path / "sites.csv", ast, "-o", tmp_path / "ast.json")
    assert a.returncode == 0 and b.returncode == 0, (a.stderr, b.stderr)
    from_csv = json.loads((tmp_path / "csv.json").read_text())["radars"]
    from_ast = json.loads((tmp_path / "ast.json").read_text())["radars"]
    for x, y in zip(from_csv, from_ast):
        assert x["radar"] == y["radar"]
        # 1 m range and 0.0055 deg azimuth LSBs move the estimate far less than its own sigma.
        assert abs(x["bias_deg"] - y["bias_deg"]) < 0.2 * x["std_deg"] + 1e-9
    assert math.isfinite(from_ast[0]["bias_deg"])
