"""One error type for bad user input: a ``ValueError`` whose message names the source, row and field.

The C++ core raises it too (its ``InvalidInput`` is translated with the same structured fields),
naming what it can see: the source (``"plots"``, ``"sites"``, ``"options"``, ``"cube"``, ...), the
0-based ``index`` and the field. The Python layer adds what only it knows -- the file and its row
numbers, the file's column names -- with :meth:`InputError.located`, never by parsing the text.
"""

from __future__ import annotations

import os
from typing import Mapping, Optional, Sequence, Union

__all__ = ["InputError"]


class InputError(ValueError):
    """Bad input. ``str(err)`` is one line: ``SOURCE: row R, field 'F': what is wrong``.

    ``source`` (a file name or the core's name of the input), ``row`` (a file row, 1 = header),
    ``index`` (0-based position in the core's arrays, when no file row is known), ``field`` and
    ``reason`` (what is wrong) are attributes.
    """

    def __init__(
        self,
        message: str,
        *,
        source: Optional[Union[str, os.PathLike]] = None,
        row: Optional[int] = None,
        field: Optional[str] = None,
        index: Optional[int] = None,
    ) -> None:
        self.source = None if source is None else os.fspath(source)
        self.row = None if row is None else int(row)
        self.index = None if index is None else int(index)
        self.field = field
        self.reason = " ".join(str(message).split())
        shown_source = None if self.source is None else _one_line(self.source)
        where = []
        if self.row is not None:
            where.append(f"row {self.row}")
        elif self.index is not None:
            where.append(f"index {self.index}")
        if field is not None:
            where.append(f"field '{_one_line(field)}'")
        text = (", ".join(where) + ": " if where else "") + self.reason
        if shown_source is not None:
            text = f"{shown_source}: {text}"
        super().__init__(text)

    def located(
        self,
        source: Optional[Union[str, os.PathLike]],
        rows: Optional[Sequence[int]] = None,
        fields: Optional[Mapping[str, str]] = None,
    ) -> "InputError":
        """The same error in the user's terms: ``source`` (a file name; ``None`` keeps the
        current one), the file row of the core's 0-based index (``rows[index]``; the index is kept
        when ``rows`` is ``None``) and the file's name of the core's field (``fields``)."""
        row, index = self.row, self.index
        if rows is not None and index is not None and 0 <= index < len(rows):
            row, index = int(rows[index]), None
        field = self.field
        if fields is not None and field is not None:
            field = fields.get(field, field)
        return InputError(self.reason, source=self.source if source is None else source, row=row, field=field,
                          index=index)

    def __reduce__(self):  # keep the structured fields across processes (executors)
        return (_rebuild, (self.reason, self.source, self.row, self.field, self.index))


def _rebuild(reason: str, source: Optional[str], row: Optional[int], field: Optional[str],
             index: Optional[int]) -> InputError:
    return InputError(reason, source=source, row=row, field=field, index=index)


_MAX_NAME = 80  # characters of a field or source name shown (a fuzzed CSV header can be a whole file)


def _one_line(name: str) -> str:
    """``name`` as shown in the one-line message: control characters escaped, long names cut."""
    text = name if name.isprintable() else name.encode("unicode_escape").decode("ascii")
    return text if len(text) <= _MAX_NAME else text[:_MAX_NAME] + "..."
