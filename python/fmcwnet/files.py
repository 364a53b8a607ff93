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


def _json_int(path: PathLike):
    def parse(text: str) -> int:
        if len(text.lstrip("-")) > MAX_JSON_INT_DIGITS:
            raise InputError(f"integer with {len(text.lstrip('-'))} digits is out of range (at most "
                             f"{MAX_JSON_INT_DIGITS})", source=path)
        return int(text)
    return parse


def _json_float(path: PathLike):
    def parse(text: str) -> float:
        x = float(text)
        if not math.isfinite(x):
            raise InputError(f"number {text[:40]!r} is out of the double range", source=path)
        return x
    return parse


def _json_constant(path: PathLike):
    def parse(name: str) -> None:
        raise InputError(f"invalid JSON: {name} is not a JSON value (use null for a missing number)", source=path)
    return parse


def read_json(path: PathLike) -> Any:
    """Read a strict JSON file (no NaN/Infinity, integers within int64, finite numbers); errors
    name the file and the line."""
    with open_input(path) as fh:
        text = _read_all(fh, path)
    if not text.strip():
        raise InputError("empty file", source=path)
    try:
        return json.loads(text, parse_int=_json_int(path), parse_float=_json_float(path),
                          parse_constant=_json_constant(path))
    except json.JSONDecodeError as exc:
        raise InputError(f"invalid JSON: {exc.msg} (line {exc.lineno}, column {exc.colno})", source=path) from None
    except RecursionError:
        raise InputError("invalid JSON: nested too deeply", source=path) from None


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
