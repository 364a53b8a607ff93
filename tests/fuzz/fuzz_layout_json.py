"""Fuzz target: layout JSON (fmcwnet.calibration.flight.load_layout, the route checked by the core)."""
import fuzzing

SUFFIX = ".json"


def read(path: str) -> object:
    from fmcwnet.calibration.flight import load_layout

    return load_layout(path)


if __name__ == "__main__":
    fuzzing.instrumented()
    fuzzing.main(read, SUFFIX)
