"""Fuzz target: the drone's GNSS log against fixed geodetic sites (read_drone_track)."""
import fuzzing

SUFFIX = ".csv"
_SITES = None


def read(path: str) -> object:
    global _SITES
    from fmcwnet.calibration.io import read_drone_track, read_sites

    if _SITES is None:
        _SITES = read_sites(fuzzing.SEEDS / "sites" / "geodetic.csv")
    return read_drone_track(path, _SITES)


if __name__ == "__main__":
    fuzzing.instrumented()
    fuzzing.main(read, SUFFIX)
