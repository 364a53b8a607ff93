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
