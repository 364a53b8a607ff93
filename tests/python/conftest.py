import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
DATA = REPO / "data"


def pytest_addoption(parser):
    parser.addoption("--runslow", action="store_true", default=False, help="run long studies")


def pytest_collection_modifyitems(config, items):
    if config.getoption("--runslow"):
        return
    skip = pytest.mark.skip(reason="long study: run with --runslow")
    for item in items:
        if "slow" in item.keywords:
            item.add_marker(skip)


@pytest.fixture
def data_dir() -> Path:
    return DATA


def _cli_prefix():
    """The installed console script when the tests run against the installed package, else
    ``python -m fmcwnet`` of whatever fmcwnet this interpreter imports (e.g. a build folder)."""
    import fmcwnet

    exe = shutil.which("fmcwnet", path=str(Path(sys.executable).parent))
    installed = "site-packages" in Path(fmcwnet.__file__).parts
    return [exe] if (exe and installed) else [sys.executable, "-m", "fmcwnet"]


@pytest.fixture
def run_cli():
    """Run the installed ``fmcwnet`` console script; returns CompletedProcess (text)."""

    def run(*args, check=False, timeout=600):
        env = dict(os.environ, MPLBACKEND="Agg")
        proc = subprocess.run(_cli_prefix() + [str(a) for a in args], capture_output=True, text=True,
                              env=env, timeout=timeout)
        if check and proc.returncode != 0:
            raise AssertionError(f"fmcwnet {' '.join(map(str, args))} failed ({proc.returncode}):\n"
                                 f"{proc.stdout}\n{proc.stderr}")
        return proc

    return run


@pytest.fixture
def assert_one_line_error():
    """Check a CLI failure: exit code 2, one line on stderr, no traceback, naming what it must."""

    def check(proc, *must_contain):
        assert proc.returncode == 2, (proc.returncode, proc.stdout, proc.stderr)
        err = proc.stderr.strip()
        assert "Traceback" not in err, err
        assert len(err.splitlines()) == 1, err
        for text in must_contain:
            assert text in err, (text, err)
        return err

    return check


def network_plots(seed, noise_seed, duration_s, period_s, sigma_range_m, sigma_azimuth_deg, sigma_rate_mps):
    """Plots of the simulated triangle (two intruders and the friend) as its sector radars see them: the
    true geometry of :func:`fmcwnet.network.scenario.seen_by` plus Gaussian noise (not the detector).
    Returns the scenario, the Sites and the plot columns (time_s, radar, range_m, azimuth_rad, rate, id)."""
    import math

    import numpy as np

    from fmcwnet.calibration.io import Sites
    from fmcwnet.detection.radar import load_radar
    from fmcwnet.network.scenario import draw_network, seen_by

    w = load_radar(DATA / "radars" / "network.json").waveform
    s = draw_network("triangle", intruders=2, seed=seed, duration_s=duration_s, waveform=w,
                     fov_rad=2 * w.field_of_view_rad)
    rng = np.random.default_rng(noise_seed)
    rows = []
    for i in range(len(s.radar)):
        for t_radar in np.arange(0.0, duration_s, period_s):
            for seen in seen_by(s, i, t_radar + s.clock_offset_s[i], w):
                az = s.heading_rad[i] + seen.phi_rad + math.radians(sigma_azimuth_deg) * rng.standard_normal()
                rows.append((t_radar, i, seen.range_m + sigma_range_m * rng.standard_normal(), az,
                             seen.radial_velocity_mps + sigma_rate_mps * rng.standard_normal(), seen.id))
    plots = {k: np.array([r[j] for r in rows]) for j, k in enumerate(("time_s", "radar", "range_m", "azimuth_rad",
                                                                      "rate", "id"))}
    sites = Sites(radar=s.radar, enu_m=s.site_enu_m, north_offset_rad=np.zeros(3), sigma_range_m=np.full(3, np.nan),
                  sigma_azimuth_rad=np.full(3, np.nan))
    return s, sites, plots
