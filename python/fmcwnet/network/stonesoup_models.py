"""The fusion's Stone Soup models with their matrices in closed form (docs/network.md):

- :class:`SiteBearingRangeRate`, the per-radar measurement model: Stone Soup's 2D bearing / range /
  range-rate model at a radar's site, reversible, with an analytic Jacobian;
- :class:`NearlyConstantVelocity2D`, the motion model: Stone Soup's ``ConstantVelocity`` on east
  and north, its 4 x 4 transition and noise matrices written directly (Stone Soup assembles them
  with ``scipy.linalg.block_diag`` at every prediction, the next largest cost after the Jacobian).

Stone Soup linearises a nonlinear model by finite differences (``stonesoup.functions.jacobian``:
five evaluations of the model through its array subclasses per update and per hypothesis), which
dominated the fusion's time. For ``h(x) = (atan2(y', x'), |p'|, p . v / |p|)`` with
``p = (x, y) - site``, ``p' = M p`` (the model's rotation, identity here) and ``v`` the target's
velocity less the sensor's, the derivatives are

    d phi / d p = (-y', x') M / |p'|^2
    d rho / d p = p'^T M / |p'|
    d rr  / d p = v^T / |p| - (p . v) p^T / |p|^3,      d rr / d v = p^T / |p|

and zero with respect to the other state components.

This module imports Stone Soup at import time: import it only where fusing.
"""

from __future__ import annotations

import math

import numpy as np
from stonesoup.models.base import ReversibleModel
from stonesoup.models.measurement.nonlinear import CartesianToBearingRangeRate2D
from stonesoup.models.transition.linear import CombinedLinearGaussianTransitionModel, ConstantVelocity
from stonesoup.types.array import CovarianceMatrix, StateVector, StateVectors

__all__ = ["SiteBearingRangeRate", "NearlyConstantVelocity2D"]


class SiteBearingRangeRate(CartesianToBearingRangeRate2D, ReversibleModel):
    """Stone Soup's 2D bearing / range / range-rate model at a radar site: reversible (one plot
    starts a tentative track: its position and the radial part of its velocity), evaluated on
    plain arrays, and with the analytic Jacobian of the module docstring."""

    def _geometry(self, state):
        sv = np.asarray(state.state_vector, dtype=float)  # plain ndarray: no per-element wrapping
        p = sv[list(self.mapping), :] - np.asarray(self.translation_offset, dtype=float)
        v = sv[list(self.velocity_mapping), :] - np.asarray(self.velocity, dtype=float)
        m = np.asarray(self.rotation_matrix, dtype=float)[:2, :2]
        return p, v, m

    def _function(self, state, noise=False, **kwargs) -> StateVectors:
        if isinstance(noise, bool) or noise is None:
            noise = self.rvs(num_samples=state.state_vector.shape[1], **kwargs) if noise else 0
        p, v, m = self._geometry(state)
        q = m @ p
        rr = np.einsum("ij,ij->j", p, v) / np.sqrt(np.einsum("ij,ij->j", p, p))
        return StateVectors([np.arctan2(q[1], q[0]), np.hypot(q[0], q[1]), rr]) + noise

    def jacobian(self, state, **kwargs) -> np.ndarray:
        p, v, m = self._geometry(state)
        if p.shape[1] != 1:
            raise ValueError("SiteBearingRangeRate.jacobian takes one state")
        p, v = p[:, 0], v[:, 0]
        q = m @ p
        q2 = float(q @ q)
        r2 = float(p @ p)
        r = math.sqrt(r2)
        jac = np.zeros((3, self.ndim_state))
        pos, vel = list(self.mapping), list(self.velocity_mapping)
        jac[0, pos] = np.array([-q[1], q[0]]) @ m / q2
        jac[1, pos] = q @ m / math.sqrt(q2)
        jac[2, pos] = v / r - float(p @ v) * p / (r2 * r)
        jac[2, vel] = p / r
        return jac

    def inverse_function(self, detection, **kwargs) -> StateVector:
        phi, rho, rr = (float(x) for x in detection.state_vector[:, 0])
        m = np.asarray(self.rotation_matrix, dtype=float)[:2, :2]
        u = m.T @ np.array([math.cos(phi), math.sin(phi)])  # the line of sight, unrotated
        res = np.zeros((self.ndim_state, 1)).view(StateVector)
        res[list(self.mapping), 0] = rho * u + np.asarray(self.translation_offset, float)[:, 0]
        res[list(self.velocity_mapping), 0] = rr * u + np.asarray(self.velocity, float)[:, 0]
        return res


class NearlyConstantVelocity2D(CombinedLinearGaussianTransitionModel):
    """Two Stone Soup ``ConstantVelocity`` models (state x, vx, y, vy) with the combined matrices
    computed directly: ``F = [[1, dt], [0, 1]]`` and ``Q = q [[dt^3/3, dt^2/2], [dt^2/2, dt]]``
    per axis (Stone Soup's ``ConstantNthDerivative`` with N = 1)."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        if len(self.model_list) != 2 or not all(type(m) is ConstantVelocity for m in self.model_list):
            raise ValueError("NearlyConstantVelocity2D combines exactly two ConstantVelocity models")

    def matrix(self, time_interval, **kwargs) -> np.ndarray:
        dt = time_interval.total_seconds()
        f = np.eye(4)
        f[0, 1] = f[2, 3] = dt
        return f

    def covar(self, time_interval, **kwargs) -> CovarianceMatrix:
        dt = abs(time_interval.total_seconds())
        block = np.array([[dt ** 3 / 3, dt ** 2 / 2], [dt ** 2 / 2, dt]])
        q = np.zeros((4, 4))
        for k, model in zip((0, 2), self.model_list):
            q[k:k + 2, k:k + 2] = block * model.noise_diff_coeff
        return CovarianceMatrix(q)
