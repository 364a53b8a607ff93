"""What the subcommands of the ``fmcwnet`` command line share: a subcommand made from its handler
(whose docstring is the command's description) and the arguments several commands take alike."""

from __future__ import annotations

import argparse
import inspect
from typing import Callable

__all__ = ["add_command", "add_dask", "add_scene", "add_seed"]


def add_command(sub: "argparse._SubParsersAction", name: str, handler: Callable[[argparse.Namespace], int],
                help: str) -> argparse.ArgumentParser:
    """Subcommand ``name`` running ``handler(args)``, described by the handler's docstring."""
    description = " ".join(inspect.cleandoc(handler.__doc__ or "").split())
    p = sub.add_parser(name, help=help, description=description or None)
    p.set_defaults(func=handler)
    return p


def add_scene(p: argparse.ArgumentParser, target_snr_db: float, clutter_snr_db: float, when: str = "") -> None:
    """``--target`` (repeatable) and ``--clutter`` of the simulators (simulate-frame, simulate-recording)."""
    p.add_argument("--target", action="append", default=[], metavar="R_M,AZ_DEG,V_MPS[,SNR_DB]",
                   help=f"a target{when}: range (m), azimuth (deg, + toward element 0), radial velocity (m/s, + "
                        f"receding), SNR per sample per element (dB, default {target_snr_db:g}); repeat")
    p.add_argument("--clutter", action="append", default=[], metavar="R_M,...",
                   help=f"ranges (m) of stationary returns at boresight, {clutter_snr_db:g} dB SNR each")


def add_seed(p: argparse.ArgumentParser, help: str = "random seed (default 1)", metavar: str = "N") -> None:
    """``--seed N`` (default 1)."""
    p.add_argument("--seed", type=int, default=1, metavar=metavar, help=help)


def add_dask(p: argparse.ArgumentParser, what: str) -> None:
    """``--dask ADDRESS`` and ``--dask-timeout-s S`` (:func:`fmcwnet.executors.executor_for`)."""
    from .executors import DASK_TIMEOUT_S

    p.add_argument("--dask", metavar="ADDRESS", help=f"run {what} on the Dask scheduler at ADDRESS (fmcwnet[dask])")
    p.add_argument("--dask-timeout-s", type=float, default=DASK_TIMEOUT_S, metavar="S",
                   help=f"give up connecting to the scheduler after S seconds (default {DASK_TIMEOUT_S:g})")
