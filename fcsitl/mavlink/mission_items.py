"""MISSION_ITEM_INT <-> the vehicle's `MissionItem`: every field validated at the MAVLink edge.

`decode_item(msg, home_amsl_m)` gives the raw `WireItem` (kept verbatim for download) and the
vehicle's `MissionItem`, or a `Refusal` (MAV_MISSION_RESULT + reason for STATUSTEXT). Rules:
- frames: GLOBAL (0), GLOBAL_RELATIVE_ALT (3), GLOBAL_INT (5), GLOBAL_RELATIVE_ALT_INT (6) for
  every item, MISSION (2) for items without a position; else UNSUPPORTED_FRAME;
- x/y are degE7 in global frames (MISSION_ITEM_INT); relative frames add the home altitude;
- params: +-Inf anywhere -> INVALID_PARAMn; NaN = default (hold 0, NAV_ACC_RAD, keep yaw, no
  speed change); yaw in degrees |yaw| <= 360; hold/delay 0..86400 s; acceptance 0..1000 m;
- NAV_WAYPOINT needs a position (not 0/0) and an altitude 0..10000 m above home;
  NAV_LOITER_TIME / NAV_LAND: x = y = 0 means "here"; NAV_TAKEOFF: NaN altitude means
  MIS_TAKEOFF_ALT, else 0 < height <= 10000 m (its x/y are not flown: it climbs vertically);
- DO_CHANGE_SPEED: p1 speed type NaN/0/1 (climb/descent speeds refused), p2 m/s in (0, 50],
  -1 or NaN = no change, -2 = back to MPC_XY_CRUISE; NAV_DELAY: p1 >= 0 s (time of day refused);
- DO_JUMP: p1 the target item and p2 the repeat count, whole numbers >= 0 (the vehicle checks
  that the target is another item of the mission);
- any other command (camera, gimbal, ...) is accepted and flagged `skipped`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from pymavlink.dialects.v20 import common as mavlink

from fcsitl.vehicle.interface import MissionCommand, MissionItem

M = mavlink
C = MissionCommand
NAN = math.nan
GLOBAL_FRAMES = frozenset({M.MAV_FRAME_GLOBAL, M.MAV_FRAME_GLOBAL_INT})
RELATIVE_FRAMES = frozenset({M.MAV_FRAME_GLOBAL_RELATIVE_ALT, M.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT})
POSITION_FRAMES = GLOBAL_FRAMES | RELATIVE_FRAMES
POSITION_COMMANDS = frozenset({C.NAV_WAYPOINT, C.NAV_LOITER_TIME, C.NAV_LAND, C.NAV_TAKEOFF})
KNOWN_COMMANDS = frozenset(int(c) for c in C)
MAX_HEIGHT_M = 10000.0
MAX_HOLD_S = 86400.0
MAX_ACCEPTANCE_M = 1000.0
MAX_SPEED_M_S = 50.0
MAX_JUMP = 65535  # jump target and repeat count (uint16 in PX4's mission_item)
INVALID_PARAM = (
    M.MAV_MISSION_INVALID_PARAM1,
    M.MAV_MISSION_INVALID_PARAM2,
    M.MAV_MISSION_INVALID_PARAM3,
    M.MAV_MISSION_INVALID_PARAM4,
)


@dataclass(frozen=True, slots=True)
class WireItem:
    """A MISSION_ITEM_INT exactly as uploaded (the download answers with these fields)."""

    seq: int
    frame: int
    command: int
    autocontinue: int
    params: tuple[float, float, float, float]
    x: int
    y: int
    z: float

    def message(self, target_system: int, target_component: int, current: bool) -> mavlink.MAVLink_message:
        return M.MAVLink_mission_item_int_message(
            target_system, target_component, self.seq, self.frame, self.command, int(current),
            self.autocontinue, *self.params, self.x, self.y, self.z, M.MAV_MISSION_TYPE_MISSION,
        )


@dataclass(frozen=True, slots=True)
class Refusal:
    result: int  # MAV_MISSION_RESULT
    reason: str


@dataclass(frozen=True, slots=True)
class DecodedItem:
    wire: WireItem
    item: MissionItem
    skipped: bool  # a command the executor does not fly (accepted, skipped in flight)


def _wire(msg: mavlink.MAVLink_message) -> WireItem:
    return WireItem(
        msg.seq, msg.frame, msg.command, msg.autocontinue,
        (msg.param1, msg.param2, msg.param3, msg.param4), msg.x, msg.y, msg.z,
    )


def _in_range(value: float, low: float, high: float) -> bool:
    return math.isnan(value) or low <= value <= high


def _param_refusal(wire: WireItem) -> Refusal | None:
    """Infinite values and the per-command parameter ranges (NaN = default everywhere)."""
    p1, p2, _, p4 = wire.params
    for index, value in enumerate(wire.params):
        if math.isinf(value):
            return Refusal(INVALID_PARAM[index], f"param{index + 1} is infinite")
    if math.isinf(wire.z):
        return Refusal(M.MAV_MISSION_INVALID_PARAM7, "altitude is infinite")
    command = wire.command
    if command in (C.NAV_WAYPOINT, C.NAV_LOITER_TIME, C.NAV_DELAY) and not _in_range(p1, 0.0, MAX_HOLD_S):
        return Refusal(M.MAV_MISSION_INVALID_PARAM1, f"time {p1} s not in 0..{MAX_HOLD_S:g}")
    if command == C.NAV_WAYPOINT and not _in_range(p2, 0.0, MAX_ACCEPTANCE_M):
        return Refusal(M.MAV_MISSION_INVALID_PARAM2, f"acceptance radius {p2} m not in 0..{MAX_ACCEPTANCE_M:g}")
    if command in (C.NAV_WAYPOINT, C.NAV_TAKEOFF, C.NAV_LAND) and not _in_range(p4, -360.0, 360.0):
        return Refusal(M.MAV_MISSION_INVALID_PARAM4, f"yaw {p4} deg not in -360..360")
    if command == C.DO_JUMP:
        for index, (value, what) in enumerate(((p1, "jump target"), (p2, "repeat count"))):
            if not (value >= 0.0 and value == int(value) and value <= MAX_JUMP):
                return Refusal(INVALID_PARAM[index], f"{what} {value} is not a whole number in 0..{MAX_JUMP}")
    if command == C.DO_CHANGE_SPEED:
        if not (math.isnan(p1) or p1 in (0.0, 1.0)):
            return Refusal(M.MAV_MISSION_INVALID_PARAM1, f"speed type {p1} not supported (0/1 only)")
        if not (math.isnan(p2) or p2 in (-1.0, -2.0) or 0.0 < p2 <= MAX_SPEED_M_S):
            return Refusal(M.MAV_MISSION_INVALID_PARAM2, f"speed {p2} m/s not in (0, {MAX_SPEED_M_S:g}]")
    return None


def _position(wire: WireItem, home_amsl_m: float) -> tuple[float, float, float] | Refusal:
    """Latitude, longitude (deg, NaN = here) and altitude (m AMSL, NaN = default) of a
    positional item in a global frame."""
    command = wire.command
    lat, lon = wire.x * 1e-7, wire.y * 1e-7
    if not -90.0 <= lat <= 90.0:
        return Refusal(M.MAV_MISSION_INVALID_PARAM5_X, f"latitude {lat} out of range")
    if not -180.0 <= lon <= 180.0:
        return Refusal(M.MAV_MISSION_INVALID_PARAM6_Y, f"longitude {lon} out of range")
    if wire.x == 0 and wire.y == 0:
        if command == C.NAV_WAYPOINT:
            return Refusal(M.MAV_MISSION_INVALID_PARAM5_X, "waypoint without a position (0, 0)")
        lat = lon = NAN
    if command == C.NAV_TAKEOFF:
        lat = lon = NAN
    if command == C.NAV_LAND:
        return lat, lon, NAN
    if math.isnan(wire.z):
        if command == C.NAV_WAYPOINT:
            return Refusal(M.MAV_MISSION_INVALID_PARAM7, "waypoint altitude missing (NaN)")
        return lat, lon, NAN
    altitude = wire.z + home_amsl_m if wire.frame in RELATIVE_FRAMES else wire.z
    height = altitude - home_amsl_m
    low = 0.0 if command != C.NAV_TAKEOFF else 1e-3
    if not low <= height <= MAX_HEIGHT_M:
        return Refusal(M.MAV_MISSION_INVALID_PARAM7, f"altitude {height:.1f} m above home not in 0..{MAX_HEIGHT_M:g}")
    return lat, lon, altitude


def decode_item(msg: mavlink.MAVLink_message, home_amsl_m: float) -> DecodedItem | Refusal:
    """Validate one MISSION_ITEM_INT (seq and mission_type are the protocol's business)."""
    wire = _wire(msg)
    command = wire.command
    positional = command in POSITION_COMMANDS
    allowed = POSITION_FRAMES if positional else POSITION_FRAMES | {M.MAV_FRAME_MISSION}
    if wire.frame not in allowed:
        return Refusal(M.MAV_MISSION_UNSUPPORTED_FRAME, f"frame {wire.frame} not supported for command {command}")
    if wire.autocontinue not in (0, 1):
        return Refusal(M.MAV_MISSION_INVALID, f"autocontinue {wire.autocontinue} is not 0/1")
    refusal = _param_refusal(wire)
    if refusal is not None:
        return refusal
    lat = lon = alt = NAN
    if positional:
        position = _position(wire, home_amsl_m)
        if isinstance(position, Refusal):
            return position
        lat, lon, alt = position
    p1, p2, _, p4 = wire.params
    hold = p1 if command in (C.NAV_WAYPOINT, C.NAV_LOITER_TIME, C.NAV_DELAY) and math.isfinite(p1) else 0.0
    yaw = math.radians(p4) if command in (C.NAV_WAYPOINT, C.NAV_TAKEOFF, C.NAV_LAND) else NAN
    acceptance = p2 if command == C.NAV_WAYPOINT and p2 > 0.0 else NAN
    speed = p2 if command == C.DO_CHANGE_SPEED and p2 != -1.0 else NAN
    jump_seq, jump_repeat = (int(p1), int(p2)) if command == C.DO_JUMP else (-1, 0)
    item = MissionItem(wire.seq, command, lat, lon, alt, hold, acceptance, yaw, speed,
                       bool(wire.autocontinue), jump_seq, jump_repeat)
    return DecodedItem(wire, item, command not in KNOWN_COMMANDS)
