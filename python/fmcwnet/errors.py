"""One error type for bad user input: a ``ValueError`` whose message names the source, row and field."""

from __future__ import annotations

from typing import Optional, Union
import os

__all__ = ["InputError"]


class InputError(ValueError):
    """Bad input. ``str(err)`` is one line: ``SOURCE: row R, field 'F': what is wrong``."""

    def __init__(
        self,
        message: str,
        *,
        source: Optional[Union[str, os.PathLike]] = None,
        row: Optional[int] = None,
        field: Optional[str] = None,
    ) -> None:
        self.source = None if source is None else os.fspath(source)
        self.row = row
        self.field = field
        self.reason = message
        where = []
        if row is not None:
            where.append(f"row {row}")
        if field is not None:
            where.append(f"field '{field}'")
        text = (", ".join(where) + ": " if where else "") + message
        if self.source is not None:
            text = f"{self.source}: {text}"
        super().__init__(" ".join(text.split()))
