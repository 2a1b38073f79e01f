"""External disturbances and wind as data, evaluated at explicit times.

Disturbance channels (one profile per axis, sim/profiles.py; an absent axis is 0):
    force_ned_N                       world force, N
    acceleration_ned_m_s2             world acceleration, m/s^2 (applied as m a)
    torque_frd_Nm                     body torque, N m
    angular_acceleration_frd_rad_s2   body angular acceleration, rad/s^2 (applied as J alpha)
Several disturbances add up. Seed 001's d1..d3 are accelerations on x'', y'', z'' and
d4..d6 angular accelerations; configs/scenarios/paper1-helix.toml carries them with the
frame conversion written next to them (docs/scenario-format.md).

Actuator disturbances (`ActuatorDisturbance`, seed 003 eq. 10 "0.3 sin t added to the
actuator dynamics") enter the first-order actuator dynamics of the wrench the rotors produce,
xi3' = -xi3 / tau + B v + d(t), with tau the airframe's motor time constant: the plant keeps
the disturbance part w_d of the wrench as its own state,
    w_d' = -w_d / tau + d(t)      thrust (N, along body -z) and body torques (N m, FRD),
solved exactly per step with d held (zero-order hold), and adds the mean of w_d over the
step to the rotors' wrench. Profiles are rates: N/s for thrust, N m/s for torques.

Wind = constant NED vector + turbulence. Turbulence is the first-order (Dryden longitudinal
form) gust filter on each NED axis, driven by seeded white noise and discretised exactly:
    g_{k+1} = a g_k + sigma sqrt(1 - a^2) n_k,   a = exp(-dt V / L),  n_k ~ N(0, 1)
i.e. a stationary Gauss-Markov process with standard deviation sigma (m/s) and correlation
time L / V (length scale L over reference airspeed V; MIL-F-8785C uses L = h and sigma from
W20 at low altitude). Dryden's lateral/vertical second-order shaping is not modelled.
"""

from __future__ import annotations

from collections.abc import Callable

import math
from typing import Annotated, Literal

import numpy as np
from pydantic import Field

from sim.config_io import StrictModel
from sim.profiles import Profile

Sigma = Annotated[float, Field(ge=0.0, le=50.0)]


class Disturbance(StrictModel):
    """One disturbance: a channel and a profile per axis (x, y, z of the channel's frame)."""

    channel: Literal[
        "force_ned_N",
        "acceleration_ned_m_s2",
        "torque_frd_Nm",
        "angular_acceleration_frd_rad_s2",
    ]
    x: Profile | None = None
    y: Profile | None = None
    z: Profile | None = None


class ActuatorDisturbance(StrictModel):
    """A disturbance rate entering the actuator dynamics (module docstring): thrust in N/s,
    x, y, z body torques in N m/s (FRD); an absent component is 0."""

    thrust: Profile | None = None
    x: Profile | None = None
    y: Profile | None = None
    z: Profile | None = None


class ActuatorDisturbanceState:
    """The disturbance part of the actuator wrench, w_d' = -w_d / tau + d(t) (module docstring).

    `step(t_s)` advances one dt_s with d(t_s) held and returns the mean of w_d over the step,
    (thrust_N, tau_x_Nm, tau_y_Nm, tau_z_Nm): exact for the held input,
        w_d(t + dt) = a w_d + tau (1 - a) d,   mean = tau d + (w_d - tau d) c1,
    a = exp(-dt / tau), c1 = tau / dt (1 - a).
    """

    def __init__(
        self, disturbances: list[ActuatorDisturbance], time_constant_s: float, dt_s: float
    ) -> None:
        if disturbances and not time_constant_s > 0.0:
            raise ValueError("actuator disturbances need a motor time constant > 0")
        self.disturbances = list(disturbances)
        self._tau = time_constant_s
        a = math.exp(-dt_s / time_constant_s) if time_constant_s > 0.0 else 0.0
        self._a = a
        self._c1 = time_constant_s / dt_s * (1.0 - a)
        self._rows = [(d.thrust, d.x, d.y, d.z) for d in self.disturbances]
        self.wrench = (0.0, 0.0, 0.0, 0.0)

    def step(self, t_s: float) -> tuple[float, float, float, float]:
        """Advance one step from t_s; -> mean disturbance wrench over it."""
        rates = [0.0, 0.0, 0.0, 0.0]
        for row in self._rows:
            for i, profile in enumerate(row):
                if profile is not None:
                    rates[i] += profile.value_at(t_s)
        tau, a, c1 = self._tau, self._a, self._c1
        mean = []
        new = []
        for w, d in zip(self.wrench, rates):
            steady = tau * d
            mean.append(steady + (w - steady) * c1)
            new.append(steady + (w - steady) * a)
        self.wrench = (new[0], new[1], new[2], new[3])
        return mean[0], mean[1], mean[2], mean[3]


class Turbulence(StrictModel):
    """Gust model parameters (module docstring)."""

    sigma_ned_m_s: tuple[Sigma, Sigma, Sigma] = (0.0, 0.0, 0.0)
    length_scale_m: float = Field(default=30.0, gt=0.0, le=1.0e4)
    reference_speed_m_s: float = Field(default=5.0, gt=0.0, le=100.0)


class Wind(StrictModel):
    """Constant wind (NED, m/s: the velocity of the air) plus optional turbulence."""

    constant_ned_m_s: tuple[float, float, float] = (0.0, 0.0, 0.0)
    turbulence: Turbulence | None = None


def _evaluator(profile) -> Callable[[float], float]:
    """The cheapest callable giving profile.value_at(t): a sinusoid's bound evaluator."""
    evaluator = getattr(profile, "evaluator", None)
    return evaluator() if evaluator is not None else profile.value_at


class DisturbanceField:
    """Sum of disturbances, as world force (N) and body torque (N m) at time t."""

    def __init__(self, disturbances: list[Disturbance], mass_kg: float, inertia: np.ndarray) -> None:
        self._mass_kg = mass_kg
        self._inertia = inertia
        self.disturbances: list[Disturbance] = []
        self._terms: tuple[tuple[int, float, Callable[[float], float]], ...] = ()  # (axis, scale, f)
        self.set(disturbances)

    def set(self, disturbances: list[Disturbance]) -> None:
        """Replace the disturbances (run-time change)."""
        self.disturbances = list(disturbances)
        force: list[list[tuple[float, Callable[[float], float]]]] = [[], [], []]
        torque: list[list[tuple[float, Callable[[float], float]]]] = [[], [], []]
        inertia = tuple(tuple(float(v) for v in row) for row in self._inertia)
        for d in self.disturbances:
            axes = (d.x, d.y, d.z)
            if d.channel in ("force_ned_N", "acceleration_ned_m_s2"):
                scale = 1.0 if d.channel == "force_ned_N" else self._mass_kg
                for terms, axis in zip(force, axes):
                    if axis is not None:
                        terms.append((scale, _evaluator(axis)))
            elif d.channel == "torque_frd_Nm":
                for terms, axis in zip(torque, axes):
                    if axis is not None:
                        terms.append((1.0, _evaluator(axis)))
            else:  # angular acceleration (rad/s^2, FRD): torque = I a, column by column
                for column, axis in enumerate(axes):
                    if axis is not None:
                        for row in range(3):
                            torque[row].append((inertia[row][column], _evaluator(axis)))
        self._terms = tuple(
            (axis, scale, value_at)
            for axis, terms in enumerate((*force, *torque))
            for scale, value_at in terms
        )

    @property
    def empty(self) -> bool:
        """No disturbance configured."""
        return not self.disturbances

    def evaluate(self, t_s: float) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
        """(force_ned_N, torque_frd_Nm) at t: per axis, the sum of scale x profile(t)."""
        sums = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]  # force x, y, z, then torque x, y, z
        for axis, scale, value_at in self._terms:
            sums[axis] += scale * value_at(t_s)
        fx, fy, fz, tx, ty, tz = sums
        return (fx, fy, fz), (tx, ty, tz)


class GustState:
    """Seeded turbulence per NED axis, advanced once per plant step (module docstring).

    The recursion runs a block of steps at a time over one draw of noise (the same numbers,
    in the same order, as one step at a time); `step()` hands out the block's values.
    """

    _BLOCK = 4096

    def __init__(self, turbulence: Turbulence, dt_s: float, rng: np.random.Generator) -> None:
        self._rng = rng
        a = math.exp(-dt_s * turbulence.reference_speed_m_s / turbulence.length_scale_m)
        self._a = a
        self._gain = tuple(s * math.sqrt(1.0 - a * a) for s in turbulence.sigma_ned_m_s)
        # Start in the stationary distribution so statistics hold from t = 0.
        n = rng.standard_normal(3)
        self.gust_ned_m_s = tuple(float(s * v) for s, v in zip(turbulence.sigma_ned_m_s, n))
        self._block: list[tuple[float, float, float]] = []
        self._index = 0

    def _refill(self) -> None:
        """The next _BLOCK gust values: g <- a g + gain n per axis, from the last value."""
        noise = self._rng.standard_normal((self._BLOCK, 3)).T.tolist()
        a = self._a
        axes = []
        for g, k, column in zip(self.gust_ned_m_s, self._gain, noise):
            values = []
            for n in column:
                g = a * g + k * n
                values.append(g)
            axes.append(values)
        self._block = list(zip(*axes))
        self._index = 0

    def step(self) -> tuple[float, float, float]:
        """Advance one step; returns the gust velocity NED (m/s)."""
        i = self._index
        if i >= len(self._block):
            self._refill()
            i = 0
        self._index = i + 1
        self.gust_ned_m_s = gust = self._block[i]
        return gust
