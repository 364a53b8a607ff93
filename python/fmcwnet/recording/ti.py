"""TI mmWave radars: the mmWave SDK chirp configuration (.cfg) and DCA1000 raw captures (adc_data.bin).

DCA1000 layout (xWR16xx/xWR18xx, docs/formats.md): little-endian int16, frame after frame; a frame
is ``loops`` chirp loops, a loop one chirp of each transmitter in turn (TDM-MIMO), a chirp each
receiver in turn, each with ``N`` samples. Complex output packs a pair of samples as
``I0 I1 Q0 Q1``; real output is ``N`` int16 per receiver. Virtual channel ``v = t * rx + r``.

The .cfg gives the waveform: the carrier is the frequency at the first ADC sample
(``startFreq + slope * adcStartTime``), the sampled ramp ``N / fs``, the chirp loop ``tx * (idleTime
+ rampEndTime)``, receivers and transmitters from ``channelCfg``/``chirpCfg``, real or complex
sampling from ``adcCfg``, the frame period from ``frameCfg``. The virtual array is assumed to be
the SDK's azimuth array: elements ``lambda / 2`` apart at the carrier, transmitters ``rx * lambda / 2`` apart.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Dict, List, Optional, Tuple, Union

import numpy as np

from ..detection.radar import Estimator, Radar, radar_from_dict
from ..errors import InputError
from ..outputs import atomic_write
from .source import FrameSource, Reader, check_heading, check_site, frame_clock, register_reader

__all__ = ["MmwaveConfig", "read_mmwave_cfg", "radar_from_mmwave", "Dca1000Capture", "dca1000_bytes",
           "write_dca1000"]

PathLike = Union[str, os.PathLike]
SPEED_OF_LIGHT = 299_792_458.0

# Command -> field names (mmWave SDK user guide, CLI commands); only the fields used are checked.
_FIELDS = {
    "profileCfg": ("profileId", "startFreq", "idleTime", "adcStartTime", "rampEndTime", "txOutPower",
                   "txPhaseShifter", "freqSlopeConst", "txStartTime", "numAdcSamples", "digOutSampleRate",
                   "hpfCornerFreq1", "hpfCornerFreq2", "rxGain"),
    "chirpCfg": ("startIdx", "endIdx", "profileId", "startFreqVar", "freqSlopeVar", "idleTimeVar",
                 "adcStartTimeVar", "txEnable"),
    "frameCfg": ("chirpStartIdx", "chirpEndIdx", "numLoops", "numFrames", "framePeriodicity", "triggerSelect",
                 "frameTriggerDelay"),
    "channelCfg": ("rxChannelEn", "txChannelEn", "cascading"),
    "adcCfg": ("numADCBits", "adcOutputFmt"),
}
MAX_CHIRP_CONFIGS = 512  # the mmWave front end's chirp configuration table (chirpCfg / frameCfg indices)
_CHIRP_INDICES = ("startIdx", "endIdx", "chirpStartIdx", "chirpEndIdx")
_REQUIRED = ("profileCfg", "chirpCfg", "frameCfg", "channelCfg")


@dataclass(frozen=True)
class MmwaveConfig:
    """What fmcwnet takes from a .cfg: one profile, the frame's chirps (transmitter per chirp)."""

    start_freq_hz: float
    idle_time_s: float
    adc_start_time_s: float
    ramp_end_time_s: float
    slope_hz_per_s: float
    samples: int
    sample_rate_hz: float
    chirp_tx: Tuple[int, ...]  # transmitter index (0-based bit of txEnable) of each chirp of a loop
    loops: int
    frame_period_s: float
    rx: int
    complex_output: bool

    def waveform_dict(self) -> Dict[str, Any]:
        """The RADAR.json ``waveform`` section of this configuration."""
        carrier = self.start_freq_hz + self.slope_hz_per_s * self.adc_start_time_s
        chirp_s = self.samples / self.sample_rate_hz
        wf: Dict[str, Any] = {
            "carrier_hz": carrier, "bandwidth_hz": self.slope_hz_per_s * chirp_s, "chirp_s": chirp_s,
            "chirp_interval_s": len(self.chirp_tx) * (self.idle_time_s + self.ramp_end_time_s),
            "sample_rate_hz": self.sample_rate_hz, "samples_per_chirp": self.samples,
            "chirps_per_frame": self.loops, "rx": self.rx,
            "element_spacing_m": SPEED_OF_LIGHT / carrier / 2.0,
        }
        if len(self.chirp_tx) > 1:
            wf["tx"] = len(self.chirp_tx)
        if not self.complex_output:
            wf["sampling"] = "real"
        return wf


def read_mmwave_cfg(path: PathLike) -> MmwaveConfig:
    """Parse the profileCfg, chirpCfg, frameCfg, channelCfg (and adcCfg) lines of an mmWave SDK .cfg."""
    src = os.fspath(path)
    try:
        with open(src, encoding="utf-8", errors="replace") as fh:
            lines = fh.read().splitlines()
    except FileNotFoundError:
        raise InputError("file not found", source=src) from None
    except OSError as exc:
        raise InputError(f"cannot read ({exc.strerror})", source=src) from None
    found: Dict[str, List[Tuple[int, Dict[str, float]]]] = {}
    for number, line in enumerate(lines, start=1):
        text = line.split("%", 1)[0].strip()
        if not text:
            continue
        words = text.split()
        fields = _FIELDS.get(words[0])
        if fields is None:
            continue  # other commands (guiMonitor, cfarCfg, ...) do not shape the samples
        values = words[1:]
        if len(values) < len(fields):
            raise InputError(f"{words[0]} needs {len(fields)} values ({' '.join(fields)}), got {len(values)}",
                             source=src, row=number, field=words[0])
        parsed = {}
        for name, value in zip(fields, values):
            try:
                parsed[name] = float(value)
            except ValueError:
                raise InputError(f"not a number: {value!r}", source=src, row=number,
                                 field=f"{words[0]}.{name}") from None
            if not math.isfinite(parsed[name]):
                raise InputError(f"must be finite, got {value!r}", source=src, row=number, field=f"{words[0]}.{name}")
            if name in _CHIRP_INDICES and not (parsed[name] == int(parsed[name]) and
                                               0 <= parsed[name] < MAX_CHIRP_CONFIGS):
                raise InputError(f"must be a chirp index in [0, {MAX_CHIRP_CONFIGS - 1}], got {value}", source=src,
                                 row=number, field=f"{words[0]}.{name}")
        found.setdefault(words[0], []).append((number, parsed))
    for cmd in _REQUIRED:
        if cmd not in found:
            raise InputError(f"no {cmd} line", source=src, field=cmd)
    frame_row, frame = found["frameCfg"][-1]
    profiles = {int(p["profileId"]): (row, p) for row, p in found["profileCfg"]}
    chirp_of: Dict[int, Tuple[int, Dict[str, float]]] = {}
    for row, c in found["chirpCfg"]:
        for idx in range(int(c["startIdx"]), int(c["endIdx"]) + 1):
            chirp_of[idx] = (row, c)
    first, last = int(frame["chirpStartIdx"]), int(frame["chirpEndIdx"])
    if last < first:
        raise InputError(f"chirpEndIdx {last} is before chirpStartIdx {first}", source=src, row=frame_row,
                         field="frameCfg.chirpEndIdx")
    chirp_tx: List[int] = []
    profile_ids = set()
    for idx in range(first, last + 1):
        if idx not in chirp_of:
            raise InputError(f"chirp {idx} of the frame has no chirpCfg", source=src, row=frame_row,
                             field="frameCfg.chirpStartIdx")
        row, c = chirp_of[idx]
        mask = int(c["txEnable"])
        if mask <= 0 or mask & (mask - 1):
            raise InputError(f"txEnable {mask} must select exactly one transmitter (TDM-MIMO)", source=src,
                             row=row, field="chirpCfg.txEnable")
        if any(c[k] != 0 for k in ("startFreqVar", "freqSlopeVar", "idleTimeVar", "adcStartTimeVar")):
            raise InputError("per-chirp variations are not supported (all must be 0)", source=src, row=row,
                             field="chirpCfg")
        chirp_tx.append(mask.bit_length() - 1)
        profile_ids.add(int(c["profileId"]))
    if len(set(chirp_tx)) != len(chirp_tx):
        raise InputError(f"a transmitter appears twice in the frame's chirps {chirp_tx}", source=src,
                         row=frame_row, field="frameCfg")
    if len(profile_ids) != 1 or next(iter(profile_ids)) not in profiles:
        raise InputError(f"the frame's chirps must use one defined profile, got {sorted(profile_ids)}", source=src,
                         row=frame_row, field="chirpCfg.profileId")
    prow, p = profiles[next(iter(profile_ids))]
    ch_row, ch = found["channelCfg"][-1]
    rx_mask, tx_mask = int(ch["rxChannelEn"]), int(ch["txChannelEn"])
    for t in chirp_tx:
        if not tx_mask >> t & 1:
            raise InputError(f"chirp transmitter {t + 1} is not enabled in txChannelEn {tx_mask}", source=src,
                             row=ch_row, field="channelCfg.txChannelEn")
    complex_output = True
    if "adcCfg" in found:
        arow, adc = found["adcCfg"][-1]
        fmt = int(adc["adcOutputFmt"])
        if fmt not in (0, 1, 2):
            raise InputError(f"must be 0 (real), 1 (complex 1x) or 2 (complex 2x), got {fmt}", source=src, row=arow,
                             field="adcCfg.adcOutputFmt")
        if int(adc["numADCBits"]) != 2:
            raise InputError("only 16-bit ADC output (numADCBits 2) is read", source=src, row=arow,
                             field="adcCfg.numADCBits")
        complex_output = fmt != 0
    if not p["digOutSampleRate"] > 0:
        raise InputError(f"must be positive, got {p['digOutSampleRate']:g}", source=src, row=prow,
                         field="profileCfg.digOutSampleRate")
    us = 1e-6
    cfg = MmwaveConfig(start_freq_hz=p["startFreq"] * 1e9, idle_time_s=p["idleTime"] * us,
                       adc_start_time_s=p["adcStartTime"] * us, ramp_end_time_s=p["rampEndTime"] * us,
                       slope_hz_per_s=p["freqSlopeConst"] * 1e12, samples=int(p["numAdcSamples"]),
                       sample_rate_hz=p["digOutSampleRate"] * 1e3, chirp_tx=tuple(chirp_tx),
                       loops=int(frame["numLoops"]), frame_period_s=frame["framePeriodicity"] * 1e-3,
                       rx=bin(rx_mask).count("1"), complex_output=complex_output)
    checks = (("profileCfg.numAdcSamples", cfg.samples >= 2 and (cfg.samples % 2 == 0 or not complex_output), prow),
              ("profileCfg.rampEndTime", cfg.adc_start_time_s + cfg.samples / cfg.sample_rate_hz
               <= cfg.ramp_end_time_s * (1 + 1e-9), prow),
              ("frameCfg.numLoops", cfg.loops >= 1, frame_row),
              ("frameCfg.framePeriodicity", cfg.frame_period_s >= cfg.loops * len(chirp_tx) *
               (cfg.idle_time_s + cfg.ramp_end_time_s) * (1 - 1e-9), frame_row),
              ("channelCfg.rxChannelEn", cfg.rx >= 1, ch_row))
    for name, ok, row in checks:
        if not ok:
            raise InputError("inconsistent with the rest of the configuration (even sample count for complex "
                             "output; ADC samples inside the ramp; frame period holding every chirp)", source=src,
                             row=row, field=name)
    return cfg


def radar_from_mmwave(cfg: MmwaveConfig, estimator: Optional[Estimator] = None, source: Optional[str] = None) -> Radar:
    """A :class:`Radar` from a parsed .cfg (estimator settings: the given ones or defaults fitted to the cube)."""
    wf = cfg.waveform_dict()
    elements = wf["rx"] * wf.get("tx", 1)
    e = estimator or Estimator(subarray=(min(8, cfg.samples), min(8, cfg.loops), min(2, elements)),
                               grid=(256, 64, 64))
    doc = {"waveform": wf, "estimator": {"subarray": list(e.subarray), "grid": list(e.grid),
                                         "model_order": e.model_order, "clutter": e.clutter,
                                         "forward_backward": e.forward_backward, "mode": e.mode}}
    return radar_from_dict(doc, source=source)


def _geometry(radar: Radar) -> Tuple[int, int, int, int, bool]:
    w = radar.waveform
    return w.tx, w.rx, w.chirps_per_frame, w.samples_per_chirp, w.sampling == "complex"


def _frame_values(radar: Radar) -> int:
    tx, rx, loops, n, cplx = _geometry(radar)
    return loops * tx * rx * n * (2 if cplx else 1)


class Dca1000Capture(FrameSource):
    """A DCA1000 ``adc_data.bin`` read frame by frame (memory-mapped) as int16 (L, P, N, 2) I/Q of
    the virtual channels. ``drop_partial`` ignores a last, incomplete frame (a capture stopped
    mid-frame); otherwise it is an error."""

    def __init__(self, path: PathLike, *, radar: Optional[Radar] = None, frame_period_s: Optional[float] = None,
                 time_s: Any = None, radar_id: Optional[str] = None, site: Any = None, heading_deg: Any = None,
                 drop_partial: bool = False) -> None:
        self.source = os.fspath(path)
        if radar is None:
            raise InputError("a DCA1000 capture carries no radar: give the .cfg or RADAR.json", source=self.source,
                             field="radar")
        self.radar = radar
        self.radar_id = radar_id or os.path.splitext(os.path.basename(self.source))[0]
        self.site = check_site(site, self.source)
        self.heading_deg = check_heading(heading_deg, self.source)
        tx, rx, loops, n, cplx = _geometry(radar)
        if cplx and n % 2:
            raise InputError(f"complex DCA1000 data pairs samples: samples_per_chirp must be even, got {n}",
                             source=self.source, field="samples_per_chirp")
        try:
            nbytes = os.path.getsize(self.source)
        except FileNotFoundError:
            raise InputError("file not found", source=self.source) from None
        per_frame = _frame_values(radar)
        frames, rest = divmod(nbytes, 2 * per_frame)
        if rest and not drop_partial:
            raise InputError(f"size {nbytes} bytes is {frames} frames of {2 * per_frame} bytes plus {rest} bytes: "
                             "truncated capture, or not this configuration (drop the partial frame to read the rest)",
                             source=self.source)
        if frames == 0:
            raise InputError(f"holds no complete frame of {2 * per_frame} bytes ({nbytes} bytes)", source=self.source)
        self._data = np.memmap(self.source, dtype="<i2", mode="r", shape=(frames, per_frame))
        self.dtype = "int16"
        self.time_s = frame_clock(frames, time_s, frame_period_s, self.source)

    def _read(self, index: int) -> np.ndarray:
        return unpack_dca1000_frame(np.asarray(self._data[index]), self.radar)

    def close(self) -> None:
        self._data = None


def unpack_dca1000_frame(values: np.ndarray, radar: Radar) -> np.ndarray:
    """One frame of DCA1000 int16 values -> int16 (tx * rx, loops, N, 2) I/Q of the virtual channels."""
    tx, rx, loops, n, cplx = _geometry(radar)
    out = np.zeros((tx, rx, loops, n, 2), dtype=np.int16)
    if cplx:
        q = values.reshape(loops, tx, rx, n // 2, 4)  # I0 I1 Q0 Q1 per pair of samples
        chirp = out.transpose(2, 0, 1, 3, 4)  # a (loops, tx, rx, N, 2) view
        chirp[..., 0::2, 0] = q[..., 0]
        chirp[..., 1::2, 0] = q[..., 1]
        chirp[..., 0::2, 1] = q[..., 2]
        chirp[..., 1::2, 1] = q[..., 3]
    else:
        out[..., 0] = values.reshape(loops, tx, rx, n).transpose(1, 2, 0, 3)
    return out.reshape(tx * rx, loops, n, 2)


def dca1000_bytes(frame: np.ndarray, radar: Radar) -> bytes:
    """The DCA1000 bytes of one int16 (tx * rx, loops, N, 2) frame (the inverse of the reader;
    real sampling writes I only and requires Q = 0)."""
    tx, rx, loops, n, cplx = _geometry(radar)
    frame = np.asarray(frame)
    if frame.dtype != np.int16 or frame.shape != (tx * rx, loops, n, 2):
        raise InputError(f"expected int16 {(tx * rx, loops, n, 2)}, got {frame.dtype} {frame.shape}", field="frame")
    chirp = frame.reshape(tx, rx, loops, n, 2).transpose(2, 0, 1, 3, 4)  # (loops, tx, rx, N, 2)
    if cplx:
        q = np.empty((loops, tx, rx, n // 2, 4), dtype="<i2")
        q[..., 0], q[..., 1] = chirp[..., 0::2, 0], chirp[..., 1::2, 0]
        q[..., 2], q[..., 3] = chirp[..., 0::2, 1], chirp[..., 1::2, 1]
        return q.tobytes()
    if np.any(chirp[..., 1]):
        raise InputError("real sampling: Q must be 0", field="frame")
    return np.ascontiguousarray(chirp[..., 0], dtype="<i2").tobytes()


def write_dca1000(path: PathLike, frames: Any, radar: Radar) -> Path:
    """Write int16 frames (F, tx * rx, loops, N, 2) as a DCA1000 capture (atomically)."""
    with atomic_write(path, "wb", encoding=None) as fh:
        for frame in frames:
            fh.write(dca1000_bytes(frame, radar))
    return Path(path)


register_reader(Reader(name="ti-dca1000", description="TI mmWave DCA1000 adc_data.bin (xWR16xx/xWR18xx)",
                       sniff=lambda path: False, open=Dca1000Capture))


