"""The fusion's Stone Soup models against Stone Soup's own: the measurement model has the same
function as ``CartesianToBearingRangeRate2D``, an analytic Jacobian equal to Stone Soup's
finite-difference ``compute_jac`` (the independent reference) and an inverse that maps a
measurement back onto it; the motion model has the matrices of Stone Soup's combined
``ConstantVelocity`` models."""

import math

import numpy as np
import pytest

pytest.importorskip("stonesoup")

from stonesoup.functions import jacobian as compute_jac  # noqa: E402
from stonesoup.models.measurement.nonlinear import CartesianToBearingRangeRate2D  # noqa: E402
from stonesoup.types.array import StateVector, StateVectors  # noqa: E402
from stonesoup.types.detection import Detection  # noqa: E402
from stonesoup.types.state import State  # noqa: E402

from stonesoup.models.transition.linear import CombinedLinearGaussianTransitionModel, ConstantVelocity  # noqa: E402

from fmcwnet.network.stonesoup_models import NearlyConstantVelocity2D, SiteBearingRangeRate  # noqa: E402


def _models(site, rotation_rad=0.0, sensor_velocity=(0.0, 0.0)):
    kw = dict(ndim_state=4, mapping=(0, 2), velocity_mapping=(1, 3), noise_covar=np.diag([1e-4, 1.0, 0.01]),
              translation_offset=StateVector(site), rotation_offset=StateVector([0.0, 0.0, rotation_rad]),
              velocity=StateVector(sensor_velocity))
    return SiteBearingRangeRate(**kw), CartesianToBearingRangeRate2D(**kw)


def _states(n, seed, site, min_range_m=20.0):
    """Targets min_range_m - 2 km from the site in every direction, at about 15 m/s (the state vector)."""
    rng = np.random.default_rng(seed)
    for _ in range(n):
        r, a = rng.uniform(min_range_m, 2000.0), rng.uniform(-math.pi, math.pi)
        yield np.array([site[0] + r * math.cos(a), rng.normal(0, 15), site[1] + r * math.sin(a), rng.normal(0, 15)])


def _central_jacobian(model, x):
    """Central differences (step 1e-5 of each component's scale: truncation and rounding ~1e-10)."""
    jac = np.zeros((3, x.size))
    for j in range(x.size):
        e = np.zeros(x.size)
        e[j] = 1e-5 * max(1.0, abs(x[j]))
        up, down = (np.asarray(model.function(State(StateVector(x + s * e))), float)[:, 0] for s in (1, -1))
        jac[:, j] = (up - down) / (2 * e[j])
    return jac


def _worst_relative(a, b):
    """Largest difference relative to each row's scale."""
    return float(np.max(np.abs(a - b) / np.max(np.abs(b), axis=1, keepdims=True)))


ROTATIONS = [(0.0, (0.0, 0.0)), (0.3, (0.0, 0.0)), (-1.2, (2.0, -3.0))]


@pytest.mark.parametrize("rotation_rad, sensor_velocity", ROTATIONS)
def test_function_matches_stone_soup(rotation_rad, sensor_velocity):
    site = np.array([120.0, -340.0])
    ours, theirs = _models(site, rotation_rad, sensor_velocity)
    for x in _states(200, 3, site):
        state = State(StateVector(x))
        np.testing.assert_allclose(np.asarray(ours.function(state), float), np.asarray(theirs.function(state), float),
                                   rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("rotation_rad, sensor_velocity", ROTATIONS)
def test_analytic_jacobian_matches_stone_soup_compute_jac(rotation_rad, sensor_velocity):
    # Stone Soup's forward difference steps 1e8 ulp of each component, good to ~1e-7 relative, but a
    # negative component's step falls back to 1e-8 (np.spacing is negative there), good to only ~1e-5 at
    # km ranges: compared here on states with positive components (a site and targets east and north).
    # Its truncation error, step / range (~1e-4 m / r), stays below 1e-6 from 100 m on.
    site = np.array([2500.0, 3000.0])
    ours, theirs = _models(site, rotation_rad, sensor_velocity)
    worst = 0.0
    for x in _states(200, 4, site, min_range_m=100.0):
        x[[1, 3]] = np.abs(x[[1, 3]]) + 1.0
        state = State(StateVector(x))
        worst = max(worst, _worst_relative(ours.jacobian(state), compute_jac(theirs.function, state)))
    assert worst < 1e-6, worst


@pytest.mark.parametrize("rotation_rad, sensor_velocity", ROTATIONS)
def test_analytic_jacobian_matches_central_differences_everywhere(rotation_rad, sensor_velocity):
    site = np.array([120.0, -340.0])
    ours, theirs = _models(site, rotation_rad, sensor_velocity)
    worst = max(_worst_relative(ours.jacobian(State(StateVector(x))), _central_jacobian(theirs, x))
                for x in _states(200, 3, site))
    assert worst < 1e-7, worst


def test_function_of_several_states_matches_stone_soup():
    ours, theirs = _models(np.array([5.0, 7.0]), 0.4, (1.0, 0.5))
    xs = StateVectors(np.column_stack(list(_states(10, 8, (5.0, 7.0)))))
    np.testing.assert_allclose(np.asarray(ours.function(State(xs)), float),
                               np.asarray(theirs.function(State(xs)), float), rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("rotation_rad", [0.0, 0.7])
def test_inverse_maps_the_measurement_back(rotation_rad):
    site = np.array([-50.0, 900.0])
    ours, _ = _models(site, rotation_rad)
    for x in _states(50, 5, site):
        true = State(StateVector(x))
        z = ours.function(true)
        back = ours.inverse_function(Detection(z, measurement_model=ours))
        # position exactly; velocity: the radial part only (range rate measures nothing across)
        np.testing.assert_allclose(np.asarray(back, float)[[0, 2], 0], np.asarray(true.state_vector, float)[[0, 2], 0],
                                   rtol=1e-10)
        np.testing.assert_allclose(float(ours.function(State(back))[2, 0]), float(z[2, 0]), rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("dt_s", [0.5, 0.013, 3.0, -0.2])
def test_motion_model_matrices_are_stone_soups(dt_s):
    from datetime import timedelta

    models = [ConstantVelocity(2.0), ConstantVelocity(0.7)]
    ours, theirs = NearlyConstantVelocity2D(models), CombinedLinearGaussianTransitionModel(models)
    dt = timedelta(seconds=dt_s)
    np.testing.assert_array_equal(ours.matrix(time_interval=dt), theirs.matrix(time_interval=dt))
    np.testing.assert_allclose(ours.covar(time_interval=dt), theirs.covar(time_interval=dt), rtol=1e-15, atol=0)
    x = State(StateVector([10.0, 1.0, -4.0, 2.0]))
    np.testing.assert_allclose(ours.function(x, time_interval=dt), theirs.function(x, time_interval=dt), rtol=1e-15)


def test_motion_model_needs_two_constant_velocity_models():
    with pytest.raises(ValueError, match="two ConstantVelocity"):
        NearlyConstantVelocity2D([ConstantVelocity(1.0)])
