"""Typed messages crossing the plant boundary (DESIGN.md seam 1).

Frames: world NED, body FRD. Quaternions are (w, x, y, z) and rotate body FRD vectors into
world NED (v_ned = R(q) v_frd). SI units; the unit and frame are part of every field name.
Vectors are plain tuples of floats so that they are cheap to build in the per-step loop.
"""

from __future__ import annotations

from typing import NamedTuple

Vec3 = tuple[float, float, float]
Quat = tuple[float, float, float, float]


class MotorCommand(NamedTuple):
    """Per-motor command, PX4 motor order (see sim/README.md).

    normalised: 0..1 per motor; the rotor-speed setpoint is w_max*sqrt(u), so the steady-state
    thrust is linear in u (u = thrust / max thrust). Values outside 0..1 are clipped by the
    plant; NaN means "motor stopped" (PX4: NaN maps to disarmed).
    """

    normalised: tuple[float, float, float, float]


class WrenchCommand(NamedTuple):
    """Idealised actuation: total thrust along body -z (N, >= 0) and body torques (N m, FRD).

    Used by paper set-ups whose model takes thrust and torques directly (seed 001). Motor
    faults do not apply in this actuation mode.
    """

    thrust_N: float
    torque_frd_Nm: Vec3


PlantCommand = MotorCommand | WrenchCommand


class TruthState(NamedTuple):
    """Plant ground truth. Read only by telemetry, logs, metrics and tests, never by laws."""

    t_s: float
    position_ned_m: Vec3
    velocity_ned_m_s: Vec3
    quaternion_wxyz: Quat
    angular_velocity_frd_rad_s: Vec3
    acceleration_ned_m_s2: Vec3
    rotor_speed_rad_s: tuple[float, float, float, float]
    motor_thrust_N: tuple[float, float, float, float]
    thrust_N: float
    torque_frd_Nm: Vec3
    disturbance_force_ned_N: Vec3
    disturbance_torque_frd_Nm: Vec3
    wind_ned_m_s: Vec3
    on_ground: bool
    last_touchdown_speed_m_s: float
