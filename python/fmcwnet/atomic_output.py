"""Outputs written atomically: a temporary file beside the target, renamed onto it when complete.

Subclasses write to ``self.tmp_path`` and release their handle in :meth:`_release`; leaving a
``with`` block normally (or by ``KeyboardInterrupt``, when ``keep_on_interrupt``) commits, any other
exception discards the temporary file, so a failed run never leaves a partial or overwritten output.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Any, Iterable, Optional, Union

from .outputs import check_output, new_file_mode

__all__ = ["AtomicOutput"]

PathLike = Union[str, os.PathLike]


class AtomicOutput:
    keep_on_interrupt = True

    def __init__(self, path: PathLike, inputs: Iterable[Optional[PathLike]] = ()) -> None:
        self.path = check_output(path, inputs)  # the one output guard (fmcwnet/outputs.py)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{self.path.name}.", suffix=".tmp", dir=self.path.parent)
        os.chmod(tmp, new_file_mode(self.path))  # not mkstemp's 0600
        os.close(fd)
        self.tmp_path = Path(tmp)
        self._open = True

    def _release(self) -> None:  # close the subclass's handle on tmp_path
        pass

    def close(self, *, commit: bool = True) -> None:
        """Close; ``commit`` renames the temporary file onto ``path``, otherwise it is removed."""
        if not self._open:
            return
        self._open = False
        try:
            self._release()
        finally:
            if commit:
                os.replace(self.tmp_path, self.path)
            else:
                self.tmp_path.unlink(missing_ok=True)

    def __enter__(self) -> "AtomicOutput":
        return self

    def __exit__(self, exc_type: Any, exc: Any, tb: Any) -> None:
        self.close(commit=exc_type is None or (self.keep_on_interrupt and exc_type is KeyboardInterrupt))
