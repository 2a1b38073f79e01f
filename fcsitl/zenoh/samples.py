"""Build the Zenoh payload documents from the vehicle's typed messages (pure functions, no I/O).

Inputs are the seams' own types: VehicleSnapshot (estimate based), TrajectorySetpoint,
AppliedWrench, ControllerInternals, FailsafeState, sim TruthState and FaultSet items.
Each builder returns the JSON document of one payload model of fcsitl/zenoh/payloads.py as a
dict with exactly that model's fields (tests validate every builder against the models and the
published JSON Schemas); `encode` serialises it. Building dicts instead of model instances
keeps per-sample validation off the control loop (a model build costs ~8 us a sample), but
the one rule validation enforced is kept: NaN/Inf become None (JSON null) only in fields whose
schema allows null, and a non-finite value in any other numeric field raises ValueError.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from math import isfinite

from fcsitl.control.types import AppliedWrench, ControllerInternals, TrajectorySetpoint
from fcsitl.vehicle.failsafe import FailsafeState
from fcsitl.vehicle.interface import VehicleSnapshot
from fcsitl.vehicle.rotations import euler_zyx_rad
import pydantic_core

from fcsitl.zenoh.payloads import SCHEMA_VERSION, OptVec3
from sim.faults import Fault
from sim.types import TruthState

_NONE3: OptVec3 = (None, None, None)
_LINEAR = ("x", "y", "z")
_ANGULAR = ("roll", "pitch", "yaw")
_ATTITUDE_CMD = ("roll_cmd_rad", "pitch_cmd_rad", "yaw_cmd_rad")
FAULT_PREFIX = "fault_"
Document = dict[str, object]


def encode(document: Document) -> bytes:
    """The JSON bytes of a payload document."""
    return pydantic_core.to_json(document)


def _require_finite(payload: str, total: float) -> None:
    """`total` is the sum of a document's non-nullable numbers: finite only if each one is."""
    if not isfinite(total):
        raise ValueError(f"{payload} payload: a non-nullable field is NaN or infinite")


def opt(value: float) -> float | None:
    """value, or None when it is NaN or infinite."""
    return value if isfinite(value) else None


def opt3(values: tuple[float, float, float]) -> OptVec3:
    a, b, c = values
    if isfinite(a + b + c):  # the sum is finite only when every term is
        return (a, b, c)
    return (opt(a), opt(b), opt(c))


def _error3(estimate: tuple[float, float, float], setpoint: OptVec3) -> OptVec3:
    (e1, e2, e3), (s1, s2, s3) = estimate, setpoint
    return (None if s1 is None else e1 - s1, None if s2 is None else e2 - s2,
            None if s3 is None else e3 - s3)


def _wrap_pi(angle_rad: float) -> float:
    return (angle_rad + math.pi) % (2.0 * math.pi) - math.pi


def _channels(values: Mapping[str, float], names: tuple[str, str, str]) -> OptVec3:
    a, b, c = (values.get(n, math.nan) for n in names)
    return opt3((a, b, c))


def state_payload(vehicle: str, s: VehicleSnapshot) -> Document:
    """StatePayload document."""
    euler = euler_zyx_rad(s.quaternion_wxyz)
    altitude_rel_m = s.altitude_amsl_m - s.home.altitude_amsl_m
    _require_finite("state", s.t_s + sum(s.position_ned_m) + sum(s.velocity_ned_m_s)
                    + s.latitude_deg + s.longitude_deg + s.altitude_amsl_m + altitude_rel_m
                    + sum(s.quaternion_wxyz) + sum(euler) + sum(s.angular_velocity_frd_rad_s))
    return {
        "schema_version": SCHEMA_VERSION,
        "vehicle": vehicle,
        "t_s": s.t_s,
        "position_ned_m": s.position_ned_m,
        "velocity_ned_m_s": s.velocity_ned_m_s,
        "latitude_deg": s.latitude_deg,
        "longitude_deg": s.longitude_deg,
        "altitude_amsl_m": s.altitude_amsl_m,
        "altitude_rel_m": altitude_rel_m,
        "quaternion_wxyz": s.quaternion_wxyz,
        "euler_rpy_rad": euler,
        "angular_velocity_frd_rad_s": s.angular_velocity_frd_rad_s,
    }


def status_payload(vehicle: str, s: VehicleSnapshot, failsafe: FailsafeState) -> Document:
    """StatusPayload document."""
    h, b = s.health, s.battery
    _require_finite("status", s.t_s)
    return {
        "schema_version": SCHEMA_VERSION,
        "vehicle": vehicle,
        "t_s": s.t_s,
        "mode": s.mode.name,
        "px4_custom_mode": s.mode.custom_mode,
        "armed": s.armed,
        "landed_state": s.landed_state.name,
        "failsafe_active": s.failsafe_active,
        "failsafe_action": failsafe.action.name,
        "failsafe_cause": failsafe.cause.name if failsafe.cause is not None else None,
        "health": {"gyro": h.gyro, "accel": h.accel, "mag": h.mag, "baro": h.baro, "gps": h.gps,
                   "battery": h.battery, "motors": h.motors, "prearm_ok": h.prearm_ok},
        "battery": {"voltage_V": opt(b.voltage_V), "current_A": opt(b.current_A),
                    "remaining_fraction": opt(b.remaining_fraction), "consumed_Ah": opt(b.consumed_Ah)},
        "gps_fix_type": s.gps.fix_type if s.gps is not None else 0,
        "gps_satellites": s.gps.satellites_visible if s.gps is not None else 0,
        "mission_seq": s.mission.current_seq,
        "mission_total": s.mission.total,
    }


def control_payload(vehicle: str, controller: str, s: VehicleSnapshot,
                    setpoint: TrajectorySetpoint | None, applied: AppliedWrench) -> Document:
    """ControlPayload document."""
    extra = s.internals.extra
    pos_sp = opt3(setpoint.position_ned_m) if setpoint is not None else _NONE3
    vel_sp = opt3(setpoint.velocity_ned_m_s) if setpoint is not None else _NONE3
    att_sp = _channels(extra, _ATTITUDE_CMD)
    (e1, e2, e3), (a1, a2, a3) = euler_zyx_rad(s.quaternion_wxyz), att_sp
    attitude_error = (None if a1 is None else _wrap_pi(e1 - a1), None if a2 is None else _wrap_pi(e2 - a2),
                      None if a3 is None else _wrap_pi(e3 - a3))
    motors = list(s.motor_outputs_normalised)
    _require_finite("control", s.t_s + applied.thrust_N + sum(applied.torque_frd_Nm) + sum(motors)
                    + sum(s.position_ned_m) + sum(s.velocity_ned_m_s) + e1 + e2 + e3)
    return {
        "schema_version": SCHEMA_VERSION,
        "vehicle": vehicle,
        "t_s": s.t_s,
        "controller": controller,
        "position_setpoint_ned_m": pos_sp,
        "velocity_setpoint_ned_m_s": vel_sp,
        "yaw_setpoint_rad": opt(setpoint.yaw_rad) if setpoint is not None else None,
        "position_error_ned_m": _error3(s.position_ned_m, pos_sp),
        "velocity_error_ned_m_s": _error3(s.velocity_ned_m_s, vel_sp),
        "attitude_setpoint_rpy_rad": att_sp,
        "attitude_error_rpy_rad": attitude_error,
        "thrust_setpoint_N": opt(extra["thrust_cmd_N"]) if "thrust_cmd_N" in extra else None,
        "thrust_N": applied.thrust_N,
        "torque_frd_Nm": applied.torque_frd_Nm,
        "sliding": {k: opt(v) for k, v in s.internals.sliding.items()},
        "motor_commands_normalised": motors,
    }


def observer_payload(vehicle: str, controller: str, t_s: float,
                     internals: ControllerInternals) -> Document:
    """ObserverPayload document."""
    d = internals.disturbance_estimate
    _require_finite("observer", t_s)
    return {
        "schema_version": SCHEMA_VERSION,
        "vehicle": vehicle,
        "t_s": t_s,
        "controller": controller,
        "disturbance_accel_ned_m_s2": _channels(d, _LINEAR),
        "disturbance_angular_accel_rpy_rad_s2": _channels(d, _ANGULAR),
        "disturbance_estimate": {k: opt(v) for k, v in d.items()},
        "fault_estimate": {k.removeprefix(FAULT_PREFIX): opt(v) for k, v in internals.extra.items()
                           if k.startswith(FAULT_PREFIX)},
    }


def faults_payload(vehicle: str, t_s: float, faults: list[tuple[int, Fault]]) -> Document:
    """FaultsPayload document."""
    records = [
        {"id": i, "unit": f.unit.value, "instance": f.instance, "type": f.type.value,
         "magnitude": opt(f.magnitude), "start_s": f.start_s, "end_s": opt(f.end_s),
         "ramp_s": f.ramp_s, "active": f.active(t_s)}
        for i, f in faults
    ]
    _require_finite("faults", t_s + sum(f.start_s + f.ramp_s for _, f in faults))
    return {"schema_version": SCHEMA_VERSION, "vehicle": vehicle, "t_s": t_s,
            "active_count": sum(r["active"] for r in records), "faults": records}


def truth_payload(vehicle: str, t: TruthState) -> Document:
    """TruthPayload document."""
    rotor_speed, motor_thrust = list(t.rotor_speed_rad_s), list(t.motor_thrust_N)
    _require_finite("truth", t.t_s + sum(t.position_ned_m) + sum(t.velocity_ned_m_s)
                    + sum(t.acceleration_ned_m_s2) + sum(t.quaternion_wxyz)
                    + sum(t.angular_velocity_frd_rad_s) + sum(rotor_speed) + sum(motor_thrust)
                    + t.thrust_N + sum(t.torque_frd_Nm) + sum(t.disturbance_force_ned_N)
                    + sum(t.disturbance_torque_frd_Nm) + sum(t.wind_ned_m_s))
    return {
        "schema_version": SCHEMA_VERSION,
        "vehicle": vehicle,
        "t_s": t.t_s,
        "position_ned_m": t.position_ned_m,
        "velocity_ned_m_s": t.velocity_ned_m_s,
        "acceleration_ned_m_s2": t.acceleration_ned_m_s2,
        "quaternion_wxyz": t.quaternion_wxyz,
        "angular_velocity_frd_rad_s": t.angular_velocity_frd_rad_s,
        "rotor_speed_rad_s": rotor_speed,
        "motor_thrust_N": motor_thrust,
        "thrust_N": t.thrust_N,
        "torque_frd_Nm": t.torque_frd_Nm,
        "disturbance_force_ned_N": t.disturbance_force_ned_N,
        "disturbance_torque_frd_Nm": t.disturbance_torque_frd_Nm,
        "wind_ned_m_s": t.wind_ned_m_s,
        "on_ground": t.on_ground,
    }
