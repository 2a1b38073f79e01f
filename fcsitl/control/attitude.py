"""Sliding-mode attitude law (inner loop): AttitudeCommand -> body torques (N m, FRD).

Channels roll, pitch, yaw are `SlidingModeChannel`s with b = 1/I_axis on the small-angle
Euler model of nptsm.md section 7, written on body rates:
    p' = ((Iy - Iz)/Ix) q r + tau_x/Ix + D_roll     (pitch, yaw analogous)
so F_v is the gyroscopic term and the observer runs on the measured body rate. The angle
error is the ZYX Euler error (yaw wrapped to (-pi, pi]); the rate error is the body rate minus
the reference Euler rates mapped to body rates at the current attitude
    p_d = phi_d' - sin(theta) psi_d',  q_d = cos(phi) theta_d' + sin(phi) cos(theta) psi_d',
    r_d = -sin(phi) theta_d' + cos(phi) cos(theta) psi_d'
(the reference accelerations are mapped the same way). By default the reference (angle, rate,
acceleration) is the state of a second-order filtered differentiator of the commanded angles
(nptsm.md 9.8), so the three are consistent (a raw angle step with a filtered rate would count
the step twice); with `use_command_rates` the reference is the command itself with
AttitudeCommand.euler_rate/euler_acceleration.
"""

from __future__ import annotations

import math

from fcsitl.control.channel_laws import SlidingModeChannel, observers_predefined_time_s
from fcsitl.control.heading import wrap_pi
from fcsitl.control.types import AppliedWrench, AttitudeCommand, StateEstimate, Vec3


def euler_zyx(q: tuple[float, float, float, float]) -> tuple[float, float, float]:
    """(roll, pitch, yaw) in rad of a (w, x, y, z) quaternion rotating FRD into NED."""
    w, x, y, z = q
    roll = math.atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
    sp = 2.0 * (w * y - z * x)
    pitch = math.asin(1.0 if sp > 1.0 else (-1.0 if sp < -1.0 else sp))
    yaw = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    return roll, pitch, yaw


class ReferenceDifferentiator:
    """Second-order filter x'' = w^2 (r - x) - 2 zeta w x' (semi-implicit Euler).

    Outputs the filtered rate x' and acceleration x'' of the reference r; `angle_wrap` filters
    the wrapped difference so that a yaw reference crossing +-pi gives no spike.
    """

    __slots__ = ("omega", "zeta", "angle_wrap", "x", "xd", "xdd")

    def __init__(self, omega_rad_s: float, zeta: float, angle_wrap: bool) -> None:
        self.omega = omega_rad_s
        self.zeta = zeta
        self.angle_wrap = angle_wrap
        self.x = 0.0
        self.xd = 0.0
        self.xdd = 0.0

    def reset(self, value: float) -> None:
        """Start at rest at value."""
        self.x, self.xd, self.xdd = value, 0.0, 0.0

    def update(self, dt_s: float, reference: float) -> tuple[float, float]:
        """-> (rate, acceleration) of the filtered reference."""
        diff = reference - self.x
        if self.angle_wrap:
            diff = wrap_pi(diff)
        w = self.omega
        self.xdd = w * w * diff - 2.0 * self.zeta * w * self.xd
        self.xd += dt_s * self.xdd
        x = self.x + dt_s * self.xd
        self.x = wrap_pi(x) if self.angle_wrap else x
        return self.xd, self.xdd


class SlidingModeAttitudeLaw:
    """AttitudeLaw (base.py) built from three channel laws."""

    def __init__(
        self,
        channels: tuple[SlidingModeChannel, SlidingModeChannel, SlidingModeChannel],
        inertia_diag_kg_m2: Vec3,
        differentiators: tuple[ReferenceDifferentiator, ...],
        use_command_rates: bool,
    ) -> None:
        self.channels = channels
        ix, iy, iz = inertia_diag_kg_m2
        self._gyro = ((iy - iz) / ix, (iz - ix) / iy, (ix - iy) / iz)
        self.differentiators = differentiators
        self.use_command_rates = use_command_rates

    @property
    def observer_predefined_time_s(self) -> float | None:
        """The PTDO predefined time T0 of this loop (s), None without observers."""
        return observers_predefined_time_s(self.channels)

    def reset(self, estimate: StateEstimate) -> None:
        """Re-arm observers at the measured body rates, differentiators at the attitude."""
        for channel, rate in zip(self.channels, estimate.angular_velocity_frd_rad_s):
            channel.reset(rate)
        for diff, angle in zip(self.differentiators, euler_zyx(estimate.quaternion_wxyz)):
            diff.reset(angle)

    def update(
        self,
        dt_s: float,
        estimate: StateEstimate,
        command: AttitudeCommand,
        applied: AppliedWrench,
    ) -> Vec3:
        """One attitude-loop step of dt_s seconds -> (tau_x, tau_y, tau_z) N m FRD."""
        roll, pitch, yaw = euler_zyx(estimate.quaternion_wxyz)
        p, q, r = estimate.angular_velocity_frd_rad_s
        if self.use_command_rates:
            ref = (command.roll_rad, command.pitch_rad, command.yaw_rad)
            dphi, dth, dpsi = command.euler_rate_rad_s
            aphi, ath, apsi = command.euler_acceleration_rad_s2
        else:
            d_roll, d_pitch, d_yaw = self.differentiators
            dphi, aphi = d_roll.update(dt_s, command.roll_rad)
            dth, ath = d_pitch.update(dt_s, command.pitch_rad)
            dpsi, apsi = d_yaw.update(dt_s, command.yaw_rad)
            ref = (d_roll.x, d_pitch.x, d_yaw.x)
        sphi, cphi = math.sin(roll), math.cos(roll)
        sth, cth = math.sin(pitch), math.cos(pitch)
        a_ = sphi * cth
        b_ = cphi * cth
        g_roll, g_pitch, g_yaw = self._gyro
        tau_x, tau_y, tau_z = applied.torque_frd_Nm
        c_roll, c_pitch, c_yaw = self.channels
        return (
            c_roll.update(dt_s, roll - ref[0], p - (dphi - sth * dpsi), p, g_roll * q * r,
                          aphi - sth * apsi, tau_x),
            c_pitch.update(dt_s, pitch - ref[1], q - (cphi * dth + a_ * dpsi), q, g_pitch * p * r,
                           cphi * ath + a_ * apsi, tau_y),
            c_yaw.update(dt_s, wrap_pi(yaw - ref[2]), r - (-sphi * dth + b_ * dpsi), r,
                         g_yaw * p * q, -sphi * ath + b_ * apsi, tau_z),
        )

    def internals(self) -> dict[str, dict[str, float]]:
        """{"disturbance_estimate": {roll, pitch, yaw} (rad/s^2), "sliding": {...}}."""
        cr, cp, cy = self.channels
        out: dict[str, dict[str, float]] = {"sliding": {"roll": cr.s, "pitch": cp.s, "yaw": cy.s}}
        if cr.observer is not None:
            out["disturbance_estimate"] = {"roll": cr.d_hat, "pitch": cp.d_hat, "yaw": cy.d_hat}
        return out
