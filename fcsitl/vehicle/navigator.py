"""Navigator: the position-loop reference for the active mode, one TrajectorySetpoint per tick.

Modes (PX4 multicopter behaviour, simplified):
- HOLD: brake smoothly to the stopping point and stay; or fly to a goto target (DO_REPOSITION)
  at the cruise speed and stay there.
- TAKEOFF: climb vertically at MPC_TKO_SPEED to the takeoff height; `takeoff_complete` is then
  set (the vehicle switches to HOLD, as PX4 does) and HOLD continues the same reference at the
  takeoff target.
- LAND: brake, then descend at MPC_Z_VEL_MAX_DN above MPC_LAND_ALT1, blending down to
  MPC_LAND_SPEED below MPC_LAND_ALT2 (heights above home), until the land detector fires; the
  descent speed ramps under MPC_ACC_DOWN_MAX and MPC_JERK_AUTO.
- RETURN: climb to the return height (RTL_RETURN_ALT, lowered inside the RTL_CONE_ANG cone,
  never below RTL_DESCEND_ALT; no climb if already higher), fly home at the cruise speed,
  descend to RTL_DESCEND_ALT, wait RTL_LAND_DELAY (-1: stay), then land as in LAND.
- OFFBOARD: pass the latest OffboardPositionTarget through, or turn an OffboardAttitudeTarget
  into an AttitudeCommand (thrust = thrust_normalised * VehicleModel.thrust_max_N).
- MISSION: fly the mission executor's current leg (`fly_leg`): GOTO/TAKEOFF/HOLD retarget the
  same continuous reference, LAND and RETURN behave as the modes of that name.
Every auto-mode reference is jerk-limited (MPC_JERK_AUTO, reference.py); stopping points are
where that reference comes to rest.
Positions in m NED (local frame), speeds m/s, heights above home m. Pure: explicit t and dt.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Mapping

from fcsitl.control.base import VehicleModel
from fcsitl.control.types import NAN, AttitudeCommand, StateEstimate, TrajectorySetpoint, Vec3
from fcsitl.vehicle.interface import (
    FlightMode,
    OffboardAttitudeTarget,
    OffboardPositionTarget,
    OffboardTarget,
)
from fcsitl.vehicle.mission import LegKind, MissionLeg
from fcsitl.vehicle.params import param
from fcsitl.vehicle.reference import SmoothReference, ramp_speed, stopping_point
from fcsitl.vehicle.rotations import euler_zyx_rad, yaw_rad

ACCEPT_RADIUS_M = 1.0  # the estimate must be this close for an RTL leg to count as reached


class ReturnPhase(enum.Enum):
    CLIMB = 1
    CRUISE = 2
    DESCEND = 3
    LOITER = 4
    LAND = 5


def _finite_or(value: float, fallback: float) -> float:
    return value if math.isfinite(value) else fallback


class Navigator:
    """Reference generation per mode. `enter` on each mode change, `step` on each tick."""

    def __init__(self, params: Mapping[str, float], home_ned_m: Vec3, model: VehicleModel) -> None:
        self._params = params
        self._home_ned_m = home_ned_m
        self._model = model
        self.mode: FlightMode | None = None
        self.takeoff_complete = False
        self.return_phase = ReturnPhase.CLIMB
        self._ref = SmoothReference((0.0, 0.0, 0.0))
        self._yaw_rad = 0.0
        self._cruise_override_m_s: float | None = None
        self._descent_speed_m_s = 0.0
        self._descent_acc_m_s2 = 0.0
        self._return_down_m = 0.0
        self._loiter_until_s = math.inf
        self._leg_kind = LegKind.HOLD

    # --- commands -----------------------------------------------------------------------------

    @property
    def landing(self) -> bool:
        """True while descending to touchdown (LAND, or the last phase of RETURN)."""
        if self.mode == FlightMode.MISSION:
            return self._leg_kind == LegKind.LAND or (
                self._leg_kind == LegKind.RETURN and self.return_phase == ReturnPhase.LAND
            )
        return self.mode == FlightMode.LAND or (
            self.mode == FlightMode.RETURN and self.return_phase == ReturnPhase.LAND
        )

    @property
    def taking_off(self) -> bool:
        """True while climbing for a takeoff (TAKEOFF mode or a mission takeoff leg)."""
        return self.mode == FlightMode.TAKEOFF or (
            self.mode == FlightMode.MISSION and self._leg_kind == LegKind.TAKEOFF
        )

    @property
    def target_ned_m(self) -> Vec3:
        """Where the reference is heading (m NED)."""
        return self._ref.target_ned_m

    def cruise_speed_m_s(self) -> float:
        """Horizontal speed of auto modes: DO_CHANGE_SPEED override or MPC_XY_CRUISE (m/s)."""
        speed = self._cruise_override_m_s
        if speed is None:
            speed = param(self._params, "MPC_XY_CRUISE")
        return max(0.1, min(speed, param(self._params, "MPC_XY_VEL_MAX")))

    def set_cruise_speed(self, speed_m_s: float | None) -> None:
        """Override the cruise speed (m/s, > 0) or return to MPC_XY_CRUISE (None)."""
        self._cruise_override_m_s = speed_m_s

    def enter(
        self,
        mode: FlightMode,
        estimate: StateEstimate,
        target_ned_m: Vec3 | None = None,
        yaw_rad_: float = NAN,
    ) -> None:
        """Start `mode` from the current estimate. target_ned_m: HOLD goto target or TAKEOFF
        target (m NED); yaw NaN keeps the current heading. HOLD right after a completed TAKEOFF
        continues the takeoff reference (no step in position or velocity) toward the target."""
        after_takeoff = (
            mode == FlightMode.HOLD and self.mode == FlightMode.TAKEOFF and self.takeoff_complete
        )
        self.mode = mode
        self.takeoff_complete = False
        self._leg_kind = LegKind.HOLD
        if after_takeoff:
            self._yaw_rad = _finite_or(yaw_rad_, self._yaw_rad)
            if target_ned_m is not None:
                self._ref.target_ned_m = target_ned_m
            return
        self._yaw_rad = _finite_or(yaw_rad_, yaw_rad(estimate.quaternion_wxyz))
        self._ref = SmoothReference(estimate.position_ned_m, estimate.velocity_ned_m_s)
        stop = stopping_point(
            estimate.position_ned_m,
            estimate.velocity_ned_m_s,
            param(self._params, "MPC_ACC_HOR"),
            self._z_acc(),
            param(self._params, "MPC_JERK_AUTO"),
        )
        self._ref.target_ned_m = stop if target_ned_m is None else target_ned_m
        if mode == FlightMode.LAND:
            self._start_descent(estimate, (stop[0], stop[1]))
        elif mode == FlightMode.RETURN:
            self.return_phase = ReturnPhase.CLIMB
            self._return_down_m = min(
                estimate.position_ned_m[2], self._home_ned_m[2] - self._return_height_m(estimate)
            )
            self._ref.target_ned_m = (stop[0], stop[1], self._return_down_m)

    def goto(self, target_ned_m: Vec3, yaw_rad_: float) -> None:
        """Retarget HOLD to `target_ned_m` (m NED) keeping the reference continuous."""
        self._ref.target_ned_m = target_ned_m
        if math.isfinite(yaw_rad_):
            self._yaw_rad = yaw_rad_

    def fly_leg(self, leg: MissionLeg, estimate: StateEstimate) -> None:
        """MISSION: fly `leg` from here on, keeping the reference continuous."""
        self._leg_kind = leg.kind
        if math.isfinite(leg.yaw_rad):
            self._yaw_rad = leg.yaw_rad
        ref = self._ref
        stop = stopping_point(
            ref.position_ned_m,
            ref.velocity_ned_m_s,
            param(self._params, "MPC_ACC_HOR"),
            self._z_acc(),
            param(self._params, "MPC_JERK_AUTO"),
            ref.acceleration_ned_m_s2,
        )
        if leg.kind == LegKind.HOLD:
            ref.target_ned_m = stop
        elif leg.kind == LegKind.LAND:
            self._start_descent(estimate, (leg.target_ned_m[0], leg.target_ned_m[1]))
        elif leg.kind == LegKind.RETURN:
            self.return_phase = ReturnPhase.CLIMB
            self._return_down_m = min(
                estimate.position_ned_m[2], self._home_ned_m[2] - self._return_height_m(estimate)
            )
            ref.target_ned_m = (stop[0], stop[1], self._return_down_m)
        else:
            ref.target_ned_m = leg.target_ned_m

    # --- per tick -----------------------------------------------------------------------------

    def step(
        self, t_s: float, dt_s: float, estimate: StateEstimate, offboard: OffboardTarget | None
    ) -> TrajectorySetpoint | AttitudeCommand:
        """The reference for this tick (t_s, dt_s in s)."""
        if self.mode == FlightMode.OFFBOARD and offboard is not None:
            return self._offboard(t_s, estimate, offboard)
        if self.mode == FlightMode.LAND:
            return self._descend(t_s, dt_s, estimate)
        if self.mode == FlightMode.RETURN:
            return self._return(t_s, dt_s, estimate)
        if self.mode == FlightMode.MISSION and self._leg_kind == LegKind.LAND:
            return self._descend(t_s, dt_s, estimate)
        if self.mode == FlightMode.MISSION and self._leg_kind == LegKind.RETURN:
            return self._return(t_s, dt_s, estimate)
        up_limit = param(self._params, "MPC_Z_VEL_MAX_UP")
        if self.taking_off:
            up_limit = param(self._params, "MPC_TKO_SPEED")
        self._advance(dt_s, up_limit)
        if self.mode == FlightMode.TAKEOFF and self._ref.at_target():
            alt_error_m = abs(estimate.position_ned_m[2] - self._ref.target_ned_m[2])
            self.takeoff_complete = alt_error_m <= param(self._params, "NAV_MC_ALT_RAD")
        return self._setpoint(t_s)

    def _z_acc(self) -> float:
        return min(param(self._params, "MPC_ACC_UP_MAX"), param(self._params, "MPC_ACC_DOWN_MAX"))

    def _advance(self, dt_s: float, up_limit_m_s: float) -> None:
        self._ref.step(
            dt_s,
            self.cruise_speed_m_s(),
            up_limit_m_s,
            param(self._params, "MPC_Z_VEL_MAX_DN"),
            param(self._params, "MPC_ACC_HOR"),
            self._z_acc(),
            param(self._params, "MPC_JERK_AUTO"),
        )

    def _setpoint(self, t_s: float) -> TrajectorySetpoint:
        ref = self._ref
        return TrajectorySetpoint(
            t_s, ref.position_ned_m, ref.velocity_ned_m_s, ref.acceleration_ned_m_s2, self._yaw_rad
        )

    def _return_height_m(self, estimate: StateEstimate) -> float:
        """RTL climb height above home (m): RTL_RETURN_ALT, limited by the cone."""
        return_alt = param(self._params, "RTL_RETURN_ALT")
        descend_alt = param(self._params, "RTL_DESCEND_ALT")
        cone_deg = param(self._params, "RTL_CONE_ANG")
        if cone_deg <= 0.0:
            return return_alt
        if cone_deg >= 90.0:
            return min(return_alt, descend_alt)
        dn = estimate.position_ned_m[0] - self._home_ned_m[0]
        de = estimate.position_ned_m[1] - self._home_ned_m[1]
        cone_height = math.hypot(dn, de) / math.tan(math.radians(cone_deg))
        return max(min(descend_alt, return_alt), min(return_alt, cone_height))

    def _leg_done(self, estimate: StateEstimate) -> bool:
        tx, ty, tz = self._ref.target_ned_m
        px, py, pz = estimate.position_ned_m
        return self._ref.at_target() and math.hypot(px - tx, py - ty, pz - tz) <= ACCEPT_RADIUS_M

    def _return(self, t_s: float, dt_s: float, estimate: StateEstimate) -> TrajectorySetpoint:
        phase = self.return_phase
        if phase == ReturnPhase.LAND:
            return self._descend(t_s, dt_s, estimate)
        self._advance(dt_s, param(self._params, "MPC_Z_VEL_MAX_UP"))
        hx, hy, hz = self._home_ned_m
        if phase == ReturnPhase.LOITER:
            if t_s >= self._loiter_until_s:
                self.return_phase = ReturnPhase.LAND
                self._start_descent(estimate, (hx, hy))
        elif self._leg_done(estimate):
            if phase == ReturnPhase.CLIMB:
                self.return_phase = ReturnPhase.CRUISE
                self._ref.target_ned_m = (hx, hy, self._return_down_m)
            elif phase == ReturnPhase.CRUISE:
                self.return_phase = ReturnPhase.DESCEND
                descend_down_m = hz - param(self._params, "RTL_DESCEND_ALT")
                self._ref.target_ned_m = (hx, hy, max(self._return_down_m, descend_down_m))
            else:
                delay_s = param(self._params, "RTL_LAND_DELAY")
                self.return_phase = ReturnPhase.LOITER
                self._loiter_until_s = math.inf if delay_s < 0.0 else t_s + delay_s
        return self._setpoint(t_s)

    def _start_descent(self, estimate: StateEstimate, xy_ned_m: tuple[float, float]) -> None:
        self._ref.target_ned_m = (xy_ned_m[0], xy_ned_m[1], self._ref.position_ned_m[2])
        self._descent_speed_m_s = max(0.0, estimate.velocity_ned_m_s[2])
        self._descent_acc_m_s2 = 0.0

    def _descent_speed_target_m_s(self, estimate: StateEstimate) -> float:
        height_m = self._home_ned_m[2] - estimate.position_ned_m[2]
        fast = param(self._params, "MPC_Z_VEL_MAX_DN")
        slow = min(fast, param(self._params, "MPC_LAND_SPEED"))
        alt1 = param(self._params, "MPC_LAND_ALT1")
        alt2 = min(alt1, param(self._params, "MPC_LAND_ALT2"))
        if height_m >= alt1:
            return fast
        if height_m <= alt2 or alt1 == alt2:
            return slow
        return slow + (fast - slow) * (height_m - alt2) / (alt1 - alt2)

    def _descend(self, t_s: float, dt_s: float, estimate: StateEstimate) -> TrajectorySetpoint:
        ref = self._ref
        ref.target_ned_m = (ref.target_ned_m[0], ref.target_ned_m[1], ref.position_ned_m[2])
        self._advance(dt_s, param(self._params, "MPC_Z_VEL_MAX_UP"))
        self._descent_speed_m_s, self._descent_acc_m_s2 = ramp_speed(
            self._descent_speed_m_s,
            self._descent_acc_m_s2,
            self._descent_speed_target_m_s(estimate),
            param(self._params, "MPC_ACC_DOWN_MAX"),
            param(self._params, "MPC_JERK_AUTO"),
            dt_s,
        )
        (px, py, _), (vx, vy, _), (ax, ay, _) = (
            ref.position_ned_m,
            ref.velocity_ned_m_s,
            ref.acceleration_ned_m_s2,
        )
        return TrajectorySetpoint(
            t_s,
            (px, py, NAN),
            (vx, vy, self._descent_speed_m_s),
            (ax, ay, self._descent_acc_m_s2),
            self._yaw_rad,
        )

    def _offboard(
        self, t_s: float, estimate: StateEstimate, target: OffboardTarget
    ) -> TrajectorySetpoint | AttitudeCommand:
        if isinstance(target, OffboardPositionTarget):
            return TrajectorySetpoint(
                t_s,
                target.position_ned_m,
                target.velocity_ned_m_s,
                target.acceleration_ned_m_s2,
                target.yaw_rad,
                target.yaw_rate_rad_s,
            )
        assert isinstance(target, OffboardAttitudeTarget)
        q = target.quaternion_wxyz
        if all(math.isfinite(c) for c in q):
            roll, pitch, yaw = euler_zyx_rad(q)
        else:
            roll, pitch, yaw = euler_zyx_rad(estimate.quaternion_wxyz)
        rates = tuple(r if math.isfinite(r) else 0.0 for r in target.body_rate_frd_rad_s)
        thrust_N = min(1.0, max(0.0, target.thrust_normalised)) * self._model.thrust_max_N
        return AttitudeCommand(thrust_N, roll, pitch, yaw, (rates[0], rates[1], rates[2]))
