"""Fuzz target: SITES.csv (fmcwnet.calibration.read_sites)."""
import fuzzing

SUFFIX = ".csv"


def read(path: str) -> object:
    from fmcwnet.calibration.io import read_sites

    return read_sites(path)


if __name__ == "__main__":
    fuzzing.instrumented()
    fuzzing.main(read, SUFFIX)
