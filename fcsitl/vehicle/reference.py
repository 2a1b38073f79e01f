"""Smooth, speed- and acceleration-limited reference toward a target point (auto modes).

Horizontal motion (north, east) is one 2-D vector problem so paths stay straight; vertical
motion is separate with its own up/down speed limits (NED: up is -z). Each step the desired
velocity points at the target with speed min(v_max, ~sqrt(2 a d)) (the fastest speed that
can still stop within the remaining distance d), and the reference velocity moves toward it by at
most a*dt. This gives a trapezoidal speed profile with position, velocity and acceleration
feed-forward. Plain float arithmetic: a step costs a few microseconds.
"""

from __future__ import annotations

import math

Vec3 = tuple[float, float, float]


def _desired_speed(
    distance_m: float, speed_toward_m_s: float, speed_max_m_s: float, acc_m_s2: float, dt_s: float
) -> float:
    """Next-step speed toward a target `distance_m` away that can still stop there (m/s).

    With trapezoidal steps, after moving (v + v_next) dt/2 the vehicle must still be able to
    brake from v_next at acc: v_next^2/(2 acc) + v_next dt/2 <= remaining distance; solved for
    v_next (the discrete form of sqrt(2 acc d)).
    """
    remaining_m = distance_m - 0.5 * speed_toward_m_s * dt_s
    if remaining_m <= 0.0:
        return 0.0
    braking = acc_m_s2 * (math.sqrt(dt_s * dt_s + 2.0 * remaining_m / acc_m_s2) - dt_s)
    return min(speed_max_m_s, braking)


class SmoothReference:
    """Reference state (position, velocity, acceleration in NED) driven toward a target."""

    __slots__ = ("position_ned_m", "velocity_ned_m_s", "acceleration_ned_m_s2", "target_ned_m")

    def __init__(self, position_ned_m: Vec3, velocity_ned_m_s: Vec3 = (0.0, 0.0, 0.0)) -> None:
        self.position_ned_m: Vec3 = position_ned_m
        self.velocity_ned_m_s: Vec3 = velocity_ned_m_s
        self.acceleration_ned_m_s2: Vec3 = (0.0, 0.0, 0.0)
        self.target_ned_m: Vec3 = position_ned_m

    def step(
        self,
        dt_s: float,
        xy_speed_max_m_s: float,
        z_speed_up_max_m_s: float,
        z_speed_down_max_m_s: float,
        xy_acc_max_m_s2: float,
        z_acc_max_m_s2: float,
    ) -> None:
        """Advance the reference by `dt_s` (s) under the given limits (all > 0)."""
        px, py, pz = self.position_ned_m
        vx, vy, vz = self.velocity_ned_m_s
        tx, ty, tz = self.target_ned_m
        # horizontal: 2-D
        ex, ey = tx - px, ty - py
        dist = math.hypot(ex, ey)
        if dist > 1e-9:
            toward = (vx * ex + vy * ey) / dist
            speed = _desired_speed(dist, toward, xy_speed_max_m_s, xy_acc_max_m_s2, dt_s)
            wx, wy = ex / dist * speed, ey / dist * speed
        else:
            wx = wy = 0.0
        dvx, dvy = wx - vx, wy - vy
        dv = math.hypot(dvx, dvy)
        dv_max = xy_acc_max_m_s2 * dt_s
        if dv > dv_max:
            dvx, dvy = dvx * dv_max / dv, dvy * dv_max / dv
        # vertical: 1-D with separate up (-z) and down (+z) limits
        ez = tz - pz
        z_speed_max = z_speed_down_max_m_s if ez > 0.0 else z_speed_up_max_m_s
        toward_z = vz if ez >= 0.0 else -vz
        wz = math.copysign(
            _desired_speed(abs(ez), toward_z, z_speed_max, z_acc_max_m_s2, dt_s), ez
        )
        dvz = max(-z_acc_max_m_s2 * dt_s, min(z_acc_max_m_s2 * dt_s, wz - vz))
        nvx, nvy, nvz = vx + dvx, vy + dvy, vz + dvz
        npx, npy, npz = (
            px + 0.5 * (vx + nvx) * dt_s,
            py + 0.5 * (vy + nvy) * dt_s,
            pz + 0.5 * (vz + nvz) * dt_s,
        )
        self.position_ned_m = (npx, npy, npz)
        self.velocity_ned_m_s = (nvx, nvy, nvz)
        self.acceleration_ned_m_s2 = (dvx / dt_s, dvy / dt_s, dvz / dt_s)

    def at_target(self, tolerance_m: float = 0.01, speed_tolerance_m_s: float = 0.05) -> bool:
        """True when the reference is within `tolerance_m` of the target and nearly at rest."""
        px, py, pz = self.position_ned_m
        tx, ty, tz = self.target_ned_m
        vx, vy, vz = self.velocity_ned_m_s
        return (
            math.hypot(px - tx, py - ty, pz - tz) <= tolerance_m
            and math.hypot(vx, vy, vz) <= speed_tolerance_m_s
        )


def stopping_point(
    position_ned_m: Vec3, velocity_ned_m_s: Vec3, xy_acc_m_s2: float, z_acc_m_s2: float
) -> Vec3:
    """Where a vehicle at `position_ned_m` moving at `velocity_ned_m_s` stops under the limits."""
    vx, vy, vz = velocity_ned_m_s
    vxy = math.hypot(vx, vy)
    k_xy = vxy / (2.0 * xy_acc_m_s2)
    return (
        position_ned_m[0] + vx * k_xy,
        position_ned_m[1] + vy * k_xy,
        position_ned_m[2] + vz * abs(vz) / (2.0 * z_acc_m_s2),
    )
