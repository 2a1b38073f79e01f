"""Zenoh payloads: one pydantic model per key, the single definition of each JSON document.

Every payload carries `schema_version`, the vehicle name and `t_s` (simulated time, s, of the
sample). Frames and units are in the field names (NED world, FRD body, SI, radians, geodetic
degrees). JSON has no NaN: `null` means "not available" (an uncommanded setpoint axis, an
unknown battery value, a fault with no end) and appears only in fields typed `... | None`.
The JSON Schema files in docs/schemas/ are generated from these models (fcsitl.zenoh.schemas).
"""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict

SCHEMA_VERSION = 1

Vec3 = tuple[float, float, float]
Quat = tuple[float, float, float, float]
OptVec3 = tuple[float | None, float | None, float | None]
OptFloat = float | None


class Payload(BaseModel):
    """Common header of every payload."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)

    schema_version: Literal[1] = SCHEMA_VERSION
    vehicle: str
    t_s: float


class StatePayload(Payload):
    """`fcsitl/<vehicle>/state`: the flight controller's state estimate (not plant truth).

    Euler angles are ZYX (roll, pitch, yaw) of body FRD relative to NED; altitude_rel_m is
    height above home (positive up).
    """

    position_ned_m: Vec3
    velocity_ned_m_s: Vec3
    latitude_deg: float
    longitude_deg: float
    altitude_amsl_m: float
    altitude_rel_m: float
    quaternion_wxyz: Quat
    euler_rpy_rad: Vec3
    angular_velocity_frd_rad_s: Vec3


class Health(BaseModel):
    """Per-sensor health flags (True = healthy) and the pre-arm check result."""

    model_config = ConfigDict(extra="forbid")

    gyro: bool
    accel: bool
    mag: bool
    baro: bool
    gps: bool
    battery: bool
    motors: bool
    prearm_ok: bool


class Battery(BaseModel):
    """Battery state; null = unknown."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)

    voltage_V: OptFloat
    current_A: OptFloat
    remaining_fraction: OptFloat
    consumed_Ah: OptFloat


class StatusPayload(Payload):
    """`fcsitl/<vehicle>/status`: mode, arming, landed state, health, battery, failsafe.

    mode is the PX4 mode flown now (a failsafe's mode while one is active); px4_custom_mode is
    the HEARTBEAT custom_mode encoding of it; landed_state a MAV_LANDED_STATE name;
    failsafe_action / failsafe_cause are PX4 failsafe names (cause null when none).
    Published on change (of anything but the battery) and periodically.
    """

    mode: str
    px4_custom_mode: int
    armed: bool
    landed_state: Literal["UNDEFINED", "ON_GROUND", "IN_AIR", "TAKEOFF", "LANDING"]
    failsafe_active: bool
    failsafe_action: str
    failsafe_cause: str | None
    health: Health
    battery: Battery
    gps_fix_type: int
    gps_satellites: int
    mission_seq: int
    mission_total: int


class ControlPayload(Payload):
    """`fcsitl/<vehicle>/control`: setpoints, tracking errors, sliding variables, actuation.

    Setpoint axes that are not commanded are null, and so are their tracking errors
    (error = estimate - setpoint). attitude_setpoint_rpy_rad / thrust_setpoint_N are what the
    position loop asked of the attitude loop; thrust_N / torque_frd_Nm are the wrench actually
    applied after allocation and saturation. sliding holds the controller's sliding variables
    by channel (x, y, z, roll, pitch, yaw; channels a law lacks are absent).
    motor_commands_normalised: 0..1 per motor, PX4 order (empty under idealised actuation).
    """

    controller: str
    position_setpoint_ned_m: OptVec3
    velocity_setpoint_ned_m_s: OptVec3
    yaw_setpoint_rad: OptFloat
    position_error_ned_m: OptVec3
    velocity_error_ned_m_s: OptVec3
    attitude_setpoint_rpy_rad: OptVec3
    attitude_error_rpy_rad: OptVec3
    thrust_setpoint_N: OptFloat
    thrust_N: float
    torque_frd_Nm: Vec3
    sliding: dict[str, OptFloat]
    motor_commands_normalised: list[float]


class ObserverPayload(Payload):
    """`fcsitl/<vehicle>/observer`: the controller's lumped-disturbance and fault estimates.

    Per channel, in the channel's acceleration units: x, y, z in m/s^2 (NED), roll, pitch,
    yaw in rad/s^2; null where the controller has no observer on that channel.
    fault_estimate: the controller's fault-observer outputs by name (empty when it has none).
    """

    controller: str
    disturbance_accel_ned_m_s2: OptVec3
    disturbance_angular_accel_rpy_rad_s2: OptVec3
    disturbance_estimate: dict[str, OptFloat]
    fault_estimate: dict[str, OptFloat]


class FaultRecord(BaseModel):
    """One injected fault (sim/faults.py Fault) with its id and whether it acts now.

    magnitude null = the type's default; end_s null = no end.
    """

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)

    id: int
    unit: str
    instance: int
    type: str
    magnitude: OptFloat
    start_s: float
    end_s: OptFloat
    ramp_s: float
    active: bool


class FaultsPayload(Payload):
    """`fcsitl/<vehicle>/faults`: the injected faults; published on change and periodically."""

    active_count: int
    faults: list[FaultRecord]


class TruthPayload(Payload):
    """`fcsitl/<vehicle>/truth`: PLANT GROUND TRUTH (what really happens), not the estimate.

    For evaluation and visualisation only; the controller never sees it.
    """

    position_ned_m: Vec3
    velocity_ned_m_s: Vec3
    acceleration_ned_m_s2: Vec3
    quaternion_wxyz: Quat
    angular_velocity_frd_rad_s: Vec3
    rotor_speed_rad_s: list[float]
    motor_thrust_N: list[float]
    thrust_N: float
    torque_frd_Nm: Vec3
    disturbance_force_ned_N: Vec3
    disturbance_torque_frd_Nm: Vec3
    wind_ned_m_s: Vec3
    on_ground: bool


class ParamsPayload(Payload):
    """Reply of the `fcsitl/<vehicle>/params` queryable: every parameter by PX4 name."""

    params: dict[str, float | int]


class InfoPayload(Payload):
    """Reply of the `fcsitl/<vehicle>/info` queryable: identity, versions, ports.

    gains: the controller's gains file (configs/controllers/NAME.toml stem, else its path);
    mavlink: link name -> bound local "HOST:PORT"; zenoh_endpoints: where this vehicle listens;
    rates_hz: the configured publication rate per key.
    """

    sysid: int
    instance: int
    airframe: str
    controller: str
    gains: str
    versions: dict[str, str]
    mavlink: dict[str, str]
    zenoh_endpoints: list[str]
    home_latitude_deg: float
    home_longitude_deg: float
    home_altitude_amsl_m: float
    rates_hz: dict[str, float]


TELEMETRY_MODELS: dict[str, type[Payload]] = {
    "state": StatePayload,
    "status": StatusPayload,
    "control": ControlPayload,
    "observer": ObserverPayload,
    "faults": FaultsPayload,
    "truth": TruthPayload,
}
QUERY_MODELS: dict[str, type[Payload]] = {"params": ParamsPayload, "info": InfoPayload}
ALL_MODELS: dict[str, type[Payload]] = {**TELEMETRY_MODELS, **QUERY_MODELS}
