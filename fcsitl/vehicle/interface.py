"""The seam between the MAVLink endpoint and the vehicle logic (commander + navigator).

The endpoint decodes MAVLink into the typed requests below and calls the `VehicleApi`; the
vehicle answers each with a `CommandOutcome` (a MAV_RESULT value plus a human reason that the
endpoint sends as STATUSTEXT on refusal). Telemetry goes the other way as a `VehicleSnapshot`,
rebuilt once per control tick. Pure data, no sockets: both sides are testable alone.

Units: SI; geodetic latitude/longitude in degrees, altitudes in m AMSL unless named `_rel_m`.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from typing import NamedTuple, Protocol

from fcsitl.control.types import NAN, ControllerInternals, Quat, Vec3


class MavResult(enum.IntEnum):
    """MAV_RESULT values (common.xml)."""

    ACCEPTED = 0
    TEMPORARILY_REJECTED = 1
    DENIED = 2
    UNSUPPORTED = 3
    FAILED = 4
    IN_PROGRESS = 5


class FlightMode(enum.Enum):
    """PX4 flight modes served, with their (main_mode, sub_mode) (px4_custom_mode.h)."""

    MANUAL = (1, 0)
    ALTCTL = (2, 0)
    POSCTL = (3, 0)
    AUTO_READY = (4, 1)
    TAKEOFF = (4, 2)
    HOLD = (4, 3)
    MISSION = (4, 4)
    RETURN = (4, 5)
    LAND = (4, 6)
    OFFBOARD = (6, 0)
    STABILIZED = (7, 0)

    @property
    def custom_mode(self) -> int:
        """PX4 HEARTBEAT custom_mode = main << 16 | sub << 24."""
        main, sub = self.value
        return (main << 16) | (sub << 24)

    @classmethod
    def from_custom_mode(cls, custom_mode: int) -> FlightMode | None:
        """Decode a packed PX4 custom_mode, or None if it is not a served mode."""
        key = ((custom_mode >> 16) & 0xFF, (custom_mode >> 24) & 0xFF)
        for mode in cls:
            if mode.value == key:
                return mode
        return None


class LandedState(enum.IntEnum):
    """MAV_LANDED_STATE values."""

    UNDEFINED = 0
    ON_GROUND = 1
    IN_AIR = 2
    TAKEOFF = 3
    LANDING = 4


@dataclass(frozen=True, slots=True)
class CommandOutcome:
    result: MavResult
    reason: str = ""

    @property
    def accepted(self) -> bool:
        return self.result == MavResult.ACCEPTED


ACCEPTED = CommandOutcome(MavResult.ACCEPTED)


class SetpointFrame(enum.Enum):
    """Frames of offboard setpoints the endpoint decodes (MAV_FRAME subset)."""

    LOCAL_NED = 1
    BODY_NED = 8  # MAV_FRAME_BODY_NED: velocity/acceleration rotated by yaw only (PX4)
    GLOBAL_REL_ALT = 6  # converted to LOCAL_NED by the endpoint before reaching the vehicle


@dataclass(frozen=True, slots=True)
class OffboardPositionTarget:
    """Decoded SET_POSITION_TARGET_* (already converted to local NED; NaN = ignored field)."""

    position_ned_m: Vec3
    velocity_ned_m_s: Vec3
    acceleration_ned_m_s2: Vec3
    yaw_rad: float = NAN
    yaw_rate_rad_s: float = NAN


@dataclass(frozen=True, slots=True)
class OffboardAttitudeTarget:
    """Decoded SET_ATTITUDE_TARGET: attitude (NaN quaternion = ignored), body rates, thrust 0..1."""

    quaternion_wxyz: Quat
    body_rate_frd_rad_s: Vec3
    thrust_normalised: float


OffboardTarget = OffboardPositionTarget | OffboardAttitudeTarget


class SensorHealth(NamedTuple):
    """Per-sensor present/enabled/healthy flags for SYS_STATUS (truthful: from the plant sensors)."""

    gyro: bool = True
    accel: bool = True
    mag: bool = True
    baro: bool = True
    gps: bool = True
    battery: bool = True
    motors: bool = True
    prearm_ok: bool = True


@dataclass(frozen=True, slots=True)
class GpsFix:
    fix_type: int  # GPS_FIX_TYPE: 0 no GPS, 1 no fix, 3 3D fix
    satellites_visible: int
    latitude_deg: float
    longitude_deg: float
    altitude_amsl_m: float
    eph_m: float
    epv_m: float
    velocity_ned_m_s: Vec3


@dataclass(frozen=True, slots=True)
class BatteryState:
    voltage_V: float
    current_A: float
    remaining_fraction: float  # 0..1; NaN when unknown
    consumed_Ah: float


@dataclass(frozen=True, slots=True)
class HomePosition:
    latitude_deg: float
    longitude_deg: float
    altitude_amsl_m: float
    position_ned_m: Vec3


class MissionProgress(NamedTuple):
    current_seq: int = 0
    total: int = 0  # 0 = no mission
    state: int = 1  # MISSION_STATE: 1 NO_MISSION, 2 NOT_STARTED, 3 ACTIVE, 4 PAUSED, 5 COMPLETE
    reached_seq: int = -1  # seq of the item completed last (-1 = none yet)
    reached_count: int = 0  # completions so far: a change means "MISSION_ITEM_REACHED reached_seq"


class MissionCommand(enum.IntEnum):
    """The MAV_CMD values the mission executor flies; any other command is skipped."""

    NAV_WAYPOINT = 16
    NAV_LOITER_TIME = 19
    NAV_RETURN_TO_LAUNCH = 20
    NAV_LAND = 21
    NAV_TAKEOFF = 22
    NAV_DELAY = 93
    DO_JUMP = 177
    DO_CHANGE_SPEED = 178


@dataclass(frozen=True, slots=True)
class MissionItem:
    """One mission item as the endpoint hands it to the vehicle (already validated).

    Position: geodetic degrees and m AMSL; NaN = "where the vehicle is" (per axis). hold_s: the
    wait after reaching the item (WAYPOINT/LOITER_TIME hold, NAV_DELAY delay). NaN
    acceptance_radius_m = NAV_ACC_RAD; NaN yaw_rad = keep the heading. speed_m_s (DO_CHANGE_SPEED):
    > 0 new cruise speed, -2 back to MPC_XY_CRUISE, NaN no change. DO_JUMP: jump_seq is the
    item flown next, jump_repeat how many times the jump is taken before the mission goes on.
    """

    seq: int
    command: int  # MAV_CMD (MissionCommand or any other, which is skipped)
    latitude_deg: float = NAN
    longitude_deg: float = NAN
    altitude_amsl_m: float = NAN
    hold_s: float = 0.0
    acceptance_radius_m: float = NAN
    yaw_rad: float = NAN
    speed_m_s: float = NAN
    autocontinue: bool = True
    jump_seq: int = -1
    jump_repeat: int = 0


class VehicleSnapshot(NamedTuple):
    """Everything telemetry needs, at one instant of sim time (the estimate, not truth)."""

    t_s: float
    armed: bool
    mode: FlightMode
    landed_state: LandedState
    failsafe_active: bool
    position_ned_m: Vec3
    velocity_ned_m_s: Vec3
    quaternion_wxyz: Quat
    angular_velocity_frd_rad_s: Vec3
    latitude_deg: float
    longitude_deg: float
    altitude_amsl_m: float
    home: HomePosition
    gps: GpsFix | None  # None while the GPS is off/failed
    battery: BatteryState
    health: SensorHealth
    motor_outputs_normalised: tuple[float, ...]
    mission: MissionProgress = MissionProgress()
    internals: ControllerInternals = ControllerInternals()


class VehicleApi(Protocol):
    """What the endpoint may ask of the vehicle. Every call returns at once (no waiting)."""

    def arm(self, force: bool) -> CommandOutcome: ...

    def disarm(self, force: bool) -> CommandOutcome: ...

    def set_mode(self, mode: FlightMode) -> CommandOutcome: ...

    def takeoff(self, altitude_amsl_m: float, yaw_rad: float) -> CommandOutcome:
        """NAV_TAKEOFF; NaN altitude = MIS_TAKEOFF_ALT above home, NaN yaw = current."""
        ...

    def land(self) -> CommandOutcome: ...

    def return_to_launch(self) -> CommandOutcome: ...

    def reposition(
        self, latitude_deg: float, longitude_deg: float, altitude_amsl_m: float, yaw_rad: float
    ) -> CommandOutcome:
        """DO_REPOSITION (goto); NaN fields keep the current value."""
        ...

    def change_speed(self, ground_speed_m_s: float) -> CommandOutcome: ...

    def offboard_target(self, target: OffboardTarget) -> None:
        """A setpoint of the offboard stream (keeps the stream alive; no ACK in MAVLink)."""
        ...

    def set_mission(self, items: tuple[MissionItem, ...]) -> CommandOutcome:
        """Replace the mission (empty = clear); refused (DENIED + reason) leaves it unchanged."""
        ...

    def set_mission_current(self, seq: int) -> CommandOutcome:
        """Make item `seq` the next one flown (DENIED when out of range)."""
        ...

    def mission_progress(self) -> MissionProgress:
        """Cheap per-tick view of the mission (no snapshot is built)."""
        ...

    def snapshot(self) -> VehicleSnapshot: ...
