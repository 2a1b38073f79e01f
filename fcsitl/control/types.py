"""Typed messages between the flight controller's parts (DESIGN.md seam 2).

World NED, body FRD, SI units, radians. NaN in a setpoint field means "not commanded" (the
PX4 trajectory_setpoint convention); NaN never appears in an estimate or a command.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import NamedTuple

Vec3 = tuple[float, float, float]
Quat = tuple[float, float, float, float]

NAN = float("nan")
NAN3: Vec3 = (NAN, NAN, NAN)


class StateEstimate(NamedTuple):
    """What the controller knows of the vehicle (never plant truth itself)."""

    t_s: float
    position_ned_m: Vec3
    velocity_ned_m_s: Vec3
    quaternion_wxyz: Quat
    angular_velocity_frd_rad_s: Vec3


def estimate_finite(e: StateEstimate) -> bool:
    """True when every field of the estimate is finite (a sum of finite floats is finite,
    NaN and Inf propagate through it)."""
    return math.isfinite(
        e.t_s + sum(e.position_ned_m) + sum(e.velocity_ned_m_s) + sum(e.quaternion_wxyz)
        + sum(e.angular_velocity_frd_rad_s)
    )


class TrajectorySetpoint(NamedTuple):
    """Position-loop reference (PX4 trajectory_setpoint semantics).

    NaN position components are not controlled (velocity control on that axis); NaN
    velocity/acceleration are feed-forward zero. yaw_rad NaN holds the current heading.
    """

    t_s: float
    position_ned_m: Vec3 = NAN3
    velocity_ned_m_s: Vec3 = NAN3
    acceleration_ned_m_s2: Vec3 = NAN3
    yaw_rad: float = NAN
    yaw_rate_rad_s: float = NAN


class AttitudeCommand(NamedTuple):
    """Output of a position law, input of an attitude law.

    Euler angles are ZYX (yaw, pitch, roll) of body FRD relative to NED. The rates and
    accelerations are the reference derivatives when the position law knows them (else 0).
    """

    thrust_N: float
    roll_rad: float
    pitch_rad: float
    yaw_rad: float
    euler_rate_rad_s: Vec3 = (0.0, 0.0, 0.0)
    euler_acceleration_rad_s2: Vec3 = (0.0, 0.0, 0.0)


class AppliedWrench(NamedTuple):
    """The thrust and body torques actually applied after allocation and saturation.

    Observers are fed this (nptsm.md section 9.4), not what the laws asked for.
    """

    thrust_N: float
    torque_frd_Nm: Vec3


@dataclass(frozen=True, slots=True)
class ControllerInternals:
    """Signals published for telemetry and benchmarks (names are stable keys).

    disturbance_estimate: lumped disturbance estimates per channel, in the channel's
    acceleration units (x, y, z in m/s^2 NED; roll, pitch, yaw in rad/s^2).
    sliding: sliding variables per channel. Channels a law does not have are absent.
    """

    disturbance_estimate: dict[str, float] = field(default_factory=dict)
    sliding: dict[str, float] = field(default_factory=dict)
    extra: dict[str, float] = field(default_factory=dict)


def feed_forward(value: float) -> float:
    """A TrajectorySetpoint feed-forward term: NaN (not commanded), or any non-finite value, is 0."""
    return value if math.isfinite(value) else 0.0
