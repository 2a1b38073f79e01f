"""Decode offboard setpoint messages into `OffboardTarget`s in local NED (or a refusal reason).

SET_POSITION_TARGET_LOCAL_NED frames: LOCAL_NED (1); LOCAL_OFFSET_NED (7, position relative to
the current one); BODY_NED (8) and BODY_OFFSET_NED (9): position offset, velocity and
acceleration are rotated by the current yaw only (as PX4 does) and yaw is relative to the
current heading. SET_POSITION_TARGET_GLOBAL_INT: degE7 lat/lon, altitude AMSL (GLOBAL_INT)
or above home (GLOBAL_RELATIVE_ALT_INT), converted around home (exact WGS-84, sim/geodesy.py).
SET_ATTITUDE_TARGET: quaternion (w, x, y, z; renormalised), body rates rad/s, thrust 0..1.
Ignored fields (type_mask) become NaN. A field that is used must be finite and in range, else
the whole message is refused (the caller counts it; nothing reaches the vehicle).
"""

from __future__ import annotations

import math

from pymavlink.dialects.v20 import common as mavlink

from fcsitl.mavlink.telemetry import euler_zyx_rad
from fcsitl.vehicle.interface import (
    OffboardAttitudeTarget,
    OffboardPositionTarget,
    VehicleSnapshot,
)
from sim.geodesy import geodetic_to_ned

M = mavlink
NAN = math.nan
MAX_OFFSET_M = 100_000.0
MAX_SPEED_M_S = 50.0
MAX_ACCEL_M_S2 = 50.0
MAX_YAW_RATE_RAD_S = 20.0
MAX_BODY_RATE_RAD_S = 50.0

_POS_BITS = (1, 2, 4)
_VEL_BITS = (8, 16, 32)
_ACC_BITS = (64, 128, 256)
_FORCE_SET = 512
_YAW_IGNORE = 1024
_YAW_RATE_IGNORE = 2048
_ALL_IGNORED = 1 | 2 | 4 | 8 | 16 | 32 | 64 | 128 | 256 | _YAW_IGNORE | _YAW_RATE_IGNORE
_LOCAL_FRAMES = {
    M.MAV_FRAME_LOCAL_NED, M.MAV_FRAME_LOCAL_OFFSET_NED, M.MAV_FRAME_BODY_NED, M.MAV_FRAME_BODY_OFFSET_NED,
}
_BODY_FRAMES = {M.MAV_FRAME_BODY_NED, M.MAV_FRAME_BODY_OFFSET_NED}
_GLOBAL_AMSL = {M.MAV_FRAME_GLOBAL, M.MAV_FRAME_GLOBAL_INT}
_GLOBAL_RELATIVE = {M.MAV_FRAME_GLOBAL_RELATIVE_ALT, M.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT}

Vec3 = tuple[float, float, float]


def _pick(name: str, mask: int, bits: tuple[int, int, int], values: Vec3, limit: float) -> tuple[Vec3, str]:
    """Used components (bit clear) as floats, ignored ones NaN; a used one must be finite, |v| <= limit."""
    out = []
    for bit, raw in zip(bits, values):
        if mask & bit:
            out.append(NAN)
            continue
        value = float(raw)
        if not math.isfinite(value) or abs(value) > limit:
            return (NAN, NAN, NAN), f"{name} {value} invalid (limit {limit})"
        out.append(value)
    return (out[0], out[1], out[2]), ""


def _rotate_yaw(vector: Vec3, yaw_rad: float) -> Vec3:
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    x, y, z = vector
    return (c * x - s * y, s * x + c * y, z)


def _common_checks(mask: int) -> str:
    if mask & _FORCE_SET:
        return "force setpoints are not supported"
    if mask & _ALL_IGNORED == _ALL_IGNORED:
        return "every field is ignored"
    return ""


def _yaw_fields(mask: int, yaw: float, yaw_rate: float) -> tuple[float, float, str]:
    yaw_out = NAN if mask & _YAW_IGNORE else float(yaw)
    rate_out = NAN if mask & _YAW_RATE_IGNORE else float(yaw_rate)
    if not mask & _YAW_IGNORE and not (math.isfinite(yaw_out) and abs(yaw_out) <= 2.0 * math.pi):
        return yaw_out, rate_out, f"yaw {yaw_out} rad invalid"
    if not mask & _YAW_RATE_IGNORE and not (math.isfinite(rate_out) and abs(rate_out) <= MAX_YAW_RATE_RAD_S):
        return yaw_out, rate_out, f"yaw rate {rate_out} rad/s invalid"
    return yaw_out, rate_out, ""


def _kinematics(mask: int, vel: Vec3, acc: Vec3) -> tuple[Vec3, Vec3, str]:
    velocity, v_error = _pick("velocity", mask, _VEL_BITS, vel, MAX_SPEED_M_S)
    acceleration, a_error = _pick("acceleration", mask, _ACC_BITS, acc, MAX_ACCEL_M_S2)
    return velocity, acceleration, v_error or a_error


def decode_local_ned(msg: mavlink.MAVLink_set_position_target_local_ned_message, snapshot: VehicleSnapshot) -> OffboardPositionTarget | str:
    """SET_POSITION_TARGET_LOCAL_NED -> target in local NED, or the refusal reason."""
    mask, frame = msg.type_mask, msg.coordinate_frame
    if frame not in _LOCAL_FRAMES:
        return f"frame {frame} not supported"
    error = _common_checks(mask)
    position, pos_error = _pick("position", mask, _POS_BITS, (msg.x, msg.y, msg.z), MAX_OFFSET_M)
    velocity, acceleration, kin_error = _kinematics(mask, (msg.vx, msg.vy, msg.vz), (msg.afx, msg.afy, msg.afz))
    yaw, yaw_rate, yaw_error = _yaw_fields(mask, msg.yaw, msg.yaw_rate)
    error = error or pos_error or kin_error or yaw_error
    if error:
        return error
    if frame in _BODY_FRAMES:
        heading = euler_zyx_rad(snapshot.quaternion_wxyz)[2]
        position = _rotate_yaw(position, heading)
        velocity = _rotate_yaw(velocity, heading)
        acceleration = _rotate_yaw(acceleration, heading)
        if yaw == yaw:
            yaw = math.remainder(yaw + heading, 2.0 * math.pi)
    if frame != M.MAV_FRAME_LOCAL_NED:
        position = tuple(p + c for p, c in zip(position, snapshot.position_ned_m))  # type: ignore[assignment]
    return OffboardPositionTarget(position, velocity, acceleration, yaw, yaw_rate)


def decode_global_int(msg: mavlink.MAVLink_set_position_target_global_int_message, snapshot: VehicleSnapshot) -> OffboardPositionTarget | str:
    """SET_POSITION_TARGET_GLOBAL_INT -> target in local NED, or the refusal reason."""
    mask, frame = msg.type_mask, msg.coordinate_frame
    if frame not in _GLOBAL_AMSL | _GLOBAL_RELATIVE:
        return f"frame {frame} not supported"
    error = _common_checks(mask)
    velocity, acceleration, kin_error = _kinematics(mask, (msg.vx, msg.vy, msg.vz), (msg.afx, msg.afy, msg.afz))
    yaw, yaw_rate, yaw_error = _yaw_fields(mask, msg.yaw, msg.yaw_rate)
    home = snapshot.home
    lat = NAN if mask & 1 else msg.lat_int * 1e-7
    lon = NAN if mask & 2 else msg.lon_int * 1e-7
    alt = NAN if mask & 4 else float(msg.alt)
    if not math.isnan(alt) and frame in _GLOBAL_RELATIVE:
        alt += home.altitude_amsl_m
    if not (math.isnan(lat) or -90.0 <= lat <= 90.0) or not (math.isnan(lon) or -180.0 <= lon <= 180.0):
        error = error or f"position {lat}, {lon} invalid"
    if not mask & 4 and not (math.isfinite(alt) and abs(alt - home.altitude_amsl_m) <= MAX_OFFSET_M):
        error = error or f"altitude {alt} m invalid"
    error = error or kin_error or yaw_error
    if error:
        return error
    ned = geodetic_to_ned(
        home.latitude_deg if math.isnan(lat) else lat,
        home.longitude_deg if math.isnan(lon) else lon,
        home.altitude_amsl_m if math.isnan(alt) else alt,
        home.latitude_deg, home.longitude_deg, home.altitude_amsl_m,
    )
    offset, far = _pick("position", mask, _POS_BITS, ned, MAX_OFFSET_M)
    if far:
        return "position too far from home"
    position = tuple(o + h for o, h in zip(offset, home.position_ned_m))
    return OffboardPositionTarget(position, velocity, acceleration, yaw, yaw_rate)  # type: ignore[arg-type]


def decode_attitude_target(msg: mavlink.MAVLink_set_attitude_target_message) -> OffboardAttitudeTarget | str:
    """SET_ATTITUDE_TARGET -> attitude target, or the refusal reason."""
    mask = msg.type_mask
    if mask & 32:
        return "thrust_body is not supported"
    quaternion: tuple[float, float, float, float] = (NAN, NAN, NAN, NAN)
    if not mask & 128:
        q = [float(v) for v in msg.q]
        if not all(math.isfinite(v) for v in q):
            return "quaternion not finite"
        norm = math.sqrt(sum(v * v for v in q))
        if not 0.9 <= norm <= 1.1:
            return f"quaternion norm {norm:.3f} is not 1"
        quaternion = tuple(v / norm for v in q)  # type: ignore[assignment]
    raw_rates = (msg.body_roll_rate, msg.body_pitch_rate, msg.body_yaw_rate)
    rates, error = _pick("body rate", mask, (1, 2, 4), raw_rates, MAX_BODY_RATE_RAD_S)
    if error:
        return error
    thrust = NAN if mask & 64 else float(msg.thrust)
    if not mask & 64 and not 0.0 <= thrust <= 1.0:
        return f"thrust {thrust} outside 0..1"
    if mask & 128 and mask & 7 == 7:
        return "neither attitude nor body rates are set"
    return OffboardAttitudeTarget(quaternion, rates, thrust)
