"""Time of writing the five Monte Carlo figures (fmcwnet montecarlo -o DIR) for a 10-run study.
Target: <= 2 s on an idle machine (docs/reliability.md). Usage:
    MPLBACKEND=Agg .venv/bin/python bench/python/bench_montecarlo_figures.py [RUNS] [REPEATS]
"""

import os
import sys
import tempfile
import time

from fmcwnet.calibration.montecarlo import paper_study
from fmcwnet.calibration.plotting import montecarlo_figures


def main() -> None:
    runs = int(sys.argv[1]) if len(sys.argv) > 1 else 10
    repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 3
    study = paper_study("triangle", runs)
    import matplotlib.figure  # noqa: F401  (its import, ~1 s, is not the figures' time)

    times = []
    with tempfile.TemporaryDirectory() as out:
        for _ in range(repeats):
            start = time.perf_counter()
            montecarlo_figures(out, study)
            times.append(time.perf_counter() - start)
    load = os.getloadavg()[0]
    print(f"montecarlo figures ({runs} runs, 5 PNGs): best {min(times):.2f} s of {repeats} "
          f"(load average {load:.1f}, {os.cpu_count()} CPUs)")


if __name__ == "__main__":
    main()
