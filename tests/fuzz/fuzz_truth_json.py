"""Fuzz target: a simulated flight's truth.json (fmcwnet.calibration.flight.read_truth)."""
import fuzzing

SUFFIX = ".json"


def read(path: str) -> object:
    from fmcwnet.calibration.flight import read_truth

    return read_truth(path, ["R1", "R2", "R3"])


if __name__ == "__main__":
    fuzzing.instrumented()
    fuzzing.main(read, SUFFIX)
