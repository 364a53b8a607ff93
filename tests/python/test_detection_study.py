"""The accuracy study script, run small (marked slow: `pytest --runslow`)."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


@pytest.mark.slow
def test_quick_study_writes_figure_and_numbers(tmp_path):
    script = REPO / "scripts" / "study_detection_accuracy.py"
    proc = subprocess.run([sys.executable, str(script), "--quick", "--snr", "-10", "--trials", "6", "--out",
                           str(tmp_path)], capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, proc.stderr
    stem = tmp_path / "detection_rmse_vs_crb"
    assert stem.with_suffix(".png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    doc = json.loads(stem.with_suffix(".json").read_text())
    points = {p["method"]: p for p in doc["points"]}
    assert set(points) == {"music-paper", "music-zoom", "fft"}
    zoom = points["music-zoom"]
    # -10 dB per sample is 35 dB integrated on the small radar, far above threshold: every frame is
    # a hit and the zoom mode's RMSE is within 2x the CRB (the claim), up to the sampling
    # spread of an RMSE from 6 frames (x sqrt(2) margin).
    assert zoom["hits"] == 6
    for key in ("range_m", "velocity_mps"):
        assert zoom["rmse_" + key] < 2 * 1.5 * zoom["crb_" + key], (key, zoom)
    assert stem.with_suffix(".csv").read_text().startswith("method,snr_db,")
