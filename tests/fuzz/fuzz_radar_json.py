"""Fuzz target: RADAR.json (fmcwnet.detection.load_radar)."""
import fuzzing

SUFFIX = ".json"


def read(path: str) -> object:
    from fmcwnet.detection.radar import load_radar

    return load_radar(path)


if __name__ == "__main__":
    fuzzing.instrumented()
    fuzzing.main(read, SUFFIX)
