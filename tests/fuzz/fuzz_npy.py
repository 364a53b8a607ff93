"""Fuzz target: a frame of beat samples, CUBE.npy (fmcwnet.detection.load_cube)."""
import fuzzing

SUFFIX = ".npy"


def read(path: str) -> object:
    from fmcwnet.detection.api import load_cube

    return load_cube(path)


if __name__ == "__main__":
    fuzzing.instrumented()
    fuzzing.main(read, SUFFIX)
