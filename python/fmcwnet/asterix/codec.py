"""ASTERIX encoding and decoding of plots with libasterix (editions: CAT048 1.32, CAT010 1.1, CAT034 1.29).

Each plot becomes one CAT048 record (I048/010 SAC/SIC, I048/140 time of day, I048/020 "single PSR
detection", I048/040 rho/theta, and for a plot of a track I048/161 track number and I048/170
"confirmed PSR track") and one CAT010 record (I010/010, I010/000 target report, I010/020
PSR, I010/140, I010/040 rho in 1 m, I010/161 track number). A CAT034 north marker (I034/000 = 1,
I034/010, I034/030, and I034/120 for a geodetic site) precedes the plots of every
``north_marker_period_s``. Time of day = radar time modulo 86,400 s (seconds since midnight).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Dict, Iterable, List, Mapping, Optional, Tuple, Union

import numpy as np

from ..errors import InputError
from ..atomic_output import AtomicOutput

__all__ = ["AsterixPlotWriter", "TargetReport", "is_asterix", "read_asterix_reports", "unwrap_time_of_day",
           "CAT048_RANGE_LSB_M", "CAT010_RANGE_LSB_M", "THETA_LSB_DEG", "TIME_LSB_S", "TRACK_NUMBER_MAX"]

PathLike = Union[str, os.PathLike]
NAUTICAL_MILE_M = 1852.0
CAT048_RANGE_LSB_M = NAUTICAL_MILE_M / 256.0  # I048/040 RHO
CAT010_RANGE_LSB_M = 1.0  # I010/040 RHO
THETA_LSB_DEG = 360.0 / 65536.0  # I048/040, I010/040 THETA
TIME_LSB_S = 1.0 / 128.0  # I048/140, I010/140, I034/030
DAY_S = 86400.0
_CATEGORIES = {10, 34, 48}
_CAT048_MAX_RANGE_M = (65535 + 0.5) * CAT048_RANGE_LSB_M
TRACK_NUMBER_MAX = 4095  # I048/161 TRN, I010/161 TRK: 12 bits
# I048/170 first part (7 bits, libasterix adds FX): CNF 0 (confirmed track), RAD 01 (PSR track), DOU 0,
# MAH 0, CDM 00 (maintaining)
_CAT048_CONFIRMED_PSR_TRACK = 0b0_01_0_0_00
_CAT010_MAX_RANGE_M = 65535.5


def _specs():
    import asterix.generated as gen  # libasterix: imported on use

    return gen.Cat_048_1_32, gen.Cat_010_1_1, gen.Cat_034_1_29


def _time_of_day(time_s: float) -> float:
    return math.fmod(float(time_s), DAY_S) % DAY_S


class AsterixPlotWriter(AtomicOutput):
    """Write plots as ASTERIX; the file appears at ``path`` on :meth:`close` (atomic, like the CSV)."""

    def __init__(self, path: PathLike, *, sac: int, sic: int, site: Optional[Mapping[str, float]] = None,
                 north_marker_period_s: float = 1.0, inputs: Iterable[Optional[PathLike]] = ()) -> None:
        for name, value in (("sac", sac), ("sic", sic)):
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not 0 <= value <= 255:
                raise InputError(f"must be an integer in [0, 255], got {value!r}", field=name)
        if not (math.isfinite(north_marker_period_s) and north_marker_period_s > 0):
            raise InputError(f"must be positive, got {north_marker_period_s!r}", field="north_marker_period_s")
        self._c48, self._c10, self._c34 = _specs()
        super().__init__(path, inputs)
        self.sac, self.sic = int(sac), int(sic)
        self.site = dict(site) if site is not None else None
        self.period_s = float(north_marker_period_s)
        self._next_marker: Optional[float] = None
        self._fh: Any = open(self.tmp_path, "wb")
        self.count = 0

    def _source(self):
        return (("SAC", self.sac), ("SIC", self.sic))

    def _north_marker(self, time_s: float) -> bytes:
        items: Dict[str, Any] = {"000": 1, "010": self._source(), "030": (_time_of_day(time_s), "s")}
        if self.site is not None and "lat_deg" in self.site:
            items["120"] = (("HGT", (round(self.site["height_m"]), "m")), ("LAT", (self.site["lat_deg"], "°")),
                            ("LON", (self.site["lon_deg"], "°")))
        return self._c34.create([self._c34.cv_record.create(items)]).unparse().to_bytes()

    def write(self, row: Any) -> None:
        """One plot (anything with time_s, range_m, azimuth_deg, track_id)."""
        t, rng = float(row.time_s), float(row.range_m)
        if not (0.0 <= rng <= _CAT048_MAX_RANGE_M):
            raise InputError(f"range {rng} m is outside what I048/040 holds [0, {_CAT048_MAX_RANGE_M:.0f}] m",
                             field="range_m")
        if self._next_marker is None or t >= self._next_marker:
            self._fh.write(self._north_marker(t))
            self._next_marker = (math.floor(t / self.period_s) + 1) * self.period_s
        tod = (_time_of_day(t), "s")
        theta = (float(row.azimuth_deg) % 360.0, "°")
        theta = (0.0, "°") if theta[0] >= 360.0 - THETA_LSB_DEG / 2 else theta  # 359.999... wraps to 0
        items48: Dict[str, Any] = {"010": self._source(), "140": tod, "020": (16,),  # TYP 1: single PSR
                                   "040": (("RHO", (rng / NAUTICAL_MILE_M, "NM")), ("THETA", theta))}
        items10: Dict[str, Any] = {"010": self._source(), "000": 1, "020": (48,),  # TYP 3: PSR
                                   "140": tod, "040": (("RHO", (min(rng, _CAT010_MAX_RANGE_M - 0.5), "m")),
                                                       ("TH", theta))}
        track = int(row.track_id)
        if 0 <= track <= TRACK_NUMBER_MAX:  # every plot of detect-stream is a confirmed track's
            items48["161"] = (0, ("TRN", track))
            items48["170"] = (_CAT048_CONFIRMED_PSR_TRACK,)
            items10["161"] = (0, ("TRK", track))
        rec48 = self._c48.cv_record.create(items48)
        rec10 = self._c10.cv_record.create(items10)
        self._fh.write(self._c48.create([rec48]).unparse().to_bytes())
        self._fh.write(self._c10.create([rec10]).unparse().to_bytes())
        self.count += 1

    def _release(self) -> None:
        self._fh.close()


def is_asterix(path: PathLike) -> bool:
    """True when the file is a chain of ASTERIX data blocks of CAT010/034/048 ending at its end."""
    try:
        data = Path(path).read_bytes()
    except OSError:
        return False
    return _blocks_valid(data)


def _split_blocks(data: bytes) -> Iterable[Tuple[int, bytes]]:
    pos = 0
    while pos < len(data):
        length = int.from_bytes(data[pos + 1:pos + 3], "big")
        yield data[pos], data[pos:pos + length]
        pos += length


def _blocks_valid(data: bytes) -> bool:
    pos = 0
    while pos < len(data):
        if len(data) - pos < 3 or data[pos] not in _CATEGORIES:
            return False
        length = int.from_bytes(data[pos + 1:pos + 3], "big")
        if length < 3 or pos + length > len(data):
            return False
        pos += length
    return len(data) > 0


@dataclass(frozen=True)
class TargetReport:
    """One decoded CAT048 or CAT010 target report (SI units, time of day as sent)."""

    category: int
    sac: int
    sic: int
    time_of_day_s: float
    range_m: float
    azimuth_deg: float
    track_id: Optional[int]
    block: int  # index of its data block in the file (for error messages)


def read_asterix_reports(path: PathLike) -> List[TargetReport]:
    """The target reports of a file: CAT010 ones if it has any (1 m range), else CAT048 ones.
    CAT034 blocks are skipped. Errors name the file and the data block."""
    from asterix.base import Bits, RawDatablock

    c48, c10, _ = _specs()
    src = os.fspath(path)
    try:
        data = Path(src).read_bytes()
    except FileNotFoundError:
        raise InputError("file not found", source=src) from None
    if not _blocks_valid(data):
        raise InputError("not a chain of ASTERIX CAT010/034/048 data blocks (truncated or another format)",
                         source=src)
    reports: Dict[int, List[TargetReport]] = {10: [], 48: []}
    for index, (cat, block) in enumerate(_split_blocks(data)):
        if cat not in reports:
            continue
        spec = c48 if cat == 48 else c10
        parsed = RawDatablock.parse(Bits.from_bytes(block))  # one block at a time (the parser recurses)
        records = parsed if isinstance(parsed, ValueError) else spec.cv_uap.parse(parsed[0].get_raw_records())
        if isinstance(records, ValueError):
            raise InputError(f"data block {index} (CAT{cat:03d}) does not decode: {records}", source=src)
        for rec in records:
            reports[cat].append(_report(rec, cat, index, src))
    chosen = reports[10] if reports[10] else reports[48]
    if not chosen:
        raise InputError("holds no CAT048 or CAT010 target report", source=src)
    return chosen


def _report(rec: Any, cat: int, index: int, src: str) -> TargetReport:
    def need(name: str) -> Any:
        item = rec.get_item(name)
        if item is None:
            raise InputError(f"data block {index}: CAT{cat:03d} record without I{cat:03d}/{name}", source=src,
                             field=f"I{cat:03d}/{name}")
        return item

    i010 = need("010").variation
    sac = i010.get_item("SAC").as_uint()
    sic = i010.get_item("SIC").as_uint()
    tod = need("140").variation.content.as_quantity("s")
    pos = need("040").variation
    if cat == 48:
        rng = pos.get_item("RHO").variation.content.as_quantity("NM") * NAUTICAL_MILE_M
        az = pos.get_item("THETA").variation.content.as_quantity("°")
        t161 = rec.get_item("161")
        track = t161.variation.get_item("TRN").as_uint() if t161 is not None else None
    else:
        rng = pos.get_item("RHO").variation.content.as_quantity("m")
        az = pos.get_item("TH").variation.content.as_quantity("°")
        t161 = rec.get_item("161")
        track = t161.variation.get_item("TRK").as_uint() if t161 is not None else None
    return TargetReport(cat, int(sac), int(sic), float(tod), float(rng), float(az), track, index)


def unwrap_time_of_day(tod_s: np.ndarray) -> np.ndarray:
    """Times of day in file order -> continuous seconds: a step back of more than half a day is
    the midnight wrap (+86,400 s)."""
    tod = np.asarray(tod_s, dtype=float)
    if tod.size == 0:
        return tod
    steps = np.diff(tod)
    wraps = np.concatenate([[0], np.cumsum(np.where(steps < -DAY_S / 2, 1, 0) - np.where(steps > DAY_S / 2, 1, 0))])
    return tod + DAY_S * wraps
