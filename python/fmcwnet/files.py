"""The user's files: CSV and JSON readers with one-line errors that name file, row and field, and the
guards on output paths."""

from __future__ import annotations

import csv
import difflib
import json
import math
import os
from typing import Any, Dict, Iterable, List, Optional, Sequence, Union

import numpy as np

from .errors import InputError

__all__ = ["read_csv_columns", "read_json", "check_keys", "did_you_mean", "MAX_JSON_INT_DIGITS"]

PathLike = Union[str, os.PathLike]

MAX_CSV_ROWS = 10_000_000  # a table this long is not a flight: refused (memory budget)
MAX_CSV_FIELD = 1 << 20  # characters in one CSV cell
csv.field_size_limit(MAX_CSV_FIELD)


def open_input(path: PathLike, *, binary: bool = False, expected: str = "a file"):
    """One of the user's input files opened for reading (text: UTF-8, BOM dropped); InputError
    naming it when it cannot be opened."""
    try:
        return open(path, "rb") if binary else open(path, newline="", encoding="utf-8-sig")
    except FileNotFoundError:
        raise InputError("file not found", source=path) from None
    except IsADirectoryError:
        raise InputError(f"is a directory, expected {expected}", source=path) from None
    except OSError as exc:
        raise InputError(f"cannot read ({exc.strerror})", source=path) from None


def read_csv_columns(
    path: PathLike,
    numeric: Sequence[str],
    *,
    text: Sequence[str] = (),
    optional_numeric: Sequence[str] = (),
    alternatives: Sequence[Sequence[str]] = (),
    known: Optional[Sequence[str]] = None,
) -> Dict[str, Any]:
    """Read a CSV file with a header row into columns.

    ``numeric`` columns are required and parsed as finite floats; ``text`` columns are required
    strings (stripped, non-empty); ``optional_numeric`` columns are parsed when present; each entry
    of ``alternatives`` is a group of numeric columns of which exactly one complete group must be
    present (for example lat/lon/height or east/north/up). Rows are numbered as in the file (the
    header is row 1). ``known`` columns are accepted and not read; any other column is refused
    with the closest known name (a typo in an optional column would otherwise be ignored).
    Returns ``{name: np.ndarray | list[str]}`` plus ``"_rows"`` (file row numbers).
    """
    with open_input(path) as fh:
        try:
            return _read_csv(fh, path, numeric, text, optional_numeric, alternatives, known)
        except UnicodeDecodeError as exc:
            raise InputError(_encoding_message(exc), source=path) from None


def _read_csv(fh, path, numeric, text, optional_numeric, alternatives, known) -> Dict[str, Any]:
    reader = csv.reader(fh)
    try:
        header = next(reader)
    except StopIteration:
        raise InputError("empty file (no header row)", source=path) from None
    except csv.Error as exc:
        raise InputError(f"not a CSV file ({exc})", source=path, row=1) from None
    header = [h.strip() for h in header]
    if any(_is_number(h) for h in header if h):  # column names are never numbers: data in row 1
        raise InputError("no header row: the first row holds numbers; add the column names "
                         f"({', '.join(list(text) + list(numeric))}, ...)", source=path, row=1)
    allowed = list(numeric) + list(text) + list(optional_numeric) + [c for g in alternatives for c in g] + list(known or ())
    for h in header if known is not None else ():  # known=None: other columns are ignored
        if h not in allowed:
            raise InputError(f"unknown column{did_you_mean(h, allowed)}; known: {', '.join(allowed)}",
                             source=path, row=1, field=h)
    seen = set()
    for h in header:
        if h in seen:
            raise InputError(f"duplicate column '{h}' in the header", source=path, row=1)
        seen.add(h)
    wanted_numeric: List[str] = list(numeric)
    for name in list(numeric) + list(text):
        if name not in header:
            raise InputError(f"missing column '{name}' (header has: {', '.join(header)})", source=path, row=1)
    if alternatives:
        groups = [g for g in alternatives if all(c in header for c in g)]
        if not groups:
            options = " or ".join("(" + ",".join(g) + ")" for g in alternatives)
            raise InputError(f"missing columns: need {options}", source=path, row=1)
        if len(groups) > 1:
            raise InputError("ambiguous columns: give only one of " +
                             " or ".join("(" + ",".join(g) + ")" for g in groups), source=path, row=1)
        wanted_numeric += list(groups[0])
    present_optional = [c for c in optional_numeric if c in header]
    index = {h: i for i, h in enumerate(header)}
    values: Dict[str, list] = {c: [] for c in wanted_numeric + present_optional + list(text)}
    rows: List[int] = []
    try:
        for row_number, record in enumerate(reader, start=2):
            if not record or all(not cell.strip() for cell in record):
                continue
            if len(rows) >= MAX_CSV_ROWS:
                raise InputError(f"more than the limit of {MAX_CSV_ROWS} data rows", source=path, row=row_number)
            if len(record) != len(header):
                raise InputError(f"has {len(record)} fields, the header has {len(header)}",
                                 source=path, row=row_number)
            for c in text:
                cell = record[index[c]].strip()
                if not cell:
                    raise InputError("empty value", source=path, row=row_number, field=c)
                values[c].append(cell)
            for c in wanted_numeric:
                values[c].append(_parse_float(record[index[c]], path, row_number, c))
            for c in present_optional:
                cell = record[index[c]].strip()
                values[c].append(math.nan if cell == "" else _parse_float(cell, path, row_number, c))
            rows.append(row_number)
    except csv.Error as exc:
        raise InputError(f"malformed CSV ({exc})", source=path, row=reader.line_num) from None
    if not rows:
        raise InputError("no data rows", source=path)
    out: Dict[str, Any] = {}
    for c, v in values.items():
        out[c] = list(v) if c in text else np.asarray(v, dtype=float)
    out["_rows"] = np.asarray(rows, dtype=np.int64)
    return out


def _is_number(cell: str) -> bool:
    try:
        float(cell)
    except ValueError:
        return False
    return True


def _parse_float(cell: str, path: PathLike, row: int, field: str) -> float:
    s = cell.strip()
    if s == "":
        raise InputError("empty value", source=path, row=row, field=field)
    try:
        x = float(s)
    except ValueError:
        raise InputError(f"not a number: {s!r}", source=path, row=row, field=field) from None
    if not math.isfinite(x):
        raise InputError(f"not finite: {s!r}", source=path, row=row, field=field)
    return x


MAX_JSON_INT_DIGITS = 18  # every JSON integer fits an int64; a longer one is refused, not overflowed


class _Refused:
    """A JSON number or constant that :func:`read_json` refuses, kept in the document until its
    place (the field to name) is known."""

    __slots__ = ("message",)

    def __init__(self, message: str) -> None:
        self.message = message


def _first_refused(doc: Any) -> "tuple[str, _Refused] | None":
    """The path (``radars[0].east_m``) and value of the first refused value in ``doc``, in document
    order, or None (iterative: a deep document cannot exhaust the stack)."""
    stack = [("", doc)]
    while stack:
        where, v = stack.pop()
        if isinstance(v, _Refused):
            return where, v
        if isinstance(v, dict):
            stack.extend((f"{where}.{k}" if where else str(k), x) for k, x in reversed(list(v.items())))
        elif isinstance(v, list):
            stack.extend((f"{where}[{i}]", x) for i, x in reversed(list(enumerate(v))))
    return None


def _json_parsers(refused: List[_Refused]) -> Dict[str, Any]:
    """json.loads' hooks: every integer within int64, every number finite, no NaN/Infinity; what is
    refused is recorded in ``refused`` and left in the document for :func:`read_json` to place."""
    def refuse(message: str) -> _Refused:
        r = _Refused(message)
        refused.append(r)
        return r

    def parse_int(text: str) -> Any:
        digits = len(text.lstrip("-"))
        if digits > MAX_JSON_INT_DIGITS:
            return refuse(f"integer with {digits} digits is out of range (at most {MAX_JSON_INT_DIGITS})")
        return int(text)

    def parse_float(text: str) -> Any:
        x = float(text)
        return x if math.isfinite(x) else refuse(f"number {text[:40]!r} is out of the double range")

    def parse_constant(name: str) -> Any:
        return refuse(f"invalid JSON: {name} is not a JSON value (use null for a missing number)")

    return {"parse_int": parse_int, "parse_float": parse_float, "parse_constant": parse_constant}


def read_json(path: PathLike) -> Any:
    """Read a strict JSON file (no NaN/Infinity, integers within int64, finite numbers); errors
    name the file and the line, or the field (``radars[0].east_m``) of a refused value."""
    with open_input(path) as fh:
        text = _read_all(fh, path)
    if not text.strip():
        raise InputError("empty file", source=path)
    refused: List[_Refused] = []
    try:
        doc = json.loads(text, **_json_parsers(refused))
    except json.JSONDecodeError as exc:
        raise InputError(f"invalid JSON: {exc.msg} (line {exc.lineno}, column {exc.colno})", source=path) from None
    except RecursionError:
        raise InputError("invalid JSON: nested too deeply", source=path) from None
    if refused:
        found = _first_refused(doc)
        if found is None:  # overwritten by a later duplicate key: still in the file
            raise InputError(refused[0].message, source=path)
        where, value = found
        raise InputError(value.message, source=path, field=where or None)
    return doc


def _read_all(fh, path: PathLike) -> str:
    try:
        return fh.read()
    except UnicodeDecodeError as exc:
        raise InputError(_encoding_message(exc), source=path) from None


def _encoding_message(exc: UnicodeDecodeError) -> str:
    return f"not UTF-8 text (byte 0x{exc.object[exc.start]:02x} cannot be decoded); save the file as UTF-8"


def did_you_mean(name: str, known: Iterable[str]) -> str:
    """`` (did you mean 'x'?)`` for the closest of ``known`` (difflib), or ``""``."""
    close = difflib.get_close_matches(name, list(known), n=1, cutoff=0.6)
    return f" (did you mean '{close[0]}'?)" if close else ""


def check_keys(doc: Dict[str, Any], known: Iterable[str], *, source: Optional[PathLike] = None,
               where: str = "") -> None:
    """Refuse a key of the JSON object ``doc`` that is not in ``known``, naming the closest known
    one; ``where`` names the object (e.g. ``"sensors[2]"``), the error's field is the key."""
    known = list(known)
    for key in doc:
        if key not in known:
            prefix = f"{where}." if where else ""
            raise InputError(f"unknown key{did_you_mean(key, known)}; known: {', '.join(known)}", source=source,
                             field=f"{prefix}{key}")
