"""Telemetry encoders: `VehicleSnapshot` -> pymavlink messages (units converted here).

Each encoder takes the snapshot and a `TelemetryContext` and returns a list of messages (empty
when there is nothing to say, e.g. GPS_RAW_INT while the GPS is off). Times: `time_boot_ms` and
`time_usec` are simulated time since boot; SYSTEM_TIME.time_unix_usec is wall time. Integer
fields are clamped to their MAVLink range; NaN becomes the field's "unknown" value.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from pymavlink.dialects.v20 import common as mavlink

from fcsitl.vehicle.interface import FlightMode, VehicleSnapshot

M = mavlink
UINT16_MAX = 65535
INT16_MAX = 32767

# MAV_SYS_STATUS_SENSOR bits
GYRO, ACCEL, MAG, BARO, GPS = 1, 2, 4, 8, 32
ANGULAR_RATE, ATTITUDE, YAW, Z, XY, MOTORS = 1024, 2048, 4096, 8192, 16384, 32768
GEOFENCE, AHRS, BATTERY, PREARM = 1 << 20, 1 << 21, 1 << 25, 1 << 28
SENSORS_PRESENT = (
    GYRO | ACCEL | MAG | BARO | GPS | ANGULAR_RATE | ATTITUDE | YAW | Z | XY | MOTORS
    | GEOFENCE | AHRS | BATTERY | PREARM
)


@dataclass(frozen=True, slots=True)
class TelemetryContext:
    """What encoders need besides the snapshot. Battery thresholds are fractions 0..1."""

    unix_time_s: float
    battery_low: float = 0.15
    battery_critical: float = 0.07
    battery_emergency: float = 0.05
    # Extra NAMED_VALUE_FLOAT pairs (faults, real-time figures), asked for only when encoded.
    named_values: Callable[[], tuple[tuple[str, float], ...]] = tuple


def clamp_int(value: float, low: int, high: int, unknown: int) -> int:
    """round(value) clamped to [low, high]; `unknown` for NaN."""
    if value != value:
        return unknown
    if value == math.inf:
        return high
    if value == -math.inf:
        return low
    return max(low, min(high, int(round(value))))


def euler_zyx_rad(q: tuple[float, float, float, float]) -> tuple[float, float, float]:
    """(roll, pitch, yaw) in rad of a (w, x, y, z) quaternion, ZYX convention."""
    w, x, y, z = q
    roll = math.atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2.0 * (w * y - z * x))))
    yaw = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    return roll, pitch, yaw


def _boot_ms(s: VehicleSnapshot) -> int:
    return clamp_int(s.t_s * 1e3, 0, 2**32 - 1, 0)


def _usec(s: VehicleSnapshot) -> int:
    return clamp_int(s.t_s * 1e6, 0, 2**64 - 1, 0)


def sensor_health_bits(s: VehicleSnapshot) -> int:
    """SYS_STATUS health bitmap, truthful from `s.health` and the GPS state."""
    h = s.health
    gps_ok = h.gps and s.gps is not None and s.gps.fix_type >= 3
    bits = GEOFENCE
    bits |= (GYRO | ANGULAR_RATE) if h.gyro else 0
    bits |= ACCEL if h.accel else 0
    bits |= (MAG | YAW) if h.mag else 0
    bits |= BARO if h.baro else 0
    bits |= (GPS | XY) if gps_ok else 0
    bits |= (ATTITUDE | AHRS) if h.gyro and h.accel else 0
    bits |= Z if h.baro or gps_ok else 0
    bits |= BATTERY if h.battery else 0
    bits |= MOTORS if h.motors else 0
    bits |= PREARM if h.prearm_ok else 0
    return bits


def encode_sys_status(s: VehicleSnapshot, ctx: TelemetryContext) -> list:
    b = s.battery
    return [
        M.MAVLink_sys_status_message(
            SENSORS_PRESENT, SENSORS_PRESENT, sensor_health_bits(s), 0,
            clamp_int(b.voltage_V * 1e3, 0, UINT16_MAX - 1, UINT16_MAX),
            clamp_int(b.current_A * 1e2, -1, INT16_MAX, -1),
            clamp_int(b.remaining_fraction * 100.0, 0, 100, -1),
            0, 0, 0, 0, 0, 0,
        )
    ]


def encode_extended_sys_state(s: VehicleSnapshot, ctx: TelemetryContext) -> list:
    return [M.MAVLink_extended_sys_state_message(M.MAV_VTOL_STATE_UNDEFINED, int(s.landed_state))]


def encode_attitude(s: VehicleSnapshot, ctx: TelemetryContext) -> list:
    roll, pitch, yaw = euler_zyx_rad(s.quaternion_wxyz)
    p, q, r = s.angular_velocity_frd_rad_s
    return [M.MAVLink_attitude_message(_boot_ms(s), roll, pitch, yaw, p, q, r)]


def encode_attitude_quaternion(s: VehicleSnapshot, ctx: TelemetryContext) -> list:
    w, x, y, z = s.quaternion_wxyz
    p, q, r = s.angular_velocity_frd_rad_s
    return [M.MAVLink_attitude_quaternion_message(_boot_ms(s), w, x, y, z, p, q, r, [0, 0, 0, 0])]


def encode_local_position_ned(s: VehicleSnapshot, ctx: TelemetryContext) -> list:
    return [M.MAVLink_local_position_ned_message(_boot_ms(s), *s.position_ned_m, *s.velocity_ned_m_s)]


def _heading_cdeg(s: VehicleSnapshot) -> int:
    yaw_deg = math.degrees(euler_zyx_rad(s.quaternion_wxyz)[2]) % 360.0
    return clamp_int(yaw_deg * 100.0, 0, 35999, UINT16_MAX)


def encode_global_position_int(s: VehicleSnapshot, ctx: TelemetryContext) -> list:
    vn, ve, vd = s.velocity_ned_m_s
    return [
        M.MAVLink_global_position_int_message(
            _boot_ms(s),
            clamp_int(s.latitude_deg * 1e7, -900000000, 900000000, 0),
            clamp_int(s.longitude_deg * 1e7, -1800000000, 1800000000, 0),
            clamp_int(s.altitude_amsl_m * 1e3, -(2**31), 2**31 - 1, 0),
            clamp_int((s.altitude_amsl_m - s.home.altitude_amsl_m) * 1e3, -(2**31), 2**31 - 1, 0),
            clamp_int(vn * 100.0, -INT16_MAX, INT16_MAX, 0),
            clamp_int(ve * 100.0, -INT16_MAX, INT16_MAX, 0),
            clamp_int(vd * 100.0, -INT16_MAX, INT16_MAX, 0),
            _heading_cdeg(s),
        )
    ]


def encode_gps_raw_int(s: VehicleSnapshot, ctx: TelemetryContext) -> list:
    g = s.gps
    if g is None:
        return []
    vn, ve, _ = g.velocity_ned_m_s
    speed = math.hypot(vn, ve)
    cog = clamp_int((math.degrees(math.atan2(ve, vn)) % 360.0) * 100.0, 0, 35999, UINT16_MAX)
    return [
        M.MAVLink_gps_raw_int_message(
            _usec(s), g.fix_type,
            clamp_int(g.latitude_deg * 1e7, -900000000, 900000000, 0),
            clamp_int(g.longitude_deg * 1e7, -1800000000, 1800000000, 0),
            clamp_int(g.altitude_amsl_m * 1e3, -(2**31), 2**31 - 1, 0),
            clamp_int(g.eph_m * 100.0, 0, UINT16_MAX - 1, UINT16_MAX),
            clamp_int(g.epv_m * 100.0, 0, UINT16_MAX - 1, UINT16_MAX),
            clamp_int(speed * 100.0, 0, UINT16_MAX - 1, UINT16_MAX),
            cog if speed > 0.2 else UINT16_MAX,
            clamp_int(g.satellites_visible, 0, 254, 255),
            clamp_int(g.altitude_amsl_m * 1e3, -(2**31), 2**31 - 1, 0),
            clamp_int(g.eph_m * 1e3, 0, 2**32 - 1, 0),
            clamp_int(g.epv_m * 1e3, 0, 2**32 - 1, 0),
            0, 0, 0,
        )
    ]


def encode_home_position(s: VehicleSnapshot, ctx: TelemetryContext) -> list:
    h = s.home
    return [
        M.MAVLink_home_position_message(
            clamp_int(h.latitude_deg * 1e7, -900000000, 900000000, 0),
            clamp_int(h.longitude_deg * 1e7, -1800000000, 1800000000, 0),
            clamp_int(h.altitude_amsl_m * 1e3, -(2**31), 2**31 - 1, 0),
            *h.position_ned_m, [1.0, 0.0, 0.0, 0.0], 0.0, 0.0, 0.0, _usec(s),
        )
    ]


def _charge_state(remaining: float, ctx: TelemetryContext) -> int:
    if remaining != remaining:
        return M.MAV_BATTERY_CHARGE_STATE_UNDEFINED
    if remaining <= ctx.battery_emergency:
        return M.MAV_BATTERY_CHARGE_STATE_EMERGENCY
    if remaining <= ctx.battery_critical:
        return M.MAV_BATTERY_CHARGE_STATE_CRITICAL
    if remaining <= ctx.battery_low:
        return M.MAV_BATTERY_CHARGE_STATE_LOW
    return M.MAV_BATTERY_CHARGE_STATE_OK


def encode_battery_status(s: VehicleSnapshot, ctx: TelemetryContext) -> list:
    b = s.battery
    voltages = [clamp_int(b.voltage_V * 1e3, 0, UINT16_MAX - 1, UINT16_MAX)] + [UINT16_MAX] * 9
    return [
        M.MAVLink_battery_status_message(
            0, M.MAV_BATTERY_FUNCTION_ALL, M.MAV_BATTERY_TYPE_LIPO, INT16_MAX, voltages,
            clamp_int(b.current_A * 1e2, -1, INT16_MAX, -1),
            clamp_int(b.consumed_Ah * 1e3, -1, 2**31 - 1, -1),
            -1,
            clamp_int(b.remaining_fraction * 100.0, 0, 100, -1),
            0, _charge_state(b.remaining_fraction, ctx), [0, 0, 0, 0], 0, 0,
        )
    ]


def encode_vfr_hud(s: VehicleSnapshot, ctx: TelemetryContext) -> list:
    vn, ve, vd = s.velocity_ned_m_s
    speed = math.hypot(vn, ve)
    outputs = [u for u in s.motor_outputs_normalised if u == u]
    throttle = 100.0 * sum(outputs) / len(outputs) if outputs and s.armed else 0.0
    heading = _heading_cdeg(s)
    return [
        M.MAVLink_vfr_hud_message(
            speed, speed, 0 if heading == UINT16_MAX else heading // 100,
            clamp_int(throttle, 0, 100, 0), s.altitude_amsl_m, -vd,
        )
    ]


def encode_altitude(s: VehicleSnapshot, ctx: TelemetryContext) -> list:
    amsl = s.altitude_amsl_m
    nan = math.nan
    return [
        M.MAVLink_altitude_message(
            _usec(s), amsl, amsl, -s.position_ned_m[2], amsl - s.home.altitude_amsl_m, nan, nan
        )
    ]


def encode_system_time(s: VehicleSnapshot, ctx: TelemetryContext) -> list:
    return [M.MAVLink_system_time_message(clamp_int(ctx.unix_time_s * 1e6, 0, 2**64 - 1, 0), _boot_ms(s))]


def encode_servo_output_raw(s: VehicleSnapshot, ctx: TelemetryContext) -> list:
    pwm = [
        clamp_int(1000.0 + 1000.0 * u, 1000, 2000, 1000) if s.armed else 1000
        for u in s.motor_outputs_normalised[:16]
    ]
    pwm += [0] * (16 - len(pwm))
    return [M.MAVLink_servo_output_raw_message(_usec(s) & 0xFFFFFFFF, 0, *pwm)]


def encode_mission_current(s: VehicleSnapshot, ctx: TelemetryContext) -> list:
    m = s.mission
    total = m.total if m.total > 0 else UINT16_MAX
    in_mission = 1 if s.mode is FlightMode.MISSION else 2 if m.total > 0 else 0
    return [M.MAVLink_mission_current_message(clamp_int(m.current_seq, 0, UINT16_MAX, 0), total, m.state, in_mission)]


# NAMED_VALUE_FLOAT names are char[10]: prefix 'd_' disturbance estimate, 's_' sliding variable.
def _named_values(s: VehicleSnapshot) -> list[tuple[str, float]]:
    i = s.internals
    pairs = [(f"d_{k}", v) for k, v in i.disturbance_estimate.items()]
    pairs += [(f"s_{k}", v) for k, v in i.sliding.items()]
    pairs += list(i.extra.items())
    return [(name[:10], value) for name, value in pairs]


def encode_named_value_float(s: VehicleSnapshot, ctx: TelemetryContext) -> list:
    ms = _boot_ms(s)
    pairs = _named_values(s) + [(name[:10], value) for name, value in ctx.named_values()]
    return [M.MAVLink_named_value_float_message(ms, name.encode(), value) for name, value in pairs]


_DEBUG_VECTORS = (
    ("DIST_XYZ", "disturbance_estimate", ("x", "y", "z")),
    ("DIST_RPY", "disturbance_estimate", ("roll", "pitch", "yaw")),
    ("SLID_XYZ", "sliding", ("x", "y", "z")),
    ("SLID_RPY", "sliding", ("roll", "pitch", "yaw")),
)


def encode_debug_vect(s: VehicleSnapshot, ctx: TelemetryContext) -> list:
    """DEBUG_VECT per channel group present; missing channels are NaN."""
    out = []
    for name, group, keys in _DEBUG_VECTORS:
        values = getattr(s.internals, group)
        if any(k in values for k in keys):
            xyz = [values.get(k, math.nan) for k in keys]
            out.append(M.MAVLink_debug_vect_message(name.encode(), _usec(s), *xyz))
    return out


Encoder = Callable[[VehicleSnapshot, TelemetryContext], list]

ENCODERS: dict[int, Encoder] = {
    M.MAVLINK_MSG_ID_SYS_STATUS: encode_sys_status,
    M.MAVLINK_MSG_ID_EXTENDED_SYS_STATE: encode_extended_sys_state,
    M.MAVLINK_MSG_ID_ATTITUDE: encode_attitude,
    M.MAVLINK_MSG_ID_ATTITUDE_QUATERNION: encode_attitude_quaternion,
    M.MAVLINK_MSG_ID_LOCAL_POSITION_NED: encode_local_position_ned,
    M.MAVLINK_MSG_ID_GLOBAL_POSITION_INT: encode_global_position_int,
    M.MAVLINK_MSG_ID_GPS_RAW_INT: encode_gps_raw_int,
    M.MAVLINK_MSG_ID_HOME_POSITION: encode_home_position,
    M.MAVLINK_MSG_ID_BATTERY_STATUS: encode_battery_status,
    M.MAVLINK_MSG_ID_VFR_HUD: encode_vfr_hud,
    M.MAVLINK_MSG_ID_ALTITUDE: encode_altitude,
    M.MAVLINK_MSG_ID_SYSTEM_TIME: encode_system_time,
    M.MAVLINK_MSG_ID_SERVO_OUTPUT_RAW: encode_servo_output_raw,
    M.MAVLINK_MSG_ID_MISSION_CURRENT: encode_mission_current,
    M.MAVLINK_MSG_ID_NAMED_VALUE_FLOAT: encode_named_value_float,
    M.MAVLINK_MSG_ID_DEBUG_VECT: encode_debug_vect,
}
