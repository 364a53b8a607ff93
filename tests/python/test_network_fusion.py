"""Stone Soup fusion of plots from a simulated network: intruders on known straight tracks seen by
sector radars with known heading errors and clock offsets. Plots here are the true geometry plus
Gaussian noise (not the detector), so the test isolates the fusion: with the true corrections each
intruder is one track close to its truth; with the raw headings the picture falls apart."""

import math

import numpy as np
import pytest

from fmcwnet.network import Corrections, FusionOptions, TruthTrack, fuse, score_tracks

from conftest import network_plots

SIGMA_RANGE_M, SIGMA_AZIMUTH_DEG, SIGMA_RATE_MPS = 1.0, 1.0, 0.3
PERIOD_S = 0.5
DURATION_S = 90.0


@pytest.fixture(scope="module")
def network():
    s, sites, plots = network_plots(4, 9, DURATION_S, PERIOD_S, SIGMA_RANGE_M, SIGMA_AZIMUTH_DEG, SIGMA_RATE_MPS)
    truths = [TruthTrack(m.id, t, np.array([m.state(x)[0] for x in t]))
              for m in s.movers() for t in [np.arange(0.0, min(DURATION_S, m.end_s), 0.25)]]
    options = FusionOptions(sigma_range_m=SIGMA_RANGE_M, sigma_azimuth_rad=math.radians(SIGMA_AZIMUTH_DEG),
                            sigma_range_rate_mps=SIGMA_RATE_MPS, target_up_m=50.0)
    return s, sites, plots, truths, options


def _fuse(network, corrections):
    s, sites, p, truths, options = network
    tracks = fuse(sites, p["time_s"], p["radar"].astype(int), p["range_m"], p["azimuth_rad"], p["rate"],
                  corrections, options)
    return tracks, score_tracks(tracks, truths)


def test_true_corrections_give_one_accurate_track_per_target(network):
    s = network[0]
    true = Corrections(-s.bias_rad, s.clock_offset_s, np.zeros(3))
    tracks, score = _fuse(network, true)
    assert score.false_tracks == 0
    for m in s.intruders:  # straight tracks (the friend's route reverses at once: its track may break there)
        if score.covered[m.id] == 0:
            continue  # never in a radar's sector during the test
        # Cross-range error of one plot at ~1 km: 1 deg -> 17 m; the filter averages several radars
        # and frames; the assumed height (50 m vs 30-80 m) adds < 1 m.
        assert score.rmse_m[m.id] < 17.0, score
        assert score.tracks[m.id] == 1, score
    assert sum(score.covered[m.id] > 0.5 for m in s.intruders) >= 1, score


def test_raw_headings_break_the_picture(network):
    s = network[0]
    _, good = _fuse(network, Corrections(-s.bias_rad, s.clock_offset_s, np.zeros(3)))
    raw_tracks, raw = _fuse(network, Corrections.none(3))
    assert raw_tracks.tracks > sum(good.tracks.values()) + good.false_tracks
    assert raw.false_tracks > 0 or any(raw.rmse_m[k] > 2 * good.rmse_m[k] for k in good.rmse_m
                                       if np.isfinite(good.rmse_m[k]))


def test_a_radar_of_unknown_north_is_left_out(network):
    # Radar 2's correction NaN (the calibration never saw the friend from it): the picture is the
    # one fused from radars 0 and 1's plots alone, not one with radar 2's ghosts.
    s, sites, p, _, options = network
    correction = -s.bias_rad.copy()
    correction[2] = np.nan
    tracks = fuse(sites, p["time_s"], p["radar"].astype(int), p["range_m"], p["azimuth_rad"], p["rate"],
                  Corrections(correction, s.clock_offset_s, np.zeros(3)), options)
    mine = p["radar"] != 2
    alone = fuse(sites, p["time_s"][mine], p["radar"][mine].astype(int), p["range_m"][mine], p["azimuth_rad"][mine],
                 p["rate"][mine], Corrections(np.nan_to_num(correction), s.clock_offset_s, np.zeros(3)), options)
    assert tracks.tracks == alone.tracks and np.array_equal(tracks.enu_m, alone.enu_m)


def test_the_correction_std_widens_the_azimuth_noise(network):
    s, sites, p, truths, options = network
    exact = Corrections(-s.bias_rad, s.clock_offset_s, np.zeros(3))
    same = Corrections(-s.bias_rad, s.clock_offset_s, np.zeros(3), np.zeros(3))
    wide = Corrections(-s.bias_rad, s.clock_offset_s, np.zeros(3), np.full(3, math.radians(3.0)))
    args = (sites, p["time_s"], p["radar"].astype(int), p["range_m"], p["azimuth_rad"], p["rate"])
    a, b, c = (fuse(*args, corr, options) for corr in (exact, same, wide))
    assert np.array_equal(a.enu_m, b.enu_m)  # a zero std changes nothing
    assert not np.array_equal(a.enu_m, c.enu_m)  # a 3 deg one weighs the azimuths less
