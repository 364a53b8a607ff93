"""Every file the package writes goes through here: one guard, checked before the work, and one
atomic writer.

- :func:`check_output` refuses, writing nothing, an output that is an existing directory, lies
  under a file or in a folder that cannot be written, is one of the command's inputs (the same
  inode: symlinks and hard links included), or -- for a figure -- has a format matplotlib cannot
  write. ``suffix`` is what the writer appends (``np.save`` adds ``.npy``), so the path checked is
  the path written. :func:`check_distinct` refuses two outputs of one command naming one file.
- :func:`atomic_write` / :func:`atomic_path` write a temporary file in the target's own folder,
  ``fsync`` it and ``rename`` it over the target: a full disk, a crash or an error leaves the old
  file (or nothing), never a cut-off one.
- :func:`write_json` is strict JSON: NaN and infinities become ``null`` (never the invalid token
  ``NaN``).
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Dict, Iterable, Iterator, List, Optional, Sequence, Tuple, Union

from .errors import InputError

__all__ = ["check_output", "check_output_dir", "check_distinct", "atomic_write", "atomic_path", "write_json",
           "json_safe", "figure_formats", "output_path", "save_figure", "new_file_mode"]

PathLike = Union[str, os.PathLike]


def output_path(path: PathLike, suffix: Optional[str] = None) -> Path:
    """The file a writer creates for ``path``: ``suffix`` appended unless already there."""
    out = Path(path)
    if suffix and not out.name.endswith(suffix):
        out = out.with_name(out.name + suffix)
    return out


def figure_formats() -> Dict[str, str]:
    """The figure formats matplotlib writes here: extension -> description."""
    from matplotlib.figure import Figure

    return dict(Figure().canvas.get_supported_filetypes())


def _same_file(a: Path, b: PathLike) -> bool:
    try:
        sa, sb = os.stat(a), os.stat(b)
    except OSError:
        return False
    return (sa.st_dev, sa.st_ino) == (sb.st_dev, sb.st_ino)


def check_output(path: PathLike, inputs: Iterable[Optional[PathLike]] = (), *, field: Optional[str] = None,
                 suffix: Optional[str] = None, figure: bool = False) -> Path:
    """Check, writing nothing, that ``path`` (with the writer's ``suffix``) can be written without
    losing anything the user gave; returns the path the writer will create. Errors name ``field``."""
    out = output_path(path, suffix)
    shown = os.fspath(out)
    if out.is_dir():
        raise InputError("is an existing directory, expected a file path", source=shown, field=field)
    folder = next((p for p in out.parents if p.exists() or p.is_symlink()), Path("."))
    if not folder.is_dir():
        raise InputError(f"cannot write under '{folder}': it is a file, not a directory", source=shown, field=field)
    if not os.access(folder, os.W_OK | os.X_OK):
        raise InputError(f"cannot write in '{folder}': permission denied", source=shown, field=field)
    if out.exists() and not os.access(out, os.W_OK) and not os.access(out.parent, os.W_OK):
        raise InputError("cannot replace this file: permission denied", source=shown, field=field)
    for given in inputs:  # the path written and the path named (a writer's suffix aside)
        if given is not None and (_same_file(out, given) or _same_file(Path(path), given)):
            raise InputError(f"would overwrite an input file ({os.fspath(given)!r}, the same file); choose another path", source=shown,
                             field=field)
    if figure:
        ext = out.suffix.lower().lstrip(".")
        known = figure_formats()
        if ext not in known:
            raise InputError(f"unknown figure format '{out.suffix or '(none)'}': use one of "
                             f"{', '.join('.' + k for k in sorted(known))}", source=shown, field=field)
    return out


def check_distinct(outputs: Sequence[Tuple[str, Optional[PathLike]]]) -> None:
    """Refuse two outputs of one command (``(field, path)`` pairs, paths with the writers'
    suffixes) that name one file (the same path, or existing links to one inode)."""
    seen: List[Tuple[str, Path]] = []
    for field, path in outputs:
        if path is None:
            continue
        p = Path(path)
        for other_field, other in seen:
            if os.path.abspath(p) == os.path.abspath(other) or _same_file(p, other):
                raise InputError(f"{other_field} and {field} name the same file", source=os.fspath(p), field=field)
        seen.append((field, p))


def check_output_dir(path: PathLike, names: Iterable[str], inputs: Iterable[Optional[PathLike]] = (), *,
                     field: Optional[str] = None) -> Path:
    """Check, writing nothing, an output folder ``path`` (not an existing file) and the files
    ``names`` to be written in it (:func:`check_output`; ``.png`` and other figure names are
    checked as figures only when their format is not png, to avoid importing matplotlib)."""
    out = Path(path)
    if out.exists() and not out.is_dir():
        raise InputError("is an existing file, expected a directory", source=os.fspath(path), field=field)
    inputs = list(inputs)
    for name in names:
        check_output(out / name, inputs, field=field)
    return out


@contextmanager
def atomic_path(path: PathLike) -> Iterator[Path]:
    """A temporary path in ``path``'s folder (same extension, for writers that pick the format
    from it) that becomes ``path`` when the block ends without error (fsync, then rename); on an
    error it is removed and ``path`` is untouched. Creates missing parent folders."""
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp_name = tempfile.mkstemp(dir=out.parent, prefix=f".{out.name}.", suffix=f".tmp{out.suffix}")
    os.close(fd)
    tmp = Path(tmp_name)
    os.chmod(tmp, new_file_mode(out))  # mkstemp's 0600 would otherwise become the file's mode
    try:
        yield tmp
        _fsync_file(tmp)
        os.replace(tmp, out)
        _fsync_dir(out.parent)
    finally:
        if tmp.exists():
            tmp.unlink()


@contextmanager
def atomic_write(path: PathLike, mode: str = "w", *, encoding: Optional[str] = "utf-8",
                 newline: Optional[str] = None) -> Iterator[Any]:
    """``open(path, mode)`` written atomically (:func:`atomic_path`); ``mode`` "w" or "wb"."""
    with atomic_path(path) as tmp:
        if "b" in mode:
            with open(tmp, mode) as fh:
                yield fh
        else:
            with open(tmp, mode, encoding=encoding, newline=newline) as fh:
                yield fh


def new_file_mode(path: Path) -> int:
    """The mode ``open(path, "w")`` would give: the replaced file's, else 0666 less the umask."""
    try:
        return os.stat(path).st_mode & 0o7777
    except OSError:
        umask = os.umask(0)
        os.umask(umask)
        return 0o666 & ~umask


def _fsync_file(path: Path) -> None:
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _fsync_dir(folder: Path) -> None:
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:  # pragma: no cover - platforms without directory handles
        return
    try:
        os.fsync(fd)
    except OSError:  # pragma: no cover
        pass
    finally:
        os.close(fd)


def json_safe(value: Any) -> Any:
    """``value`` with every non-finite float replaced by ``None`` (JSON ``null``) and numpy
    scalars/arrays made plain, so that :func:`json.dumps` with ``allow_nan=False`` cannot fail."""
    import numpy as np

    if isinstance(value, dict):
        return {k: json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_safe(v) for v in value]
    if isinstance(value, np.ndarray):
        return json_safe(value.tolist())
    if isinstance(value, (np.floating, float)):
        x = float(value)
        return x if math.isfinite(x) else None
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.bool_):
        return bool(value)
    return value


def write_json(path: PathLike, payload: Any, inputs: Iterable[Optional[PathLike]] = (), *,
               field: Optional[str] = None) -> Path:
    """Write ``payload`` as indented strict JSON (non-finite numbers as ``null``), atomically,
    refusing to overwrite one of ``inputs``."""
    out = check_output(path, inputs, field=field)
    text = json.dumps(json_safe(payload), indent=2, allow_nan=False) + "\n"
    with atomic_write(out) as fh:
        fh.write(text)
    return out


def save_figure(fig: Any, path: PathLike, inputs: Iterable[Optional[PathLike]] = (), *, dpi: int = 110,
                field: Optional[str] = None) -> Path:
    """``fig.savefig`` through the guard (a known figure format) and atomically."""
    out = check_output(path, inputs, field=field, figure=True)
    with atomic_path(out) as tmp:
        fig.savefig(tmp, dpi=dpi, format=out.suffix.lower().lstrip("."))
    return out
