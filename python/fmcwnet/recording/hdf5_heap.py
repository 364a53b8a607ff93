"""Bounded checks of the HDF5 structures libhdf5 would otherwise walk without a bound.

libhdf5 (2.0) decodes a global heap collection (the storage of every variable-length value: a
variable-length string attribute, a vlen dataset) with a loop that advances by each object's
declared size: a damaged object of size 0 stops the advance and the loop never ends
(``H5HG__cache_heap_deserialize``); a size near 2**64 wraps the pointer. The recording format
writes no variable-length value, so a file of ours never reaches that loop. A file that holds
one (older recordings wrote text attributes as variable-length strings) is checked here first:
every collection libhdf5 could decode ("GCOL", version 1, anywhere in the file) is walked with
libhdf5's own arithmetic, bounded by the collection, and a walk that stalls, wraps, overruns the
collection or runs past the end of the file (libhdf5 reads zeros there) refuses the file.
"""

from __future__ import annotations

import mmap
from typing import Optional

from ..errors import InputError

__all__ = ["check_global_heaps"]

_SUPERBLOCK = b"\x89HDF\r\n\x1a\n"
_COLLECTION = b"GCOL\x01"  # signature + the one version libhdf5 decodes
_MASK = (1 << 64) - 1


def _align8(n: int) -> int:
    return ((n + 7) & _MASK) // 8 * 8  # H5HG_ALIGN in size_t arithmetic


def _sizeof_lengths(data: mmap.mmap) -> Optional[int]:
    """The superblock's "size of lengths" (libhdf5 looks for it at 0, 512, 1024, ...)."""
    offset = 0
    while offset + 16 <= len(data):
        if data[offset:offset + 8] == _SUPERBLOCK:
            version = data[offset + 8]
            at = offset + (14 if version < 2 else 10)
            return data[at] if at < len(data) else None
        offset = 512 if offset == 0 else offset * 2
    return None


def _walk_fails(data: mmap.mmap, start: int, length_size: int) -> Optional[str]:
    """Why libhdf5's decode of the collection at ``start`` would not end cleanly, or None."""
    header = _align8(8 + length_size)  # H5HG_SIZEOF_HDR: signature, version, reserved, size
    if start + header > len(data):
        return "its header runs past the end of the file"
    size = int.from_bytes(data[start + 8:start + header], "little")
    if size > len(data) - start:
        return f"its declared size {size} runs past the end of the file"
    obj_header = _align8(8 + length_size)  # H5HG_SIZEOF_OBJHDR: index, references, reserved, size
    p = header
    while p < size:
        if p + obj_header > size:
            return None  # the tail is free space (libhdf5 takes it as such)
        index = int.from_bytes(data[start + p:start + p + 2], "little")
        obj_size = int.from_bytes(data[start + p + 8:start + p + obj_header], "little")
        need = (obj_header + _align8(obj_size)) & _MASK if index > 0 else obj_size
        if need == 0:
            return f"object at byte {start + p} has size 0 (libhdf5 would loop forever)"
        if need > size - p:
            return f"object at byte {start + p} overruns the collection"
        p += need
    return None


def check_global_heaps(path: str, source: str) -> None:
    """Raise InputError if any global heap collection in ``path`` would stall or overrun libhdf5's
    decode. Reads the file once (memory-mapped); called only for files that hold
    variable-length values."""
    with open(path, "rb") as fh:
        try:
            data = mmap.mmap(fh.fileno(), 0, access=mmap.ACCESS_READ)
        except ValueError:  # an empty file: nothing to decode
            return
    with data:
        length_size = _sizeof_lengths(data)
        if length_size not in (2, 4, 8):
            raise InputError(f"not a readable HDF5 recording (superblock size of lengths {length_size})",
                             source=source)
        at = data.find(_COLLECTION)
        while at >= 0:
            why = _walk_fails(data, at, length_size)
            if why is not None:
                raise InputError(f"damaged HDF5 global heap at byte {at}: {why}", source=source)
            at = data.find(_COLLECTION, at + 1)
