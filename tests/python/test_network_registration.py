"""Registration of the norths on targets of opportunity: a simulated triangle of sector radars
with known heading errors watching two intruders and the friend. The plots are the true geometry
plus Gaussian noise (not the detector, not the fusion's model: the intruders fly at their own
heights, the fusion assumes 50 m), so the truth is the simulated heading error; the friend
calibration's corrections are that truth plus a drawn error of its standard error."""

import math

import numpy as np
import pytest

from fmcwnet.network import Corrections, FusionOptions, RegistrationOptions, register_on_targets
from fmcwnet.network.pipeline import PlotTable

from conftest import network_plots

SIGMA_RANGE_M, SIGMA_AZIMUTH_DEG, SIGMA_RATE_MPS = 0.5, 0.5, 0.3
FRIEND_STD_DEG = 0.3  # the friend calibration's standard error (0.05-0.3 deg in the network study)
PERIOD_S = 0.5
DURATION_S = 90.0


@pytest.fixture(scope="module")
def network():
    s, sites, p = network_plots(4, 11, DURATION_S, PERIOD_S, SIGMA_RANGE_M, SIGMA_AZIMUTH_DEG, SIGMA_RATE_MPS)
    n = len(p["time_s"])
    plots = PlotTable(time_s=p["time_s"], radar=p["radar"].astype(np.int64), range_m=p["range_m"],
                      azimuth_rad=p["azimuth_rad"], radial_velocity_mps=p["rate"], power_db=np.zeros(n),
                      track_id=np.zeros(n, np.int64))
    friend = p["id"] == "friend"
    options = FusionOptions(sigma_range_m=SIGMA_RANGE_M, sigma_azimuth_rad=math.radians(1.0),
                            sigma_range_rate_mps=SIGMA_RATE_MPS, target_up_m=50.0)
    off = math.radians(FRIEND_STD_DEG) * np.random.default_rng(5).standard_normal(3)
    calibrated = Corrections(-s.bias_rad + off, s.clock_offset_s.copy(), np.zeros(3),
                             np.full(3, math.radians(FRIEND_STD_DEG)))
    return s, sites, plots, friend, options, calibrated


def test_the_targets_recover_every_north_within_3_std(network):
    s, sites, plots, friend, options, calibrated = network
    reg = register_on_targets(sites, plots, friend, calibrated, options)
    c = reg.corrections
    for i in range(3):
        err_deg = math.degrees(c.correction_rad[i] + s.bias_rad[i])
        std_deg = math.degrees(c.correction_std_rad[i])
        assert abs(err_deg) < 3 * std_deg, (i, err_deg, std_deg)
        # ~ 0.5 deg per plot over a few hundred plots; correlated along each track: well under the friend's
        assert std_deg < FRIEND_STD_DEG / 2, (i, std_deg)
        assert reg.plots_used[i] >= 40
        t_err = math.degrees(reg.targets_correction_rad[i] + s.bias_rad[i])
        assert abs(t_err) < 3 * math.degrees(reg.targets_std_rad[i]), (i, t_err)
    # Clocks and range biases are the friend calibration's, untouched.
    assert np.array_equal(c.clock_offset_s, calibrated.clock_offset_s)
    assert np.array_equal(c.range_bias_m, calibrated.range_bias_m)
    record = reg.to_dict()
    assert [r["radar"] for r in record["radars"]] == list(s.radar)
    assert record["radars"][0]["correction_deg"] == pytest.approx(math.degrees(c.correction_rad[0]))


def test_a_radar_the_friend_never_calibrated_gets_its_north_from_the_targets(network):
    s, sites, plots, friend, options, calibrated = network
    correction = calibrated.correction_rad.copy()
    correction[2] = np.nan  # the friend calibration never saw the drone from radar 2
    std = calibrated.correction_std_rad.copy()
    std[2] = np.nan
    reg = register_on_targets(sites, plots, friend, Corrections(correction, calibrated.clock_offset_s,
                                                                 np.zeros(3), std), options)
    c = reg.corrections
    assert math.isfinite(c.correction_rad[2]) and c.usable().all()
    err_deg = math.degrees(c.correction_rad[2] + s.bias_rad[2])  # the heading error was up to 15 deg
    assert abs(err_deg) < 3 * math.degrees(c.correction_std_rad[2]), err_deg
    assert math.degrees(c.correction_std_rad[2]) < 0.2


def test_without_a_shared_target_the_friend_corrections_stand(network):
    s, sites, plots, friend, options, calibrated = network
    alone = plots.subset(plots.radar == 0)  # no other radar: no picture to register radar 0 against
    reg = register_on_targets(sites, alone, friend[plots.radar == 0], calibrated, options)
    assert np.array_equal(reg.corrections.correction_rad, calibrated.correction_rad)
    assert np.array_equal(reg.corrections.correction_std_rad, calibrated.correction_std_rad)
    assert np.all(np.isnan(reg.targets_correction_rad)) and not reg.plots_used.any()


def test_registration_options_are_validated():
    with pytest.raises(ValueError, match="range_gate_m"):
        RegistrationOptions(range_gate_m=-1.0).validate()
    with pytest.raises(ValueError, match="min_plots"):
        RegistrationOptions(min_plots=2).validate()
