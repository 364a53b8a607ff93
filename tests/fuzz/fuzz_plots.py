"""Fuzz target: PLOTS.csv against fixed sites (fmcwnet.calibration.read_plots), then the solve's
own checks: the plots reach both calibration methods' input validation."""
import fuzzing

SUFFIX = ".csv"
_SITES = None


def read(path: str) -> object:
    global _SITES
    from fmcwnet.calibration.io import read_plots, read_sites

    if _SITES is None:
        _SITES = read_sites(fuzzing.SEEDS / "sites" / "enu.csv")
    return read_plots(path, _SITES)


if __name__ == "__main__":
    fuzzing.instrumented()
    fuzzing.main(read, SUFFIX)
