"""The user's files: CSV and JSON readers with one-line errors that name file, row and field, and the
guards on output paths."""

from __future__ import annotations

import csv
import json
import math
import os
from pathlib import Path
from typing import Any, Dict, Iterable, List, Optional, Sequence, Union

import numpy as np

from .errors import InputError

__all__ = ["read_csv_columns", "read_json", "ensure_output_path", "ensure_output_dir"]

PathLike = Union[str, os.PathLike]


def _open_text(path: PathLike):
    try:
        return open(path, newline="", encoding="utf-8-sig")
    except FileNotFoundError:
        raise InputError("file not found", source=path) from None
    except IsADirectoryError:
        raise InputError("is a directory, expected a file", source=path) from None
    except OSError as exc:
        raise InputError(f"cannot read ({exc.strerror})", source=path) from None


def read_csv_columns(
    path: PathLike,
    numeric: Sequence[str],
    *,
    text: Sequence[str] = (),
    optional_numeric: Sequence[str] = (),
    alternatives: Sequence[Sequence[str]] = (),
) -> Dict[str, Any]:
    """Read a CSV file with a header row into columns.

    ``numeric`` columns are required and parsed as finite floats; ``text`` columns are required
    strings (stripped, non-empty); ``optional_numeric`` columns are parsed when present; each entry
    of ``alternatives`` is a group of numeric columns of which exactly one complete group must be
    present (for example lat/lon/height or east/north/up). Rows are numbered as in the file (the
    header is row 1). Returns ``{name: np.ndarray | list[str]}`` plus ``"_rows"`` (file row numbers).
    """
    with _open_text(path) as fh:
        reader = csv.reader(fh)
        try:
            header = next(reader)
        except StopIteration:
            raise InputError("empty file (no header row)", source=path) from None
        except csv.Error as exc:
            raise InputError(f"not a CSV file ({exc})", source=path, row=1) from None
        header = [h.strip() for h in header]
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


def read_json(path: PathLike) -> Any:
    """Read a JSON file; errors name the file and the line."""
    with _open_text(path) as fh:
        text = fh.read()
    if not text.strip():
        raise InputError("empty file", source=path)
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise InputError(f"invalid JSON: {exc.msg} (line {exc.lineno}, column {exc.colno})", source=path) from None


def ensure_output_path(path: PathLike, inputs: Iterable[Optional[PathLike]] = (), *, field: Optional[str] = None,
                       create: bool = True) -> Path:
    """Refuse an output path that is an existing directory, lies under an existing file, or would
    overwrite one of the command's own inputs (errors name ``field``, e.g. the CLI flag); then,
    with ``create``, create its parent folders (``create=False``: only check, write nothing)."""
    out = Path(path)
    if out.is_dir():
        raise InputError("is an existing directory, expected a file path", source=path, field=field)
    for parent in out.parents:
        if parent.exists():
            if not parent.is_dir():
                raise InputError(f"cannot write under '{parent}': it is a file, not a directory", source=path,
                                 field=field)
            break
    for given in inputs:
        if given is not None and Path(given).exists() and out.exists() and out.resolve() == Path(given).resolve():
            raise InputError("output would overwrite an input file; choose another path", source=path, field=field)
    if create:
        out.parent.mkdir(parents=True, exist_ok=True)
    return out


def ensure_output_dir(path: PathLike, names: Iterable[str], inputs: Iterable[Optional[PathLike]] = (), *,
                      field: Optional[str] = None) -> Path:
    """Check, writing nothing, an output directory ``path`` (not an existing file) and the files
    ``names`` to be written in it (:func:`ensure_output_path` with ``create=False``)."""
    out = Path(path)
    if out.exists() and not out.is_dir():
        raise InputError("is an existing file, expected a directory", source=path, field=field)
    inputs = list(inputs)
    for name in names:
        ensure_output_path(out / name, inputs, field=field, create=False)
    return out
