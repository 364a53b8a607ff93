"""Fuzz target: a TI mmWave SDK .cfg (fmcwnet.recording.ti.read_mmwave_cfg), then the radar it
describes (radar_from_mmwave: the waveform's own checks)."""
import fuzzing

SUFFIX = ".cfg"


def read(path: str) -> object:
    from fmcwnet.recording.ti import radar_from_mmwave, read_mmwave_cfg

    return radar_from_mmwave(read_mmwave_cfg(path), source=path)


if __name__ == "__main__":
    fuzzing.instrumented()
    import fmcwnet.recording.ti  # noqa: F401
    fuzzing.main(read, SUFFIX)
