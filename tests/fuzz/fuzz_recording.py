"""Fuzz target: an HDF5 recording (fmcwnet.recording.open), its attributes and first frames."""
import itertools

import fuzzing

SUFFIX = ".h5"


def read(path: str) -> object:
    from fmcwnet import recording

    with recording.open(path) as rec:
        return [cube.shape for _, cube in itertools.islice(rec, 3)]


if __name__ == "__main__":
    fuzzing.instrumented()
    import fmcwnet.recording  # noqa: F401  (h5py's import is not the first input's time)
    fuzzing.main(read, SUFFIX)
