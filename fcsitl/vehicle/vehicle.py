"""The vehicle: commander + navigator + land detector + failsafes around one FlightController.

`Vehicle` implements `VehicleApi` for the MAVLink endpoint and is stepped by the service once
per control tick with `update(t_s, estimate, inputs) -> plant command`. Pure: explicit sim time,
no clock, no I/O. Guarantees on the returned command:
- disarmed (or terminated): motors stopped (MotorCommand of zeros; WrenchCommand of zeros for
  idealised actuation);
- a non-finite estimate or a non-finite controller output never reaches the plant: the vehicle
  sends the blind-descent command (equal motor commands at BLIND_DESCENT_HOVER_FRACTION of
  hover thrust, zero torque) and the ESTIMATE_INVALID failsafe lands once the estimate is back;
- on the ground in HOLD/LAND/RETURN the motors idle (thrust_min_N, level attitude), and in
  MISSION once the mission is complete or its landing leg has touched down.
MISSION flies the `MissionExecutor` (mission.py) legs through the navigator.
Commands return at once with a CommandOutcome; a refusal carries the reason for STATUSTEXT.
Autonomous transitions (failsafes, auto-disarm, takeoff done) queue StatusEvents for
`drain_events()`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

from fcsitl.control.base import FlightController, VehicleModel
from fcsitl.control.types import (
    NAN, AttitudeCommand, StateEstimate, TrajectorySetpoint, Vec3, estimate_finite,
)
from fcsitl.geo import GeoPoint, TelemetryGeodetic, geodetic_to_ned, is_valid_geodetic, ned_to_geodetic
from fcsitl.vehicle.commander import ArmingContext, Commander, mode_refusal, prearm_failure
from fcsitl.vehicle.events import Severity, StatusEvent
from fcsitl.vehicle.failsafe import (
    ACTION_MODE,
    Action,
    BatteryLevel,
    Failsafe,
    FailsafeFlags,
    FailsafeState,
    battery_level,
    datalink_lost,
    geofence_breached,
    offboard_loss_action,
)
from fcsitl.vehicle.interface import (
    ACCEPTED,
    BatteryState,
    CommandOutcome,
    FlightMode,
    GpsFix,
    HomePosition,
    LandedState,
    MavResult,
    MissionCommand,
    MissionItem,
    MissionProgress,
    OffboardAttitudeTarget,
    OffboardPositionTarget,
    OffboardTarget,
    SensorHealth,
    VehicleSnapshot,
)
from fcsitl.vehicle.land_detector import LandDetector
from fcsitl.vehicle.mission import LegKind, MissionExecutor, MissionLeg, plan_items
from fcsitl.vehicle.navigator import Navigator
from fcsitl.vehicle.params import param
from fcsitl.vehicle.rotations import yaw_rad
from sim.types import MotorCommand, PlantCommand, WrenchCommand

BLIND_DESCENT_HOVER_FRACTION = 0.95
IDLE_MODES = frozenset({FlightMode.HOLD, FlightMode.LAND, FlightMode.RETURN})
_UNKNOWN_BATTERY = BatteryState(NAN, NAN, NAN, NAN)
PREARM_TELEMETRY_PERIOD_S = 0.1  # pre-arm status in telemetry: refreshed at 10 Hz of sim time


@dataclass(frozen=True, slots=True)
class VehicleInputs:
    """Per-tick inputs besides the estimate (from the plant sensors and the endpoint).

    last_gcs_heartbeat_t_s: sim time (s) of the last GCS HEARTBEAT; None = never had a GCS.
    actuator_failure: the service's actuator-failure detection (observer based).
    """

    health: SensorHealth
    gps: GpsFix | None
    battery: BatteryState
    last_gcs_heartbeat_t_s: float | None = None
    actuator_failure: bool = False


def _finite(values: tuple[float, ...]) -> bool:
    return all(math.isfinite(v) for v in values)


def _command_finite(command: object) -> bool:
    if isinstance(command, MotorCommand):
        return _finite(command.normalised)
    if isinstance(command, WrenchCommand):
        return math.isfinite(command.thrust_N) and _finite(command.torque_frd_Nm)
    return False


def _target_acceptable(target: OffboardTarget) -> bool:
    """Offboard targets may carry NaN (ignored fields) but never Inf; thrust must be 0..1."""
    if isinstance(target, OffboardPositionTarget):
        values = (
            *target.position_ned_m,
            *target.velocity_ned_m_s,
            *target.acceleration_ned_m_s2,
            target.yaw_rad,
            target.yaw_rate_rad_s,
        )
        return not any(math.isinf(v) for v in values)
    if isinstance(target, OffboardAttitudeTarget):
        q = target.quaternion_wxyz
        q_ok = _finite(q) and abs(math.sqrt(sum(c * c for c in q)) - 1.0) < 1e-3
        q_ok = q_ok or all(math.isnan(c) for c in q)
        rates_ok = not any(math.isinf(r) for r in target.body_rate_frd_rad_s)
        return q_ok and rates_ok and 0.0 <= target.thrust_normalised <= 1.0
    return False


class Vehicle:
    """PX4-like vehicle logic around one controller (implements VehicleApi)."""

    def __init__(
        self,
        controller: FlightController,
        params: Mapping[str, float],
        home: HomePosition,
        model: VehicleModel,
    ) -> None:
        self._controller = controller
        self.last_setpoint: TrajectorySetpoint | None = None  # the last one flown (telemetry)
        self._supervisor_divider = max(1, int(getattr(controller, "position_divider", 1)))
        self._fast_ticks = 0
        self._reference: TrajectorySetpoint | AttitudeCommand | None = None
        self._t_full_s: float | None = None
        self._health_key: tuple = ()
        self._health: SensorHealth | None = None
        self._params = params
        self._home = home
        self._model = model
        home_geo = GeoPoint(home.latitude_deg, home.longitude_deg, home.altitude_amsl_m)
        hn, he, hd = home.position_ned_m
        self._origin = ned_to_geodetic((-hn, -he, -hd), home_geo)
        self._telemetry_geo = TelemetryGeodetic(self._origin)
        self._hover_N = model.mass_kg * model.gravity_m_s2
        self._commander = Commander()
        self._navigator = Navigator(params, home.position_ned_m, model)
        self._land = LandDetector()
        self._failsafe = Failsafe()
        self._fs_state = FailsafeState()
        self._events: list[StatusEvent] = []
        self._t_s = 0.0
        self._ticks = 0
        self._estimate: StateEstimate | None = None
        self._estimate_valid = False
        self._inputs: VehicleInputs | None = None
        self._user_mode = FlightMode.HOLD
        self._user_mode_changed = False
        self._mode_target_ned_m: Vec3 | None = None
        self._mode_yaw_rad = NAN
        self._offboard_target: OffboardTarget | None = None
        self._offboard_t_s: float | None = None
        self._battery_level = BatteryLevel.NONE
        self._last_command: PlantCommand = self._stop_command()
        self._snapshot: VehicleSnapshot | None = None
        self._mission = MissionExecutor(home.position_ned_m)
        self._mission_leg: MissionLeg | None = None

    # --- VehicleApi -----------------------------------------------------------------------------

    def arm(self, force: bool) -> CommandOutcome:
        """COMPONENT_ARM_DISARM param1=1 (force: param2 21196 skips the pre-arm checks)."""
        was_armed = self._commander.armed
        outcome = self._commander.arm(self._t_s, force, self._arming_context(), self._params)
        if outcome.accepted and not was_armed:
            if self._estimate is not None:
                self._controller.reset(self._estimate)
            self._navigator.mode = None
            self._snapshot = None
            self._events.append(StatusEvent(Severity.INFO, "Armed by external command"))
        return outcome

    def disarm(self, force: bool) -> CommandOutcome:
        """COMPONENT_ARM_DISARM param1=0 (force: param2 21196 disarms in the air)."""
        was_armed = self._commander.armed
        outcome = self._commander.disarm(force, self._land.landed)
        if outcome.accepted and was_armed:
            self._on_disarmed("Disarmed by external command")
        return outcome

    def set_mode(self, mode: FlightMode) -> CommandOutcome:
        """DO_SET_MODE / SET_MODE with PX4's transition rules (idempotent)."""
        if self._commander.terminated:
            return CommandOutcome(MavResult.DENIED, "Mode change denied: flight terminated")
        if mode == self._user_mode and mode == self.effective_mode():
            return ACCEPTED
        refusal = mode_refusal(
            mode, self._offboard_alive(), self._gps_ok(), bool(self._mission.items)
        )
        if refusal is not None:
            return refusal
        self._request_mode(mode)
        return ACCEPTED

    def takeoff(self, altitude_amsl_m: float, yaw_rad_: float) -> CommandOutcome:
        """NAV_TAKEOFF: NaN altitude = MIS_TAKEOFF_ALT above home; an altitude below home AMSL
        is read as relative to home (MAVProxy sends relative); NaN yaw keeps the heading."""
        if math.isinf(altitude_amsl_m) or math.isinf(yaw_rad_):
            return CommandOutcome(MavResult.DENIED, "Takeoff denied: invalid altitude or yaw")
        refusal = mode_refusal(FlightMode.TAKEOFF, self._offboard_alive(), self._gps_ok(), False)
        if refusal is not None:
            return refusal
        if self._commander.terminated:
            return CommandOutcome(MavResult.DENIED, "Takeoff denied: flight terminated")
        if math.isnan(altitude_amsl_m):
            height_m = param(self._params, "MIS_TAKEOFF_ALT")
        elif altitude_amsl_m < self._home.altitude_amsl_m:
            height_m = altitude_amsl_m
        else:
            height_m = altitude_amsl_m - self._home.altitude_amsl_m
        if height_m <= 0.0:
            return CommandOutcome(MavResult.DENIED, "Takeoff denied: altitude below home")
        north, east = self._current_xy()
        self._request_mode(
            FlightMode.TAKEOFF, (north, east, self._home.position_ned_m[2] - height_m), yaw_rad_
        )
        return ACCEPTED

    def land(self) -> CommandOutcome:
        """NAV_LAND at the current position."""
        return self.set_mode(FlightMode.LAND)

    def return_to_launch(self) -> CommandOutcome:
        """NAV_RETURN_TO_LAUNCH."""
        return self.set_mode(FlightMode.RETURN)

    def reposition(
        self, latitude_deg: float, longitude_deg: float, altitude_amsl_m: float, yaw_rad_: float
    ) -> CommandOutcome:
        """DO_REPOSITION: fly there at the cruise speed and hold (mode HOLD); NaN keeps current."""
        if not self._commander.armed or self._land.landed:
            return CommandOutcome(MavResult.DENIED, "Reposition denied: vehicle not flying")
        if not self._gps_ok():
            return CommandOutcome(MavResult.DENIED, "Reposition denied: no global position")
        if any(math.isinf(v) for v in (latitude_deg, longitude_deg, altitude_amsl_m, yaw_rad_)):
            return CommandOutcome(MavResult.DENIED, "Reposition denied: invalid coordinates")
        here = self._estimate.position_ned_m if self._estimate is not None else (0.0, 0.0, 0.0)
        north, east = here[0], here[1]
        if not (math.isnan(latitude_deg) and math.isnan(longitude_deg)):
            if not is_valid_geodetic(latitude_deg, longitude_deg):
                return CommandOutcome(MavResult.DENIED, "Reposition denied: invalid coordinates")
            north, east, _ = geodetic_to_ned(
                GeoPoint(latitude_deg, longitude_deg, self._origin.altitude_amsl_m), self._origin
            )
        down = here[2]
        if not math.isnan(altitude_amsl_m):
            down = self._origin.altitude_amsl_m - altitude_amsl_m
        self._request_mode(FlightMode.HOLD, (north, east, down), yaw_rad_)
        return ACCEPTED

    def change_speed(self, ground_speed_m_s: float) -> CommandOutcome:
        """DO_CHANGE_SPEED: > 0 sets the cruise speed (m/s, capped at MPC_XY_VEL_MAX);
        -1 or NaN = no change; -2 = back to MPC_XY_CRUISE."""
        if math.isnan(ground_speed_m_s) or ground_speed_m_s == -1.0:
            return ACCEPTED
        if ground_speed_m_s == -2.0:
            self._navigator.set_cruise_speed(None)
            return ACCEPTED
        if not math.isfinite(ground_speed_m_s) or ground_speed_m_s <= 0.0:
            return CommandOutcome(MavResult.DENIED, "Change speed denied: invalid speed")
        self._navigator.set_cruise_speed(ground_speed_m_s)
        return ACCEPTED

    def offboard_target(self, target: OffboardTarget) -> None:
        """A setpoint of the offboard stream; unacceptable values (Inf, bad thrust) are dropped."""
        if _target_acceptable(target):
            self._offboard_target = target
            self._offboard_t_s = self._t_s

    def set_mission(self, items: tuple[MissionItem, ...]) -> CommandOutcome:
        """Replace the mission (empty = clear; in MISSION the vehicle then holds). Refused when
        a value is infinite, a DO_JUMP does not target another item, or the first waypoint is
        farther than MIS_DIST_1WP (m) from home."""
        for item in items:
            values = (item.latitude_deg, item.longitude_deg, item.altitude_amsl_m, item.hold_s,
                      item.acceptance_radius_m, item.yaw_rad, item.speed_m_s)
            if any(math.isinf(v) for v in values):
                return CommandOutcome(MavResult.DENIED, f"Mission rejected: item {item.seq} invalid")
            if item.command == MissionCommand.DO_JUMP and not (
                0 <= item.jump_seq < len(items) and item.jump_seq != item.seq
            ):
                return CommandOutcome(
                    MavResult.DENIED,
                    f"Mission rejected: DO_JUMP item {item.seq} jumps to {item.jump_seq}, "
                    f"not another item of 0..{len(items) - 1}",
                )
        planned = plan_items(items, self._to_ned)
        limit_m = param(self._params, "MIS_DIST_1WP")
        first = next((p for p in planned if math.isfinite(p.target_ned_m[0])), None)
        if first is not None and limit_m > 0.0:
            hn, he, _ = self._home.position_ned_m
            distance_m = math.hypot(first.target_ned_m[0] - hn, first.target_ned_m[1] - he)
            if distance_m > limit_m:
                return CommandOutcome(
                    MavResult.DENIED,
                    f"Mission rejected: first waypoint {distance_m:.0f} m from home "
                    f"(MIS_DIST_1WP {limit_m:.0f} m)",
                )
        self._mission.load(planned)
        self._mission_leg = None
        self._snapshot = None
        if not planned and self._user_mode == FlightMode.MISSION:
            self._request_mode(FlightMode.HOLD)
        elif self._navigator.mode == FlightMode.MISSION and self._estimate is not None:
            self._mission.begin(self._estimate.position_ned_m, self._land.landed, self._params)
        return ACCEPTED

    def set_mission_current(self, seq: int) -> CommandOutcome:
        """MISSION_SET_CURRENT / DO_SET_MISSION_CURRENT: fly item `seq` next."""
        if not self._mission.set_current(seq):
            total = len(self._mission.items)
            return CommandOutcome(MavResult.DENIED, f"Set mission current: {seq} not in 0..{total - 1}")
        self._snapshot = None
        return ACCEPTED

    def mission_progress(self) -> MissionProgress:
        """Current item, total, MISSION_STATE and the last item reached."""
        active = self._commander.armed and self.effective_mode() == FlightMode.MISSION
        return self._mission.progress(active)

    def drain_events(self) -> tuple[StatusEvent, ...]:
        """Pending (severity, text) events for STATUSTEXT, oldest first; clears the queue."""
        if not self._events:
            return ()
        events, self._events = self._events, []
        return tuple(events)

    def effective_mode(self) -> FlightMode:
        """The mode flown now (the failsafe's mode while one is active, else the user's)."""
        return ACTION_MODE.get(self._fs_state.action, self._user_mode)

    @property
    def armed(self) -> bool:
        """True while armed (cheap; snapshot() also carries it)."""
        return self._commander.armed

    @property
    def failsafe_state(self) -> FailsafeState:
        """The failsafe decision of the last tick."""
        return self._fs_state

    # --- per tick -------------------------------------------------------------------------------

    def update(self, t_s: float, estimate: StateEstimate, inputs: VehicleInputs) -> PlantCommand:
        """One control tick at sim time `t_s` (s); returns the plant command.

        The supervisory logic (land detector, auto-disarm, failsafes, navigator) runs at the
        controller's position-loop rate, the only rate at which the position law reads a new
        setpoint; on the ticks in between the controller flies the last reference.
        """
        self._t_s, self._inputs, self._snapshot = t_s, inputs, None
        self._ticks += 1
        self._estimate_valid = estimate_finite(estimate)
        if self._estimate_valid:
            self._estimate = estimate
            if self._fast_ticks > 0 and self._reference is not None and self._commander.armed:
                self._fast_ticks -= 1
                return self._follow(estimate, self._reference)
        dt_s = t_s - self._t_full_s if self._t_full_s is not None else self._controller.tick_dt_s
        if not dt_s > 0.0:
            dt_s = self._controller.tick_dt_s
        self._t_full_s = t_s
        self._fast_ticks = self._supervisor_divider - 1
        self._reference = None
        est = self._estimate
        if est is None:
            self._last_command = self._stop_command()
            return self._last_command
        commander = self._commander
        thrust_fraction = self._controller.applied().thrust_N / self._hover_N
        landed = self._land.update(t_s, commander.armed, est, thrust_fraction)
        reason = commander.auto_disarm_reason(t_s, landed, self._params)
        if reason is not None:
            self._on_disarmed(reason)
        self._update_failsafe(t_s, est, inputs)
        self._check_offboard_loss(t_s)
        if not commander.armed:
            self._navigator.mode = None
            self._last_command = self._stop_command()
            return self._last_command
        command = self._fly(t_s, dt_s, est, landed)
        if not _command_finite(command):
            self._events.append(StatusEvent(Severity.CRITICAL, "Non-finite control output"))
            command = self._blind_descent_command()
        self._last_command = command
        return command

    def _fly(self, t_s: float, dt_s: float, est: StateEstimate, landed: bool) -> object:
        mode = self.effective_mode()
        navigator = self._navigator
        if mode != navigator.mode:
            target, yaw = None, NAN
            if mode == self._user_mode:
                target, yaw = self._mode_target_ned_m, self._mode_yaw_rad
                self._mode_target_ned_m, self._mode_yaw_rad = None, NAN
            if mode == FlightMode.TAKEOFF and target is None:
                down = self._home.position_ned_m[2] - param(self._params, "MIS_TAKEOFF_ALT")
                target = (est.position_ned_m[0], est.position_ned_m[1], down)
            navigator.enter(mode, est, target, yaw)
            if mode == FlightMode.MISSION:
                self._mission.begin(est.position_ned_m, landed, self._params)
                self._mission_leg = None
        if not self._estimate_valid:
            return self._blind_descent_command()
        mission_idle = mode == FlightMode.MISSION and self._step_mission(t_s, est, landed)
        if landed and (mode in IDLE_MODES or mission_idle):
            idle = AttitudeCommand(self._model.thrust_min_N, 0.0, 0.0, yaw_rad(est.quaternion_wxyz))
            self._reference = idle
            return self._controller.update_attitude(est, idle)
        reference = navigator.step(t_s, dt_s, est, self._offboard_target)
        if navigator.takeoff_complete and self._user_mode == FlightMode.TAKEOFF:
            self._user_mode = FlightMode.HOLD
            self._mode_target_ned_m = navigator.target_ned_m
            self._events.append(StatusEvent(Severity.INFO, "Takeoff complete, holding"))
        self._reference = reference
        if isinstance(reference, AttitudeCommand):
            return self._controller.update_attitude(est, reference)
        self.last_setpoint = reference
        return self._controller.update(est, reference)

    def _follow(self, est: StateEstimate, reference: TrajectorySetpoint | AttitudeCommand) -> PlantCommand:
        """A tick between supervisory updates: fly the last reference."""
        if isinstance(reference, AttitudeCommand):
            command = self._controller.update_attitude(est, reference)
        else:
            command = self._controller.update(est, reference)
        if not _command_finite(command):
            self._events.append(StatusEvent(Severity.CRITICAL, "Non-finite control output"))
            self._fast_ticks = 0
            command = self._blind_descent_command()
        self._last_command = command
        return command

    def _step_mission(self, t_s: float, est: StateEstimate, landed: bool) -> bool:
        """Advance the mission and retarget the navigator; True when it may idle on the ground."""
        mission = self._mission
        was_complete = mission.complete
        leg = mission.update(t_s, est.position_ned_m, landed, self._params)
        speed = mission.take_speed_change()
        if speed is not None:
            self.change_speed(speed)
        if mission.complete and not was_complete:
            self._events.append(StatusEvent(Severity.INFO, "Mission finished"))
        if leg is not None and leg is not self._mission_leg:
            self._navigator.fly_leg(leg, est)
            self._mission_leg = leg
        return leg is None or mission.complete or leg.kind in (LegKind.LAND, LegKind.RETURN)

    def _to_ned(self, latitude_deg: float, longitude_deg: float, altitude_amsl_m: float) -> Vec3:
        """Local NED (m) of a geodetic point; NaN lat/lon or altitude give NaN components."""
        origin = self._origin
        down = origin.altitude_amsl_m - altitude_amsl_m
        if math.isnan(latitude_deg) or math.isnan(longitude_deg):
            return (NAN, NAN, down)
        north, east, _ = geodetic_to_ned(
            GeoPoint(latitude_deg, longitude_deg, origin.altitude_amsl_m), origin
        )
        return (north, east, down)

    def _update_failsafe(self, t_s: float, est: StateEstimate, inputs: VehicleInputs) -> None:
        commander = self._commander
        level = battery_level(inputs.battery.remaining_fraction, self._params)
        self._battery_level = max(self._battery_level, level) if commander.armed else level
        flags = FailsafeFlags(
            armed=commander.armed,
            user_mode=self._user_mode,
            datalink_lost=datalink_lost(t_s, inputs.last_gcs_heartbeat_t_s, self._params),
            geofence_breached=geofence_breached(
                est.position_ned_m, self._home.position_ned_m, self._params
            ),
            battery_level=self._battery_level,
            gps_lost=not self._gps_ok(),
            actuator_failure=inputs.actuator_failure,
            estimate_invalid=not self._estimate_valid,
        )
        state = self._failsafe.update(t_s, flags, self._params, self._user_mode_changed)
        self._user_mode_changed = False
        self._fs_state = state
        self._events.extend(self._failsafe.events)
        self._failsafe.events.clear()
        if state.action == Action.TERMINATE and not commander.terminated:
            commander.terminate()
            self._on_disarmed("Flight terminated")
        elif state.action == Action.DISARM and commander.armed:
            commander.disarm(force=True, landed=self._land.landed)
            self._on_disarmed("Failsafe: disarmed")

    def _check_offboard_loss(self, t_s: float) -> None:
        """Offboard stream silent for COM_OF_LOSS_T: replace the user's mode (PX4 fallback)."""
        if self._user_mode != FlightMode.OFFBOARD or not self._commander.armed:
            return
        if self._offboard_alive():
            return
        action = offboard_loss_action(self._params)
        self._events.append(StatusEvent(Severity.CRITICAL, f"Offboard lost: {action.name.title()}"))
        if action == Action.TERMINATE:
            self._commander.terminate()
            self._on_disarmed("Flight terminated")
        elif action == Action.DISARM:
            self._commander.disarm(force=True, landed=self._land.landed)
            self._on_disarmed("Disarmed: offboard lost")
        else:
            self._user_mode = ACTION_MODE[action]
            self._mode_target_ned_m = None

    # --- helpers --------------------------------------------------------------------------------

    def _request_mode(self, mode: FlightMode, target: Vec3 | None = None, yaw: float = NAN) -> None:
        """A user mode request (counts as a mode change for failsafe takeover). A target
        (m NED) retargets the navigator at once when it already flies `mode`."""
        self._user_mode_changed = True
        self._snapshot = None
        if target is not None and self._navigator.mode == mode:
            self._navigator.goto(target, yaw)
            self._mode_target_ned_m, self._mode_yaw_rad = None, NAN
        elif target is not None or mode != self._user_mode:
            self._mode_target_ned_m, self._mode_yaw_rad = target, yaw
        self._user_mode = mode

    def _on_disarmed(self, text: str) -> None:
        self._navigator.mode = None
        self._snapshot = None
        self._events.append(StatusEvent(Severity.INFO, text))

    def _offboard_alive(self) -> bool:
        return (
            self._offboard_t_s is not None
            and self._t_s - self._offboard_t_s <= param(self._params, "COM_OF_LOSS_T")
        )

    def _gps_ok(self) -> bool:
        inputs = self._inputs
        return (
            inputs is not None
            and inputs.health.gps
            and inputs.gps is not None
            and inputs.gps.fix_type >= 3
        )

    def _current_xy(self) -> tuple[float, float]:
        if self._estimate is None:
            return (self._home.position_ned_m[0], self._home.position_ned_m[1])
        return (self._estimate.position_ned_m[0], self._estimate.position_ned_m[1])

    def _arming_context(self) -> ArmingContext:
        inputs = self._inputs
        est = self._estimate
        return ArmingContext(
            estimate_valid=self._estimate_valid,
            health=inputs.health if inputs is not None else SensorHealth(),
            gps_ok=self._gps_ok(),
            battery_remaining_fraction=(
                inputs.battery.remaining_fraction if inputs is not None else NAN
            ),
            failsafe_active=self._fs_state.active,
            geofence_breached=est is not None
            and geofence_breached(est.position_ned_m, self._home.position_ned_m, self._params),
            landed=self._land.landed,
        )

    def _stop_command(self) -> PlantCommand:
        if self._model.idealised_actuation:
            return WrenchCommand(0.0, (0.0, 0.0, 0.0))
        return MotorCommand((0.0, 0.0, 0.0, 0.0))

    def _blind_descent_command(self) -> PlantCommand:
        thrust_N = BLIND_DESCENT_HOVER_FRACTION * self._hover_N
        if self._model.idealised_actuation:
            return WrenchCommand(thrust_N, (0.0, 0.0, 0.0))
        u = min(1.0, thrust_N / (4.0 * self._model.motor_thrust_max_N))
        return MotorCommand((u, u, u, u))

    # --- telemetry ------------------------------------------------------------------------------

    def landed_state(self) -> LandedState:
        """MAV_LANDED_STATE for EXTENDED_SYS_STATE."""
        if not self._commander.armed or self._land.landed:
            return LandedState.ON_GROUND
        if self._navigator.taking_off:
            return LandedState.TAKEOFF
        if self._navigator.landing:
            return LandedState.LANDING
        return LandedState.IN_AIR

    def _telemetry_health(self, inputs: VehicleInputs | None) -> SensorHealth:
        """The inputs' sensor health with prearm_ok from the pre-arm checks, re-evaluated when
        a sensor's health, the GPS fix, the estimate's validity, the failsafe, landing or
        termination change and at least every PREARM_TELEMETRY_PERIOD_S of sim time (so battery
        level, position against the geofence and parameter changes show within that period;
        arming itself always runs the checks afresh)."""
        health = inputs.health if inputs is not None else SensorHealth()
        key = (math.floor(self._t_s / PREARM_TELEMETRY_PERIOD_S), self._estimate_valid,
               self._commander.terminated, health, self._gps_ok(), self._fs_state.active,
               self._land.landed)
        if key == self._health_key and self._health is not None:
            return self._health
        prearm_ok = not self._commander.terminated and (
            prearm_failure(self._arming_context(), self._params) is None
        )
        if health.prearm_ok != prearm_ok:
            health = health._replace(prearm_ok=prearm_ok)
        self._health_key, self._health = key, health
        return health

    def snapshot(self) -> VehicleSnapshot:
        """Telemetry view of the last tick (estimate based; cached until the next tick)."""
        if self._snapshot is not None:
            return self._snapshot
        est = self._estimate or StateEstimate(
            self._t_s, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
        )
        geo = self._telemetry_geo.to_geodetic(est.position_ned_m)
        inputs = self._inputs
        health = self._telemetry_health(inputs)
        command = self._last_command
        outputs = command.normalised if isinstance(command, MotorCommand) else ()
        self._snapshot = VehicleSnapshot(
            t_s=self._t_s,
            armed=self._commander.armed,
            mode=self.effective_mode(),
            landed_state=self.landed_state(),
            failsafe_active=self._fs_state.active,
            position_ned_m=est.position_ned_m,
            velocity_ned_m_s=est.velocity_ned_m_s,
            quaternion_wxyz=est.quaternion_wxyz,
            angular_velocity_frd_rad_s=est.angular_velocity_frd_rad_s,
            latitude_deg=geo.latitude_deg,
            longitude_deg=geo.longitude_deg,
            altitude_amsl_m=geo.altitude_amsl_m,
            home=self._home,
            gps=inputs.gps if inputs is not None else None,
            battery=inputs.battery if inputs is not None else _UNKNOWN_BATTERY,
            health=health,
            motor_outputs_normalised=outputs,
            mission=self.mission_progress(),
            internals=self._controller.internals(),
        )
        return self._snapshot
