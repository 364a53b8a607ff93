"""A simulated network's truth: sector radars on a layout's sites (set-up heading, unknown heading
error, clock offset), the friend drone on the layout's route, intruders on their own straight
tracks, and what each radar sees of them at a given time (docs/network.md).

Conventions (docs/conventions.md, "Radars in a network"): a radar with set-up heading ``h`` and
north error ``delta`` sees a target at true azimuth ``A`` at boresight angle
``phi = A + delta - h`` and reports ``A_m = h + phi = A + delta``; it sees it only within its
field of view (``|phi| <= fov / 2``) and its instrumented range. Its clock reads true time minus
its clock offset. SNR from the radar equation (:class:`LinkBudget`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Dict, List, Optional, Sequence

import numpy as np

from ..calibration.flight import PAPER_MAX_BIAS_DEG, flight_area_heading_deg, load_layout

__all__ = ["LinkBudget", "NetworkScenario", "Mover", "SeenTarget", "draw_network", "seen_by"]

BOLTZMANN_J_PER_K = 1.380649e-23
T0_K = 290.0
MAX_CLOCK_OFFSET_S = 0.5  # each radar's clock offset drawn in U(-0.5, 0.5) s
RCS_RANGE_M2 = (0.01, 0.1)  # small drones
CLUTTER_PER_RADAR = 3  # stationary returns (masts, trees) per radar


@dataclass(frozen=True)
class LinkBudget:
    """Radar equation (monostatic): per-sample, per-element SNR of a point target,
    ``Pt G^2 lambda^2 sigma / ((4 pi)^3 R^4 k T0 F L B)`` with B the sample rate (complex samples).
    Defaults (assumed; the paper gives no link budget, only the required 1500 m): 30 dBm transmit
    power, 30 dBi antennas, 8 dB noise figure, 3 dB losses, which puts the smallest drone
    (0.01 m^2) at about 13 dB after coherent integration over a network-preset frame at 1500 m."""

    transmit_power_w: float = 1.0
    antenna_gain_db: float = 30.0
    noise_figure_db: float = 8.0
    losses_db: float = 3.0

    def snr_db(self, waveform: Any, range_m: float, rcs_m2: float) -> float:
        g = 10.0 ** (self.antenna_gain_db / 10.0)
        num = self.transmit_power_w * g * g * waveform.wavelength_m ** 2 * rcs_m2
        den = (4.0 * math.pi) ** 3 * range_m ** 4 * BOLTZMANN_J_PER_K * T0_K * waveform.sample_rate_hz
        return 10.0 * math.log10(num / den) - self.noise_figure_db - self.losses_db


@dataclass
class Mover:
    """A target moving along a polyline at constant speed and height (true time)."""

    id: str
    waypoints_en_m: np.ndarray  # (k, 2)
    speed_mps: float
    up_m: float
    rcs_m2: float
    start_s: float = 0.0

    def __post_init__(self) -> None:
        wp = np.asarray(self.waypoints_en_m, float)
        self._legs = np.linalg.norm(np.diff(wp, axis=0), axis=1)
        self._t = self.start_s + np.concatenate([[0.0], np.cumsum(self._legs)]) / self.speed_mps

    @property
    def end_s(self) -> float:
        return float(self._t[-1])

    def state(self, t: float):
        """(position (3,), velocity (3,)) at true time t, or None outside its flight."""
        if t < self._t[0] or t > self._t[-1]:
            return None
        k = min(int(np.searchsorted(self._t, t, side="right")) - 1, len(self._legs) - 1)
        wp = np.asarray(self.waypoints_en_m, float)
        u = (wp[k + 1] - wp[k]) / self._legs[k]
        p = wp[k] + u * self.speed_mps * (t - self._t[k])
        return np.array([p[0], p[1], self.up_m]), np.array([u[0] * self.speed_mps, u[1] * self.speed_mps, 0.0])

    def sample(self, times: np.ndarray) -> Dict[str, List[float]]:
        """truth.json's arrays at the given true times (inside the flight)."""
        rows = [self.state(float(t)) for t in times]
        keep = [(t, s[0]) for t, s in zip(times, rows) if s is not None]
        return {"time_s": [float(t) for t, _ in keep], "east_m": [float(p[0]) for _, p in keep],
                "north_m": [float(p[1]) for _, p in keep], "up_m": [float(p[2]) for _, p in keep]}


@dataclass
class NetworkScenario:
    """Truth of one simulated network (frame ENU = the sites' local frame, true north = frame north)."""

    layout_name: str
    radar: List[str]
    site_enu_m: np.ndarray  # (n, 3)
    heading_rad: np.ndarray  # (n,) set-up boresight
    fov_rad: np.ndarray  # (n,) full field of view
    bias_rad: np.ndarray  # (n,) north error delta (eq. 3)
    clock_offset_s: np.ndarray  # (n,) true time = radar time + offset
    max_range_m: float  # instrumented range
    friend: Mover
    intruders: List[Mover]
    clutter_enu_m: List[np.ndarray]  # per radar (c, 3) stationary scatterers
    clutter_rcs_m2: List[np.ndarray]
    link: LinkBudget = field(default_factory=LinkBudget)

    def movers(self) -> List[Mover]:
        return [self.friend] + list(self.intruders)


@dataclass
class SeenTarget:
    """A target as one radar sees it: range, boresight angle (rad, clockwise), radial velocity, SNR."""

    id: str
    range_m: float
    phi_rad: float
    radial_velocity_mps: float
    snr_db: float


def draw_network(layout: Any, *, intruders: int, seed: int, duration_s: Optional[float], waveform: Any,
                 fov_rad: float, margin_m: float = 150.0) -> NetworkScenario:
    """The truth of one network: the layout's sites and route (``load_layout`` spec), headings
    from the layout (else toward the flight area, to 0.1 deg), fields of view from the layout (else
    ``fov_rad``), biases from the layout (else U(-15, 15) deg, the paper's), clock offsets,
    ``intruders`` straight tracks crossing the flight area, clutter; all drawn from ``seed``."""
    lay, sensors = load_layout(layout)
    rng = np.random.default_rng(seed)
    n = len(lay.radar_ids)
    enu = np.asarray(lay.site_enu_m, float)
    toward = np.round(flight_area_heading_deg(lay), 1)  # set up as a person would: to 0.1 deg
    heading = np.deg2rad([s.get("heading_deg", toward[i]) for i, s in enumerate(sensors)])
    fov = np.array([math.radians(s["fov_deg"]) if "fov_deg" in s else fov_rad for s in sensors])
    drawn_bias = rng.uniform(-PAPER_MAX_BIAS_DEG, PAPER_MAX_BIAS_DEG, n)
    bias = np.deg2rad([s.get("bias_deg", drawn_bias[i]) for i, s in enumerate(sensors)])
    clock = rng.uniform(-MAX_CLOCK_OFFSET_S, MAX_CLOCK_OFFSET_S, n)
    wp = np.asarray(lay.waypoints_en_m, float)
    friend = Mover("friend", wp, float(lay.speed_mps), float(lay.height_m), float(rng.uniform(*RCS_RANGE_M2)))
    span = duration_s if duration_s is not None else friend.end_s
    centre = wp.mean(axis=0)
    reach = 0.5 * float(np.max(np.linalg.norm(enu[:, :2] - centre, axis=1)))
    movers = []
    for j in range(intruders):
        speed = float(rng.uniform(5.0, 11.0))  # below the preset's unambiguous 12.5 m/s
        course = float(rng.uniform(0.0, 2.0 * math.pi))
        u = np.array([math.sin(course), math.cos(course)])
        mid = centre + rng.uniform(-0.3, 0.3, 2) * reach
        half = 0.5 * speed * span
        movers.append(Mover(f"intruder{j + 1}", np.array([mid - half * u, mid + half * u]), speed,
                            float(rng.uniform(30.0, 80.0)), float(rng.uniform(*RCS_RANGE_M2))))
    clutter, clutter_rcs = [], []
    for i in range(n):
        r = rng.uniform(margin_m, 0.8 * waveform.max_range_m, CLUTTER_PER_RADAR)
        a = heading[i] + rng.uniform(-0.4, 0.4, CLUTTER_PER_RADAR) * fov[i]
        clutter.append(np.column_stack([enu[i, 0] + r * np.sin(a), enu[i, 1] + r * np.cos(a),
                                        np.full(CLUTTER_PER_RADAR, enu[i, 2] + 5.0)]))
        clutter_rcs.append(rng.uniform(0.5, 5.0, CLUTTER_PER_RADAR))
    return NetworkScenario(layout_name=lay.name, radar=list(lay.radar_ids), site_enu_m=enu, heading_rad=heading,
                           fov_rad=fov, bias_rad=bias, clock_offset_s=clock,
                           max_range_m=float(waveform.max_range_m), friend=friend, intruders=movers,
                           clutter_enu_m=clutter, clutter_rcs_m2=clutter_rcs)


def _geometry(s: NetworkScenario, i: int, p: np.ndarray, v: np.ndarray):
    los = p - s.site_enu_m[i]
    r = float(np.linalg.norm(los))
    az = math.atan2(los[0], los[1])
    phi = math.remainder(az + s.bias_rad[i] - s.heading_rad[i], 2.0 * math.pi)
    return r, phi, float(los @ v / r)


def seen_by(s: NetworkScenario, i: int, true_time_s: float, waveform: Any, *,
            guard: float = 0.98) -> (List[SeenTarget]):
    """The movers radar ``i`` sees at ``true_time_s``: inside its field of view, inside ``guard``
    of its instrumented range and unambiguous velocity; SNR from the link budget."""
    out = []
    half = 0.5 * min(s.fov_rad[i], 2.0 * waveform.field_of_view_rad)
    for m in s.movers():
        st = m.state(true_time_s)
        if st is None:
            continue
        r, phi, vr = _geometry(s, i, *st)
        if abs(phi) > half or not (1.0 < r < guard * s.max_range_m) or abs(vr) > guard * waveform.max_velocity_mps:
            continue
        out.append(SeenTarget(m.id, r, phi, vr, s.link.snr_db(waveform, r, m.rcs_m2)))
    return out


def clutter_seen_by(s: NetworkScenario, i: int, waveform: Any) -> List[SeenTarget]:
    """Radar ``i``'s stationary clutter returns (inside its field of view by construction)."""
    out = []
    for k, (p, rcs) in enumerate(zip(s.clutter_enu_m[i], s.clutter_rcs_m2[i])):
        r, phi, _ = _geometry(s, i, p, np.zeros(3))
        if abs(phi) < waveform.field_of_view_rad and r < s.max_range_m:
            out.append(SeenTarget(f"clutter{k + 1}", r, phi, 0.0, s.link.snr_db(waveform, r, float(rcs))))
    return out


def truth_document(s: NetworkScenario, times_s: Sequence[float]) -> Dict[str, Any]:
    """truth.json: the radars' errors and clocks, the friend's and the intruders' trajectories."""
    t = np.asarray(times_s, float)
    return {"radars": [{"radar": r, "bias_deg": math.degrees(s.bias_rad[i]),
                        "heading_deg": math.degrees(s.heading_rad[i]) % 360.0,
                        "clock_offset_s": float(s.clock_offset_s[i])} for i, r in enumerate(s.radar)],
            "friend": s.friend.sample(t),
            "intruders": [{"id": m.id, **m.sample(t)} for m in s.intruders]}
