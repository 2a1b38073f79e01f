"""`NoisyTruthNavigator`: the controller's state estimate = plant truth + seeded noise.

Not an estimator: it says so in its name. Position, velocity and body rates get independent
noise of standard deviation sigma per axis; attitude gets a small random rotation (rotation
vector with such components, in rad, applied in the body frame: q_est = q (x) exp(delta/2)).
The noise is white (correlation_time_s = 0) or, as the error of a fused estimate behaves (an
EKF's output is smooth, its error wanders slowly), first-order Gauss-Markov with correlation
time tau: n_k+1 = a n_k + sqrt(1 - a^2) sigma w_k, a = exp(-dt/tau), stationary std sigma.
Body rates stay white (gyro-like) in both cases.
The output dataclass uses the field names of fcsitl.control.types.StateEstimate so that the
service converts it field for field (sim never imports fcsitl).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from pydantic import Field

from sim.config_io import StrictModel
from sim.types import Quat, TruthState, Vec3


class NavigatorNoise(StrictModel):
    """Per-axis white-noise standard deviations of the navigation estimate."""

    position_m: float = Field(default=0.0, ge=0.0, le=100.0)
    velocity_m_s: float = Field(default=0.0, ge=0.0, le=100.0)
    attitude_rad: float = Field(default=0.0, ge=0.0, le=1.0)
    angular_velocity_rad_s: float = Field(default=0.0, ge=0.0, le=10.0)
    correlation_time_s: float = Field(default=0.0, ge=0.0, le=100.0)  # 0 = white


class NavigationEstimate(NamedTuple):
    """Navigation output (NED/FRD, SI). Same field names as fcsitl StateEstimate."""

    t_s: float
    position_ned_m: Vec3
    velocity_ned_m_s: Vec3
    quaternion_wxyz: Quat
    angular_velocity_frd_rad_s: Vec3


def _perturb(q: Quat, dx: float, dy: float, dz: float) -> Quat:
    """q (x) exp((dx, dy, dz)/2), renormalised."""
    angle = math.sqrt(dx * dx + dy * dy + dz * dz)
    if angle == 0.0:
        return q
    s = math.sin(0.5 * angle) / angle
    bw, bx, by, bz = math.cos(0.5 * angle), dx * s, dy * s, dz * s
    w, x, y, z = q
    r = (
        w * bw - x * bx - y * by - z * bz,
        w * bx + x * bw + y * bz - z * by,
        w * by - x * bz + y * bw + z * bx,
        w * bz + x * by - y * bx + z * bw,
    )
    rw, rx, ry, rz = r
    n = math.sqrt(rw * rw + rx * rx + ry * ry + rz * rz)
    return (rw / n, rx / n, ry / n, rz / n)


class NoisyTruthNavigator:
    """Truth plus configurable white noise; all zero noise returns truth exactly."""

    def __init__(self, noise: NavigatorNoise, rng: np.random.Generator) -> None:
        self.noise = noise
        self._rng = rng
        self._sigmas = np.repeat(
            [noise.position_m, noise.velocity_m_s, noise.attitude_rad, noise.angular_velocity_rad_s], 3
        )
        self._noisy = bool(np.any(self._sigmas > 0.0))
        self._pool: list[float] = []
        self._pool_index = 0
        self._state = [0.0] * 9
        self._t_prev: float | None = None
        self._gm_dt = math.nan
        self._gm_ab = (0.0, 0.0)

    def estimate(self, truth: TruthState) -> NavigationEstimate:
        """The estimate for one truth sample."""
        if not self._noisy:
            return NavigationEstimate(
                truth.t_s,
                truth.position_ned_m,
                truth.velocity_ned_m_s,
                truth.quaternion_wxyz,
                truth.angular_velocity_frd_rad_s,
            )
        if self._pool_index + 12 > len(self._pool):  # one generator call per 256 estimates
            self._pool = (np.tile(self._sigmas, 256) * self._rng.standard_normal(12 * 256)).tolist()
            self._pool_index = 0
        i = self._pool_index
        self._pool_index = i + 12
        n = self._pool[i:i + 12]
        tau = self.noise.correlation_time_s
        if tau > 0.0:  # Gauss-Markov on position, velocity and attitude (first 9 components)
            dt = truth.t_s - self._t_prev if self._t_prev is not None else tau
            self._t_prev = truth.t_s
            if dt != self._gm_dt:  # the factors of the last interval, kept while dt repeats
                a = math.exp(-max(dt, 0.0) / tau)
                self._gm_dt, self._gm_ab = dt, (a, math.sqrt(1.0 - a * a))
            a, b = self._gm_ab
            state = self._state
            state = self._state = [a * x + b * w for x, w in zip(state, n)]
            n = state + n[9:]
        p, v, w = truth.position_ned_m, truth.velocity_ned_m_s, truth.angular_velocity_frd_rad_s
        return NavigationEstimate(
            truth.t_s,
            (p[0] + n[0], p[1] + n[1], p[2] + n[2]),
            (v[0] + n[3], v[1] + n[4], v[2] + n[5]),
            _perturb(truth.quaternion_wxyz, n[6], n[7], n[8]),
            (w[0] + n[9], w[1] + n[10], w[2] + n[11]),
        )
