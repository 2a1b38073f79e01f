"""Actuator stages: thrust + body torques -> plant command + the wrench actually applied.

`QuadXAllocator` (motor actuation). Motor i at (x_i, y_i) FRD with thrust T_i along body -z
and spin sign c_i (VehicleModel docstring): the wrench is r x F with F = (0, 0, -T_i):
    T     = sum T_i
    tau_x = -sum y_i*T_i,   tau_y = sum x_i*T_i,   tau_z = sum c_i*k_m*T_i
(nptsm.md section 7 allocation, with the NED/FRD signs). Priorities under saturation
(each motor in [0, T_max]), as PX4's multicopter allocation without airmode: roll/pitch
first, the collective thrust (clamped to [0, n*T_max]) lowered, never raised, to make room for
their differential at the top; what still does not fit scales roll/pitch down together; yaw
last (scaled down first, to what the remaining headroom allows). The applied wrench is
recomputed from the clamped motor thrusts. The command is normalised u_i = T_i / T_max.

`IdealisedActuation`: thrust and torques applied directly (seed 001 set-up), clamped to the
VehicleModel limits; returns a WrenchCommand.
"""

from __future__ import annotations

import numpy as np

from fcsitl.control.base import VehicleModel
from fcsitl.control.types import AppliedWrench
from sim.types import MotorCommand, PlantCommand, WrenchCommand


def _clamp(value: float, upper: float) -> float:
    """value clamped to [0, upper]."""
    return 0.0 if value < 0.0 else (upper if value > upper else value)


def _largest_fraction(base: tuple[float, ...], delta: tuple[float, ...], upper: float) -> float:
    """Largest f in [0, 1] with base_i + f*delta_i in [0, upper] for all i (base in range)."""
    frac = 1.0
    for b, d in zip(base, delta):
        total = b + d
        if total > upper:
            f = (upper - b) / d
        elif total < 0.0:
            f = -b / d
        else:
            continue
        if f < frac:
            frac = f
    return frac if frac > 0.0 else 0.0


class QuadXAllocator:
    """`apply(thrust_N, tau_x, tau_y, tau_z) -> (MotorCommand, AppliedWrench)`."""

    __slots__ = ("_mix", "_rows", "_collective", "_t_max", "_n")

    def __init__(self, model: VehicleModel) -> None:
        n = len(model.motor_position_frd_m)
        if n != 4 or len(model.motor_spin) != 4:
            raise ValueError("QuadXAllocator needs exactly 4 motors")
        km = model.yaw_moment_per_thrust_m
        mix = np.array(
            [
                [1.0] * 4,
                [-y for (_, y) in model.motor_position_frd_m],
                [x for (x, _) in model.motor_position_frd_m],
                [c * km for c in model.motor_spin],
            ]
        )
        inv = np.linalg.inv(mix)
        self._n = n
        self._t_max = model.motor_thrust_max_N
        self._mix = tuple(tuple(float(v) for v in row) for row in mix)
        # per motor: (collective, roll, pitch, yaw) columns of the inverse mix
        self._rows = tuple(tuple(float(v) for v in inv[i, :]) for i in range(4))
        self._collective = tuple(row[0] for row in self._rows)  # each motor's share of the thrust

    def motor_thrusts(
        self, thrust_N: float, tau_x: float, tau_y: float, tau_z: float
    ) -> tuple[float, float, float, float]:
        """Prioritised motor thrusts (N), each in [0, T_max]."""
        t_max = self._t_max
        thrust = 0.0 if thrust_N < 0.0 else min(thrust_N, self._n * t_max)
        (c0, a0, b0, y0), (c1, a1, b1, y1), (c2, a2, b2, y2), (c3, a3, b3, y3) = self._rows
        # each motor: collective share + roll/pitch differential + yaw differential
        m0 = c0 * thrust + (a0 * tau_x + b0 * tau_y) + y0 * tau_z
        m1 = c1 * thrust + (a1 * tau_x + b1 * tau_y) + y1 * tau_z
        m2 = c2 * thrust + (a2 * tau_x + b2 * tau_y) + y2 * tau_z
        m3 = c3 * thrust + (a3 * tau_x + b3 * tau_y) + y3 * tau_z
        if (0.0 <= m0 <= t_max and 0.0 <= m1 <= t_max
                and 0.0 <= m2 <= t_max and 0.0 <= m3 <= t_max):
            return m0, m1, m2, m3
        diff = (a0 * tau_x + b0 * tau_y, a1 * tau_x + b1 * tau_y,
                a2 * tau_x + b2 * tau_y, a3 * tau_x + b3 * tau_y)
        thrust = self._thrust_with_room(thrust, diff)
        base = (c0 * thrust, c1 * thrust, c2 * thrust, c3 * thrust)
        alpha = _largest_fraction(base, diff, t_max)
        rp = (base[0] + alpha * diff[0], base[1] + alpha * diff[1],
              base[2] + alpha * diff[2], base[3] + alpha * diff[3])
        yaw = (y0 * tau_z, y1 * tau_z, y2 * tau_z, y3 * tau_z)
        beta = _largest_fraction(rp, yaw, t_max)
        return (
            _clamp(rp[0] + beta * yaw[0], t_max), _clamp(rp[1] + beta * yaw[1], t_max),
            _clamp(rp[2] + beta * yaw[2], t_max), _clamp(rp[3] + beta * yaw[3], t_max),
        )

    def _thrust_with_room(self, thrust_N: float, diff: tuple[float, ...]) -> float:
        """Collective thrust (N) lowered, never raised, so that the roll/pitch differential
        `diff` (N per motor) fits below T_max; when it cannot fit at any collective, lowered to
        the collective that centres it (where the most of it fits)."""
        t_max = self._t_max
        high = min((t_max - d) / c for c, d in zip(self._collective, diff))  # top motor at T_max
        low = max(-d / c for c, d in zip(self._collective, diff))  # bottom motor at 0
        fit = high if low <= high else 0.5 * (low + high)
        return thrust_N if thrust_N <= fit else max(fit, 0.0)

    def wrench(self, motor_thrust_N: tuple[float, float, float, float]) -> AppliedWrench:
        """Thrust and torques produced by the given motor thrusts."""
        t0, t1, t2, t3 = motor_thrust_N
        r0, r1, r2, r3 = self._mix
        return AppliedWrench(  # positional: thrust_N, torque_frd_Nm
            t0 + t1 + t2 + t3,
            (
                r1[0] * t0 + r1[1] * t1 + r1[2] * t2 + r1[3] * t3,
                r2[0] * t0 + r2[1] * t1 + r2[2] * t2 + r2[3] * t3,
                r3[0] * t0 + r3[1] * t1 + r3[2] * t2 + r3[3] * t3,
            ),
        )

    def apply(
        self, thrust_N: float, tau_x: float, tau_y: float, tau_z: float
    ) -> tuple[PlantCommand, AppliedWrench]:
        """-> (MotorCommand normalised u_i = T_i/T_max, AppliedWrench from the clamped T_i)."""
        t = self.motor_thrusts(thrust_N, tau_x, tau_y, tau_z)
        inv = 1.0 / self._t_max
        command = MotorCommand((t[0] * inv, t[1] * inv, t[2] * inv, t[3] * inv))  # normalised
        return command, self.wrench(t)


class IdealisedActuation:
    """Clamp thrust to [thrust_min, thrust_max] and |tau_i| to torque_max_i -> WrenchCommand."""

    __slots__ = ("_t_min", "_t_max", "_tau_max")

    def __init__(self, model: VehicleModel) -> None:
        self._t_min = model.thrust_min_N
        self._t_max = model.thrust_max_N
        self._tau_max = model.torque_max_frd_Nm

    def apply(
        self, thrust_N: float, tau_x: float, tau_y: float, tau_z: float
    ) -> tuple[PlantCommand, AppliedWrench]:
        """-> (WrenchCommand, AppliedWrench) with the clamped values (identical)."""
        lx, ly, lz = self._tau_max
        thrust = min(max(thrust_N, self._t_min), self._t_max)
        torque = (min(max(tau_x, -lx), lx), min(max(tau_y, -ly), ly), min(max(tau_z, -lz), lz))
        return (
            WrenchCommand(thrust_N=thrust, torque_frd_Nm=torque),
            AppliedWrench(thrust_N=thrust, torque_frd_Nm=torque),
        )


ActuatorStage = QuadXAllocator | IdealisedActuation


def actuator_for(model: VehicleModel) -> ActuatorStage:
    """The actuator stage the model asks for (idealised_actuation flag)."""
    return IdealisedActuation(model) if model.idealised_actuation else QuadXAllocator(model)
