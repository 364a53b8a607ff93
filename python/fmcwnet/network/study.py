"""The network study of docs/network.md: per layout and seed, simulate the network's recordings,
run the whole chain, and score the fused picture against the truth three ways: the raw headings
(before calibration), the chain's corrections (after), and the true corrections (= a tracker fed
bias-free plots: measured = true + bias + noise, minus the true bias, with the true clocks), and
the friend calibration's corrections alone (friend-only: without the registration on the other
targets, :mod:`.registration`), and after's norths with the true clocks and no range biases
(true-clocks: what the friend calibration's clock offsets and range biases leave in the picture).

    nice -n 10 .venv/bin/python -m fmcwnet.network.study -o out/study   # triangle and square, seeds 1-10, 120 s

The square is ``square-network`` (data/layouts/square-network.json): the square's sites with a
flight planned by ``plan-route`` for the network's sector radars and the study's 120 s; the square's
own route (6.40 km, for omnidirectional 2.5 km radars) leaves some radars' range or sector for most
of its first 120 s, so they would get no correction. The triangle's own route keeps the friend in
every radar's sector and range for at least 77 % of its first 120 s at any heading error.
A layout is a built-in name, a layout JSON, or the name of a file in data/layouts/.

Cases run two at a time (``--workers``), one core each, so the per-case stage times are one
core's; ``cases.json`` and ``summary.md`` (the tables) are rewritten after every case, so an
interrupted study keeps the tables of the cases it finished.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import shutil
import sys
import time
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np

__all__ = ["run_case", "main", "layout_spec", "DEFAULT_LAYOUTS"]

# after = friend calibration + registration; true-clocks = after's norths with the true clock offsets
# and no range biases (a diagnostic: what the friend calibration's clocks and range biases cost)
VARIANTS = ("before", "friend-only", "after", "true-clocks", "bias-free")
DEFAULT_LAYOUTS = "triangle,square-network"
LAYOUTS_DIR = os.path.join("data", "layouts")  # from the repository root


def layout_spec(name: str) -> str:
    """What :func:`~fmcwnet.network.simulate.simulate_network` takes for a study layout: a file or
    a built-in name as given, else data/layouts/<name>.json (from the repository root) where it exists."""
    from .. import _core

    if Path(name).is_file() or name in _core.builtin_layout_names():
        return name
    candidate = os.path.join(LAYOUTS_DIR, f"{name}.json")
    return candidate if os.path.isfile(candidate) else name


def _truths(truth: Dict[str, Any]):
    from .scoring import TruthTrack

    friend = TruthTrack("friend", np.asarray(truth["friend"]["time_s"]),
                        np.column_stack([truth["friend"][k] for k in ("east_m", "north_m", "up_m")]))
    intruders = [TruthTrack(m["id"], np.asarray(m["time_s"]), np.column_stack([m[k] for k in
                                                                                ("east_m", "north_m", "up_m")]))
                 for m in truth["intruders"]]
    return friend, intruders


def run_case(layout: str, seed: int, duration_s: float, frame_period_s: float, radar_path: str, work: Path,
             executor=None, threads: int = 0, gnss_sigma_m: Optional[float] = None) -> Tuple[Dict[str, Any], Any]:
    """One layout and seed: the chain's corrections against the truth and the fused pictures'
    scores (a JSON-able dict), and the chain's :class:`~fmcwnet.network.pipeline.NetworkRun`.
    ``gnss_sigma_m``: the friend's GNSS log noise (default the simulator's)."""
    from ..detection.radar import load_radar
    from .fusion import Corrections
    from .pipeline import _fuse, run_network
    from .scoring import score_tracks
    from .simulate import GNSS_SIGMA_M, simulate_network

    sim, out = work / "sim", work / "out"
    gnss_sigma_m = GNSS_SIGMA_M if gnss_sigma_m is None else gnss_sigma_m
    start = time.perf_counter()
    simulate_network(layout_spec(layout), sim, load_radar(radar_path), duration_s=duration_s,
                     frame_period_s=frame_period_s, intruders=2, seed=seed, gnss_sigma_m=gnss_sigma_m,
                     executor=executor)
    simulate_s = time.perf_counter() - start
    # The field team knows its receiver: the calibration's track prior is the simulated GNSS noise.
    run = run_network(sim, out, drone_track=sim / "friend_gnss.csv", drone_track_sigma_m=gnss_sigma_m,
                      executor=executor, threads=threads, figure=False)
    truth = json.loads((sim / "truth.json").read_text())
    bias = np.radians([r["bias_deg"] for r in truth["radars"]])
    clock = np.asarray([r["clock_offset_s"] for r in truth["radars"]])
    exact = _fuse(run.sites, run.plots, Corrections(-bias, clock, np.zeros(len(bias))), run.options, False)
    friend_only = _fuse(run.sites, run.plots, Corrections.from_calibration(run.calibration), run.options, False)
    reg = run.registration.corrections
    true_clocks = _fuse(run.sites, run.plots, Corrections(reg.correction_rad, clock, np.zeros(len(bias)),
                                                          reg.correction_std_rad), run.options, False)
    friend, intruders = _truths(truth)
    case: Dict[str, Any] = {"layout": layout, "seed": seed, "duration_s": duration_s, "gnss_sigma_m": gnss_sigma_m,
                            "simulate_s": simulate_s,
                            "stages_s": dict(run.stages), "recording_s": run.recording_s}
    cal = run.calibration
    case["radars"] = [{"radar": r, "bias_deg": math.degrees(cal.bias_rad[i]), "std_deg": math.degrees(cal.std_rad[i]),
                       "true_bias_deg": math.degrees(bias[i]),
                       "z": float((cal.bias_rad[i] - bias[i]) / cal.std_rad[i])} for i, r in enumerate(cal.radar)]
    for i, rec in enumerate(case["radars"]):  # the registered north (bias = -correction)
        rec["registered_bias_deg"] = -math.degrees(reg.correction_rad[i])
        rec["registered_std_deg"] = math.degrees(reg.correction_std_rad[i])
        rec["registered_z"] = float((-reg.correction_rad[i] - bias[i]) / reg.correction_std_rad[i])
        rec["targets_plots"] = int(run.registration.plots_used[i])
    for name, tracks in zip(VARIANTS, (run.before, friend_only, run.after, true_clocks, exact)):
        s = score_tracks(tracks, [friend] + intruders)
        case[name] = {"intruder_rmse_m": {m.id: s.rmse_m[m.id] for m in intruders},
                      "intruder_covered": {m.id: s.covered[m.id] for m in intruders},
                      "breaks": sum(s.breaks[m.id] for m in intruders), "false_tracks": s.false_tracks,
                      "hours": s.hours, "tracks": tracks.tracks}
    return case, run


def _seeds(text: str) -> List[int]:
    if "-" in text:
        a, b = text.split("-")
        return list(range(int(a), int(b) + 1))
    return [int(x) for x in text.split(",")]


def _within(mine: Sequence[Dict[str, Any]], variant: str) -> str:
    """Intruder tracks of ``variant`` within 1.5x of the bias-free tracker's RMSE."""
    ratios = [c[variant]["intruder_rmse_m"][k] / c["bias-free"]["intruder_rmse_m"][k] for c in mine
              for k in c[variant]["intruder_rmse_m"]
              if np.isfinite(c[variant]["intruder_rmse_m"][k]) and
              np.isfinite(c["bias-free"]["intruder_rmse_m"][k])]
    return f"{sum(r <= 1.5 for r in ratios)}/{len(ratios)}"


def _north(mine: Sequence[Dict[str, Any]], z_key: str, bias_key: str) -> Tuple[str, str, str]:
    """Radars within 3 std, max |z| and the heading error RMS / max of one estimate of the norths."""
    z = np.array([r[z_key] for c in mine for r in c["radars"]])
    err = np.array([r[bias_key] - r["true_bias_deg"] for c in mine for r in c["radars"]])
    fit = np.isfinite(z)  # a radar that never saw the friend has no correction: not within 3 std
    if not fit.any():
        return f"0/{z.size}", "-", "-"
    return (f"{int(np.sum(np.abs(z[fit]) < 3))}/{z.size}", f"{np.max(np.abs(z[fit])):.2f}",
            f"{np.sqrt(np.mean(err[fit] ** 2)):.3f} / {np.max(np.abs(err[fit])):.3f}")


def summarize(cases: Sequence[Dict[str, Any]]) -> str:
    """The markdown tables of docs/network.md."""
    lines = ["| layout | seeds | radars within 3 std friend / registered | max abs z friend / registered | "
             "heading error RMS / max (deg) friend; registered | "
             "intruder RMSE before / friend-only / after / true-clocks / bias-free (m) | "
             "intruder tracks within 1.5x bias-free friend-only; after; true-clocks | "
             "breaks per hour before / friend-only / after / true-clocks / bias-free | "
             "false tracks per hour before / friend-only / after / true-clocks / bias-free |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for layout in sorted({c["layout"] for c in cases}):
        mine = [c for c in cases if c["layout"] == layout]
        f_in, f_z, f_err = _north(mine, "z", "bias_deg")
        r_in, r_z, r_err = _north(mine, "registered_z", "registered_bias_deg")
        cells = []
        for metric in ("rmse", "breaks", "false"):
            vals = []
            for v in VARIANTS:
                if metric == "rmse":
                    e = np.array([x for c in mine for x in c[v]["intruder_rmse_m"].values() if np.isfinite(x)])
                    vals.append(f"{np.sqrt(np.mean(e ** 2)):.2f}" if e.size else "-")
                else:
                    key = "breaks" if metric == "breaks" else "false_tracks"
                    hours = sum(c[v]["hours"] for c in mine)
                    vals.append(f"{sum(c[v][key] for c in mine) / hours:.0f}" if hours else "-")
            cells.append(" / ".join(vals))
        lines.append(f"| {layout} | {len(mine)} | {f_in} / {r_in} | {f_z} / {r_z} | {f_err}; {r_err} | "
                     f"{cells[0]} | {_within(mine, 'friend-only')}; {_within(mine, 'after')}; {_within(mine, 'true-clocks')} | "
                     + " | ".join(cells[1:])
                     + " |")
    lines += ["", "| layout | seed | recording s | detect+track s | calibrate s | register s | fuse s | "
              "chain x real time |", "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for c in cases:
        st = c["stages_s"]
        chain = st["detect+track"] + st["calibrate"] + st.get("register", 0.0) + st["fuse"]
        lines.append(f"| {c['layout']} | {c['seed']} | {c['recording_s']:.0f} | {st['detect+track']:.1f} | "
                     f"{st['calibrate']:.2f} | {st.get('register', 0.0):.1f} | {st['fuse']:.1f} | "
                     f"{c['recording_s'] / chain:.2f} |")
    return "\n".join(lines)


def _study_case(layout: str, seed: int, duration_s: float, frame_period_s: float, radar_path: str,
                work: str, gnss_sigma_m: Optional[float]) -> Dict[str, Any]:
    """One case on one core (a worker of the study's pool): the scores; the recordings removed."""
    case, _ = run_case(layout, seed, duration_s, frame_period_s, radar_path, Path(work), threads=1,
                       gnss_sigma_m=gnss_sigma_m)
    shutil.rmtree(Path(work) / "sim", ignore_errors=True)  # the recordings are large
    return case


def main(argv: Sequence[str] = None) -> int:
    from concurrent.futures import ProcessPoolExecutor, as_completed

    p = argparse.ArgumentParser(prog="python -m fmcwnet.network.study", description=__doc__.splitlines()[0])
    p.add_argument("--layouts", default=DEFAULT_LAYOUTS,
                   help=f"comma-separated layouts (default {DEFAULT_LAYOUTS}; names of data/layouts/*.json allowed)")
    p.add_argument("--seeds", default="1-10", help="e.g. 1-10 (default) or 1,4,7")
    p.add_argument("--duration-s", type=float, default=120.0)
    p.add_argument("--frame-period-s", type=float, default=0.5)
    p.add_argument("--radar", help="every radar's preset (default: the bundled network preset)")
    p.add_argument("--workers", type=int, default=2, help="cases run at once, one core each (default 2)")
    from .simulate import GNSS_SIGMA_M

    p.add_argument("--gnss-sigma-m", type=float,
                   help=f"the friend's GNSS log noise (default the simulator's, {GNSS_SIGMA_M:g} m)")
    p.add_argument("-o", "--output", required=True)
    args = p.parse_args(argv)
    if args.radar is None:
        from ..detection.radar import preset_path

        args.radar = preset_path("network")
    if args.gnss_sigma_m is not None:  # checked before any work (a worker's error would be a traceback)
        from .simulate import check_gnss_sigma

        check_gnss_sigma(args.gnss_sigma_m)
    out = Path(args.output)
    out.mkdir(parents=True, exist_ok=True)
    todo = [(layout, seed) for seed in _seeds(args.seeds) for layout in args.layouts.split(",")]
    cases: List[Dict[str, Any]] = []
    start = time.perf_counter()
    with ProcessPoolExecutor(max_workers=args.workers) as pool:
        futures = {pool.submit(_study_case, layout, seed, args.duration_s, args.frame_period_s, args.radar,
                               os.fspath(out / f"{layout}-{seed}"), args.gnss_sigma_m): (layout, seed)
                   for layout, seed in todo}
        for future in as_completed(futures):  # each finished case saved at once: an interrupted study keeps them
            case = future.result()
            cases.append(case)
            cases.sort(key=lambda c: (c["seed"], c["layout"]))
            print(json.dumps({k: case[k] for k in ("layout", "seed", "after", "bias-free", "before")}),
                  file=sys.stderr, flush=True)
            (out / "cases.json").write_text(json.dumps(cases, indent=1))
            (out / "summary.md").write_text(summarize(cases) + "\n")  # the cases so far
            print(f"{len(cases)}/{len(todo)} cases, {time.perf_counter() - start:.0f} s", file=sys.stderr, flush=True)
    table = summarize(cases)
    (out / "summary.md").write_text(table + "\n")
    print(table)
    return 0


if __name__ == "__main__":
    from ..errors import InputError

    try:
        sys.exit(main())
    except InputError as exc:  # bad input: one line, exit 2 (as the fmcwnet command line)
        print(f"python -m fmcwnet.network.study: error: {exc}", file=sys.stderr)
        sys.exit(2)
