"""Seed 001's position loop: per-axis reference shaping, state/disturbance estimation, channel
law, then the paper's thrust/attitude extraction (extraction.py).

Per NED axis i (e = r - y, seed 001's error sign):
    reference   r, r', r''  from a CascadeTD on the setpoint position (seed 001), or the
                setpoint's own position/velocity/acceleration (TD absent; NaN -> 0)
    estimation  y', D^      from a LinearESO fed the virtual input this law issued on its last
                update (seed 001's u_i, after the extraction and its limits), or the
                measured velocity and D^ = 0 (observer absent). How the attitude loop
                realises u_i (tilt lag, heading error) is a coupling term, part of D.
    law         a = law.command(e, r' - y', r'')
    force       F_i = (a - D^_i - g*[i == z]) / b0_i          (seed 001's u_i = (1/b0)[...])
Gravity is a known model term for every controller (drift of the z channel, never estimated).
A NaN setpoint position on an axis means velocity control there (e = 0, r' from the setpoint).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from fcsitl.control.heading import YawReference
from fcsitl.control.base import VehicleModel
from fcsitl.control.seed001.eso import LinearESO
from fcsitl.control.seed001.euler import body_z_axis_ned, quaternion_to_euler_rad
from fcsitl.control.seed001.extraction import extract_attitude
from fcsitl.control.seed001.laws import ChannelLaw
from fcsitl.control.seed001.td import CascadeTD
from fcsitl.control.types import (
    feed_forward,
    AppliedWrench,
    AttitudeCommand,
    StateEstimate,
    TrajectorySetpoint,
    Vec3,
)

AXES = ("x", "y", "z")


def issued_force_ned(thrust_N: float, roll_rad: float, pitch_rad: float, yaw_rad: float) -> Vec3:
    """Rotor force (N, NED) of an attitude command: -f (third column of R(phi, theta, psi)),
    i.e. -(u_x, u_y, u_z) of seed 001 for the commanded f_d, phi_d, theta_d, psi_d."""
    cr, sr = math.cos(roll_rad), math.sin(roll_rad)
    cp, sp = math.cos(pitch_rad), math.sin(pitch_rad)
    cy, sy = math.cos(yaw_rad), math.sin(yaw_rad)
    return (
        -thrust_N * (cr * sp * cy + sr * sy),
        -thrust_N * (cr * sp * sy - sr * cy),
        -thrust_N * cr * cp,
    )


class Seed001PositionLaw:
    """PositionLaw of seed 001's controllers (nftsmc-eso, nftsmc, pd-eso, pid)."""

    def __init__(
        self,
        model: VehicleModel,
        laws: Sequence[ChannelLaw],
        b0_per_kg: Sequence[float],
        differentiators: Sequence[CascadeTD | None],
        observers: Sequence[LinearESO | None],
    ) -> None:
        self._model = model
        self._laws = tuple(laws)
        self._b0 = tuple(b0_per_kg)
        self._tds = tuple(differentiators)
        self._esos = tuple(observers)
        self._td_started = [False, False, False]
        self._yaw = YawReference()
        self._disturbance = [0.0, 0.0, 0.0]
        self._sliding: dict[str, float] = {}
        self._reference = [0.0, 0.0, 0.0]
        self._issued: tuple[float, float, float] | None = None

    def reset(self, estimate: StateEstimate) -> None:
        """Start observers on the estimate; the TDs start on the next setpoint."""
        for i, eso in enumerate(self._esos):
            if eso is not None:
                eso.reset(estimate.position_ned_m[i], estimate.velocity_ned_m_s[i], 0.0)
            self._laws[i].reset()
        self._td_started = [False, False, False]
        self._yaw.reset()
        self._disturbance = [0.0, 0.0, 0.0]
        self._sliding = {}
        self._issued = None

    def update(
        self,
        dt_s: float,
        estimate: StateEstimate,
        setpoint: TrajectorySetpoint,
        applied: AppliedWrench,
    ) -> AttitudeCommand:
        """One position-loop step -> thrust (N) and roll/pitch/yaw reference (rad)."""
        model = self._model
        gravity = model.gravity_m_s2
        issued = self._issued
        if issued is None:  # first update: the applied thrust along the measured body axis
            bz = body_z_axis_ned(estimate.quaternion_wxyz)
            thrust = applied.thrust_N
            issued = (-thrust * bz[0], -thrust * bz[1], -thrust * bz[2])
        force = [0.0, 0.0, 0.0]
        for i in range(3):
            y = estimate.position_ned_m[i]
            drift = gravity if i == 2 else 0.0
            eso = self._esos[i]
            if eso is not None:
                eso.update(dt_s, y, issued[i], drift)
                rate, disturbance = eso.z2, eso.z3
            else:
                rate, disturbance = estimate.velocity_ned_m_s[i], 0.0
            ref, ref_rate, ref_accel = self._reference_of(i, dt_s, y, setpoint)
            law = self._laws[i]
            accel = law.command(dt_s, ref - y, ref_rate - rate, ref_accel)
            force[i] = (accel - disturbance - drift) / self._b0[i]
            self._disturbance[i] = disturbance
            self._reference[i] = ref
            sliding = law.sliding_variable()
            if sliding is not None:
                self._sliding[AXES[i]] = sliding
        yaw = self._yaw.update(dt_s, quaternion_to_euler_rad(estimate.quaternion_wxyz)[2], setpoint.yaw_rad, setpoint.yaw_rate_rad_s)
        thrust_cmd, roll, pitch = extract_attitude(
            (force[0], force[1], force[2]),
            yaw,
            model.tilt_max_rad,
            model.thrust_min_N,
            model.thrust_max_N,
        )
        self._issued = issued_force_ned(thrust_cmd, roll, pitch, yaw)
        return AttitudeCommand(thrust_N=thrust_cmd, roll_rad=roll, pitch_rad=pitch, yaw_rad=yaw)

    def _reference_of(
        self, i: int, dt_s: float, y: float, setpoint: TrajectorySetpoint
    ) -> tuple[float, float, float]:
        """(r, r', r'') of axis i: TD output, raw setpoint, or velocity-only (NaN position)."""
        target = setpoint.position_ned_m[i]
        rate = feed_forward(setpoint.velocity_ned_m_s[i])
        accel = feed_forward(setpoint.acceleration_ned_m_s2[i])
        if not math.isfinite(target):
            self._td_started[i] = False
            return y, rate, accel
        td = self._tds[i]
        if td is None:
            return target, rate, accel
        if not self._td_started[i]:
            td.reset(target, rate, accel)
            self._td_started[i] = True
        return td.update(dt_s, target)

    def internals(self) -> dict[str, dict[str, float]]:
        """Disturbance estimates (m/s^2 NED, gravity excluded), sliding variables, references."""
        return {
            "disturbance_estimate": {AXES[i]: self._disturbance[i] for i in range(3)},
            "sliding": dict(self._sliding),
            "extra": {f"reference_{AXES[i]}_m": self._reference[i] for i in range(3)},
        }
