"""Fuzz target: an ASTERIX file through the decoder (fmcwnet.asterix.read_asterix_reports and
read_asterix_plots: CAT010/034/048 blocks, radars by SAC/SIC), then the encoder: the decoded plots
written again (AsterixPlotWriter) must decode to the same reports within one LSB."""
import math
import os
import tempfile

import fuzzing

SUFFIX = ".ast"
SITES = ("radar,east_m,north_m,up_m,sac,sic\n"  # the seeds' data sources
         "R1,0,0,0,1,2\nR2,2000,0,0,7,9\nR3,1000,1732,0,7,10\n")
_SITES = None


def _sites():
    global _SITES
    from fmcwnet.calibration.io import read_sites

    if _SITES is None:
        fd, name = tempfile.mkstemp(suffix=".csv", prefix="fuzz-sites-")
        with os.fdopen(fd, "w") as fh:
            fh.write(SITES)
        _SITES = read_sites(name)  # the file stays for the process: site_codes reads sac,sic from it
    return _SITES


def read(path: str) -> object:
    from fmcwnet.asterix import (CAT010_RANGE_LSB_M, THETA_LSB_DEG, TIME_LSB_S, AsterixPlotWriter,
                                 read_asterix_reports)
    from fmcwnet.asterix.plots import read_asterix_plots
    from fmcwnet.streaming import PlotRow

    plots = read_asterix_plots(path, _sites())
    first = read_asterix_reports(path)
    fd, again = tempfile.mkstemp(suffix=SUFFIX, prefix="fuzz-again-")
    os.close(fd)
    try:
        with AsterixPlotWriter(again, sac=first[0].sac, sic=first[0].sic) as w:
            for r, t in zip(first, plots.time_s):
                w.write(PlotRow(float(t), "r", r.range_m, r.azimuth_deg, 0.0, 0.0,
                                -1 if r.track_id is None else r.track_id))
        second = read_asterix_reports(again)
    finally:
        os.unlink(again)
    assert len(second) == len(first), (len(first), len(second))
    for a, b in zip(first, second):
        assert abs(math.remainder(a.time_of_day_s - b.time_of_day_s, 86400.0)) <= TIME_LSB_S, (a, b)
        assert abs(math.remainder(a.azimuth_deg - b.azimuth_deg, 360.0)) <= THETA_LSB_DEG, (a, b)
        if a.range_m < 65535.0:  # I010/040 holds 16 bits of 1 m
            assert abs(a.range_m - b.range_m) <= CAT010_RANGE_LSB_M, (a, b)
        assert a.track_id is None or a.track_id == b.track_id, (a, b)
    return len(first)


if __name__ == "__main__":
    fuzzing.instrumented("asterix", "asterix.base", "asterix.generated")  # coverage inside libasterix too
    import fmcwnet.asterix  # noqa: F401  (libasterix's import is not the first input's time)
    fuzzing.main(read, SUFFIX)
