"""Running a study's independent chunks on any ``concurrent.futures.Executor`` or a Dask cluster.

A study (Monte Carlo, route-planning sweep) splits into chunks that do not share state; each chunk
is a call of a top-level (picklable) function on plain arguments (numbers, strings, numpy arrays).
:func:`map_ordered` runs them in this process (``executor=None``) or on an executor and returns
the results in input order, so the numbers do not depend on where or in which order chunks ran.
:func:`executor_for` turns the CLI's ``--dask ADDRESS`` into such an executor (``fmcwnet[dask]``).
"""

from __future__ import annotations

import concurrent.futures
import contextlib
import math
import socket
import sys
from typing import Any, Callable, Iterator, List, Optional, Sequence, Tuple

from .errors import InputError

__all__ = ["chunk_ranges", "map_ordered", "executor_for", "check_dask_timeout", "DASK_TIMEOUT_S"]

DASK_TIMEOUT_S = 30.0  # --dask-timeout-s: how long a scheduler is waited for
PROBE_TIMEOUT_S = 2.0  # a scheduler's port that refuses (or a host that does not resolve) fails at once


def chunk_ranges(total: int, chunk: int) -> List[Tuple[int, int]]:
    """``(first, count)`` pairs covering ``0 .. total - 1`` in chunks of at most ``chunk``."""
    if total < 0 or chunk < 1:
        raise ValueError(f"chunk_ranges: need total >= 0 and chunk >= 1, got {total}, {chunk}")
    return [(first, min(chunk, total - first)) for first in range(0, total, chunk)]


def map_ordered(fn: Callable[..., Any], args: Sequence[Tuple[Any, ...]],
                executor: Optional[concurrent.futures.Executor] = None, *,
                progress: Optional[Callable[[int], None]] = None) -> List[Any]:
    """``[fn(*a) for a in args]``, on ``executor`` when given; results in the order of ``args``.

    With an executor, ``fn`` must be a module-level function and ``args`` picklable (a Dask or
    process pool sends them to other processes). The first failing chunk's exception is raised.
    ``progress(k)`` is called after each finished call with its index.
    """
    if executor is None:
        out = []
        for k, a in enumerate(args):
            out.append(fn(*a))
            if progress is not None:
                progress(k)
        return out
    futures = [executor.submit(fn, *a) for a in args]
    try:
        results = []
        for k, f in enumerate(futures):
            results.append(f.result())
            if progress is not None:
                progress(k)
        return results
    finally:
        for f in futures:
            f.cancel()


@contextlib.contextmanager
def progress_bar(total: int, unit: str, desc: str, enabled: Optional[bool] = None) -> Iterator[Callable[[int], None]]:
    """A tqdm bar on stderr when ``enabled`` (default: stderr is a terminal); yields ``update(n)``
    (a no-op when disabled, e.g. in CI logs and pipes)."""
    if enabled is None:
        enabled = sys.stderr.isatty()
    if not enabled:
        yield lambda n: None
        return
    from tqdm import tqdm

    with tqdm(total=total, unit=unit, desc=desc, file=sys.stderr, leave=False, dynamic_ncols=True) as bar:
        yield bar.update


def check_dask_timeout(timeout_s: float) -> float:
    """``--dask-timeout-s``: finite and > 0 (InputError naming the flag)."""
    if not (math.isfinite(timeout_s) and timeout_s > 0):
        raise InputError(f"must be > 0, got {timeout_s:g}", field="--dask-timeout-s")
    return float(timeout_s)


def _probe_scheduler(address: str) -> None:
    """Fail at once where the scheduler's TCP port refuses or its host does not resolve (a Dask
    Client would retry until its timeout); a silent port is left to the Client's timeout."""
    scheme, _, rest = address.rpartition("://")
    if scheme not in ("", "tcp", "tls"):
        return
    host, sep, port = rest.rpartition(":")
    if not sep or not port.isdigit():
        return
    try:
        socket.create_connection((host.strip("[]"), int(port)), timeout=PROBE_TIMEOUT_S).close()
    except (ConnectionRefusedError, socket.gaierror) as exc:
        raise InputError(f"cannot reach the Dask scheduler at {address!r}: {exc}", field="--dask") from None
    except OSError:  # a timeout or an unreachable route: the Client's own timeout decides
        return


@contextlib.contextmanager
def executor_for(dask_address: Optional[str], *, timeout_s: float = DASK_TIMEOUT_S
                 ) -> Iterator[Optional[concurrent.futures.Executor]]:
    """``None`` for no address (run here), else an executor on the Dask scheduler at the address.

    Raises :class:`~fmcwnet.InputError` (field ``--dask``) when Dask is not installed (the
    optional extra ``fmcwnet[dask]``) or the scheduler cannot be reached within ``timeout_s``
    (at once where its port refuses the connection).
    """
    if dask_address is None:
        yield None
        return
    timeout_s = check_dask_timeout(timeout_s)
    try:
        from dask.distributed import Client
    except ImportError:
        raise InputError("needs Dask: pip install 'fmcwnet[dask]'", field="--dask") from None
    _probe_scheduler(dask_address)
    try:
        client = Client(dask_address, timeout=timeout_s)
    except (OSError, TimeoutError, ValueError) as exc:
        raise InputError(f"cannot reach the Dask scheduler at {dask_address!r}: {exc}", field="--dask") from None
    try:
        yield client.get_executor()
    finally:
        client.close()

