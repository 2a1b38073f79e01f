"""Payload models, builders, committed JSON Schema files and the sim-time rate schedule."""

from __future__ import annotations

import json
import math

import pydantic
import pytest

from zenoh_support import SCHEMAS, check_payload
from fcsitl.control.types import AppliedWrench, ControllerInternals, TrajectorySetpoint
from fcsitl.vehicle.failsafe import FailsafeState
from fcsitl.vehicle.interface import (
    BatteryState, FlightMode, HomePosition, LandedState, SensorHealth, VehicleSnapshot,
)
from fcsitl.zenoh.payloads import ALL_MODELS, SCHEMA_VERSION, TELEMETRY_MODELS, StatePayload
from fcsitl.zenoh.samples import (
    control_payload, encode, faults_payload, observer_payload, state_payload, status_payload,
    truth_payload,
)
from fcsitl.zenoh.schedule import RateSchedule
from fcsitl.zenoh.schemas import SCHEMA_DIR, schema_documents
from sim.faults import Fault, FaultType, FaultUnit

HOME = HomePosition(47.397742, 8.545594, 488.0, (0.0, 0.0, 0.0))


def _snapshot() -> VehicleSnapshot:
    return VehicleSnapshot(
        t_s=3.0, armed=True, mode=FlightMode.POSCTL, landed_state=LandedState.IN_AIR,
        failsafe_active=False, position_ned_m=(1.0, 2.0, -3.0), velocity_ned_m_s=(0.1, 0.0, 0.0),
        quaternion_wxyz=(1.0, 0.0, 0.0, 0.0), angular_velocity_frd_rad_s=(0.0, 0.0, 0.0),
        latitude_deg=47.39775, longitude_deg=8.5456, altitude_amsl_m=491.0, home=HOME, gps=None,
        battery=BatteryState(16.0, 10.0, math.nan, 0.1), health=SensorHealth(),
        motor_outputs_normalised=(0.5, 0.5, 0.5, 0.5),
        internals=ControllerInternals({"x": 0.1, "yaw": math.nan}, {"z": 0.2},
                                      {"roll_cmd_rad": 0.01, "thrust_cmd_N": 15.0, "fault_rho1": 0.3}),
    )


def test_committed_schema_files_equal_the_generated_ones():
    generated = schema_documents()
    committed = {p.name: p.read_text() for p in SCHEMA_DIR.glob("*.schema.json")}
    assert committed == generated, "run: python -m fcsitl.zenoh.schemas"
    assert set(SCHEMAS) == set(ALL_MODELS)


def test_builders_map_nan_to_null_only_where_the_schema_allows_it():
    s = _snapshot()
    setpoint = TrajectorySetpoint(3.0, position_ned_m=(1.5, math.nan, -3.0))
    control = control_payload("v1", "nptsm2", s, setpoint, AppliedWrench(15.0, (0.0, 0.0, 0.0)))
    assert control["position_setpoint_ned_m"] == (1.5, None, -3.0)
    assert control["position_error_ned_m"] == pytest.approx((-0.5, None, 0.0))
    assert control["attitude_setpoint_rpy_rad"] == (0.01, None, None)
    observer = observer_payload("v1", "nptsm2", 3.0, s.internals)
    assert observer["disturbance_accel_ned_m_s2"] == (0.1, None, None)
    assert observer["disturbance_estimate"] == {"x": 0.1, "yaw": None}
    assert observer["fault_estimate"] == {"rho1": 0.3}
    status = status_payload("v1", s, FailsafeState())
    assert status["battery"]["remaining_fraction"] is None and status["mode"] == "POSCTL"
    assert status["px4_custom_mode"] == FlightMode.POSCTL.custom_mode
    fault = Fault(unit=FaultUnit.MOTOR, instance=2, type=FaultType.STUCK_COMMAND, start_s=1.0)
    faults = faults_payload("v1", 3.0, [(7, fault)])
    assert faults["active_count"] == 1 and faults["faults"][0]["end_s"] is None
    assert faults["faults"][0]["magnitude"] is None
    for topic, payload in [("control", control), ("observer", observer), ("status", status),
                           ("faults", faults), ("state", state_payload("v1", s))]:
        assert payload["schema_version"] == SCHEMA_VERSION
        wire = json.loads(encode(payload))
        check_payload(topic, wire)  # the committed JSON Schema
        model = TELEMETRY_MODELS[topic].model_validate(wire)  # the pydantic model, same fields
        assert set(wire) == set(type(model).model_fields)


def test_every_builder_document_is_its_model_exactly():
    from sim.types import TruthState

    truth = TruthState(2.0, (1.0, 2.0, -3.0), (0.1, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0), (0.0, 0.0, 0.0),
                       (0.0, 0.0, 0.2), (800.0,) * 4, (3.6,) * 4, 14.4, (0.0, 0.0, 0.0),
                       (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (1.0, 0.0, 0.0), False, math.nan)
    document = truth_payload("v1", truth)
    model = TELEMETRY_MODELS["truth"].model_validate(json.loads(encode(document)))
    assert json.loads(model.model_dump_json()) == json.loads(encode(document))


def test_a_non_finite_value_in_a_non_nullable_field_is_refused_by_the_builder():
    s = _snapshot()
    with pytest.raises(ValueError, match="state payload"):
        state_payload("v1", s._replace(position_ned_m=(math.nan, 0.0, 0.0)))
    with pytest.raises(ValueError, match="control payload"):
        control_payload("v1", "nptsm2", s, None, AppliedWrench(math.inf, (0.0, 0.0, 0.0)))


def test_a_nan_in_a_non_nullable_field_is_refused():
    with pytest.raises(pydantic.ValidationError):
        StatePayload(vehicle="v1", t_s=math.nan, position_ned_m=(0, 0, 0), velocity_ned_m_s=(0, 0, 0),
                     latitude_deg=0, longitude_deg=0, altitude_amsl_m=0, altitude_rel_m=0,
                     quaternion_wxyz=(1, 0, 0, 0), euler_rpy_rad=(0, 0, 0),
                     angular_velocity_frd_rad_s=(0, 0, 0))


def test_rate_schedule_keeps_the_mean_rate_on_a_coarse_tick_grid():
    schedule = RateSchedule({"a": 50.0, "b": 20.0, "c": 1.0, "off": 0.0})
    counts = {"a": 0, "b": 0, "c": 0, "off": 0}
    for tick in range(2500):  # 10 s of 4 ms ticks
        for key in schedule.due(tick * 0.004):
            counts[key] += 1
    assert counts == {"a": 500, "b": 200, "c": 10, "off": 0}
