"""`fmcwnet simulate-flight --seed S` is run S of `fmcwnet montecarlo` (default --seed 1): the same drawn
sensor settings, and the paper's method on its plots leaves the same error as that run."""

import numpy as np
import pytest

from fmcwnet import _core
from fmcwnet.calibration import calibrate, read_plots, read_sites, simulate_flight, write_flight


@pytest.mark.parametrize("layout,seed", [("triangle", 0), ("square", 3)])
def test_simulated_flight_is_that_montecarlo_run(layout, seed, tmp_path):
    mc = _core.montecarlo(layout, runs=1, seed=1, first_run=seed)
    flight = simulate_flight(layout, seed)
    s = flight.scenario
    np.testing.assert_array_equal(np.asarray(s.bias_rad), np.asarray(mc.before_rad)[0])
    np.testing.assert_array_equal(np.asarray(s.sigma_range_m), np.asarray(mc.sigma_range_m)[0])
    np.testing.assert_array_equal(np.asarray(s.scan_rate_hz), np.asarray(mc.scan_rate_hz)[0])
    # Through the files (the CLI's path): the paper's method gives the run's error after calibration
    # up to the CSV's decimal rounding of the plots.
    write_flight(tmp_path, flight)
    sites = read_sites(tmp_path / "sites.csv")
    result = calibrate(sites, read_plots(tmp_path / "plots.csv", sites))
    after = _core.wrap_angle(np.asarray(s.bias_rad) + np.asarray(result.correction_rad))
    np.testing.assert_allclose(after, np.asarray(mc.after_rad)[0], atol=np.deg2rad(0.01))


def test_wrap_angle_is_on_minus_pi_exclusive_to_pi_inclusive():
    w = _core.wrap_angle(np.array([-np.pi, np.pi, 3 * np.pi, -3 * np.pi, 0.5]))
    np.testing.assert_array_equal(w, [np.pi, np.pi, np.pi, np.pi, 0.5])
    assert isinstance(_core.wrap_angle(-np.pi), float)
